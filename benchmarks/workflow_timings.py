"""Per-stage and per-job wall times of a finished workflow, from Snakemake's benchmark files.

    .venv/bin/python benchmarks/workflow_timings.py [--results results] [--log PATH]

Reads ``results/benchmarks/**/*.tsv`` (one per DEM job and specimen) and each DEM job's
``result.json`` (time step, steps, bonds), and prints two Markdown tables: per stage (jobs,
summed and longest job wall time, DEM steps) and per DEM job. With ``--log`` (the
captured output of ``make reproduce``, or Snakemake's own log under ``.snakemake/log``) it
also prints the end-to-end wall time from the log's first and last timestamps and, per
stage, the window from its first DEM job's start to its last one's end beside the
summed job time: ``idle core-s`` = cores × window − summed job time is what the stage
barrier and the job order cost.
"""

from __future__ import annotations

import argparse
import json
import re
from datetime import datetime
from pathlib import Path

import pandas as pd


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--log", default=None)
    ap.add_argument("--cores", type=int, default=2, help="cores of the run (for --log)")
    args = ap.parse_args(argv)
    res = Path(args.results)
    rows = []
    for tsv in sorted((res / "benchmarks").rglob("*.tsv")):
        rule = tsv.relative_to(res / "benchmarks").parts[0]
        b = pd.read_csv(tsv, sep="\t")
        row = {"rule": rule, "job": str(tsv.relative_to(res / "benchmarks").with_suffix("")),
               "wall_s": float(b["s"].iloc[0]), "max_rss_mb": float(b["max_rss"].iloc[0])}
        if rule == "dem_puncture":
            stage, run = tsv.parent.name, tsv.stem
            out = json.loads((res / stage / "runs" / run / "result.json").read_text())
            row.update(stage=stage, dt_s=out["dt_s"], steps=out["steps"], bonds=out["bonds_formed"],
                       max_force_n=out["max_force_n"])
        else:
            row["stage"] = "specimens"
        rows.append(row)
    jobs = pd.DataFrame(rows)
    per_stage = jobs.groupby("stage", sort=False).agg(jobs=("wall_s", "size"), sum_wall_s=("wall_s", "sum"),
                                                      longest_job_s=("wall_s", "max"))
    print(per_stage.round(1).to_markdown())
    print(f"\nall jobs: {len(jobs)}, summed wall {jobs['wall_s'].sum() / 60:.1f} min\n")
    dem = jobs[jobs["rule"] == "dem_puncture"].astype({"bonds": int, "steps": int})
    cols = ["stage", "job", "bonds", "dt_s", "steps", "wall_s", "max_rss_mb", "max_force_n"]
    print(dem[cols].to_markdown(index=False, floatfmt=".4g"))
    if args.log:
        _log_windows(Path(args.log).read_text(), jobs, args.cores)


def _log_windows(text, jobs, cores):
    """End-to-end time and per-stage DEM windows from a Snakemake log."""
    stamp = re.compile(r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]$")
    now, stamps, start, end, stage_of = None, [], {}, {}, {}
    for line in text.splitlines():
        m = stamp.match(line)
        if m:
            now = datetime.strptime(re.sub(" +", " ", m.group(1)), "%a %b %d %H:%M:%S %Y")
            stamps.append(now)
        elif m := re.match(r"Job (\d+): Stage (\w+): DEM puncture run", line):
            start[m.group(1)], stage_of[m.group(1)] = now, m.group(2)
        elif m := re.search(r"Finished job(?:id)?:? (\d+)", line):
            end[m.group(1)] = now
    if not stamps:
        print("\n--log: no Snakemake timestamps found")
        return
    print(f"\nend to end (first to last Snakemake timestamp): {(stamps[-1] - stamps[0]).total_seconds() / 60:.1f} min")
    rows = []
    for stage in dict.fromkeys(stage_of.values()):
        ids = [j for j, s in stage_of.items() if s == stage and j in end]
        window = (max(end[j] for j in ids) - min(start[j] for j in ids)).total_seconds()
        summed = jobs.loc[jobs["stage"] == stage, "wall_s"].sum()
        rows.append({"stage": stage, "window_s": window, "sum_wall_s": summed,
                     "idle_core_s": cores * window - summed})
    print(pd.DataFrame(rows).round(0).to_markdown(index=False))


if __name__ == "__main__":
    main()
