"""What numba's reference counting costs in a per-particle loop: the velocity-Verlet kicks.

    .venv/bin/python benchmarks/kick_refcount.py [--particles 3961]

Both variants run the engine's two half kicks per step over every particle, with an
``inline="always"`` helper. The old helper took the arrays and branched on the
rolling-resistance clamp; numba keeps an atomic increment/decrement of the array
reference counts around such an inlined call when the branches defeat its pruning, per
particle and kick. The engine's helper (``plugcal.dem.engine._kick``) hands scalars to
``_kicked`` and does the branching there, so no reference count is touched in the loop.
Same arithmetic: the results are compared bit for bit. Alternating, median of 7 × 2000
steps each.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
from numba import njit

from plugcal.dem.engine import _kick
from plugcal.dem.settings import JIT


@njit(inline="always", **JIT, cache=False)
def _kick_with_arrays(i, h, vel, omg, frc, trq, rollm, invm, invI):
    """The helper as it was before (git 9de364e)."""
    im = invm[i]
    vel[i, 0] += h * frc[i, 0] * im
    vel[i, 1] += h * frc[i, 1] * im
    vel[i, 2] += h * frc[i, 2] * im
    ii = invI[i]
    omg[i, 0] += h * trq[i, 0] * ii
    omg[i, 1] += h * trq[i, 1] * ii
    omg[i, 2] += h * trq[i, 2] * ii
    if rollm[i] > 0.0:
        w = math.sqrt(omg[i, 0] ** 2 + omg[i, 1] ** 2 + omg[i, 2] ** 2)
        if w > 0.0:
            dw = h * rollm[i] * ii
            f = 0.0 if dw >= w else (w - dw) / w
            omg[i, 0] *= f
            omg[i, 1] *= f
            omg[i, 2] *= f


def _steps(kick):
    @njit(**JIT)
    def run(k, vel, omg, frc, trq, rollm, invm, invI, pos):
        for _ in range(k):
            for i in range(vel.shape[0]):
                if invm[i] == 0.0:
                    continue
                kick(i, 1e-6, vel, omg, frc, trq, rollm, invm, invI)
                pos[i, 0] += 1e-6 * vel[i, 0]
            for i in range(vel.shape[0]):
                if invm[i] == 0.0:
                    continue
                kick(i, 1e-6, vel, omg, frc, trq, rollm, invm, invI)
    return run


def _state(n):
    rng = np.random.default_rng(0)
    return [rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.normal(size=(n, 3)),
            rng.normal(size=(n, 3)), rng.uniform(0, 1e-9, n), np.ones(n), np.ones(n),
            np.zeros((n, 3))]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=3961)
    args = ap.parse_args(argv)
    old, new = _steps(_kick_with_arrays), _steps(_kick)
    a, b = _state(args.particles), _state(args.particles)
    old(50, *a)
    new(50, *b)
    assert all(np.array_equal(x, y) for x, y in zip(a, b)), "the two kicks differ"
    times = {"arrays": [], "scalars": []}
    for _ in range(7):
        for name, f, s in (("arrays", old, a), ("scalars", new, b)):
            t = time.perf_counter()
            f(2000, *s)
            times[name].append((time.perf_counter() - t) / 2000 * 1e6)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{args.particles} particles, two half kicks per step: helper taking arrays "
          f"{med['arrays']:.1f} us/step, taking scalars {med['scalars']:.1f} us/step "
          f"({med['arrays'] / med['scalars']:.1f}x)")


if __name__ == "__main__":
    main()
