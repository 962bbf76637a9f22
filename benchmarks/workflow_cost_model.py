"""What a paper-scale workflow's DEM time is made of, and what a wall-time target needs.

    .venv/bin/python benchmarks/workflow_cost_model.py --results results [results_seed2 ...] \
        [--target-min 20] [--overhead-min 1.9] [--cores 2]

For every DEM job of the finished runs given, its compiled-kernel time per step is fitted
by least squares as

    kernel_seconds / steps = a + b * B

where B is the job's mean number of intact bonds over its stroke (the ``bonds_intact``
column of ``force_displacement.csv``, sampled every millisecond of simulated time; the
bond passes visit only intact bonds, ``dem.bond.compact_bonds``). ``a`` [µs per step] is
everything that does not scale with the bonds (contacts, walls, integration, neighbour
rebuilds), ``b`` [ns per bond-step] the two bond passes. The script prints the fit, the
split of each run's summed kernel time into the two parts, and the speed-ups a wall-time
target on ``--cores`` cores would need: of both parts together, of the other part alone
(the bond part as it is) and of the bond part with the other part as it is or
``--fixed-speedups`` times faster. ``--overhead-min`` is the
wall time a run spends outside the summed DEM time over the cores (Snakemake, the
kernels' compilation, specimens, statistics, report, the stage barriers: the
difference between ``/usr/bin/time`` and the summed DEM job time / cores of a measured
run).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd


def jobs_of(results: Path) -> pd.DataFrame:
    """One row per DEM job of a finished run: steps, kernel time, mean intact bonds."""
    rows = []
    for out in sorted(results.glob("*/runs/*/result.json")):
        r = json.loads(out.read_text())
        curve = pd.read_csv(out.parent / "force_displacement.csv", usecols=["bonds_intact"])
        rows.append({"run": str(results), "job": str(out.parent.relative_to(results)),
                     "steps": r["steps"], "kernel_s": r["kernel_seconds"],
                     "wall_s": r["wall_seconds"], "bonds_formed": r["bonds_formed"],
                     "mean_intact_bonds": float(curve["bonds_intact"].mean())})
    if not rows:
        raise SystemExit(f"{results}: no */runs/*/result.json (not a finished workflow's results)")
    return pd.DataFrame(rows)


def fit(jobs: pd.DataFrame):
    """Least-squares ``a`` [s/step], ``b`` [s/(bond step)] and R² of the per-step cost."""
    y = jobs["kernel_s"] / jobs["steps"]
    x = np.column_stack([np.ones(len(jobs)), jobs["mean_intact_bonds"]])
    (a, b), *_ = np.linalg.lstsq(x, y, rcond=None)
    r2 = 1.0 - ((y - x @ [a, b]) ** 2).sum() / ((y - y.mean()) ** 2).sum()
    return float(a), float(b), float(r2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", nargs="+", required=True, type=Path)
    ap.add_argument("--target-min", type=float, default=20.0)
    ap.add_argument("--overhead-min", type=float, required=True,
                    help="measured wall time beyond the summed DEM job time / cores [min]")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--fixed-speedups", type=float, nargs="+", default=[1.0],
                    help="speed-ups of the non-bond part for which to print the bond part's need")
    args = ap.parse_args(argv)
    jobs = pd.concat([jobs_of(r) for r in args.results], ignore_index=True)
    a, b, r2 = fit(jobs)
    jobs["fixed_part_s"] = jobs["steps"] * a
    jobs["bond_part_s"] = jobs["steps"] * b * jobs["mean_intact_bonds"]
    print(f"fit over {len(jobs)} DEM jobs: a = {a * 1e6:.1f} µs per step, "
          f"b = {b * 1e9:.2f} ns per bond-step, R² = {r2:.3f}\n")
    per_run = jobs.groupby("run").agg(jobs=("steps", "size"), steps=("steps", "sum"),
                                      kernel_min=("kernel_s", "sum"), job_wall_min=("wall_s", "sum"),
                                      fixed_min=("fixed_part_s", "sum"),
                                      bond_min=("bond_part_s", "sum"))
    for col in ("kernel_min", "job_wall_min", "fixed_min", "bond_min"):
        per_run[col] /= 60.0
    # the DEM job time a target leaves, with the jobs' non-kernel time kept as measured
    budget = args.cores * (args.target_min - args.overhead_min)
    outside = per_run["job_wall_min"] - per_run["kernel_min"]
    need = budget - outside
    per_run["predicted_wall_min"] = per_run["job_wall_min"] / args.cores + args.overhead_min
    per_run["speedup_needed_both"] = per_run["kernel_min"] / need
    per_run["speedup_needed_fixed_only"] = per_run["fixed_min"] / (need - per_run["bond_min"])
    for f in args.fixed_speedups:
        per_run[f"bonds_needed_if_fixed_x{f:g}"] = (per_run["bond_min"]
                                                    / (need - per_run["fixed_min"] / f))
    print(per_run.round(2).to_markdown())
    print(f"\n(target {args.target_min:g} min on {args.cores} cores with {args.overhead_min:g} min "
          f"outside the DEM jobs: {budget:.1f} min of DEM job time; a negative speed-up means the "
          "other part alone already exceeds it)")


if __name__ == "__main__":
    main()
