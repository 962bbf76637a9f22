"""Run a puncture test and write its outputs (shared by the CLI and the workflow), and read
a run directory's feature series back (the report)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import PlugcalError
from ..io import atomic_directory, atomic_write_csv, atomic_write_json, read_json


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


def feature_series(run_dir) -> tuple[np.ndarray, np.ndarray, dict]:
    """The force–displacement series a run's curve features were computed from, read back
    from its directory (as :func:`puncture_to_directory` wrote it).

    The series is the run's ``puncture.peak_series``: the forward stroke of
    ``force_displacement.csv`` (``force_smoothed_n`` for ``smoothed``, ``force_n`` for
    ``interval``) or ``samples_10hz.csv`` (``sampled``), so that the features recorded in
    ``result.json`` lie on the curve drawn.

    Parameters
    ----------
    run_dir : path
        A run directory ``<stage>/runs/<run>/``.

    Returns
    -------
    (ndarray, ndarray, dict)
        Displacement from the trigger point [m], force [N], and the run's ``result.json``.

    Raises
    ------
    PlugcalError
        A missing file, or a ``result.json`` without ``features`` (written before the curve
        features existed: rerun its DEM job).
    """
    import pandas as pd

    run_dir = Path(run_dir)
    result = read_json(run_dir / "result.json")
    if "features" not in result:
        raise PlugcalError(f"{run_dir / 'result.json'}: no curve features (written before they existed; "
                           f"rerun this DEM job)")
    series = result.get("puncture", {}).get("peak_series", "smoothed")
    name = "samples_10hz.csv" if series == "sampled" else "force_displacement.csv"
    path = run_dir / name
    if not path.is_file():
        raise PlugcalError(f"{path}: not found (a run directory holds it beside result.json)")
    table = pd.read_csv(path)
    disp = table["displacement_m"].to_numpy(float)
    if series == "sampled":             # the 10 Hz samples start at the trigger and stop at the bottom
        return disp, table["force_n"].to_numpy(float), result
    # the forward stroke as run_puncture selects it: after the trigger, up to the deepest point
    forward = (disp >= 0) & (np.arange(len(disp)) <= int(np.argmax(disp)))
    column = "force_smoothed_n" if series == "smoothed" else "force_n"
    return disp[forward], table[column].to_numpy(float)[forward], result
