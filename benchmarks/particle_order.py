"""Does a spatially sorted particle order make a bonded step faster?

    .venv/bin/python benchmarks/particle_order.py [--contact-radius 1.6e-3] [--rounds 6]

The specimen's particles are numbered in the order the pour created them, which is
random in space: the particles a bond or a contact joins are far apart in every
per-particle array. LIGGGHTS and LAMMPS renumber atoms along a space-filling curve
(``atom_modify sort``) so that neighbours share cache lines. This script builds the
config's block twice, in its own order and in Morton (Z-curve) order of 2 mm cells,
bonds both at the given contact radius with the paper's optimum bond set, removes the
mould, runs 1 ms, and times alternately (one thread) the force evaluation and the bond
kernel (median of 200 calls each, loads frozen by dt = 1e-12 s) and 1000 full steps.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import PAPER_OPTIMUM, bond_evaluation, force_evaluation, median_us  # noqa: E402

from plugcal.dem import Simulation  # noqa: E402
from plugcal.io import read_yaml  # noqa: E402
from plugcal.specimen.block import block_scene, generate_block  # noqa: E402
from plugcal.specimen.setup import block_spec_from_config, materials_from_config  # noqa: E402


def morton_order(x, cell):
    """Permutation sorting the points ``x`` [m] along a Z-curve of cubic cells [m]."""
    q = np.floor((x - x.min(axis=0)) / cell).astype(np.int64)
    key = np.zeros(len(x), np.int64)
    for bit in range(16):
        for axis in range(3):
            key |= ((q[:, axis] >> bit) & 1) << (3 * bit + axis)
    return np.argsort(key, kind="stable")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--seed", type=int, default=20230617)
    ap.add_argument("--contact-radius", type=float, default=1.6e-3, help="X1 [m]")
    ap.add_argument("--rounds", type=int, default=6)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    cfg = read_yaml(args.config)
    mats = materials_from_config(cfg)
    blk = generate_block(block_spec_from_config(cfg), args.seed, *mats, log=lambda m: None)
    orders = {"pour order": np.arange(len(blk.r)), "Morton order": morton_order(blk.x, 2e-3)}
    sims = {}
    for name, order in orders.items():
        s = Simulation(block_scene(blk.x[order], blk.r[order], blk.spec, *mats, duration=0.0,
                                   contact_radius=args.contact_radius, bonds=PAPER_OPTIMUM, dt=1e-5))
        s.form_bonds()
        s.set_wall_active("mould", False)
        s.run(duration=1e-3)
        gap = np.abs(np.diff(blk.x[order], axis=0)).sum(axis=1).mean()
        print(f"{name}: {s.n} particles, {s._nb} bonds, mean |x_k+1 - x_k|_1 = {gap * 1e3:.1f} mm")
        sims[name] = s

    times = {name: [] for name in sims}
    for _ in range(args.rounds):
        for name, s in sims.items():
            t0, n0 = time.perf_counter(), s.step
            s.run(duration=1000 * s.dt)
            step = (time.perf_counter() - t0) / (s.step - n0) * 1e6
            times[name].append((median_us(lambda: force_evaluation(s, dt=1e-12), 200),
                                 median_us(lambda: bond_evaluation(s, dt=1e-12), 200), step))
    for name, rows in times.items():
        f, b, st = (statistics.median(r[k] for r in rows) for k in range(3))
        print(f"{name}: force evaluation {f:.0f} us, bond kernel {b:.0f} us, full step {st:.0f} us "
              f"(medians of {args.rounds} alternating rounds; full steps: "
              + ", ".join(f"{r[2]:.0f}" for r in rows) + ")")


if __name__ == "__main__":
    main()
