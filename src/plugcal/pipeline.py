"""The calibration procedure as file-to-file steps (one function per Snakemake rule).

Every function reads the outputs of the previous stage and the validated config, and
writes its own outputs atomically. Rules in ``workflow/rules`` only unpack ``snakemake``
and call these, so the whole procedure can also be run and tested without Snakemake.

Design tables hold the factors as columns ``X1``..``X6`` in SI units (m, N/m³, Pa), plus
``run`` (1-based, the run order) and, where it applies, the coded columns ``X?_coded``.
One YAML *point file* per run holds the six bond parameters the DEM job needs, so that a
change of one design point reruns only that DEM job (Snakemake compares checksums).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .errors import PlugcalError
from .io import atomic_write_bytes, atomic_write_csv, atomic_write_json, atomic_write_text, read_json
# the paper's calibrated set: with the paper's tables (the report needs it too, and sits below)
from .stats.paper import paper_optimum_point  # noqa: F401

RESPONSE = "max_force_n"
#: the one DEM run at the paper's own calibrated parameters, for the comparison
PAPER_OPTIMUM_STAGE = "paper_optimum"
#: our DEM at every published EDEM point of the paper (Tables 3, 5, 7), for the comparison
PAPER_POINTS_STAGE = "paper_points"


# ---------------------------------------------------------------- config helpers
def factor_table(cfg) -> list[dict]:
    """The screening factors (name, key, low, high, unit) from the config."""
    return list(cfg["factors"])


def alpha_of(cfg) -> float:
    """The significance level of every test of the workflow (``screening.alpha``) [-]: the
    screening ANOVA, the Box-Behnken ANOVA and its intervals, and the verification t-test
    (at confidence 1 - alpha)."""
    return float(cfg["screening"]["alpha"])


def screening_levels(cfg):
    from .doe.coding import FactorLevels

    f = factor_table(cfg)
    return FactorLevels(names=[x["name"] for x in f], low=[x["low"] for x in f],
                        high=[x["high"] for x in f], units=[x["unit"] for x in f])


def run_ids(n: int) -> list[str]:
    """Zero-padded run ids ``001``.. used in file names (never floats)."""
    return [f"{k:03d}" for k in range(1, n + 1)]


def n_runs(cfg, stage: str) -> int:
    """Number of DEM runs of a stage, from the config alone (no checkpoints needed)."""
    if stage == "screening":
        k = len(cfg["factors"])
        return 2 ** (k - len(cfg["screening"]["generators"]))
    if stage == "ascent":
        return int(cfg["ascent"]["steps"])
    if stage == "bbd":
        k = int(cfg["ascent"]["n_factors"])
        return 2 * k * (k - 1) + int(cfg["bbd"]["center_points"])
    if stage == "verify":
        return int(cfg["verify"]["replicates"])
    if stage == PAPER_OPTIMUM_STAGE:
        return 1
    if stage == PAPER_POINTS_STAGE:
        return int(paper_points_table()["point_run"].max())
    raise PlugcalError(f"unknown stage {stage!r}")


def _write_points(design: pd.DataFrame, cfg, points_dir, where: str) -> None:
    from .specimen.puncture import BondParams

    points_dir = Path(points_dir)
    keys = {f["name"]: f["key"] for f in factor_table(cfg)}
    points = []
    for _, row in design.iterrows():
        point = {keys[name]: float(row[name]) for name in keys}
        # refuse an unphysical point (a negative stiffness at the far end of an ascent
        # path) here, with its run number, not later inside a DEM job
        BondParams.from_mapping(point, where=f"{where} run {int(row['run'])}")
        points.append(point)
    points_dir.mkdir(parents=True, exist_ok=True)
    for (_, row), point in zip(design.iterrows(), points):
        text = yaml.safe_dump(point, sort_keys=True)
        path = points_dir / f"{int(row['run']):03d}.yaml"
        atomic_write_text(path, text)


def _finish_design(design: pd.DataFrame, cfg, out_csv, points_dir):
    _write_points(design, cfg, points_dir, where=str(out_csv))
    atomic_write_csv(out_csv, design)


# ---------------------------------------------------------------- screening
def screening_design(cfg, out_csv):
    """Write the screening design table (see :func:`screening_table`)."""
    atomic_write_csv(out_csv, screening_table(cfg))


def paper_points_table(paper=None) -> pd.DataFrame:
    """The paper's 39 published EDEM points (:meth:`PaperTables.design_points`, SI) with
    ``point_run``: the DEM run of stage ``paper_points`` that computes each. Identical
    points (Table 7's five centre runs and Table 5's step 5) share one run: a DEM run on
    one specimen is deterministic.

    Without ``paper``, the tables of :func:`plugcal.paper_data.default_paper_dir` are
    parsed once per version of their files (:func:`_default_paper_points`): building the
    DAG asks for every DEM job's point, and parsing the tables for each was most of it.
    The caller gets its own copy.
    """
    if paper is None:
        return _default_paper_points().copy()
    return _points_table(paper)


def _default_paper_points() -> pd.DataFrame:
    """:func:`paper_points_table` of the default paper tables, cached on the directory and
    every table file's name, size and modification time (ns): an edited table is read
    again at the next call, so the points (and the DEM jobs' params, which Snakemake
    compares to decide a rerun) always follow the files."""
    from .paper_data import default_paper_dir

    d = default_paper_dir()
    files = tuple((p.name, st.st_size, st.st_mtime_ns)
                  for p in sorted(d.iterdir()) if p.suffix in (".csv", ".yaml")
                  for st in (p.stat(),))
    return _paper_points_of(str(d), files)


@lru_cache(maxsize=4)
def _paper_points_of(paper_dir: str, files: tuple) -> pd.DataFrame:
    """The points of the tables in ``paper_dir`` (``files``: only the cache key)."""
    from .stats.paper import load_paper_tables

    return _points_table(load_paper_tables(paper_dir))


def _points_table(paper) -> pd.DataFrame:
    pts = paper.design_points()
    key = pts[["X1", "X2", "X3", "X4", "X5", "X6"]].apply(tuple, axis=1)
    first = {k: n for n, k in enumerate(dict.fromkeys(key), start=1)}
    pts["point_run"] = [first[k] for k in key]
    return pts


def paper_point(cfg, run: int, paper=None) -> dict:
    """Bond parameters (SI, by parameter key) of run ``run`` of stage ``paper_points``.

    Raises
    ------
    PlugcalError
        If the config's factors are not the paper's X1–X6, or there is no such run.
    """
    pts = paper_points_table(paper)
    row = pts[pts["point_run"] == int(run)]
    if row.empty:
        raise PlugcalError(f"paper_points has no run {run} (1..{pts['point_run'].max()})")
    names = {f["name"]: f["key"] for f in factor_table(cfg)}
    if set(names) != {"X1", "X2", "X3", "X4", "X5", "X6"}:
        raise PlugcalError("paper_points needs the paper's factors X1-X6 in the config")
    return {key: float(row.iloc[0][name]) for name, key in names.items()}


def collect_paper_points(run_dirs, out_csv, out_json, alpha=0.05):
    """``paper_points.csv`` (:data:`plugcal.stats.parity.POINT_COLUMNS`, one row per
    published point) and the agreement summary ``paper_points.json``."""
    from .stats.parity import POINT_COLUMNS, parity_summary

    pts = paper_points_table()
    results = [read_json(Path(d) / "result.json") for d in run_dirs]
    if len(results) != pts["point_run"].max():
        raise PlugcalError(f"paper_points: {pts['point_run'].max()} runs expected, "
                           f"{len(results)} given")
    for col, key in (("ours_n", "max_force_n"), ("bonds_formed", "bonds_formed"),
                     ("bonds_broken_at_max", "bonds_broken_at_max"),
                     ("lost_particles", "lost_particles"), ("particles", "particles")):
        pts[col] = [results[k - 1][key] for k in pts["point_run"]]
    summary = parity_summary(pts, alpha=alpha)
    atomic_write_csv(out_csv, pts[POINT_COLUMNS + ["particles", "point_run"]])
    atomic_write_json(out_json, summary)


def point_of(design: pd.DataFrame, cfg, run: int) -> dict:
    """The six bond parameters (SI, by parameter key) of one run of a design."""
    row = design.set_index("run").loc[int(run)]
    return {f["key"]: float(row[f["name"]]) for f in factor_table(cfg)}


def screening_table(cfg) -> pd.DataFrame:
    """Two-level fractional factorial of the six factors (paper Table 3 order by default).

    Depends on the config alone, so the workflow computes it at parse time and hands each
    DEM job its own row as ``params``: editing one factor range reruns only the jobs
    whose parameters changed.
    """
    from .doe.factorial import fractional_factorial
    from .doe.runorder import apply_run_order, standard_order_of_rows

    levels = screening_levels(cfg)
    names = list(levels.names)
    sc = cfg["screening"]
    ff = fractional_factorial(len(names), sc["generators"], names=names)
    coded = ff.coded.copy()
    order = sc["run_order"]
    if order == "paper":
        from .stats.paper import load_paper_tables

        paper = load_paper_tables().screening_runs()
        rows = levels.to_coded(paper[names].to_numpy())
        seq = standard_order_of_rows(np.rint(rows), coded, names)
        design = apply_run_order(coded, std_order_sequence=seq)
    elif order == "random":
        design = apply_run_order(coded, seed=int(cfg["seed"]))
    else:
        design = apply_run_order(coded)
    natural = levels.to_natural(design[names].to_numpy())
    out = pd.DataFrame({"run": np.arange(1, len(design) + 1)})
    if "StdOrder" in design:
        out["std_order"] = design["StdOrder"].to_numpy()
    for k, name in enumerate(names):
        out[name] = natural[:, k]
    for name in names:
        out[f"{name}_coded"] = design[name].to_numpy()
    return out


def collect_responses(design_csv, run_dirs, out_csv):
    """Design table + the response and run statistics of every DEM job, then its curve
    features (:data:`plugcal.specimen.features.FEATURES`, SI; ``peak_force_n`` is
    ``max_force_n``)."""
    from .specimen.features import FEATURES

    design = pd.read_csv(design_csv)
    rows = []
    for d in run_dirs:
        res = read_json(Path(d) / "result.json")
        feats = {k: np.nan if v is None else v for k, v in (res.get("features") or {}).items()}
        rows.append({RESPONSE: res["max_force_n"],
                     "displacement_at_max_mm": res["displacement_at_max_m"] * 1e3,
                     "max_force_unsmoothed_n": res["max_force_unsmoothed_n"],
                     "max_force_sampled_10hz_n": res["max_force_sampled_10hz_n"],
                     "bonds_formed": res["bonds_formed"], "bonds_broken": res["bonds_broken"],
                     "lost_particles": res.get("lost_particles", 0),
                     "bonds_broken_at_max": res.get("bonds_broken_at_max"),
                     "lost_particles_at_max": res.get("lost_particles_at_max"),
                     "dt_s": res["dt_s"], "steps": res["steps"],
                     "dem_wall_s": res["wall_seconds"],
                     # the curve features (specimen.features), SI, after today's columns;
                     # empty for a result.json written before the DEM runs recorded them
                     **{k: feats.get(k, np.nan) for k in FEATURES}})
    if len(rows) != len(design):
        raise PlugcalError(f"{design_csv}: {len(design)} runs but {len(rows)} results")
    atomic_write_csv(out_csv, pd.concat([design, pd.DataFrame(rows)], axis=1))


def analyze_screening_stage(cfg, responses_csv, out_json, pareto_png):
    """Minitab-style main-effects ANOVA of the screening responses (Table 4)."""
    from .report.figures import pareto_chart
    from .stats.screening import screening_anova

    data = pd.read_csv(responses_csv)
    levels = screening_levels(cfg)
    res = screening_anova(data, list(levels.names), RESPONSE, alpha=alpha_of(cfg), levels=levels)
    atomic_write_json(out_json, res.to_dict())
    coef = res.coefficients[res.coefficients["Term"] != "Constant"]
    atomic_write_bytes(pareto_png, pareto_chart(list(coef["Term"]), list(coef["T-Value"]),
                                                res.t_critical, res.alpha,
                                                title="Standardised effects (screening)"))


# ---------------------------------------------------------------- ascent
def _moving_factors(cfg, screening):
    n = int(cfg["ascent"]["n_factors"])
    ranking = [t for t in screening["ranking"] if t in screening["factors"]]
    return ranking[:n]


def ascent_design(cfg, screening_json, out_csv, points_dir, path_json):
    """Steepest-ascent path on the most significant factors (Table 5)."""
    from .doe.ascent import steepest_ascent_path

    asc = cfg["ascent"]
    levels = screening_levels(cfg)
    scr = read_json(screening_json)
    if asc["source"] == "paper":
        # the paper's path: its factors, from its step-1 values (Table 5)
        moving = list(asc["paper_factors"])
        start_cfg = asc.get("paper_start", {})
    else:
        # this run's path: the most significant factors, from `start` if given
        moving = _moving_factors(cfg, scr)
        start_cfg = asc.get("start", {})
    coefs = {row["Term"]: row["Coef"] for row in scr["coefficients"]}
    start = {k: v for k, v in start_cfg.items() if k in moving} or None
    incr = {k: v for k, v in asc.get("increments", {}).items() if k in moving} or None
    n_steps = int(asc["steps"])

    def path_from(step1):
        return steepest_ascent_path({f: coefs[f] for f in levels.names}, levels, moving,
                                    n_steps=n_steps, mode=asc["mode"], increments=incr,
                                    start=step1, direction="toward_target",
                                    intercept=coefs["Constant"], target=float(cfg["target_force"]))

    path = path_from(start)
    if start is None:
        # default: the path is centred on the screening centre, so that it sweeps the
        # screening range in the direction of the effects, whichever way that is. The
        # paper's Table 5 path is of this kind (X6 1.1 -> 2.1 mm about the 1.6 mm centre;
        # X2, X3 0.9 -> 8.9e6, 0.4e6 above centre); a path *from* the centre with the paper's
        # increments runs out of the physical range in a few steps when it descends.
        centre = dict(zip(levels.names, levels.center))
        half = 0.5 * (n_steps - 1)
        path = path_from({f: centre[f] - half * path.increment[f] for f in moving})
    atomic_write_json(path_json, path.to_dict())
    steps = path.steps
    out = pd.DataFrame({"run": steps["Step"].to_numpy()})
    for name in levels.names:
        out[name] = steps[name].to_numpy()
    _finish_design(out, cfg, out_csv, points_dir)


def select_best_step(cfg, path_json, responses_csv, out_json):
    """Best ascent step by Eq. (1) and the Box–Behnken levels from steps k−1/k/k+1 (Table 6)."""
    from .doe.ascent import AscentPath, bbd_levels_from_path, best_step

    data = pd.read_csv(responses_csv)
    path = AscentPath.from_dict(read_json(path_json))
    best = best_step(data[RESPONSE].to_numpy(), float(cfg["target_force"]), data["run"].to_numpy())
    levels = bbd_levels_from_path(path, best.step, edge=cfg["ascent"]["edge"])
    atomic_write_json(out_json, {"best": best.to_dict(), "bbd": levels.to_dict(),
                                 "moving": path.moving})


# ---------------------------------------------------------------- specimens
def bbd_center_runs(cfg) -> list[int]:
    """Run numbers (1-based) of the Box–Behnken centre points (standard order: last)."""
    n = n_runs(cfg, "bbd")
    return list(range(n - int(cfg["bbd"]["center_points"]) + 1, n + 1))


def block_seed(cfg, stage: str, run: int) -> int:
    """Specimen seed of one DEM run, from the config alone (the DAG needs it at parse time).

    Every run is on the base specimen, except the verification replicates (new specimens,
    as each physical test uses a new block) and, with ``bbd.replicate_specimens``, the
    second and later Box–Behnken centre points: replicates of a deterministic simulation
    on one specimen are identical, which leaves no pure error and makes the lack-of-fit
    test meaningless; on new specimens they measure the specimen-to-specimen spread, the
    DEM counterpart of the paper's EDEM centre-point scatter.
    """
    base = int(cfg["seed"])
    if stage == "verify":
        return verify_seeds(cfg)[int(run) - 1]
    if stage == "bbd" and cfg["bbd"].get("replicate_specimens", True):
        centres = bbd_center_runs(cfg)
        if int(run) in centres[1:]:
            return base + 100 + centres.index(int(run))
    return base


def dem_job_priority(cfg, stage: str, run: int, point: dict | None = None) -> float:
    """Scheduling priority of one DEM job (Snakemake starts the highest first) [-].

    Every DEM job (≥ 1) goes before a specimen that no DEM job needs yet (0,
    :func:`block_job_priority`), so the later stages' specimens fill the cores that idle
    at a stage's end instead of delaying the first DEM jobs. Within a stage the heavy
    jobs go first (longest-processing-time order: the stage then ends on short jobs):

    * screening, whose points the config fixes: by a cost proxy, the contact radius
      cubed (the bond count) times the bond radius. In the paper-scale run the 8 runs at
      X1 = 2.0 mm took 83–200 s and the 8 at 1.2 mm 32–51 s (``docs/benchmarks.md``);
    * ascent, whose points an upstream job writes after Snakemake has fixed the
      priorities: the two ends of the path first, then inwards. Along a straight path the
      cost changes monotonically with X1 and X6, so its heaviest step is at one end (in
      both paper-scale runs, step 1 took 200 s, the others 28–115 s);
    * Box–Behnken and verification: 1 (their runs cost about the same);
    * the run at the paper's optimum, which nothing downstream waits for but the report:
      0.5, so that it takes a core the calibration's stages leave idle.

    Parameters
    ----------
    cfg : dict
        The workflow config.
    stage : str
        ``screening``, ``ascent``, ``bbd``, ``verify`` or ``paper_optimum``.
    run : int
        Run number (1-based).
    point : dict, optional
        A screening run's bond parameters (SI, as :func:`point_of`).
    """
    if stage == PAPER_OPTIMUM_STAGE:
        return 0.5
    if stage == PAPER_POINTS_STAGE:
        return 0.25       # a comparison nothing in the calibration waits for
    if stage == "screening":
        return 1.0 + (point["contact_radius"] / 1e-3) ** 3 * point["bond_radius"] / 1e-3
    if stage == "ascent":
        n = n_runs(cfg, "ascent")
        return 1.0 + abs(int(run) - 0.5 * (n + 1)) / n
    return 1.0


def block_job_priority(cfg, seed: int) -> int:
    """Scheduling priority of one specimen job: the base specimen (which the screening
    needs) first, the others when a core is free (see :func:`dem_job_priority`)."""
    return 2 if int(seed) == int(cfg["seed"]) else 0


def specimen_seeds(cfg) -> list[int]:
    """Every specimen seed the workflow uses, sorted."""
    seeds = {block_seed(cfg, stage, run) for stage in ("screening", "ascent", "bbd", "verify")
             for run in range(1, n_runs(cfg, stage) + 1)}
    return sorted(seeds)


# ---------------------------------------------------------------- Box-Behnken
def _bbd_levels(best_json):
    from .doe.coding import FactorLevels

    return FactorLevels.from_dict(read_json(best_json)["bbd"]["levels"])


def bbd_design(cfg, best_json, out_csv, points_dir):
    """Box–Behnken design on the moving factors (Table 7); the others at mid-level."""
    from .doe.boxbehnken import box_behnken

    lv = _bbd_levels(best_json)
    names = list(lv.names)
    coded = box_behnken(len(names), center=int(cfg["bbd"]["center_points"]), names=names)
    natural = lv.to_natural(coded[names].to_numpy())
    base = screening_levels(cfg)
    centre = dict(zip(base.names, base.center))
    out = pd.DataFrame({"run": np.arange(1, len(coded) + 1)})
    for name in base.names:
        out[name] = natural[:, names.index(name)] if name in names else centre[name]
    for name in names:
        out[f"{name}_coded"] = coded[name].to_numpy()
    out["block_seed"] = [block_seed(cfg, "bbd", run) for run in out["run"]]
    _finish_design(out, cfg, out_csv, points_dir)


def fit_bbd_stage(cfg, best_json, responses_csv, out_json, features_json=None):
    """Design-Expert-style quadratic fit, ANOVA and equations (Table 8, Eq. 2).

    ``bbd.specimen_analysis``: ``blocked`` (default) fits the surface on the runs on the base
    specimen, less its offset from the centre mean of all specimens, with the centre
    point's specimen-to-specimen spread as the pure error (:mod:`plugcal.stats.specimens`);
    ``pooled`` fits all runs as they are.

    With ``features_json``: also one surface per feature of ``targets.features`` other than
    the peak (whose surface is ``out_json``), ``{feature: model}``; ``{}`` for the peak alone.
    """
    import math

    from .specimen.features import PEAK
    from .stats.quadratic import fit_quadratic
    from .stats.specimens import on_base_specimen, specimen_effect

    lv = _bbd_levels(best_json)
    names = list(lv.names)
    data = pd.read_csv(responses_csv)
    others = [f for f in target_features(cfg) if f != PEAK]
    for f in others:
        if f not in data or not all(math.isfinite(v) for v in data[f]):
            bad = [] if f not in data else [int(r) for r, v in zip(data["run"], data[f]) if not math.isfinite(v)]
            raise PlugcalError(f"{responses_csv}: feature {f} is undefined in run(s) {bad or 'all'} "
                               f"(a window of it leaves the simulated curve: puncture.*_window_*)")
    blocked = cfg["bbd"].get("specimen_analysis", "blocked") == "blocked"
    fits = {}
    for response in [RESPONSE, *others]:
        effect = specimen_effect(data, names, response, int(cfg["seed"]), levels=lv) if blocked else None
        fits[response] = fit_quadratic(
            data if effect is None else on_base_specimen(data, effect, response), names, response,
            levels=lv, alpha=alpha_of(cfg), external_pure_error=None if effect is None else effect.pure_error)
        if effect is not None:
            fits[response].specimen_effect = effect.to_dict()
            fits[response].notes.insert(0, effect.note(response))
    res = fits.pop(RESPONSE)
    atomic_write_json(out_json, res.to_dict())
    if features_json is not None:
        atomic_write_json(features_json, {f: m.to_dict() for f, m in fits.items()})
    return res


def optimise_stage(cfg, model_json, out_json, contour_png, uncertainty_json=None, features_json=None):
    """Desirability optimisation of the fitted surface (``model.json`` of :func:`fit_bbd_stage`,
    loaded, not fitted again) to the target force; with ``uncertainty_json`` also how well
    the data determine each calibrated factor (:func:`plugcal.stats.uncertainty.parameter_uncertainty`:
    the prediction band and a parametric bootstrap of ``optimise.bootstrap_draws`` refits,
    seeded by ``seed``), and the band drawn on the level set.

    When ``targets.features`` lists more than the peak: the multi-response optimisation
    (:func:`optimise_multi_stage`, on the surfaces of ``features_json`` from
    :func:`fit_bbd_stage`) instead; with the peak alone, today's optimisation, unchanged."""
    from .specimen.features import PEAK

    if target_features(cfg) != [PEAK]:
        return optimise_multi_stage(cfg, model_json, features_json, out_json, contour_png,
                                    uncertainty_json)
    from .report.figures import level_set_contours
    from .stats.optimize import optimize_to_target
    from .stats.quadratic import QuadraticResult

    model = QuadraticResult.from_dict(read_json(model_json))
    opt = cfg["optimise"]
    target = float(cfg["target_force"])
    res = optimize_to_target(model, target, n_starts=int(opt["starts"]),
                             seed=int(cfg["seed"]), rule=opt["rule"])
    atomic_write_json(out_json, res.to_dict())
    chosen = [res.chosen["coded"][f] for f in model.factors]
    band = None
    if uncertainty_json is not None:
        from .stats.uncertainty import parameter_uncertainty

        ref = res.chosen.get("reference_coded")
        unc = parameter_uncertainty(model, target, chosen, rule=opt["rule"],
                                    reference_coded=None if ref is None else [ref[f] for f in model.factors],
                                    n_draws=int(opt.get("bootstrap_draws", 500)), seed=int(cfg["seed"]))
        atomic_write_json(uncertainty_json, unc)
        band = (unc["band"]["low"], unc["band"]["high"])
    atomic_write_bytes(contour_png, level_set_contours(model, target, chosen_coded=chosen,
                                                       response_label="max puncture force [N]", band=band))


