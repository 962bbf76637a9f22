"""The neighbour search (one list rebuild) against the version before it, side by side.

    .venv/bin/python benchmarks/neighbour_search.py [--seed 20230617] [--rounds 3]

The older ``half_pairs`` is ``plugcal.dem.neighbours`` as of commit b90eb50 (each
candidate's position gathered by its particle index, a branch per test), loaded from
git so that it is compared as it was. Both build the lists of the paper-scale block
bonded at the paper's optimum after 1 ms without the mould: the contact list (physical
radii, 0.2 mm skin), the bond list (contact radii 1.6 mm, no skin) and the contact list
with 10 % of the particles removed (zero radius); the lists must be identical. Then each
is timed alternately (median of 50 calls per round), with the rest of a rebuild
(history carry-over, wall candidates) for scale.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, engine_module_at, median_us  # noqa: E402

from plugcal.dem import neighbours  # noqa: E402

OLD_COMMIT = "b90eb50"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=20230617)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    old = engine_module_at(OLD_COMMIT, "neighbours")
    s = bonded_block(args.seed)
    s.set_wall_active("mould", False)
    s.run(duration=1e-3)
    removed = np.where(np.random.default_rng(0).random(s.n) < 0.1, 0.0, s._rad)
    cases = {"contacts (0.2 mm skin)": (s._rad, s.skin), "bonds (contact radius 1.6 mm)": (s._crad, 0.0),
             "contacts, 10 % removed": (removed, s.skin)}
    for name, (rad, skin) in cases.items():
        a = old.half_pairs(s._pos, rad, skin, s._lo, s._hi)
        b = neighbours.half_pairs(s._pos, rad, skin, s._lo, s._hi)
        same = np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
        print(f"{name}: {len(b[0])} pairs, identical {same}")
        if not same:
            raise SystemExit("the two neighbour searches disagree")
    call = (s._pos, s._rad, s.skin, s._lo, s._hi)
    rows = [(median_us(lambda: old.half_pairs(*call), 50), median_us(lambda: neighbours.half_pairs(*call), 50))
            for _ in range(args.rounds)]
    a, b = statistics.median(r[0] for r in rows), statistics.median(r[1] for r in rows)
    pi, pj = neighbours.half_pairs(*call)
    merge = median_us(lambda: neighbours.merge_history(s._pi, s._pj, s._psh, pi, pj), 50)
    walls = median_us(lambda: neighbours.wall_candidates(s._pos, s._rad, s.skin, s._wkind, s._wgeom,
                                                         s._wdisp, s._wactive), 50)
    print(f"{s.n} particles, contact list: {OLD_COMMIT} {a:.0f} us, now {b:.0f} us, ratio {a / b:.2f} "
          f"(rounds: " + ", ".join(f"{x:.0f}/{y:.0f}" for x, y in rows) + ")")
    print(f"rest of a rebuild: history carry-over {merge:.0f} us, wall candidates {walls:.0f} us")


if __name__ == "__main__":
    main()
