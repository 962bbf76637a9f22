"""The vectorised bond kernel against the scalar one it replaced, side by side.

    .venv/bin/python benchmarks/bond_kernel.py [--seed 20230617] [--threads 1 2]

The scalar kernel is ``plugcal.dem.bond.bond_forces`` as of commit 755488c (one bond
after the other, branches on breakage; array-of-structures state), loaded from git so
that it is compared as it was. Both kernels step the paper-scale block bonded at the
paper's optimum (contact radius 1.6 mm) through 200 steps of the same random motion and
must agree (breakage, stored loads, particle loads); then each is timed alternately
(median of 300 calls, loads frozen by dt = 1e-12 s) on one and on more threads of the
update pass. The vector instructions in the update pass's assembly are counted.
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, engine_module_at, median_us  # noqa: E402

from plugcal.dem import bond as vectorised  # noqa: E402
from plugcal.dem.bond import BOND_LOAD_ROWS  # noqa: E402
from plugcal.dem.settings import JIT  # noqa: E402

SCALAR_COMMIT = "755488c"


def scalar_kernel():
    """``bond_forces`` of the scalar kernel, compiled from the git history."""
    return engine_module_at(SCALAR_COMMIT, "bond").bond_forces


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=20230617)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    scalar = scalar_kernel()
    s = bonded_block(args.seed)
    nb, bi, bj, p = s._nb, s._bi, s._bj, s._bparams
    common = (s._rad, s._invm, s._invI)
    rng = np.random.default_rng(1)
    vel = rng.normal(0, 3e-2, s._vel.shape)
    omg = rng.normal(0, 30.0, s._omg.shape)

    st_s, in_s = np.zeros((nb, 8)), np.ones(nb, np.bool_)
    (st_v, work), in_v = vectorised.bond_arrays(nb), np.ones(nb, np.bool_)
    frc_s, trq_s, frc_v, trq_v = (np.zeros_like(s._frc) for _ in range(4))
    broken_s = broken_v = 0
    for _ in range(200):
        for a in (frc_s, trq_s, frc_v, trq_v):
            a[:] = 0.0
        broken_s += scalar(nb, bi, bj, st_s, in_s, p, s._pos, vel, omg, *common, frc_s, trq_s, 1e-5)
        broken_v += vectorised.bond_forces(nb, bi, bj, st_v, in_v, p, s._pos, vel, omg, *common,
                                           frc_v, trq_v, 1e-5, work)

    def rel(a, b):
        return float(np.abs(a - b).max() / np.abs(a).max())

    print(f"{s.n} particles, {nb} bonds; after 200 steps of random motion: broken {broken_s} (scalar) "
          f"vs {broken_v} (vectorised), flags equal {bool((in_s == in_v).all())}, max rel. difference "
          f"stored loads {rel(st_s, st_v[:BOND_LOAD_ROWS].T):.1e}, forces {rel(frc_s, frc_v):.1e}, torques {rel(trq_s, trq_v):.1e}")

    st_s, in_s = np.zeros((nb, 8)), np.ones(nb, np.bool_)
    (st_v, work), in_v = vectorised.bond_arrays(nb), np.ones(nb, np.bool_)
    frozen = 1e-12
    for threads in args.threads:
        numba.set_num_threads(threads)
        rows = []
        for _ in range(3):
            a = median_us(lambda: scalar(nb, bi, bj, st_s, in_s, p, s._pos, s._vel, s._omg, *common,
                                         frc_s, trq_s, frozen), 300) * 1e3 / nb
            b = median_us(lambda: vectorised.bond_forces(nb, bi, bj, st_v, in_v, p, s._pos, s._vel, s._omg,
                                                         *common, frc_v, trq_v, frozen, work), 300) * 1e3 / nb
            rows.append((a, b))
        a, b = statistics.median(r[0] for r in rows), statistics.median(r[1] for r in rows)
        print(f"threads {threads}: scalar {a:.1f} ns/bond, vectorised {b:.1f} ns/bond, ratio {a / b:.2f} "
              f"(three alternating rounds: " + ", ".join(f"{x:.1f}/{y:.1f}" for x, y in rows) + ")")
    # a fresh compilation (a kernel loaded from the disk cache carries no assembly)
    fresh = numba.njit(parallel=True, **JIT)(vectorised.update_bonds.py_func)
    fresh(nb, bi, bj, st_v, in_v.view(np.uint8), p, s._pos, s._vel, s._omg, *common, frozen, work)
    asm = list(fresh.inspect_asm().values())[0]
    print("update pass assembly: " + ", ".join(f"{op} {len(re.findall(op, asm))}"
                                               for op in ("vgatherqpd", "vsqrtpd", "vdivpd", "ymm", "zmm")))


if __name__ == "__main__":
    main()
