"""A design point's puncture along the stroke at several fixed steps: is a contact unstable?

    .venv/bin/python benchmarks/contact_stability_timeline.py --results results --stage screening --run 5 \\
        --dts 2e-5,1.5e-5 [--every 0.05] [--csv out.csv]

Runs the design point (its row in ``results/<stage>/design.csv``, on that stage's
specimen) at each fixed step with the engine's stability monitor **off**
(``max_contact_stability: 0``), two runs at a time, and prints, every ``--every`` seconds
of simulated time, for each step side by side: the cone force, the bonds broken so far, the
kinetic energy and the fastest particle's speed (maxima over the window), and the largest
contact stability number ω·dt (the monitor's quantity, ``docs/puncture.md``). A contact
that the step cannot integrate shows as a kinetic energy and particle speeds that jump by
orders of magnitude while the smaller step's stay at the cone's pace (0.03 m/s).
"""

from __future__ import annotations

import argparse
import copy
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import design_point, puncture  # noqa: E402

from plugcal.io import read_yaml  # noqa: E402


def _timeline(cfg, block, point):
    rows = []

    def hook(s):
        r = s.records[-1]
        free = s._invm > 0
        speed = np.sqrt((s._vel[free] ** 2).sum(1))
        rows.append({"t_s": r.time, "force_n": r.wall_force_mean[s.wall_index("cone")][2],
                     "bonds_broken": r.bonds_broken, "kinetic_energy_j": r.kinetic_energy,
                     "max_speed_m_s": float(speed.max()), "contact_stability": r.contact_stability})

    res = puncture(cfg, block, point, on_record=hook)["result"]
    return pd.DataFrame(rows), res["max_force_n"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--stage", required=True, choices=["screening", "ascent", "bbd", "verify"])
    ap.add_argument("--run", type=int, required=True)
    ap.add_argument("--dts", default="2e-5,1.5e-5", help="comma-separated fixed time steps [s]")
    ap.add_argument("--every", type=float, default=0.05, help="print window [s of simulated time]")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--csv", help="also write every record of every step here")
    args = ap.parse_args(argv)
    cfg = read_yaml(args.config)
    point, seed, block = design_point(args.results, args.stage, args.run, cfg)
    dts = [float(d) for d in args.dts.split(",") if d]
    configs = []
    for dt in dts:
        c = copy.deepcopy(cfg)
        c["puncture"].update(dt=dt, max_contact_stability=0.0)
        configs.append(c)
    with ProcessPoolExecutor(2) as pool:
        out = list(pool.map(_timeline, configs, [block] * len(dts), [point] * len(dts)))
    print(f"{args.stage} run {args.run} on specimen {seed}; peak force: " +
          ", ".join(f"{dt:g} s {peak:.3f} N" for dt, (_, peak) in zip(dts, out)))
    cols = ("force_n", "bonds_broken", "kinetic_energy_j", "max_speed_m_s", "contact_stability")
    print("t [s] | " + " | ".join(f"{c} @ " + " / ".join(f"{dt:g}" for dt in dts) for c in cols))
    end = max(df["t_s"].max() for df, _ in out)
    for t in np.arange(args.every, end + 1e-9, args.every):
        cells = []
        for c in cols:
            vals = []
            for df, _ in out:
                w = df[(df["t_s"] > t - args.every) & (df["t_s"] <= t)]
                v = (w[c].mean() if c == "force_n" else w[c].max()) if len(w) else float("nan")
                vals.append(f"{v:.3g}" if c != "bonds_broken" else f"{v:.0f}")
            cells.append(" / ".join(vals))
        print(f"{t:.2f} | " + " | ".join(cells))
    if args.csv:
        pd.concat([df.assign(dt_s=dt) for dt, (df, _) in zip(dts, out)]).to_csv(args.csv, index=False)


if __name__ == "__main__":
    main()
