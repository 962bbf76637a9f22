"""The engine benchmarks' common test object: the config's block, bonded at a contact radius.

Imported by the scripts next to it (``from paper_block import bonded_block``), with

* :func:`puncture`: one whole puncture test, as a workflow job runs it;
* :func:`design_point`: a finished workflow's design point, with its specimen;
* :func:`force_evaluation`, :func:`bond_evaluation`: one call of the engine's force pass
  or bond kernel on a simulation's own arrays;
* :func:`engine_module_at`: an engine module as an older commit had it (for side-by-side
  timings against the code a change replaced);
* :func:`median_us`: their timer.
"""

from __future__ import annotations

import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from plugcal.dem import BondModel, Simulation  # noqa: E402
from plugcal.dem.bond import bond_forces  # noqa: E402
from plugcal.io import read_yaml  # noqa: E402
from plugcal.specimen.block import Block, block_scene, generate_block  # noqa: E402
from plugcal.specimen.puncture import BondParams, run_puncture  # noqa: E402
from plugcal.specimen.setup import (block_spec_from_config, materials_from_config,  # noqa: E402
                                    puncture_spec_from_config)

#: the paper's optimum bond set (S_n, S_t [N/m³], σ_c, τ_c [Pa], R_B [m])
PAPER_OPTIMUM = BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.813e-3)


def bonded_block(seed=20230617, config=ROOT / "config/config.yaml", contact_radius=1.6e-3, dt=1e-5,
                 bonds=PAPER_OPTIMUM):
    """A :class:`Simulation` of the config's specimen of ``seed`` with its bonds formed
    (mould still in place, nothing run)."""
    cfg = read_yaml(config)
    mats = materials_from_config(cfg)
    blk = generate_block(block_spec_from_config(cfg), seed, *mats, log=lambda m: None)
    sim = Simulation(block_scene(blk.x, blk.r, blk.spec, *mats, duration=0.0, contact_radius=contact_radius,
                                 bonds=bonds, dt=dt))
    sim.form_bonds()
    return sim


def puncture(config, block, params, **hooks):
    """One puncture test as a workflow job runs it: ``run_puncture``'s record.

    ``config`` and ``params`` are files or mappings (the protocol and materials; the bond
    parameters), ``block`` a specimen file; ``hooks`` go to ``run_puncture`` (``on_record``).
    """
    cfg = read_yaml(config) if isinstance(config, (str, Path)) else config
    point = read_yaml(params) if isinstance(params, (str, Path)) else params
    materials, interactions = materials_from_config(cfg)
    return run_puncture(Block.load(block), BondParams.from_mapping(point), puncture_spec_from_config(cfg),
                        materials, interactions, **hooks)


def design_point(results, stage, run, cfg):
    """Run ``run`` of ``stage`` in a finished workflow's ``results`` directory: its bond
    parameters (from the stage's ``design.csv``, keyed as ``cfg['factors']`` name them),
    the seed of the specimen the stage used for it and that specimen's file."""
    import pandas as pd

    row = pd.read_csv(Path(results) / stage / "design.csv").set_index("run").loc[run]
    point = {f["key"]: float(row[f["name"]]) for f in cfg["factors"]}
    seed = int(row["block_seed"]) if "block_seed" in row.index else int(cfg["seed"])
    return point, seed, Path(results) / "blocks" / f"seed{seed}.npz"


def force_evaluation(s, nbonds=None, pairs=None, dt=None):
    """One ``engine.compute_forces`` call on the arrays of the simulation ``s``: its
    ``nbonds`` first bonds (all by default), its pair list or ``pairs`` = (pi, pj, psh),
    its time step or ``dt`` [s]. Returns what the kernel returns."""
    return s._force_pass(s._nb if nbonds is None else nbonds, pairs, dt)


def bond_evaluation(s, dt=None):
    """One ``bond.bond_forces`` call (the bond kernel alone) on the simulation ``s``."""
    return bond_forces(s._nb, s._bi, s._bj, s._bstate, s._bintact, s._bparams, s._pos, s._vel, s._omg,
                       s._rad, s._invm, s._invI, s._frc, s._trq, s.dt if dt is None else dt, s._bwork)


def engine_module_at(commit, name):
    """``plugcal.dem.<name>`` as of ``commit``, loaded from git under another module name.

    Its relative imports resolve to this checkout's ``plugcal.dem`` (the JIT settings, the
    helpers it calls) and its kernels are compiled without the disk cache.
    """
    src = subprocess.run(["git", "-C", str(ROOT), "show", f"{commit}:src/plugcal/dem/{name}.py"],
                         check=True, capture_output=True, text=True).stdout
    src = src.replace("from .", "from plugcal.dem.").replace("cache=CACHE", "cache=False")
    path = Path(tempfile.mkdtemp()) / f"{name}_{commit}.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def median_us(call, repeat):
    """Median wall time of ``call()`` over ``repeat`` calls after one untimed call [µs]."""
    call()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6
