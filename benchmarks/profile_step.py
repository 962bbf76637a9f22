"""Where a bonded puncture step spends its time: forces, bonds, contacts + walls.

    .venv/bin/python benchmarks/profile_step.py [--config config/config.yaml] [--seed 20230617] [--threads 1]
        [--contact-radius 1.6e-3]

Generates the config's block, bonds it with the paper's optimum bond set at contact radius
X1 (default 1.6 mm, the paper's optimum), removes the mould, and times (median of 200
calls each) the full force evaluation, the bond kernel alone, and the contact + wall part
alone, then one full velocity-Verlet step. ``--threads`` is the
scene's ``options.threads`` (the bond update pass; everything else is serial).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numba

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bond_evaluation, bonded_block, force_evaluation, median_us  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--seed", type=int, default=20230617)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--contact-radius", type=float, default=1.6e-3, help="X1 [m]")
    args = ap.parse_args(argv)
    s = bonded_block(args.seed, args.config, contact_radius=args.contact_radius)
    s.scene.options.threads = args.threads
    numba.set_num_threads(args.threads)
    s.set_wall_active("mould", False)
    s.run(duration=1e-3)

    full = median_us(lambda: force_evaluation(s), 200)
    b = median_us(lambda: bond_evaluation(s), 200)
    cw = median_us(lambda: force_evaluation(s, nbonds=0), 200)
    rebuilds0 = s.rebuilds
    t0 = time.perf_counter()
    s.run(duration=2000 * s.dt)
    step = (time.perf_counter() - t0) / 2000 * 1e6
    print(f"neighbour rebuilds during the 2000 timed steps: {s.rebuilds - rebuilds0}")
    print(f"particles {s.n}, bonds {s._nb}, contact pairs {s.contacts}, pair-list entries {len(s._pi)}")
    print(f"force evaluation {full:8.0f} us   bonds {b:8.0f} us ({b * 1e3 / s._nb:.1f} ns/bond)   "
          f"contacts+walls {cw:8.0f} us ({cw * 1e3 / max(s.contacts, 1):.1f} ns/contact)")
    print(f"full step        {step:8.0f} us   ({s.n / step:.2f} M particle-steps/s)")


if __name__ == "__main__":
    main()
