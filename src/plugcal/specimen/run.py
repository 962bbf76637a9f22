"""Run a puncture test and write its outputs (shared by the CLI and the workflow)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io import atomic_directory, atomic_write_csv, atomic_write_json


def _snapshot_writer(directory: Path, store: dict):
    from ..dem.vtk import write_vtp

    def snap(stage, sim):
        i, j, intact = sim.bonds()
        x = sim.positions()
        broken = np.zeros(len(x), np.int64)
        np.add.at(broken, i[~intact], 1)
        np.add.at(broken, j[~intact], 1)
        store[stage] = {"x": x.copy(), "cone_z": float(sim.wall_position("cone")[2])}
        if directory is not None:
            write_vtp(directory / f"stage_{stage}.vtp", x,
                      {"radius": sim.radii(), "velocity": sim.velocities(), "broken_bonds": broken},
                      lines=np.column_stack([i[intact], j[intact]]))

    return snap


def puncture_to_directory(block, params, spec, materials, interactions, out, snapshots=False,
                          figures=False, log=None):
    """Run :func:`~plugcal.specimen.puncture.run_puncture` and write ``out`` atomically.

    Writes ``result.json``, ``force_displacement.csv`` (dense), ``samples_10hz.csv``,
    ``final_state.npz`` (positions, radii, bond pairs and their state), and optionally
    ``stage_[a-d].vtp`` and PNG renders. Returns the result record.
    """
    from .puncture import run_puncture

    def progress(frac, eta):
        if log:
            log(f"progress {100 * frac:5.1f} % of the stroke, ETA {eta:6.1f} s")

    with atomic_directory(out) as tmp:
        stages: dict = {}
        snap = _snapshot_writer(tmp if snapshots else None, stages) if (snapshots or figures) else None
        run = run_puncture(block, params, spec, materials, interactions, progress=progress, snapshot=snap)
        sim = run["simulation"]
        result = run["result"]
        atomic_write_csv(tmp / "force_displacement.csv", run["curve"])
        atomic_write_csv(tmp / "samples_10hz.csv", run["samples"])
        i, j, intact = sim.bonds()
        np.savez_compressed(tmp / "final_state.npz", x=sim.positions(), r=sim.radii(),
                            x0=block.x, bond_i=i, bond_j=j, bond_intact=intact,
                            cone_apex_z=sim.wall_position("cone")[2])
        if figures:
            from .renders import render_block, render_cut, render_stages

            (tmp / "block.png").write_bytes(render_block(block.x, block.r, i, j))
            (tmp / "cut.png").write_bytes(render_cut(block.x, sim.positions(), block.r, i, j, intact,
                                                     cone=spec.cone, apex_z=float(sim.wall_position("cone")[2])))
            (tmp / "stages.png").write_bytes(render_stages(stages, block.r, spec.cone))
        atomic_write_json(tmp / "result.json", result)
    return result
