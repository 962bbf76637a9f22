"""Peak force of one design point against the time step: is ``dt: auto`` converged there?

    .venv/bin/python benchmarks/time_step_convergence.py --results results --stage screening --run 10 \\
        --fractions 0.63,0.5,0.35,0.25 [--dts 1e-5,5e-6] [--config config/config.yaml]

Runs the design point ``--run`` of ``--stage`` (its row in ``results/<stage>/design.csv``,
on the specimen that stage used for it) with ``dt: auto`` at each fraction of the bond
network's stability limit (``puncture.dt_bond_fraction``) and at each fixed step, on the
config's protocol otherwise, two runs at a time (one per core). Prints the time step,
peak force, displacement at the peak, bonds broken and wall time of each.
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

from paper_block import puncture  # noqa: E402

from plugcal.io import read_yaml  # noqa: E402


def _one(cfg, block_path, point, label):
    return label, puncture(cfg, block_path, point)["result"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--stage", required=True, choices=["screening", "ascent", "bbd", "verify"])
    ap.add_argument("--run", type=int, required=True)
    ap.add_argument("--fractions", default="0.5", help="comma-separated dt_bond_fraction values")
    ap.add_argument("--dts", default="", help="comma-separated fixed time steps [s]")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    cfg = read_yaml(args.config)
    results = Path(args.results)
    design = pd.read_csv(results / args.stage / "design.csv").set_index("run").loc[args.run]
    keys = {f["name"]: f["key"] for f in cfg["factors"]}
    point = {key: float(design[name]) for name, key in keys.items()}
    seed = int(design["block_seed"]) if "block_seed" in design.index else int(cfg["seed"])
    block = results / "blocks" / f"seed{seed}.npz"
    variants = []
    for f in filter(None, args.fractions.split(",")):
        c = copy.deepcopy(cfg)
        c["puncture"].update(dt="auto", dt_bond_fraction=float(f))
        variants.append((c, f"auto, fraction {float(f):g}"))
    for d in filter(None, args.dts.split(",")):
        c = copy.deepcopy(cfg)
        c["puncture"]["dt"] = float(d)
        variants.append((c, f"fixed {float(d):g} s"))
    print(f"{args.stage} run {args.run} on specimen {seed}: " +
          ", ".join(f"{k} {v:g}" for k, v in point.items()))
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(_one, c, block, point, label) for c, label in variants]
        for fut in futures:
            label, r = fut.result()
            print(f"{label}: dt {r['dt_s']:.4g} s, peak {r['max_force_n']:.4f} N at "
                  f"{r['displacement_at_max_m'] * 1e3:.2f} mm, bonds broken {r['bonds_broken_at_max']} "
                  f"at the peak, {r['bonds_broken']} of {r['bonds_formed']} by the end, "
                  f"{r['lost_particles']} particles lost, {r['wall_seconds']:.0f} s")


if __name__ == "__main__":
    main()