# ---------------------------------------------------------------- curve features and targets
def target_features(cfg) -> list[str]:
    """The features the calibration matches (``targets.features``; default the peak alone)."""
    from .specimen.features import PEAK

    return list((cfg.get("targets") or {}).get("features") or [PEAK])


def measured_feature_curves(paths, puncture_cfg=None) -> list:
    """Every measured replicate with its curve features, as the report draws them.

    Parameters
    ----------
    paths : sequence of path
        Texture-analyser exports (:mod:`plugcal.stats.measured_curves`).
    puncture_cfg : dict, optional
        The config's ``puncture`` section: its feature windows are the DEM runs' own.

    Returns
    -------
    list of :class:`~plugcal.report.figures.FeatureCurve`
        One per replicate, in file order (SI; ``measured`` true).
    """
    from .report.figures import FeatureCurve
    from .specimen.features import curve_features, windows_of
    from .specimen.setup import puncture_spec_from_config
    from .stats.measured_curves import read_measured_curves

    windows = windows_of(puncture_spec_from_config({"puncture": dict(puncture_cfg or {})}))
    return [FeatureCurve(label=c.label, displacement_m=c.displacement_m, force_n=c.force_n,
                         features=curve_features(c.displacement_m, c.force_n, **windows, where=c.label),
                         measured=True, **windows)
            for c in read_measured_curves(paths)]


