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
under the same switches is read back from ``results/parity/cache/``, not rerun.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import multiprocessing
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
    "contact_shared_legacy_stress": {"bond_lifetime": "contact", "bond_network": "shared",
                                     "normal_stress": "legacy_api"},
    # no rolling resistance lets the base layer roll: the free block then escapes the
    # cone, so that reading is tried with the block held in its tray cell too
    "contact_shared_no_rolling_tray": {"bond_lifetime": "contact", "bond_network": "shared",
                                       "dynamic_friction": "ignored", "support": "tray"},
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


def _cache_path(point, switches) -> Path:
    """Where one point's row under one set of switches is kept (results/parity/cache)."""
    key = json.dumps({"point": point, "switches": switches}, sort_keys=True)
    return ROOT / "results" / "parity" / "cache" / (hashlib.sha256(key.encode()).hexdigest()[:16] + ".json")


#: what every point of a worker process shares, loaded once by :func:`_init_worker`: the
#: config (its ``puncture`` section is the base the switches overlay), the base specimen
#: and the materials (the switches change only the puncture protocol, so one block and one
#: set of materials serve every setting; the runs copy what they change)
_WORKER: dict = {}


def _init_worker():
    """Process-pool initializer: read the config, the block and the materials once."""
    from plugcal.specimen.setup import materials_from_config

    cfg = _config()
    _WORKER.update(cfg=cfg, block=_block(cfg), materials=materials_from_config(cfg))


def _pool(jobs: int) -> ProcessPoolExecutor:
    """Worker processes for :func:`_run_point`, each initialised by :func:`_init_worker`.

    The base specimen is made here first, if missing, so that two workers do not both
    generate it (they would write the same file). Making it runs numba's parallel
    kernels in this process, and GNU OpenMP aborts a process forked after that: the
    workers are spawned.
    """
    _block(_config())
    return ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_worker)


def _run_point(args):
    """One puncture (in a worker process): returns the paper_points row (cached)."""
    point, switches = args
    cache = _cache_path(point, switches)
    if cache.is_file():
        return json.loads(cache.read_text())
    from plugcal.errors import PlugcalError
    from plugcal.specimen.puncture import BondParams, run_puncture
    from plugcal.specimen.setup import puncture_spec_from_config

    if not _WORKER:                  # called outside a pool made by _pool
        _init_worker()
    cfg = {**_WORKER["cfg"], "puncture": {**_WORKER["cfg"]["puncture"], **switches}}
    spec = puncture_spec_from_config(cfg)
    block = _WORKER["block"]
    params = BondParams(**{KEYS[f]: point[f] for f in KEYS})
    t0 = time.perf_counter()
    try:
        res = run_puncture(block, params, spec, *_WORKER["materials"])["result"]
    except PlugcalError as exc:
        # a setting under which the block does not hold is a result too: record it
        row = {**point, "ours_n": math.nan, "error": str(exc), "bonds_formed": 0,
               "bonds_broken_at_max": 0, "lost_particles": 0, "particles": block.n,
               "max_force_smoothed_n": math.nan, "max_force_sampled_10hz_n": math.nan,
               "dt_s": math.nan, "wall_seconds": time.perf_counter() - t0}
        print(f"  {switches or 'today'} {point}: failed: {exc}", flush=True)
        return row
    row = {**point, "ours_n": res["max_force_n"], "bonds_formed": res["bonds_formed"],
           "bonds_broken_at_max": res["bonds_broken_at_max"],
           "lost_particles": res["lost_particles"], "particles": res["particles"],
           "max_force_smoothed_n": res["max_force_smoothed_n"],
           "max_force_sampled_10hz_n": res["max_force_sampled_10hz_n"],
           "dt_s": res["dt_s"], "wall_seconds": time.perf_counter() - t0}
    cache.parent.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps(row))
    print(f"  {switches or 'today'} {point}: {row['ours_n']:.3f} N, {row['wall_seconds']:.0f} s",
          flush=True)
    return row


def summarise(df: pd.DataFrame) -> dict:
    """The study row of one setting: :func:`plugcal.stats.parity.parity_summary` plus
    the cost (median wall time of a point) and the median lost fraction."""
    from plugcal.stats.parity import parity_summary

    failed = df["ours_n"].isna()
    if failed.all():
        return {"points": int(len(df)), "failed": int(failed.sum()),
                "error": str(df.get("error", pd.Series([""])).dropna().iloc[0])}
    out = parity_summary(df[~failed])
    out["failed"] = int(failed.sum())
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
    with _pool(jobs) as pool:
        rows = list(pool.map(_run_point, [(p, switches) for p in unique]))
    by_point = {tuple(r[f] for f in factors): r for r in rows}
    out = pts.copy()
    for col in ("ours_n", "bonds_formed", "bonds_broken_at_max", "lost_particles", "particles",
                "max_force_smoothed_n", "max_force_sampled_10hz_n", "dt_s", "wall_seconds",
                "error"):
        out[col] = [by_point[tuple(r[f] for f in factors)].get(col) for _, r in pts.iterrows()]
    summary = {"setting": name, "switches": switches, "tables": tables, **summarise(out)}
    OUT.mkdir(parents=True, exist_ok=True)
    out.to_csv(csv, index=False)
    (OUT / f"{tag}.json").write_text(json.dumps(summary, indent=2) + "\n")
    return out, summary


