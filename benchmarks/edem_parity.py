"""EDEM parity study: our DEM at the paper's published EDEM points under named model settings.

Each *setting* is a set of ``puncture:`` switches (``plugcal.specimen.puncture.SWITCHES``)
on top of ``config/config.yaml``; every point runs on the base specimen (the config's seed)
with the calibration's puncture protocol. Per setting this writes one CSV of points
(``paper_points.csv`` columns) and one JSON row of the study table: Pearson r on log force,
the median ours/paper ratio per table and over the fit set, the factors our screening ANOVA
of the Table 3 points finds significant, bonds per particle, lost particles and the cost.

The fit set is Tables 3 and 5 (22 points); Table 7 is the held-out check, run once with the
chosen setting (``--tables 7``) and never used to choose.

Usage (two worker processes, one per core)::

    python benchmarks/edem_parity.py --settings today,contact --tables 3,5
    python benchmarks/edem_parity.py --settings edem --tables 7      # held out, once

Results go to ``docs/data/edem_parity/<setting>_t<tables>.{csv,json}``; a point already run
under the same setting (same switches, same point) is read back, not rerun.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "data" / "edem_parity"

#: the settings of the study, each a set of puncture switches (and the formation radius of
#: a shared network), stated before any run. ``today`` is plugcal's own model.
SETTINGS = {
    "today": {},
    "contact": {"bond_lifetime": "contact"},
    "shared": {"bond_network": "shared"},
    "no_moments": {"bond_moments": "not_applied"},
    "centres": {"bond_shear_velocity": "centres"},
    "legacy_stress": {"normal_stress": "legacy_api"},
    "tray": {"support": "tray"},
    "no_rolling": {"dynamic_friction": "ignored"},
    "sampled": {"peak_series": "sampled"},
    # the combinations
    "contact_shared": {"bond_lifetime": "contact", "bond_network": "shared"},
    "legacy_api": {"bond_lifetime": "contact", "bond_network": "shared",
                   "bond_moments": "not_applied", "bond_shear_velocity": "centres",
                   "normal_stress": "legacy_api"},
    "contact_shared_no_rolling": {"bond_lifetime": "contact", "bond_network": "shared",
                                  "dynamic_friction": "ignored"},
    "contact_shared_tray": {"bond_lifetime": "contact", "bond_network": "shared",
                            "support": "tray"},
}

KEYS = {"X1": "contact_radius", "X2": "normal_stiffness", "X3": "tangential_stiffness",
        "X4": "critical_normal_stress", "X5": "critical_tangential_stress", "X6": "bond_radius"}


def _config():
    from plugcal.io import read_yaml

    return read_yaml(ROOT / "config" / "config.yaml")


def _block(cfg):
    """The base specimen, generated once and cached under results/parity/."""
    from plugcal.specimen.block import Block, generate_block
    from plugcal.specimen.setup import block_spec_from_config, materials_from_config

    path = ROOT / "results" / "parity" / f"block_seed{cfg['seed']}.npz"
    if path.is_file():
        return Block.load(path)
    block = generate_block(block_spec_from_config(cfg), int(cfg["seed"]), *materials_from_config(cfg),
                           log=lambda m: None)
    path.parent.mkdir(parents=True, exist_ok=True)
    block.save(path)
    return block


def _run_point(args):
    """One puncture (in a worker process): returns the paper_points row."""
    point, switches = args
    from plugcal.specimen.puncture import BondParams, run_puncture
    from plugcal.specimen.setup import materials_from_config, puncture_spec_from_config

    cfg = _config()
    cfg["puncture"] = {**cfg["puncture"], **switches}
    spec = puncture_spec_from_config(cfg)
    block = _block(cfg)
    params = BondParams(**{KEYS[f]: point[f] for f in KEYS})
    t0 = time.perf_counter()
    res = run_puncture(block, params, spec, *materials_from_config(cfg))["result"]
    return {**point, "ours_n": res["max_force_n"], "bonds_formed": res["bonds_formed"],
            "bonds_broken_at_max": res["bonds_broken_at_max"],
            "lost_particles": res["lost_particles"], "particles": res["particles"],
            "max_force_smoothed_n": res["max_force_smoothed_n"],
            "max_force_sampled_10hz_n": res["max_force_sampled_10hz_n"],
            "dt_s": res["dt_s"], "wall_seconds": time.perf_counter() - t0}


def summarise(df: pd.DataFrame) -> dict:
    """The study row of one setting: :func:`plugcal.stats.parity.parity_summary` plus
    the cost (median wall time of a point) and the median lost fraction."""
    from plugcal.stats.parity import parity_summary

    out = parity_summary(df)
    out["lost_fraction_median"] = float(np.median(df["lost_particles"] / df["particles"]))
    out["wall_seconds_median"] = float(df["wall_seconds"].median())
    return out


def run_setting(name: str, tables: list[int], jobs: int) -> tuple[pd.DataFrame, dict]:
    from plugcal.stats.paper import load_paper_tables

    switches = SETTINGS[name]
    pts = load_paper_tables().design_points()
    pts = pts[pts["table"].isin(tables)].reset_index(drop=True)
    tag = f"{name}_t{''.join(map(str, tables))}"
    csv = OUT / f"{tag}.csv"
    factors = list(KEYS)
    # identical points (Table 7's centre runs) are one deterministic run
    unique = pts.drop_duplicates(subset=factors)[factors].to_dict("records")
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        rows = list(pool.map(_run_point, [(p, switches) for p in unique]))
    by_point = {tuple(r[f] for f in factors): r for r in rows}
    out = pts.copy()
    for col in ("ours_n", "bonds_formed", "bonds_broken_at_max", "lost_particles", "particles",
                "max_force_smoothed_n", "max_force_sampled_10hz_n", "dt_s", "wall_seconds"):
        out[col] = [by_point[tuple(r[f] for f in factors)][col] for _, r in pts.iterrows()]
    summary = {"setting": name, "switches": switches, "tables": tables, **summarise(out)}
    OUT.mkdir(parents=True, exist_ok=True)
    out.to_csv(csv, index=False)
    (OUT / f"{tag}.json").write_text(json.dumps(summary, indent=2) + "\n")
    return out, summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--settings", required=True, help="comma-separated names: " + ", ".join(SETTINGS))
    ap.add_argument("--tables", default="3,5")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    tables = [int(t) for t in a.tables.split(",")]
    for name in a.settings.split(","):
        if name not in SETTINGS:
            print(f"edem_parity: unknown setting {name!r}; one of {', '.join(SETTINGS)}", file=sys.stderr)
            return 2
    for name in a.settings.split(","):
        t0 = time.perf_counter()
        _, s = run_setting(name, tables, a.jobs)
        print(json.dumps({k: v for k, v in s.items() if k != "p_values"}), flush=True)
        print(f"# {name}: {time.perf_counter() - t0:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