def measured_features(paths, puncture_cfg=None) -> tuple[pd.DataFrame, dict]:
    """The curve features of every measured replicate and their spread.

    ``paths`` and ``puncture_cfg`` as for :func:`measured_feature_curves`, which reads and
    computes them.

    Returns
    -------
    (DataFrame, dict)
        One row per replicate (``replicate`` and :data:`~plugcal.specimen.features.FEATURES`,
        SI), and ``{feature: spread}`` (:func:`~plugcal.stats.measured_curves.replicate_spread`)
        of the features defined on every replicate.
    """
    import math

    from .specimen.features import FEATURES
    from .stats.measured_curves import replicate_spread

    rows = [{"replicate": c.label, **c.features} for c in measured_feature_curves(paths, puncture_cfg)]
    table = pd.DataFrame(rows, columns=["replicate", *FEATURES])
    spread = {f: replicate_spread(dict(zip(table["replicate"], table[f])), f) for f in FEATURES
              if all(math.isfinite(v) for v in table[f])}
    return table, spread


def target_goals(cfg) -> dict:
    """Every listed feature's goal: ``target`` [SI] and where it comes from, the
    desirability settings of ``targets.desirability`` and, with measured curves, its spread.

    The peak's target is ``target_force``; another feature's is its ``target`` or else the
    mean of ``targets.measured_curves``.

    Raises
    ------
    PlugcalError
        A feature without a target (no ``target`` and no measured curves), or undefined on
        a measured replicate; and any problem of the measured files.
    """
    from .specimen.features import PEAK
    from .stats.measured_curves import replicate_spread

    tg = cfg.get("targets") or {}
    features = target_features(cfg)
    paths = list(tg.get("measured_curves") or [])
    spread = {}
    if paths:
        table, spread = measured_features(paths, cfg.get("puncture"))
        for f in features:       # a listed feature must be defined on every replicate
            if f not in spread:
                replicate_spread(dict(zip(table["replicate"], table[f])), f)
    goals = {}
    for f in features:
        des = dict((tg.get("desirability") or {}).get(f) or {})
        given = des.pop("target", None)
        if f == PEAK:
            target, source = float(cfg["target_force"]), "target_force"
        elif given is not None:
            target, source = float(given), f"targets.desirability.{f}.target"
        elif f in spread:
            target, source = spread[f]["mean"], "mean of targets.measured_curves"
        else:
            raise PlugcalError(f"targets.features lists {f}: it needs targets.desirability.{f}.target "
                               f"or targets.measured_curves (the measured mean)")
        goals[f] = {"target": target, "source": source, **des, "measured": spread.get(f)}
    return goals