def run_optimum(name: str) -> dict:
    """Our force at the paper's calibrated set (its Design-Expert X2, X3, X6; the others at
    Table 2's mid-level, as its verification ran them) under one setting, beside the
    paper's EDEM verification mean."""
    from plugcal.stats.paper import load_paper_tables, paper_optimum_point

    paper = load_paper_tables()
    cfg = _config()
    by_key = paper_optimum_point(cfg, paper)
    point = {f: by_key[k] for f, k in KEYS.items()}
    row = _run_point((point, SETTINGS[name]))
    mean = float(paper.published["verification"]["mean_n"])
    out = {"setting": name, "switches": SETTINGS[name], "point": point,
           "ours_n": row["ours_n"], "paper_edem_mean_n": mean, "ratio": row["ours_n"] / mean,
           "lost_fraction": row["lost_particles"] / row["particles"],
           "bonds_formed": row["bonds_formed"], "wall_seconds": row["wall_seconds"]}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}_optimum.json").write_text(json.dumps(out, indent=2) + "\n")
    return out


def study_table(tables="35") -> str:
    """The study as a markdown table, one row per setting run on ``tables`` (from the
    JSON files in ``docs/data/edem_parity``)."""
    def fmt(v, spec=".2f"):
        return "" if v is None else format(v, spec)

    head = ("| setting | switches | r (log) | median ratio T3 | median ratio T5 "
            "| median ratio | significant (T3 ANOVA) | bonds/particle | lost, max | "
            "s/point |\n|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for path in sorted(OUT.glob(f"*_t{tables}.json")):
        s = json.loads(path.read_text())
        sw = ", ".join(f"{k}: {v}" for k, v in s["switches"].items()) or "(today)"
        if "all" not in s:
            rows.append(f"| {s['setting']} | {sw} | failed at every point: {s['error']} "
                        "| | | | | | | |")
            continue
        rows.append(f"| {s['setting']} | {sw} | {fmt(s['all'].get('r_log'))} "
                    f"| {fmt(s.get('table3', {}).get('median_ratio'))} "
                    f"| {fmt(s.get('table5', {}).get('median_ratio'))} | {fmt(s['all']['median_ratio'])} "
                    f"| {', '.join(s.get('significant', [])) or '-'} | {fmt(s['bonds_per_particle'], '.1f')} "
                    f"| {fmt(100 * s['lost_fraction_max'], '.1f')} % | {fmt(s['wall_seconds_median'], '.0f')} |")
    return "\n".join([head] + rows)


def exponents_table(tables="35") -> str:
    """Table 3 read as a power law, ln F = c + sum_k a_k ln X_k, fitted to the paper's EDEM
    forces and to each setting's (markdown), with R^2 of each fit.

    The exponents say how each factor scales the peak; EDEM's own R^2 bounds the Pearson r
    on log force that any model without EDEM's interactions and scatter can reach on
    Table 3 (r = sqrt(R^2) for the fit itself).
    """
    names = [f"X{i}" for i in range(1, 7)]

    def fit(df, col):
        t3 = df[df["table"] == 3]
        A = np.column_stack([np.ones(len(t3))] + [np.log(t3[n].to_numpy(float)) for n in names])
        y = np.log(t3[col].to_numpy(float))
        coef = np.linalg.lstsq(A, y, rcond=None)[0]
        r2 = 1.0 - np.sum((y - A @ coef) ** 2) / np.sum((y - y.mean()) ** 2)
        return coef[1:], r2

    head = ("| forces | " + " | ".join(names) + " | R² |\n|---|" + "---|" * (len(names) + 1))
    rows, paper_done = [], False
    for path in sorted(OUT.glob(f"*_t{tables}.csv")):
        df = pd.read_csv(path)
        if not paper_done:
            a, r2 = fit(df, "paper_n")
            rows.append("| the paper's EDEM | " + " | ".join(f"{v:.2f}" for v in a) + f" | {r2:.3f} |")
            paper_done = True
        a, r2 = fit(df, "ours_n")
        rows.append(f"| {path.stem.rsplit('_t', 1)[0]} | " + " | ".join(f"{v:.2f}" for v in a) + f" | {r2:.3f} |")
    return "\n".join([head] + rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--settings", help="comma-separated names: " + ", ".join(SETTINGS))
    ap.add_argument("--tables", default="3,5")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--table", action="store_true", help="print the study table of --tables and exit")
    ap.add_argument("--exponents", action="store_true",
                    help="print Table 3 read as a power law (EDEM and each setting) and exit")
    ap.add_argument("--optimum", action="store_true",
                    help="run only the paper's calibrated set under each setting")
    a = ap.parse_args(argv)
    if a.table or a.exponents:
        tag = a.tables.replace(",", "")
        print(study_table(tag) if a.table else exponents_table(tag))
        return 0
    if not a.settings:
        ap.error("--settings is required")
    tables = [int(t) for t in a.tables.split(",")]
    for name in a.settings.split(","):
        if name not in SETTINGS:
            print(f"edem_parity: unknown setting {name!r}; one of {', '.join(SETTINGS)}", file=sys.stderr)
            return 2
    if a.optimum:
        with _pool(a.jobs) as pool:
            for out in pool.map(run_optimum, a.settings.split(",")):
                print(json.dumps(out), flush=True)
        return 0
    for name in a.settings.split(","):
        t0 = time.perf_counter()
        _, s = run_setting(name, tables, a.jobs)
        print(json.dumps({k: v for k, v in s.items() if k != "p_values"}), flush=True)
        print(f"# {name}: {time.perf_counter() - t0:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
