"""The Box–Behnken's specimens: the pooled and the blocked analysis side by side (issue 22, item 5).

For each results directory (a published ``reports/results*`` or a run's ``results/``, read
as ``bbd_responses.csv`` + ``best.json`` or ``bbd/responses.csv`` + ``ascent/best.json``)
this prints the centre point on each specimen, the base specimen's offset, the residual of
the surface on the base specimen against the centre's specimen spread, and the coded
coefficients of both analyses (``bbd.specimen_analysis: pooled`` and ``blocked``, the
fit_bbd stage's own code). With two or more directories (the same experiment on specimens
of other seeds), also how far each coefficient moves between them under each analysis.

With ``--study RUN_DIR`` (a finished workflow directory: its ``results/bbd/points``,
``results/blocks`` and ``results/bbd/responses.csv``), it also tests the blocked analysis'
assumption, that a specimen shifts every design point by the same force: the Box–Behnken's
highest- and lowest-force runs are run again on each new centre specimen
(``plugcal puncture``, two at a time; kept under ``RUN_DIR/results/specimen_study``), and
each specimen's difference from the base specimen is printed at the three points, with the
additive (one offset per specimen) and the proportional (one factor per specimen) model's
residual SD.

Usage::

    python benchmarks/bbd_specimens.py reports/results reports/results_seed2
    python benchmarks/bbd_specimens.py --study /path/to/finished/run
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from plugcal import pipeline  # noqa: E402


def files_of(directory: Path) -> tuple[Path, Path]:
    """``(responses, best)`` of a published directory or of a run's ``results/``."""
    for responses, best in (("bbd_responses.csv", "best.json"), ("bbd/responses.csv", "ascent/best.json")):
        if (directory / responses).is_file() and (directory / best).is_file():
            return directory / responses, directory / best
    sys.exit(f"{directory}: no Box-Behnken responses (bbd_responses.csv or bbd/responses.csv)")


def both_fits(cfg: dict, directory: Path) -> dict:
    responses, best = files_of(directory)
    seed = int(pd.read_csv(responses)["block_seed"].iloc[0])
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for analysis in ("pooled", "blocked"):
            c = cfg | {"seed": seed, "bbd": {**cfg["bbd"], "specimen_analysis": analysis}}
            out[analysis] = pipeline.fit_bbd_stage(c, best, responses, Path(tmp) / f"{analysis}.json")
    return out


def study(run_dir: Path, jobs: int = 2, config: Path | None = None) -> tuple[pd.DataFrame, pd.Series, int]:
    """The chosen edge points on every new centre specimen: force [N] per (specimen, run),
    the base specimen's forces at those runs and its seed."""
    res = pd.read_csv(run_dir / "results" / "bbd" / "responses.csv")
    coded = res[[c for c in res if c.endswith("_coded")]]
    centre = coded.abs().sum(axis=1) == 0
    base = int(res.loc[~centre, "block_seed"].iloc[0])
    edges = res[~centre].sort_values("max_force_n")
    chosen = [int(edges["run"].iloc[-1]), int(edges["run"].iloc[0])]
    centre_run = int(res.loc[centre & (res["block_seed"] == base), "run"].iloc[0])
    new = [int(s) for s in res.loc[centre & (res["block_seed"] != base), "block_seed"]]
    out = run_dir / "results" / "specimen_study"
    plugcal = Path(sys.executable).with_name("plugcal")
    config = config or run_dir / "config" / "config.yaml"

    def one(job):
        seed, run = job
        target = out / f"seed{seed}" / f"{run:03d}"
        if not (target / "result.json").is_file():
            subprocess.run([str(plugcal), "puncture", "--block", str(run_dir / "results" / "blocks" / f"seed{seed}.npz"),
                            "--params", str(run_dir / "results" / "bbd" / "points" / f"{run:03d}.yaml"),
                            "--config", str(config), "--out", str(target)],
                           check=True, stdout=subprocess.DEVNULL)
            print(f"  specimen {seed}, run {run}: done", flush=True)
        return seed, run, json.loads((target / "result.json").read_text())["max_force_n"]

    with ThreadPoolExecutor(jobs) as pool:
        rows = list(pool.map(one, [(s, r) for s in new for r in chosen]))
    table = pd.DataFrame(rows, columns=["seed", "run", "force"]).pivot(index="seed", columns="run", values="force")
    table[centre_run] = [float(res.loc[centre & (res["block_seed"] == s), "max_force_n"].iloc[0]) for s in table.index]
    base_row = res[res["block_seed"] == base].set_index("run")["max_force_n"]
    return table[[*chosen, centre_run]], base_row[[*chosen, centre_run]], base