def optimise_multi_stage(cfg, model_json, features_json, out_json, contour_png, uncertainty_json=None):
    """Design-Expert's multi-response optimisation (:func:`plugcal.stats.multiresponse.optimize_multi`):
    the peak's surface ``model_json`` and the other features' ``features_json``
    (:func:`fit_bbd_stage`), each feature's goal from :func:`target_goals`, the composite
    desirability maximised.

    ``optimum.json``: the multi-response result, its joint uncertainty, the measured spread
    of each target, and ``chosen.predicted``, the peak force predicted at the chosen point
    (which the report and the verification read). ``uncertainty.json``: the peak force's own
    view of the chosen point (:func:`~plugcal.stats.uncertainty.parameter_uncertainty`, its
    ``scope`` says so: its bootstrap re-runs the single-response rule). The contour plot is
    the peak's level set with the chosen point.
    """
    from .report.figures import level_set_contours
    from .specimen.features import PEAK, UNITS
    from .stats.multiresponse import goal_with_limits, optimize_multi
    from .stats.quadratic import QuadraticResult

    peak = QuadraticResult.from_dict(read_json(model_json))
    goals_cfg = target_goals(cfg)
    fitted = read_json(features_json) if features_json is not None else {}
    missing = [f for f in goals_cfg if f != PEAK and f not in fitted]
    if missing:
        raise PlugcalError(f"{features_json}: no fitted surface of {', '.join(missing)} (rerun fit_bbd)")
    models = {f: peak if f == PEAK else QuadraticResult.from_dict(fitted[f]) for f in goals_cfg}
    goals = {f: goal_with_limits(models[f], g["target"], g["weight_low"], g["weight_high"], g["importance"],
                                 g.get("low"), g.get("high"), name=f"targets.{f} [{UNITS[f]}]")
             for f, g in goals_cfg.items()}
    opt = cfg["optimise"]
    res = optimize_multi(models, goals, n_starts=int(opt["starts"]), seed=int(cfg["seed"]), rule=opt["rule"])
    chosen = [res["chosen"]["coded"][f] for f in peak.factors]
    target = float(cfg["target_force"])
    res["chosen"]["predicted"] = float(peak.predict(chosen)[0])
    res["chosen"]["prediction"] = peak.prediction(chosen)
    res["targets"] = {f: {"target": g["target"], "source": g["source"], "measured": g["measured"]}
                      for f, g in goals_cfg.items()}
    atomic_write_json(out_json, res)
    band = None
    if uncertainty_json is not None:
        from .stats.uncertainty import parameter_uncertainty

        unc = parameter_uncertainty(peak, target, chosen, rule=opt["rule"],
                                    n_draws=int(opt.get("bootstrap_draws", 500)), seed=int(cfg["seed"]))
        unc["scope"] = ("the peak force alone at the multi-response point (its bootstrap re-runs the "
                        "single-response rule); the joint uncertainty is optimum.json's joint_uncertainty")
        atomic_write_json(uncertainty_json, unc)
        band = (unc["band"]["low"], unc["band"]["high"])
    atomic_write_bytes(contour_png, level_set_contours(peak, target, chosen_coded=chosen,
                                                       response_label="max puncture force [N]", band=band))


