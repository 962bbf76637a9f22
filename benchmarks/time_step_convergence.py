"""Peak force of design points against the time step: is ``dt: auto`` converged there?

    .venv/bin/python benchmarks/time_step_convergence.py --results results --stage screening --runs 5,13 \\
        --rules 0.2/0.5,0.2/0.35,0.2/0.25,0.15/0.35 [--dts 1.5e-5,1e-5] [--config config/config.yaml] \\
        [--csv out.csv]

Runs each design point of ``--runs`` of ``--stage`` (its row in
``results/<stage>/design.csv``, on the specimen that stage used for it) with ``dt: auto``
under each rule ``R/B`` (``puncture.dt_rayleigh_fraction`` / ``dt_bond_fraction``: dt =
min(R × Rayleigh time, B × the bond network's stability limit); a bare ``B`` keeps the
config's R) and at each fixed step, on the config's protocol otherwise, two runs at a
time (one per core). Prints, and with ``--csv`` writes, the time step, peak force,
displacement at the peak, bonds broken at the peak and by the end, particles lost, the
largest contact stability number ω·dt (and the steps a run was restarted from when the
engine's stability monitor stopped it) and wall time of each. The runs are the workflow's DEM jobs (``run_puncture``, same inputs),
so a rule that a workflow run used reproduces its response to the last digit.
"""

from __future__ import annotations

import argparse
import copy
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import design_point, puncture  # noqa: E402

from plugcal.io import read_yaml  # noqa: E402
from plugcal.specimen.puncture import PunctureSpec  # noqa: E402


def _one(cfg, block_path, point):
    r = puncture(cfg, block_path, point)["result"]
    return {"dt_s": r["dt_s"], "max_force_n": r["max_force_n"],
            "displacement_at_max_mm": r["displacement_at_max_m"] * 1e3,
            "bonds_broken_at_max": r["bonds_broken_at_max"], "bonds_broken": r["bonds_broken"],
            "bonds_formed": r["bonds_formed"], "lost_particles": r["lost_particles"],
            "max_contact_stability": r["max_contact_stability"],
            "restarted_from_dt_s": " ".join(f"{x['dt_s']:.4g}" for x in r["dt_restarts"]),
            "wall_s": r["wall_seconds"]}


def variants(cfg, rules, dts):
    """(label, config) for each rule ``R/B`` or ``B`` and each fixed step [s]."""
    out = []
    for rule in filter(None, rules.split(",")):
        c = copy.deepcopy(cfg)
        rayleigh, _, bond = rule.rpartition("/")
        c["puncture"].update(dt="auto", dt_bond_fraction=float(bond))
        if rayleigh:
            c["puncture"]["dt_rayleigh_fraction"] = float(rayleigh)
        r = c["puncture"].get("dt_rayleigh_fraction", PunctureSpec.dt_rayleigh_fraction)
        out.append((f"auto {r:g}/{float(bond):g}", c))
    for d in filter(None, dts.split(",")):
        c = copy.deepcopy(cfg)
        c["puncture"]["dt"] = float(d)
        out.append((f"fixed {float(d):g} s", c))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--stage", required=True, choices=["screening", "ascent", "bbd", "verify"])
    ap.add_argument("--runs", required=True, help="comma-separated run numbers of the stage")
    ap.add_argument("--rules", default="", help="comma-separated R/B (or B) dt: auto rules")
    ap.add_argument("--dts", default="", help="comma-separated fixed time steps [s]")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--csv", help="also write the table here")
    args = ap.parse_args(argv)
    cfg = read_yaml(args.config)
    jobs = []
    for run in (int(r) for r in args.runs.split(",")):
        point, seed, block = design_point(args.results, args.stage, run, cfg)
        print(f"{args.stage} run {run} on specimen {seed}: " +
              ", ".join(f"{k} {v:g}" for k, v in point.items()))
        jobs += [(run, label, c, block, point) for label, c in variants(cfg, args.rules, args.dts)]
    rows = []
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(_one, c, block, point) for _, _, c, block, point in jobs]
        for (run, label, *_), fut in zip(jobs, futures):
            r = {"stage": args.stage, "run": run, "time_step": label, **fut.result()}
            rows.append(r)
            print(f"run {run}, {label}: dt {r['dt_s']:.4g} s, peak {r['max_force_n']:.4f} N at "
                  f"{r['displacement_at_max_mm']:.2f} mm, bonds broken {r['bonds_broken_at_max']} at the "
                  f"peak, {r['bonds_broken']} of {r['bonds_formed']} by the end, "
                  f"{r['lost_particles']} particles lost, contact stability {r['max_contact_stability']:.3f}"
                  + (f" (restarted from dt {r['restarted_from_dt_s']} s)" if r["restarted_from_dt_s"] else "")
                  + f", {r['wall_s']:.0f} s", flush=True)
    if args.csv:
        pd.DataFrame(rows).to_csv(args.csv, index=False)


if __name__ == "__main__":
    main()
