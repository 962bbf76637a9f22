"""What the bond kernel's model switches cost on the default path, side by side.

    .venv/bin/python benchmarks/bond_switches_cost.py [--before cedfde4] [--selects e1d9058]
                                                       [--repeat 300]

The bond update of ``--before`` (the kernel before the separation cutoff and the legacy
API switches), of ``--selects`` (those switches computed for every bond and selected,
before the kernel was specialised per switch combination) and of this checkout step the
paper-scale block bonded at the paper's optimum (contact radius 1.6 mm, 29 061 bonds)
with the same random velocities; all must give the same particle loads to the last bit,
then each call is timed in turn (median of ``--repeat`` rounds, loads frozen by
dt = 1e-12 s, one thread). Printed: the median per call of each and their ratios to
``--before``; then the same for ``--selects`` and this checkout with
``bond_lifetime: contact`` cutoffs set (same loads while no bond separates).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, engine_module_at  # noqa: E402

from plugcal.dem import bond as current  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", default="cedfde4")
    ap.add_argument("--selects", default="e1d9058")
    ap.add_argument("--repeat", type=int, default=300)
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    old = engine_module_at(a.before, "bond")
    sel = engine_module_at(a.selects, "bond")
    sim = bonded_block()
    n, nb = sim.n, sim._nb
    rng = np.random.default_rng(1)
    vel = rng.normal(0, 1e-3, (n, 3))
    omg = rng.normal(0, 1.0, (n, 3))
    args = (sim._bi, sim._bj)
    kin = (sim._pos, vel, omg, sim._rad, sim._invm, sim._invI)

    def runner(module, params, cutoff2=None):
        state, work = (module.bond_arrays(nb) if cutoff2 is None
                       else module.bond_arrays(nb, cutoff2))
        intact = np.ones(nb, np.bool_)
        frc, trq = np.zeros((n, 3)), np.zeros((n, 3))

        def call():
            frc[:] = 0.0
            trq[:] = 0.0
            module.bond_forces(nb, *args, state, intact, params, *kin, frc, trq, 1e-12, work)
            return frc, trq
        return call

    optimum = (7.3e6, 6.775e6, 1.813e-3, 2600.0, 2600.0)
    p_old = old.bond_parameters(*optimum)
    p_sel = sel.bond_parameters(*optimum)
    p_new = current.bond_parameters(*optimum)
    p_cut = current.bond_parameters(*optimum, separation_cutoff=True)
    cut2 = (2 * 1.6e-3) ** 2
    calls = {"before": runner(old, p_old), "selects": runner(sel, p_sel),
             "now": runner(current, p_new),
             "selects, contact cutoffs": runner(sel, p_sel, cut2),
             "now, contact cutoffs": runner(current, p_cut, cut2)}
    ref = [x.copy() for x in calls["before"]()]
    for name in list(calls)[1:]:
        got = calls[name]()
        assert all(np.array_equal(r, g) for r, g in zip(ref, got)), name
    times = {k: [] for k in calls}
    for _ in range(a.repeat):
        for name, call in calls.items():
            t0 = time.perf_counter()
            call()
            times[name].append(time.perf_counter() - t0)
    med = {k: statistics.median(v) * 1e6 for k, v in times.items()}
    out = {"bonds": nb, "median_us": med,
           "ratio_to_before": {k: med[k] / med["before"] for k in med if k != "before"},
           "ratio_now_to_selects": med["now"] / med["selects"],
           "ratio_cutoffs_now_to_selects": med["now, contact cutoffs"] / med["selects, contact cutoffs"]}
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