# ---------------------------------------------------------------- verification
def verify_seeds(cfg) -> list[int]:
    """Specimen seeds of the verification replicates (new, distinct from the base seed)."""
    return [int(cfg["seed"]) + 1 + k for k in range(int(cfg["verify"]["replicates"]))]


def verify_design(cfg, optimum_json, out_csv, points_dir):
    """The calibrated point, once per verification replicate (each on a new specimen)."""
    opt = read_json(optimum_json)
    chosen = opt["chosen"]["natural"]
    base = screening_levels(cfg)
    centre = dict(zip(base.names, base.center))
    rows = []
    for k, seed in enumerate(verify_seeds(cfg), start=1):
        row = {"run": k, "block_seed": seed}
        for name in base.names:
            row[name] = float(chosen[name]) if name in chosen else centre[name]
        rows.append(row)
    _finish_design(pd.DataFrame(rows), cfg, out_csv, points_dir)


def verify_ttest_stage(cfg, responses_csv, out_json):
    """SPSS-style one-sample t-test of the replicates against the measured force; beside it
    the TOST equivalence test at ``verify.equivalence_margin``, the power of both tests, the
    prediction interval for the mean of as many new specimens, (with
    ``verify.physical_csv``) the SPSS independent-samples test with its Welch row, and (with
    ``targets.features`` beyond the peak) each feature's tests, :func:`verify_features_stage`."""
    from .specimen.features import PEAK
    from .stats.verification import (equivalence_test, independent_ttest, one_sample_ttest,
                                     prediction_interval_of_mean, relative_error_percent,
                                     verification_power)

    data = pd.read_csv(responses_csv)
    sims = data[RESPONSE].to_numpy()
    target = float(cfg["target_force"])
    alpha, margin = alpha_of(cfg), float(cfg["verify"]["equivalence_margin"])
    out = {"replicates": sims.tolist(), "mean_n": float(sims.mean()), "target_n": target,
           "relative_error_percent": relative_error_percent(target, float(sims.mean())),
           "one_sample": one_sample_ttest(sims, target, confidence=1.0 - alpha).to_dict(),
           "equivalence": equivalence_test(sims, target, margin, alpha).to_dict(),
           "power": verification_power(sims, target, margin, alpha).to_dict(),
           "prediction_interval": prediction_interval_of_mean(sims, confidence=1.0 - alpha)}
    phys = cfg["verify"].get("physical_csv")
    if phys:
        measured = pd.read_csv(phys).iloc[:, 0].to_numpy(float)
        out["independent"] = independent_ttest(sims, measured, confidence=1.0 - alpha_of(cfg)).to_dict()
    if target_features(cfg) != [PEAK]:
        out["features"] = verify_features_stage(cfg, data, margin, alpha)
    atomic_write_json(out_json, out)