def print_study(table: pd.DataFrame, base_row: pd.Series, base: int) -> None:
    print(f"\n## specimen study: force [N] at Box-Behnken runs {list(table.columns)} "
          f"(the last: the centre) on the base specimen {base} and the new specimens")
    print(pd.concat([base_row.to_frame(base).T, table]).to_string(float_format=lambda v: f"{v:.4f}"))
    diff = table - base_row
    ratio = table / base_row
    print("difference from the base specimen [N]:")
    print(diff.to_string(float_format=lambda v: f"{v:+.4f}"))
    print("ratio to the base specimen:")
    print(ratio.to_string(float_format=lambda v: f"{v:.4f}"))
    # each specimen: one offset (additive) or one factor (proportional) for all its points,
    # each by least squares
    y, b = table.to_numpy(), base_row.to_numpy()[None, :]
    add = (y - b) - (y - b).mean(axis=1, keepdims=True)
    prop = y - b * ((y * b).sum(axis=1, keepdims=True) / (b * b).sum())
    dof = table.size - len(table)
    print(f"residual SD, one offset per specimen: {np.sqrt(np.sum(add ** 2) / dof):.4f} N; "
          f"one factor per specimen: {np.sqrt(np.sum(prop ** 2) / dof):.4f} N ({dof} df each)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="*", type=Path)
    ap.add_argument("--config", type=Path, default=ROOT / "config" / "config.yaml")
    ap.add_argument("--study", type=Path, help="a finished workflow directory: run the specimen study there")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--study-config", type=Path, help="the run's config (default RUN_DIR/config/config.yaml)")
    args = ap.parse_args(argv)
    if args.study:
        print_study(*study(args.study, args.jobs, args.study_config))
    cfg = yaml.safe_load(args.config.read_text())
    coefs = {}
    for directory in args.results:
        fits = both_fits(cfg, directory)
        eff = fits["blocked"].specimen_effect
        print(f"\n## {directory}")
        print("centre point per specimen [N]: " + ", ".join(
            f"{s}: {v:.4f}" for s, v in zip(eff["centre_seeds"], eff["centre_values"])))
        print(f"base specimen {eff['base_seed']}: offset {eff['offset']:+.4f} N from the centre mean "
              f"{eff['centre_mean']:.4f} N; specimen SD {eff['sd']:.4f} N ({eff['df']} df)")
        for name, fit in fits.items():
            rows = fit.anova.set_index("Source")
            lof = rows.loc["Lack of Fit"] if "Lack of Fit" in rows.index else None
            print(f"{name:8s} runs {fit.n:2d}  residual SD {fit.fit.mse ** 0.5:.4f} N ({fit.fit.df_resid} df)  "
                  f"lack of fit F {lof['F-value']:.3f}, p {lof['p-value']:.3g}  "
                  f"adj. R² {fit.fit_statistics['Adjusted R-squared']:.4f}")
        table = pd.DataFrame({name: fit.fit.beta for name, fit in fits.items()}, index=fits["pooled"].terms)
        table["blocked − pooled"] = table["blocked"] - table["pooled"]
        print(table.to_string(float_format=lambda v: f"{v:.4f}"))
        coefs[directory] = table
    if len(coefs) > 1:
        print("\n## between the directories: max − min of each coefficient")
        spread = pd.DataFrame({a: pd.concat([t[a] for t in coefs.values()], axis=1).pipe(lambda f: f.max(axis=1) - f.min(axis=1))
                               for a in ("pooled", "blocked")})
        print(spread.to_string(float_format=lambda v: f"{v:.4f}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
