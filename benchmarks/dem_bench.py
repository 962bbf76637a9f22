"""plugcal engine vs LIGGGHTS, side by side in one run, and the cost scaling.

    .venv/bin/python benchmarks/dem_bench.py --repeat 3 --out docs/data/dem_bench.json

Case (a) runs alternately in plugcal and LIGGGHTS (Debian package `liggghts`, generated deck,
`benchmarks/liggghts/run_liggghts.py`) on `benchmarks/data/pack_4000.csv`, so both see the same
machine load; the ratio of medians is reported. Then case (b) (bonded, cone indentation) and
the 1k–32k scaling of case (a) in plugcal alone. ``--only-case-b --threads 1 2`` times case
(b) alone, alternating the thread counts of the bond pass.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "benchmarks" / "liggghts"))

from plugcal.dem import bench  # noqa: E402
from plugcal.io import atomic_write_json  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pack", default=str(ROOT / "benchmarks/data/pack_4000.csv"))
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-liggghts", action="store_true")
    ap.add_argument("--scaling-steps", type=int, default=4000)
    ap.add_argument("--only-scaling", action="store_true", help="skip cases (a) and (b)")
    ap.add_argument("--only-case-b", action="store_true", help="case (b) alone")
    ap.add_argument("--threads", type=int, nargs="+", default=[1], help="case (b): bond-pass threads")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    xr = pd.read_csv(args.pack)[["x", "y", "z", "r"]].to_numpy(float)
    ours, theirs = [], []
    out = {}
    if args.only_case_b:
        runs = [bench.case_b(xr, args.steps // 2, threads=t) for _ in range(args.repeat) for t in args.threads]
        out["case_b"] = {f"threads_{t}": {"runs": [r for r in runs if r["threads"] == t],
                                          "median_particle_steps_per_s": statistics.median(
                                              r["particle_steps_per_s"] for r in runs if r["threads"] == t)}
                         for t in args.threads}
        print(json.dumps({k: v["median_particle_steps_per_s"] for k, v in out["case_b"].items()}), flush=True)
        atomic_write_json(args.out, out)
        return
    if args.only_scaling:
        args.repeat = 0
    for k in range(args.repeat):
        ours.append(bench.case_a(xr, args.steps))
        print("plugcal case (a)", ours[-1], flush=True)
        if not args.no_liggghts:
            from run_liggghts import run_liggghts

            theirs.append(run_liggghts(args.pack, steps=args.steps, procs=1))
            print("LIGGGHTS case (a)", {k: theirs[-1][k] for k in ("wall_s", "particle_steps_per_s")}, flush=True)
    if ours:
        med = statistics.median(r["particle_steps_per_s"] for r in ours)
        out["case_a"] = {"plugcal_runs": ours, "plugcal_median_particle_steps_per_s": med}
    if theirs:
        lmed = statistics.median(r["particle_steps_per_s"] for r in theirs)
        out["case_a"].update({"liggghts_runs": theirs, "liggghts_median_particle_steps_per_s": lmed,
                              "ratio_plugcal_over_liggghts": med / lmed})
    if args.repeat:
        b = [bench.case_b(xr, args.steps // 2) for _ in range(args.repeat)]
        out["case_b"] = {"runs": b, "median_particle_steps_per_s": statistics.median(r["particle_steps_per_s"] for r in b)}
        print("case (b)", out["case_b"]["median_particle_steps_per_s"], flush=True)
    sc = bench.scaling(xr, args.scaling_steps)
    base = sc[1]["wall_s"] / (sc[1]["particles"] * sc[1]["steps"])
    for row in sc:
        row["cost_per_particle_step_relative"] = row["wall_s"] / (row["particles"] * row["steps"]) / base
    out["scaling"] = sc
    print(pd.DataFrame(sc)[["tiles", "particles", "particle_steps_per_s", "cost_per_particle_step_relative",
                            "bytes_per_particle", "settling_steps", "rebuilds_while_timed"]].to_string(),
          flush=True)
    atomic_write_json(args.out, out)


if __name__ == "__main__":
    main()