def verify_features_stage(cfg, data: pd.DataFrame, margin: float, alpha: float) -> dict:
    """Each listed feature of the verification runs ``data`` against its target, and
    against the measured replicates where ``targets.measured_curves`` gives them
    (:func:`plugcal.stats.feature_verification.verify_features`)."""
    from .specimen.features import PEAK
    from .stats.feature_verification import verify_features

    goals = target_goals(cfg)
    simulated = {f: data[RESPONSE if f == PEAK else f].to_numpy(float) for f in goals}
    paths = list((cfg.get("targets") or {}).get("measured_curves") or [])
    measured = None
    if paths:
        table = measured_features(paths, cfg.get("puncture"))[0]
        measured = {f: table[f].to_numpy(float) for f in goals}
    return verify_features(simulated, goals, measured, margin, alpha)


# ---------------------------------------------------------------- report
def compare_with_ttest(cfg) -> str | None:
    """The ``ttest.json`` of the other published result ``report.compare_with`` names (a
    directory such as ``reports/results_seed2``), or None when it names none. The render
    rule declares it as an input and the report reads it: one place joins the path."""
    other = (cfg.get("report") or {}).get("compare_with")
    return str(Path(other) / "ttest.json") if other else None


def render_report_stage(cfg, inputs, out_html):
    """The calibration report (:func:`plugcal.report.calibration.render_calibration_report`)
    with what only this layer joins: the measured curves of ``targets.measured_curves``
    with their features (the DEM runs' windows) and the other published seed's verification
    (``report.compare_with``)."""
    from .report.calibration import render_calibration_report

    paths = list((cfg.get("targets") or {}).get("measured_curves") or [])
    measured = measured_feature_curves(paths, cfg.get("puncture")) if paths else []
    return render_calibration_report(cfg, inputs, out_html, measured=measured, other_ttest=compare_with_ttest(cfg))
