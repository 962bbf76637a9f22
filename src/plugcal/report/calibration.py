"""The calibration report: the paper's Tables 3–8 beside ours, figures, assumptions,
verification and provenance, as one self-contained HTML file."""

from __future__ import annotations

import io
import json
import math
import platform
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from ..errors import PlugcalError
from ..io import read_json
from ..paper_data import block_model_counts
from ..specimen.puncture import RESTART_DT_FACTOR, PunctureSpec
from ..specimen.setup import puncture_spec_from_config
from ..stats.paper import COLUMNS
from .figures import FEATURE_DISPLAY, FeatureCurve, feature_curves_chart
from .html import Page

DISPLAY = {"X1": (1e3, "mm"), "X2": (1e-6, "x10^6 N/m^3"), "X3": (1e-6, "x10^6 N/m^3"),
           "X4": (1.0, "Pa"), "X5": (1.0, "Pa"), "X6": (1e3, "mm")}


def display_unit(name, default_unit="") -> tuple[float, str]:
    """``(multiplier from SI, unit)`` a factor is shown in; factors ``DISPLAY`` does not
    know are shown as they are, in ``default_unit``."""
    return DISPLAY.get(name, (1.0, default_unit))


def surface_axes(names) -> tuple[dict, dict]:
    """``(display_scale, units)`` for :func:`figures.response_surfaces`, which *divides*
    SI values by its scale (the paper table's convention), while ``DISPLAY`` multiplies."""
    return {k: 1.0 / display_unit(k)[0] for k in names}, {k: display_unit(k)[1] for k in names}


def _display(frame: pd.DataFrame, names) -> pd.DataFrame:
    """Copy with factor columns converted to display units, the unit in the column name."""
    out = frame.copy()
    for n in names:
        if n in out:
            s, u = display_unit(n)
            out = out.rename(columns={n: f"{n} [{u}]"})
            out[f"{n} [{u}]"] = out[f"{n} [{u}]"] * s
    return out


# Column heads of the report's tables: words with units instead of the code names of the
# CSV/JSON files (those stay as they are in results/ and reports/results*/).
HEADS = {
    "run": "run", "std_order": "standard order", "step": "step", "block_seed": "specimen seed",
    "max_force_n": "max force [N]", "paper_max_force_n": "paper's max force [N]",
    "ratio_ours_to_paper": "ours / paper [-]", "displacement_at_max_mm": "displacement at the peak [mm]",
    "max_force_unsmoothed_n": "max force, unsmoothed [N]", "max_force_sampled_10hz_n": "max force, sampled at 10 Hz [N]",
    "bonds_formed": "bonds formed", "bonds_broken": "bonds broken", "bonds_broken_at_max": "bonds broken at the peak",
    "lost_particles": "particles lost", "lost_particles_at_max": "particles lost at the peak",
    "dt_s": "time step [s]", "steps": "time steps", "dem_wall_s": "DEM wall time [s]",
    "relative_error_percent": "relative error [%]", "packing_fraction": "packing fraction [-]",
    "mean_coordination": "mean coordination number",
    # SPSS one-sample test fields
    "n": "n", "mean": "mean [N]", "std": "SD [N]", "se_mean": "SE of the mean [N]", "test_value": "test value [N]",
    "t": "t", "df": "df", "sig_two_tailed": "P (two-tailed)", "mean_difference": "mean difference [N]",
    "ci_low": "CI of the difference, low [N]", "ci_high": "CI of the difference, high [N]", "confidence": "confidence",
    # optimiser
    "Number": "number", "predicted": "predicted force [N]", "desirability": "desirability D [-]",
    "distance_to_center": "distance to the centre (coded)",
    # Minitab / Design-Expert fields, with units
    "Adj SS": "Adj SS [N²]", "Adj MS": "Adj MS [N²]", "Effect": "Effect [N]", "Coef": "Coef [N]",
    "SE Coef": "SE Coef [N]", "P-Value": "P", "Sum of Squares": "Sum of Squares [N²]", "Mean Square": "Mean Square [N²]",
    "p-value": "P", "Std. Dev.": "Std. Dev. [N]", "Mean": "Mean [N]", "C.V. %": "C.V. [%]", "PRESS": "PRESS [N²]",
    # the paper's tables (config/paper)
    "source": "source", "sum_of_squares": "sum of squares [N²]", "mean_square": "mean square [N²]", "f_value": "F",
    "p_value_printed": "P as printed", "p_value": "P", "p_qualifier": "P qualifier", "significance": "significance",
    "coded_level": "coded level",
    # audit and provenance
    "decimals": "decimals printed", "particles": "particles", "restarts": "restarts",
    "max_contact_stability": "largest contact ω·dt [-]", "particle_steps_per_s": "particle steps per second [1/s]",
    "job_wall_s (benchmark)": "job wall time [s]", "max_rss_mb": "peak memory [MB]",
}


def is_p_value(head) -> bool:
    """A p-value column (shown to 3 significant digits): ``P``, ``P (...)``, ``P as printed``."""
    return str(head) == "P" or str(head).startswith(("P (", "P as "))


def heads(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with the column heads of :data:`HEADS`; ``X1_coded`` becomes ``X1 (coded)``."""
    names = {c: HEADS.get(c, f"{c[:-6]} (coded)" if str(c).endswith("_coded") else c) for c in frame.columns}
    return frame.rename(columns=names)


def _table(sec, frame: pd.DataFrame, caption: str = "", formats: dict | None = None, numeric_text: bool = False, **kw):
    """A report table: heads in words (:func:`heads`), p-values to 3 significant digits and,
    with ``numeric_text``, cells that hold numbers as text (the audit's published and
    recomputed values, read from CSV as text) as numbers."""
    shown = heads(frame)
    for c in shown.columns if numeric_text else ():
        if not pd.api.types.is_numeric_dtype(shown[c]):
            shown[c] = pd.Series([_as_number(v) for v in shown[c]], index=shown.index, dtype=object)
    fm = {c: ".3g" for c in shown.columns if is_p_value(c)}
    fm.update(formats or {})
    return sec.table(shown, caption=caption, formats=fm, **kw)


def _as_number(v):
    """A text cell that is a decimal number (``"0.00018098882633280446"``) as a float; other
    cells (``"<0.0001"``, words, integers written as text) as they are."""
    if isinstance(v, str) and any(ch in v for ch in ".eE"):
        try:
            return float(v)
        except ValueError:
            return v
    return v


def reversed_levels(levels) -> list[str]:
    """Factors whose coded -1 is the higher natural value (``levels``: a ``FactorLevels``
    mapping with ``names``, ``low``, ``high``): the path descended along them."""
    return [n for n, lo, hi in zip(levels["names"], levels["low"], levels["high"]) if lo > hi]


def specimen_table(effect: dict) -> tuple[pd.DataFrame, str]:
    """The Box–Behnken centre point on each specimen, and the caption that says what the
    blocked analysis made of them (``specimen_effect`` of ``model.json``)."""
    seeds = effect["centre_seeds"]
    frame = pd.DataFrame({"specimen seed": seeds, "centre force [N]": effect["centre_values"],
                          "specimen": ["base: carries every other run" if s == effect["base_seed"] else "new"
                                       for s in seeds]})
    caption = (f"The centre point on {len(seeds)} specimens: mean {effect['centre_mean']:.4f} N, SD "
               f"{effect['sd']:.4f} N ({effect['df']} df, the pure error of Table 8's lack-of-fit test). The "
               f"surface is fitted on the {effect['n_base_runs']} runs on the base specimen less its offset "
               f"{effect['offset']:+.4f} N from the mean, so it answers for the mean specimen; one centre point "
               "per specimen gives that run leverage 1, so PRESS and predicted R² are undefined "
               "(bbd.specimen_analysis: blocked; docs/statistics.md).")
    return frame, caption


def reversed_levels_note(levels) -> str:
    """One sentence for each table or figure in coded units whose levels run backwards, or ``""``."""
    rev = reversed_levels(levels)
    if not rev:
        return ""
    parts = []
    for n, lo, hi in zip(levels["names"], levels["low"], levels["high"]):
        if n in rev:
            s, u = display_unit(n)
            parts.append(f"{n}: low (-1) = {lo * s:g} {u}, high (+1) = {hi * s:g} {u}")
    return ("Reversed coded levels: the ascent path descends along " + ", ".join(rev) + ", so the Box–Behnken "
            "levels run from the higher value at -1 to the lower at +1 (" + "; ".join(parts) + "). A negative coded "
            "coefficient of such a factor therefore means the force rises with its natural value.")


def solutions_table(solutions: pd.DataFrame, factors) -> pd.DataFrame:
    """The optimiser's ranked solutions for the report: factor columns ``X1`` as ``X1
    (coded)``, ``X1_natural`` (SI) as ``X1 [mm]`` in display units, each where it was."""
    out = solutions.copy()
    for f in factors:
        scale, unit = display_unit(f)
        if f"{f}_natural" in out:
            out[f"{f}_natural"] = out[f"{f}_natural"] * scale
        out = out.rename(columns={f: f"{f} (coded)", f"{f}_natural": f"{f} [{unit}]"})
    return out


def _paper_display(frame: pd.DataFrame) -> pd.DataFrame:
    """A paper table (SI factor columns such as ``x6_bond_radius_m``) in the units of ours."""
    renamed = frame.rename(columns={v: k for k, v in COLUMNS.items()})
    return _display(renamed, [k for k in COLUMNS if k in renamed])


def _png_curves(run_dirs, title) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    colours = plt.get_cmap("tab20" if len(run_dirs) > 10 else "tab10")
    for k, d in enumerate(run_dirs):
        c = pd.read_csv(Path(d) / "force_displacement.csv")
        c = c[c["displacement_m"] >= 0]
        ax.plot(c["displacement_m"] * 1e3, c["force_smoothed_n"], lw=0.8, color=colours(k % colours.N),
                label=f"run {Path(d).name}")
    ax.set_xlabel("displacement after trigger [mm]")
    ax.set_ylabel("cone force (smoothed) [N]")
    ax.set_title(title)
    if run_dirs:  # every curve named; beside the axes when there are many
        if len(run_dirs) <= 6:
            ax.legend(fontsize=7)
        else:
            ax.legend(fontsize=6, ncol=2 if len(run_dirs) > 8 else 1, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                      title="design point", title_fontsize=7)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def _git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10).stdout.strip() or "unknown"
    except Exception:
        return "unknown"


def _versions() -> pd.DataFrame:
    from importlib import metadata

    rows = [{"package": "python", "version": platform.python_version()}]
    for pkg in ("plugcal", "snakemake", "numba", "numpy", "pandas", "scipy", "statsmodels", "matplotlib"):
        try:
            rows.append({"package": pkg, "version": metadata.version(pkg)})
        except metadata.PackageNotFoundError:
            rows.append({"package": pkg, "version": "not installed"})
    return pd.DataFrame(rows)


def _benchmarks(run_dirs) -> pd.DataFrame:
    rows = []
    for d in run_dirs:
        d = Path(d)
        stage, run = d.parent.parent.name, d.name
        tsv = Path("results/benchmarks/dem_puncture") / stage / f"{run}.tsv"
        res = read_json(d / "result.json")
        row = {"stage": stage, "run": run, "particles": res["particles"], "steps": res["steps"],
               "dt_s": res["dt_s"], "restarts": len(res.get("dt_restarts", [])),
               "max_contact_stability": res.get("max_contact_stability", np.nan),
               "dem_wall_s": res["wall_seconds"],
               "particle_steps_per_s": res["particle_steps_per_second"]}
        if tsv.is_file():
            b = pd.read_csv(tsv, sep="\t")
            row["job_wall_s (benchmark)"] = float(b["s"].iloc[0])
            row["max_rss_mb"] = float(b["max_rss"].iloc[0]) if "max_rss" in b else np.nan
        rows.append(row)
    return pd.DataFrame(rows)


def _time_step_row(spec, used, restarts) -> dict:
    """The assumptions-table row of the time step: the rule of the :class:`PunctureSpec`
    ``spec``, the steps the DEM jobs used [s] and how many of them were rerun smaller."""
    span = f"{min(used):.3g}–{max(used):.3g} s over {len(used)} DEM runs" if used else "no runs"
    guard = (f"stability monitor at omega*dt = {spec.max_contact_stability:g} (Hertz stiffness at the current overlap)"
             if spec.max_contact_stability > 0 else "stability monitor off")
    if spec.dt != "auto":
        return {"item": "time step", "value": f"{float(spec.dt):g} s", "why": f"fixed in the config ({span}); {guard}"}
    rule = (f"min({spec.dt_rayleigh_fraction:g} x Rayleigh time, {spec.dt_bond_fraction:g} x the bond network's exact "
            f"stability limit 2/omega_max); {guard}, a run it stops is rerun at {RESTART_DT_FACTOR:g} x dt "
            f"({restarts} of {len(used)} were)")
    default = PunctureSpec()
    if (spec.dt_rayleigh_fraction, spec.dt_bond_fraction, spec.max_contact_stability) == (
            default.dt_rayleigh_fraction, default.dt_bond_fraction, default.max_contact_stability):
        why = (f"{rule}. The defaults: a contact squeezed by the cone stiffens with its overlap, which the Rayleigh time "
               "does not see; at 0.2 of it such contacts went unstable late in the stroke at some design points and the "
               "peak force was up to 52 % low (docs/puncture.md)")
    else:
        why = f"{rule}; not plugcal's defaults, whose evidence is in docs/puncture.md"
    return {"item": "time step", "value": f"auto per design point: {span}", "why": why}


def verification_banner(tt: dict, alpha: float) -> str:
    """The verification verdict in one paragraph (``tt``: ``results/verify/ttest.json``):
    the relative error, the t-test with its power, the TOST equivalence result and the
    prediction interval. A ``ttest.json`` written before these existed gives the t-test only."""
    one = tt["one_sample"]
    target = float(tt["target_n"])
    verdict = "does not reject" if one["sig_two_tailed"] > alpha else "rejects"
    text = (f"Verification: mean of {one['n']} specimens {tt['mean_n']:.3f} N against the target {target:.3f} N "
            f"(relative error {tt['relative_error_percent']:.2f} %). The one-sample t-test {verdict} equality at "
            f"α = {alpha:g} (p = {one['sig_two_tailed']:.3g})")
    pw, eq = tt.get("power"), tt.get("equivalence")
    if pw is None or eq is None:
        return text + "."
    m = 100 * eq["margin"]
    power = (f"{pw['n']} specimens at their SD of {pw['sd']:.3g} N give it {100 * pw['ttest_power']:.2g} % power to "
             f"detect a {m:g} % difference ({pw['margin']:.3g} N)")
    if one["sig_two_tailed"] > alpha:
        text += f", but {power}: not rejecting is {'weak' if pw['ttest_power'] < 0.8 else 'fair'} evidence. "
    else:
        text += f" ({power}). "
    if eq["equivalent"]:
        text += (f"The TOST equivalence test shows the mean within ±{m:g} % of the target "
                 f"(p = {eq['p_value']:.3g}; {100 * (1 - 2 * eq['alpha']):.0f} % CI {eq['ci_low']:.3f}–{eq['ci_high']:.3f} N "
                 f"inside {eq['low']:.3f}–{eq['high']:.3f} N).")
    else:
        text += (f"The TOST equivalence test does not show the mean within ±{m:g} % of the target "
                 f"(p = {eq['p_value']:.3g}; {100 * (1 - 2 * eq['alpha']):.0f} % CI {eq['ci_low']:.3f}–{eq['ci_high']:.3f} N, "
                 f"bounds {eq['low']:.3f}–{eq['high']:.3f} N; its power at this SD is {100 * pw['tost_power']:.2g} %")
        text += (f", {pw['n_for_tost_power_80']} specimens would give 80 %)." if pw.get("n_for_tost_power_80") else ").")
    pi = tt.get("prediction_interval")
    if pi:
        text += (f" The mean of {pi['n_new']} new specimens is predicted in {pi['low']:.3f}–{pi['high']:.3f} N "
                 f"({100 * pi['confidence']:.0f} % prediction interval).")
    return text


def feature_verification_table(features: dict, margin: float) -> tuple[pd.DataFrame, str]:
    """Each listed curve feature of the verification runs against its target (``ttest.json``'s
    ``features``, :func:`plugcal.stats.feature_verification.verify_features`)."""
    from ..specimen.features import UNITS

    rows = []
    for f, v in features.items():
        unit = UNITS[f]
        welch = v.get("welch") or {}
        rows.append({"feature": f, "target": f"{v['target']:.4g} {unit}", "target from": v["source"],
                     "runs": v["n"], "mean": f"{v['mean']:.4g} {unit}", "SD": f"{v['sd']:.3g} {unit}",
                     "error [%]": v["relative_error_percent"], "P (t-test)": v["one_sample"]["sig_two_tailed"],
                     "P (TOST)": v["equivalence"]["p_value"], "equivalent": v["equivalence"]["equivalent"],
                     "P (Welch, against the measured replicates)": welch.get("sig_two_tailed")})
    return (pd.DataFrame(rows),
            f"Every calibrated feature at the calibrated point: the runs' mean against the feature's target "
            f"(one-sample t-test; TOST at ±{100 * margin:g} % of the target) and, where measured curves give it, "
            "against the measured replicates (Welch's t-test, unequal variances).")


def verification_tables(tt: dict) -> list[tuple[pd.DataFrame, str]]:
    """``(frame, caption)`` for each verification table beside the SPSS one-sample test:
    the equivalence test, the power of both tests, the prediction interval and, with physical
    replicates, the independent-samples test (pooled and Welch rows)."""
    out = []
    eq = tt.get("equivalence")
    if eq:
        out.append((pd.DataFrame([{
            "margin [%]": 100 * eq["margin"], "lower bound [N]": eq["low"], "upper bound [N]": eq["high"],
            "t (mean > lower)": eq["t_lower"], "P (mean > lower)": eq["p_lower"], "t (mean < upper)": eq["t_upper"],
            "P (mean < upper)": eq["p_upper"], "P (TOST)": eq["p_value"], "df": eq["df"],
            f"{100 * (1 - 2 * eq['alpha']):.0f} % CI of the mean, low [N]": eq["ci_low"],
            f"{100 * (1 - 2 * eq['alpha']):.0f} % CI of the mean, high [N]": eq["ci_high"],
            "equivalent": eq["equivalent"]}]),
            f"TOST equivalence test (Schuirmann 1987; statsmodels ttost_mean) of the mean against the target "
            f"±{100 * eq['margin']:g} % (verify.equivalence_margin), at α = {eq['alpha']:g}."))
    pw = tt.get("power")
    if pw:
        out.append((pd.DataFrame([{
            "specimens": pw["n"], "SD assumed [N]": pw["sd"], "difference of interest [N]": pw["margin"],
            "t-test power [%]": 100 * pw["ttest_power"], "TOST power [%]": 100 * pw["tost_power"],
            "specimens for 80 % TOST power": pw["n_for_tost_power_80"]}]),
            "Power at the replicates' own SD: the t-test's probability of rejecting equality when the true mean is "
            "off by the margin (statsmodels TTestPower), and the TOST's probability of showing equivalence when "
            "the true mean is the target (exact, Owen's integral)."))
    pi = tt.get("prediction_interval")
    if pi:
        out.append((pd.DataFrame([{"new specimens": pi["n_new"], "mean [N]": pi["mean"], "SD [N]": pi["sd"],
                                   "low [N]": pi["low"], "high [N]": pi["high"], "confidence": pi["confidence"]}]),
                    f"Prediction interval for the mean of {pi['n_new']} new specimens at the calibrated point "
                    "(mean ± t s √(1/n + 1/m))."))
    ind = tt.get("independent")
    if ind:
        rows = [{"test": r["label"], "t": r["t"], "df": r["df"], "P (two-tailed)": r["sig_two_tailed"],
                 "mean difference [N]": r["mean_difference"], "SE of the difference [N]": r["se_difference"],
                 "CI low [N]": r["ci_low"], "CI high [N]": r["ci_high"]}
                for r in (ind["equal_variances_assumed"], ind["equal_variances_not_assumed"])]
        out.append((pd.DataFrame(rows),
                    f"Independent-samples test, {ind['n1']} simulations against {ind['n2']} physical replicates "
                    f"(mean {ind['mean2']:.3f} N, SD {ind['std2']:.3f} N); Levene F = {ind['levene_f']:.3g}, "
                    f"P = {ind['levene_sig']:.3g}. The Welch row (equal variances not assumed) is the one to read."))
    return out


# ---------------------------------------------------------------- the other published seed (issue 22, item 2)
def _number(tt: dict, keys: tuple, path) -> float:
    """``tt[k0][k1]…`` as a finite float, or a one-line error naming ``path`` and the key."""
    value = tt
    for k in keys:
        if not isinstance(value, dict) or k not in value:
            raise PlugcalError(f"{path}: no {'.'.join(keys)} (not a ttest.json of plugcal's verify_ttest)")
        value = value[k]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PlugcalError(f"{path}: {'.'.join(keys)} must be a finite number, got {value!r}")
    return float(value)


def read_other_seed_ttest(path, target_force: float, margin: float, alpha: float) -> dict:
    """The verification of the other published seed (``report.compare_with``), checked.

    Parameters
    ----------
    path : path
        Its ``ttest.json`` (:func:`plugcal.pipeline.verify_ttest_stage`).
    target_force : float
        This run's ``target_force`` [N]: the other result must have tested against it.
    margin, alpha : float
        This run's ``verify.equivalence_margin`` and significance level [-], for a file
        written before the TOST existed (its equivalence is then computed here from its
        replicates, and the sentence says so).

    Returns
    -------
    dict
        ``path``, ``n``, ``mean_n`` [N], ``target_n`` [N], ``p`` (two-tailed t-test),
        ``equivalence`` (``margin``, ``p_value``, ``equivalent``) and ``tost_computed``.

    Raises
    ------
    PlugcalError
        One line naming the file: missing, not JSON, a key missing or not a number, fewer
        than two replicates, or a target other than ``target_force``.
    """
    from ..stats.verification import equivalence_test

    tt = read_json(path)        # a missing file or bad JSON: one line naming it
    if not isinstance(tt, dict):
        raise PlugcalError(f"{path}: expected a mapping of the verification's fields, got {type(tt).__name__}")
    out = {"path": str(path), "n": int(_number(tt, ("one_sample", "n"), path)),
           "mean_n": _number(tt, ("mean_n",), path), "target_n": _number(tt, ("target_n",), path),
           "p": _number(tt, ("one_sample", "sig_two_tailed"), path)}
    if abs(out["target_n"] - float(target_force)) > 1e-9 * abs(float(target_force)):
        raise PlugcalError(f"{path}: tested against {out['target_n']:g} N, not this run's target_force "
                           f"{float(target_force):g} N (report.compare_with must name a result of the same experiment)")
    eq = tt.get("equivalence")
    if eq is not None:
        out["equivalence"] = {"margin": _number(tt, ("equivalence", "margin"), path),
                              "p_value": _number(tt, ("equivalence", "p_value"), path),
                              "equivalent": bool(eq.get("equivalent"))}
        out["tost_computed"] = False
        return out
    reps = tt.get("replicates")
    if not isinstance(reps, list) or len(reps) < 2:
        raise PlugcalError(f"{path}: no equivalence test and no replicates to compute it from (needs 2 or more)")
    values = [_number({"replicates": v}, ("replicates",), path) for v in reps]
    try:
        test = equivalence_test(values, out["target_n"], margin, alpha)
    except PlugcalError as exc:
        raise PlugcalError(f"{path}: {exc}") from None
    out["equivalence"] = {"margin": test.margin, "p_value": test.p_value, "equivalent": test.equivalent}
    out["tost_computed"] = True
    return out


def other_seed_sentence(other: dict, alpha: float) -> str:
    """One sentence on the other published seed's verification (``other``:
    :func:`read_other_seed_ttest`): its mean, its difference from the target, its t-test p
    and its TOST verdict."""
    diff = other["mean_n"] - other["target_n"]
    eq = other["equivalence"]
    t_verdict = "does not reject" if other["p"] > alpha else "rejects"
    tost = "shows" if eq["equivalent"] else "does not show"
    source = ("computed here from its replicates, its file predating the test"
              if other["tost_computed"] else "from its file")
    return (f"The other published seed ({other['path']}): mean of {other['n']} specimens {other['mean_n']:.3f} N, "
            f"{abs(diff):.3f} N ({100 * abs(diff) / other['target_n']:.2f} %) {'above' if diff > 0 else 'below'} "
            f"the target {other['target_n']:.3f} N; its one-sample t-test {t_verdict} equality at α = {alpha:g} "
            f"(p = {other['p']:.3g}), and its TOST {tost} the mean within ±{100 * eq['margin']:g} % of the target "
            f"(p = {eq['p_value']:.3g}; {source}).")


# ---------------------------------------------------------------- force–displacement curves (issue 23, item 5)
def verification_curve(run_dir) -> FeatureCurve:
    """A verification run's feature series with the features and windows its
    ``result.json`` recorded (:func:`plugcal.specimen.run.feature_series`)."""
    from types import SimpleNamespace

    from ..specimen.features import windows_of
    from ..specimen.run import feature_series

    d, f, result = feature_series(run_dir)
    # the windows the run itself used (its protocol record), not today's config
    windows = windows_of(SimpleNamespace(**result["puncture"]))
    # result.json holds an undefined feature as null (JSON has no NaN)
    features = {k: math.nan if v is None else float(v) for k, v in result["features"].items()}
    return FeatureCurve(label=f"verification run {Path(run_dir).name} (seed {result['block_seed']})",
                        displacement_m=d, force_n=f, features=features, **windows)


def feature_table(curves) -> pd.DataFrame:
    """The features of each curve (``figures.FeatureCurve``) in display units (heads in
    words with units, :data:`figures.FEATURE_DISPLAY`), and under each group of two or more
    (the DEM runs, the measured replicates) its mean ± SD (n - 1)."""
    from ..stats.measured_curves import replicate_spread

    rows = []
    for measured, group in ((False, "verification runs"), (True, "measured replicates")):
        members = [c for c in curves if c.measured == measured]
        for c in members:
            rows.append({"curve": c.label, **{head: float(c.features[f]) * s for f, (head, s) in FEATURE_DISPLAY.items()}})
        if len(members) < 2:
            continue
        row = {"curve": f"{group}: mean ± SD"}
        for f, (head, s) in FEATURE_DISPLAY.items():
            values = {c.label: float(c.features[f]) for c in members}
            if all(np.isfinite(v) for v in values.values()):     # blank where a window left a curve
                sp = replicate_spread(values, f)
                # equal values (a peak at the stroke's end in every run) leave rounding noise, not a spread
                sd = 0.0 if sp["sd"] <= 1e-9 * abs(sp["mean"]) else sp["sd"]
                row[head] = f"{sp['mean'] * s:.4g} ± {sd * s:.2g}"
        rows.append(row)
    return pd.DataFrame(rows, columns=["curve", *(h for h, _ in FEATURE_DISPLAY.values())])


def curves_section(sec, run_dirs, measured=()) -> None:
    """The subsection of the force–displacement curves of the verification runs (and the
    measured curves when given) with their features marked, and the table of the features."""
    curves = [verification_curve(d) for d in run_dirs] + list(measured)
    title = "Force–displacement curves: verification runs" + (" and measured curves" if measured else "")
    sub = sec.section(title)
    if not curves:
        return
    c0 = curves[0]
    (sa, sb), (ra, rb) = c0.stiffness_window_m, c0.residual_window_m
    sub.figure(feature_curves_chart(curves, title), caption=(
        "Each curve is the series its features were computed from (puncture.peak_series for a DEM run), "
        f"displacement counted from the trigger point. Marked on each: the peak force (dot; square for a measured "
        f"replicate), the initial-stiffness secant over {sa * 1e3:g}–{sb * 1e3:g} mm of stroke (thick segment, its ends ticked), and "
        f"the residual window {ra * 1e3:g}–{rb * 1e3:g} mm after the peak (shaded) with the mean force over it (dotted)."))
    _table(sub, feature_table(curves), caption=(
        "The curve features (plugcal.specimen.features) of each curve; a blank cell: the feature's window leaves "
        "that curve." + (" The measured replicates' features use the config's puncture: windows, the DEM runs' own."
                         if measured else "")))


def screening_diagnostics(sec, cfg: dict, scr: pd.DataFrame, an: dict, path: dict, alpha: float, figures) -> None:
    """Under Table 4: the alias chains of the screening fraction, every contrast's effect
    with Lenth's PSE and margins of error (and the half-normal plot), the share of the error
    term each aliased chain carries, the analysis on log force, and why each factor of the
    ascent goes forward (``scr``: screening responses; ``an``: ``anova.json``; ``path``:
    ``path.json``)."""
    from ..doe.factorial import fractional_factorial
    from ..stats.lenth import error_shares, lenth_pse, saturated_effects
    from ..stats.screening import screening_anova

    names = [f["name"] for f in cfg["factors"]]
    design = fractional_factorial(len(names), cfg["screening"]["generators"], names=names)
    gens = ", ".join(f"{names[design.letters.index(k)]} = "
                     + "·".join(names[design.letters.index(c)] for c in w.lstrip("-")) for k, w in design.generators.items())
    chains = design.contrast_chains()
    model = set(design.letters)
    rows = [{"contrast": k + 1, "alias chain (words up to 3 factors)": design.chain_in_names(
                 [w for w in c if len(w.lstrip("-")) <= 3] or c[:1]),
             "in the model": "yes" if c[0].lstrip("-") in model else "no (error term)"}
            for k, c in enumerate(chains)]
    _table(sec, pd.DataFrame(rows), caption=(
        f"Alias chains of the 2^({len(names)}-{len(design.generators)}) screening fraction, generators {gens} "
        f"(screening.generators {list(cfg['screening']['generators'])}); defining relation "
        f"I = {design.chain_in_names(design.defining_relation().split(' = ')[1:])}. Each row is one column of the "
        "16-run design: the effects of a chain cannot be told apart. The main-effects model fits the six main-effect "
        "chains; the other nine make up its error term."))

    coded = scr[[f"{n}_coded" for n in names]].rename(columns=lambda c: c[: -len("_coded")])
    eff = saturated_effects(design, coded, scr["max_force_n"])
    lenth = lenth_pse(eff["effect"], alpha)
    eff["beyond ME"] = eff["abs_effect"] > lenth.me
    eff["beyond SME"] = eff["abs_effect"] > lenth.sme
    labels = [c.split(" = ")[0] for c in eff["chain"]]
    sec.figure(figures.half_normal_plot(labels, eff["effect"], lenth.pse, lenth.me, lenth.sme),
               caption=(f"Half-normal plot of all {lenth.m} effects of the saturated model (each point a chain, labelled by "
                        f"its shortest word), with Lenth's PSE = {lenth.pse:.3g} N, ME = {lenth.me:.3g} N and SME = "
                        f"{lenth.sme:.3g} N (d = {lenth.df:g}, α = {alpha:g})."), width="60%")
    _table(sec, eff[["chain", "effect", "beyond ME", "beyond SME"]].rename(columns={"chain": "alias chain", "effect": "effect [N]"}),
           caption=(f"Every effect (mean at +1 minus mean at -1) beside Lenth's margins: ME = {lenth.me:.3g} N one at a "
                    f"time, SME = {lenth.sme:.3g} N simultaneously."))
    shares = error_shares(eff, sorted(model))
    worst = shares.iloc[0]
    sec.text(f"The error term of the main-effects ANOVA is the {len(shares)} non-model chains; the largest, "
             f"{worst['chain']}, carries {100 * worst['error_share']:.0f} % of its sum of squares "
             f"(effect {worst['effect']:.3g} N), the next {shares.iloc[1]['chain']} "
             f"{100 * shares.iloc[1]['error_share']:.0f} %. An interaction in such a chain inflates the error and "
             "hides main effects; the half-normal plot and Lenth's margins judge every effect without that error term.")

    # the analysis on log force: a multiplicative model of the force
    logged = coded.assign(log_force=np.log(scr["max_force_n"].to_numpy(float)))
    lg = screening_anova(logged, names, "log_force", alpha=alpha, data_units="coded")
    lin = pd.DataFrame(an["coefficients"]).set_index("Term")
    lgc = lg.coefficients.set_index("Term")
    both = pd.DataFrame([{"term": t, "T (force)": lin.loc[t, "T-Value"], "P (force)": lin.loc[t, "P-Value"],
                          "T (log force)": lgc.loc[t, "T-Value"], "P (log force)": lgc.loc[t, "P-Value"],
                          "effect on log force [-]": lgc.loc[t, "Effect"],
                          "force ratio high/low [-]": float(np.exp(lgc.loc[t, "Effect"]))} for t in names])
    _table(sec, both, caption=(
        f"The screening ANOVA also on ln(max force): significant at α = {alpha:g} on force "
        f"{', '.join(an['significant']) or 'none'}, on log force {', '.join(lg.significant) or 'none'}. "
        "exp(effect) is the factor by which the force changes from the low to the high level."))

    # why each factor of the ascent goes forward
    moving = list(path.get("moving", []))
    asc = cfg["ascent"]
    ranking = [t for t in an["ranking"] if t in names]
    why = []
    for f in moving:
        p = float(lin.loc[f, "P-Value"]) if f in lin.index else float("nan")
        if asc.get("source") == "paper":
            reason = "the paper's Table 5 factors (ascent.source: paper)"
        elif p < alpha:
            reason = f"significant (P = {p:.3g} < α = {alpha:g})"
        else:
            reason = (f"not significant (P = {p:.3g} ≥ α = {alpha:g}); it goes forward only through the rule "
                      f"ascent.n_factors = {asc['n_factors']} (the {asc['n_factors']} largest |T|), as rank "
                      f"{ranking.index(f) + 1 if f in ranking else '?'}")
        why.append({"factor": f, "rank by |T|": ranking.index(f) + 1 if f in ranking else None, "P": p, "why it goes to the ascent": reason})
    if why:
        _table(sec, pd.DataFrame(why), caption="The factors of the steepest-ascent path and why each goes forward.")


def table3_beside_paper(scr: pd.DataFrame, paper, names) -> pd.DataFrame:
    """Our screening responses (``screening/responses.csv``) with the paper's Table 3 force at
    the same design point (``paper_max_force_n``, matched by value to 6 significant digits)
    and ``ratio_ours_to_paper``."""
    t3 = paper.table3.rename(columns={v: k for k, v in COLUMNS.items()})
    key = [f"_{n}" for n in names]
    left = scr.assign(**{f"_{n}": scr[n].map(lambda v: float(f"{v:.6g}")) for n in names})
    right = t3.assign(**{f"_{n}": t3[n].map(lambda v: float(f"{v:.6g}")) for n in names})
    merged = left.merge(right[key + ["max_force_n"]].rename(columns={"max_force_n": "paper_max_force_n"}),
                        on=key, how="left").drop(columns=key)
    merged["ratio_ours_to_paper"] = merged["max_force_n"] / merged["paper_max_force_n"]
    return merged


def _p(v) -> str:
    return f"{float(v):.2g}" if float(v) >= 0.001 else f"{float(v):.1e}"


def _printed_decimals(v: float) -> int:
    s = repr(float(v))
    return len(s.split(".")[1]) if "." in s and "e" not in s else 0


def differences_from_paper(cfg: dict, paper, counts: dict, anova: dict, screening: pd.DataFrame,
                           ascent: pd.DataFrame, optimum: dict, block_stats: dict, replay: dict,
                           ttest: dict | None = None) -> list[str]:
    """The section "Differences from the paper, and why": one plain sentence (or two) per
    difference, every number read from the run's outputs (``anova.json``, the screening and
    ascent responses, ``optimum.json``, the base specimen's ``seed<S>.json``, the paper
    replay's ``replay.json``) or from ``config/paper`` (``paper``, ``counts``)."""
    names = [f["name"] for f in cfg["factors"]]
    key_of = {f["name"]: f["key"].replace("_", " ") for f in cfg["factors"]}
    alpha = float(anova.get("alpha", cfg["screening"]["alpha"]))
    target = float(cfg["target_force"])
    out = []

    # significant factors
    coefs = pd.DataFrame(anova["coefficients"]).set_index("Term")
    ours = [f"{t} ({key_of.get(t, t)}, p = {_p(coefs.loc[t, 'P-Value'])})" for t in anova["significant"]]
    t4 = paper.table4.set_index("source")
    theirs = [f"{t} ({key_of.get(t, t)}, p {'< ' if str(t4.loc[t, 'p_qualifier']) == '<' else '= '}"
              f"{t4.loc[t, 'p_value']:g})" for t in paper.published["screening"]["significant"]]
    bonds = {float(k): int(v) for k, v in block_stats["bonds_by_contact_radius_mm"].items()}
    rc = sorted(bonds)
    out.append(
        f"Screening: at α = {alpha:g} our DEM finds {', '.join(ours) or 'no factor'} significant; the paper's Table 4 "
        f"finds {', '.join(theirs)}. In our model the contact radius X1 decides which particle pairs are bonded: "
        f"on the base specimen {bonds[rc[0]]} bonds form at {rc[0]:g} mm and {bonds[rc[-1]]} at {rc[-1]:g} mm "
        f"({bonds[rc[-1]] / bonds[rc[0]]:.1f} times as many), so X1 changes the stiffness of the whole network, "
        "where the paper's stiffnesses X2 and X3 dominate.")

    # force scale at Table 3's points
    merged = table3_beside_paper(screening, paper, names)
    ok = merged["paper_max_force_n"].notna()
    if ok.any():
        r = merged.loc[ok, "ratio_ours_to_paper"]
        out.append(
            f"Force scale: at the {int(ok.sum())} design points of the paper's Table 3 our maximum force is "
            f"{r.median():.2f} times the paper's EDEM force (median of ours/paper; {r.min():.2f}–{r.max():.2f}), "
            "so the same parameter values do not give the same force, and the calibrated values cannot be the same.")

    # bonds per particle
    n_ours = int(block_stats["particles"])
    per = {k: bonds[k] / n_ours for k in rc}
    paper_per = counts["bonds"] / counts["particles"]
    out.append(
        f"Bonds: the paper's block has {counts['particles']} particles and {counts['bonds']} bonds, "
        f"{paper_per:.2f} bonds per particle; our base specimen has {n_ours} particles and "
        f"{per[rc[0]]:.2f}–{per[rc[-1]]:.2f} bonds per particle over contact radii {rc[0]:g}–{rc[-1]:g} mm "
        f"({per[rc[0]] / paper_per:.1f}–{per[rc[-1]] / paper_per:.1f} times the paper's). More bonds per particle "
        "make a stiffer, stronger block at the same bond parameters, which is part of the force scale above.")

    # ascent direction
    f_ours = ascent.sort_values("run")["max_force_n"].to_numpy(float)
    f_paper = paper.table5.sort_values("step")["max_force_n"].to_numpy(float)
    b0_ours = float(screening["max_force_n"].mean())
    b0_paper = float(paper.table3["max_force_n"].mean())

    def way(f):
        return "rises" if f[-1] > f[0] else "falls"

    out.append(
        f"Ascent direction: our path {way(f_ours)} from {f_ours[0]:.2f} to {f_ours[-1]:.2f} N, the paper's "
        f"{way(f_paper)} from {f_paper[0]:.2f} to {f_paper[-1]:.2f} N. The path moves toward the target "
        f"{target:g} N from the screening's mean force: {b0_ours:.2f} N here (above the target, so the factors step "
        f"down), {b0_paper:.2f} N in the paper's Table 3 (below it, so they step up).")

    # calibrated values
    nat = optimum["chosen"]["natural"]
    po = paper.published["optimum"]

    def shown(k, v):
        s, u = display_unit(k)
        return f"{k} = {v * s:.4g} {u}"

    pshown = ", ".join(shown(k, float(v)) for k, v in po.items() if k in names)
    common = [k for k in nat if k in po]
    text = (f"Calibrated values: ours are {', '.join(shown(k, v) for k, v in nat.items())} (the factors of our ascent), "
            f"the paper's {pshown}.")
    if common:
        text += (" The factor both calibrate, " + ", ".join(common) + ", differs: "
                 + "; ".join(f"{shown(k, nat[k])} against {shown(k, float(po[k]))}" for k in common)
                 + ", because the two models differ in force scale and bond count.")
    out.append(text)

    # Eq. 2 and P = 0.799, from the replay
    eq2 = replay.get("eq2") or {}
    if eq2.get("published") and eq2.get("ours_if_ranges_steps_4_5_display_units"):
        pub, alt = eq2["published"], eq2["ours_if_ranges_steps_4_5_display_units"]
        agree = sum(abs(alt[t] - v) <= 0.5 * 10 ** -_printed_decimals(v) + 1e-12 for t, v in pub.items())
        out.append(
            f"Eq. 2: the paper's equation does not describe its own Table 7 in the units of its Table 6 (RMS error "
            f"{eq2['rms_published_vs_table7_n']:.2f} N at the design points); the coded fit of Table 7 expanded with the "
            f"levels of steps 4 and 5 of Table 5 instead of 4 and 6 reproduces {agree} of its {len(pub)} coefficients to "
            "the printed precision: the factor ranges appear to have been entered wrongly, and the published optimum "
            "comes from that equation. Our equation is expanded from our own levels.")
    ver = replay.get("verification") or {}
    pv = paper.published["verification"]
    if ver.get("sd_required") is not None:
        text = (f"P = {pv['p_value']:g}: the paper's one-sample t-test of {pv['n_replicates']} runs with mean "
                f"{pv['mean_n']:g} N needs a replicate SD of {ver['sd_required']:.3f} N, "
                f"{ver['sd_required'] / ver['sd_pure_error']:.1f} times the SD of its own centre points "
                f"({ver['sd_pure_error']:.3f} N), which would give P = {ver['p_with_pure_error_sd']:.2f}")
        if ttest:
            text += (f"; our {ttest['one_sample']['n']} runs give P = {ttest['one_sample']['sig_two_tailed']:.3g} at a "
                     f"mean of {ttest['mean_n']:.3f} N, and either P above α only fails to reject")
        out.append(text + ".")
    out.append("What closes the force-scale gap: the model switches that follow EDEM's documented semantics (bonds "
               "that live with their contact, one bond network shared by both particles) and their study at the "
               "paper's own points are described in docs/edem-parity.md in the repository.")
    return out


def uncertainty_tables(unc: dict) -> tuple[list[str], list[tuple[pd.DataFrame, str]]]:
    """Sentences and ``(frame, caption)`` tables of ``results/optimum/uncertainty.json``
    (:func:`plugcal.stats.uncertainty.parameter_uncertainty`), factors in display units."""
    band, boot = unc["band"], unc["bootstrap"]
    rows = []
    for b, r in zip(band["factors"], boot["factors"]):
        f = b["factor"]
        s, u = display_unit(f)
        row = {"factor": f, "unit": u, "calibrated": r.get("chosen_natural", np.nan) * s}
        if "joint_min_natural" in b:
            row.update({"band, jointly: min": b["joint_min_natural"] * s, "band, jointly: max": b["joint_max_natural"] * s,
                        "band, alone: min": b["alone_min_natural"] * s, "band, alone: max": b["alone_max_natural"] * s})
        row.update({"jointly, share of the design range [%]": 100 * b["joint_share"],
                    "alone, share of the design range [%]": 100 * b["alone_share"]})
        if "low_natural" in r:
            row.update({f"bootstrap {100 * boot['level']:.0f} %: low": r["low_natural"] * s,
                        f"bootstrap {100 * boot['level']:.0f} %: high": r["high_natural"] * s})
        row["bootstrap, share of the design range [%]"] = 100 * r["share"]
        row["the data"] = unc["verdicts"][f]
        rows.append(row)
    frame = pd.DataFrame(rows)
    caption = (f"How well the data determine each calibrated factor. Band: the points of the design box whose predicted "
               f"force lies within {band['low']:.3f}–{band['high']:.3f} N, the target ± the half-width "
               f"{band['half_width']:.3f} N of the {100 * (1 - band['alpha']):.0f} % prediction interval at the optimum "
               f"({100 * band['share_of_box']:.0f} % of the box); 'jointly': the factor's range over that set, the others "
               "free; 'alone': along the factor with the others at their calibrated values. Bootstrap: "
               f"{boot['n_draws']} refits of the Box–Behnken on responses resampled from the fitted values with the "
               f"model's {boot['sd_source'].replace('_', ' ')} SD {boot['sd']:.3f} N (seed {boot['seed']}), the rule "
               f"'{boot['rule']}' re-run on each ({boot['n_failed']} reached no point on the target); the interval holds "
               f"{100 * boot['level']:.0f} % of the re-chosen values.")
    det = [f for f, v in unc["verdicts"].items() if v == "determined"]
    joint = [f for f, v in unc["verdicts"].items() if v == "determined given the others"]
    undet = [f for f, v in unc["verdicts"].items() if v == "not determined"]
    pct = 100 * band["threshold"]
    text = []
    if det:
        text.append(f"The data determine {', '.join(det)}: over every point consistent with the target it stays within "
                    f"less than {pct:.0f} % of its design range.")
    if joint:
        text.append(f"{', '.join(joint)}: determined only given the others. Along each alone the band is narrow, but over "
                    f"the whole set consistent with the target each covers {pct:.0f} % or more of its range: the target "
                    "fixes a combination of them (the level set is a surface), not each value.")
    if undet:
        text.append(f"{', '.join(undet)}: not determined by the data; the force hardly depends on it within the design "
                    "range (even alone it covers most of the range), and its calibrated value is set by the rule "
                    f"'{boot['rule']}', not by the measurements.")
    text.append("The bootstrap intervals measure how far the specimen-to-specimen scatter moves the rule's chosen "
                "point; they are narrow because the rule always picks the point of the level set nearest the "
                "reference, so they do not contradict the band.")
    return text, [(frame, caption)]


def render_calibration_report(cfg: dict, inputs: dict, out_path, measured=(), other_ttest=None) -> Path:
    """Write ``reports/calibration_report.html`` from the workflow's stage outputs.

    Parameters
    ----------
    cfg : dict
        The validated config.
    inputs : dict
        The render rule's named inputs (stage outputs and run directories).
    out_path : path
        The HTML file.
    measured : sequence of :class:`~plugcal.report.figures.FeatureCurve`
        The measured replicates with their features (:func:`plugcal.pipeline.measured_feature_curves`),
        drawn and tabulated with the verification runs'.
    other_ttest : path, optional
        The other published seed's ``ttest.json`` (``report.compare_with``): the verification
        section says what it gave.
    """
    from ..stats.paper import load_paper_tables, paper_optimum_point
    from ..stats.quadratic import QuadraticResult
    from . import figures

    paper = load_paper_tables()
    counts = block_model_counts(paper.paper_dir)  # the paper's block model: particles, bonds
    names = [f["name"] for f in cfg["factors"]]
    target = float(cfg["target_force"])
    page = Page("plugcal calibration report",
                subtitle="DEM bonding parameters of a plug-seedling substrate block, after Bai et al. (2023)")

    runs = inputs["runs"] if isinstance(inputs["runs"], list) else [inputs["runs"]]
    timings = _benchmarks(runs)
    tt = read_json(inputs["ttest"])
    opt = read_json(inputs["optimum"])
    best = read_json(inputs["best"])
    model = read_json(inputs["model"])
    chosen = opt["chosen"]["natural"]
    one = tt["one_sample"]
    alpha = float(cfg["screening"]["alpha"])  # the workflow's one significance level
    page.note(verification_banner(tt, alpha), kind="ok" if tt.get("equivalence", {}).get("equivalent") else "warning")

    # ---------------------------------------------------------------- differences (first)
    sec = page.section("Differences from the paper, and why")
    blocks_in = inputs["blocks"] if isinstance(inputs["blocks"], list) else [inputs["blocks"]]
    base_stats = next((read_json(s) for s in blocks_in if Path(s).name == f"seed{int(cfg['seed'])}.json"),
                      read_json(blocks_in[0]))
    for sentence in differences_from_paper(cfg, paper, counts, read_json(inputs["anova"]),
                                           pd.read_csv(inputs["screening"]), pd.read_csv(inputs["ascent"]), opt,
                                           base_stats, read_json(inputs["replay"]), tt):
        sec.text(sentence)

    # ---------------------------------------------------------------- summary
    sec = page.section("Calibrated parameters")
    base = {f["name"]: 0.5 * (f["low"] + f["high"]) for f in cfg["factors"]}
    paper_point = paper_optimum_point(cfg, paper)
    rows = []
    for f in cfg["factors"]:
        n = f["name"]
        s, u = display_unit(n, f["unit"])
        ours = chosen.get(n, base[n])
        rows.append({"factor": n, "parameter": f["key"], "unit": u, "ours": ours * s,
                     "paper": paper_point[f["key"]] * s,
                     "source (ours)": "optimum" if n in chosen else "mid-level"})
    _table(sec, pd.DataFrame(rows), caption="Ours beside the paper's optimum (its X2, X3, X6; the other factors at the mid-level of its Table 2).")

    # ---------------------------------------------------------------- assumptions
    sec = page.section("Assumptions the paper left open")
    b, p = cfg["block"], cfg["puncture"]
    c = p["cone"]
    sec.table(pd.DataFrame([
        {"item": "block geometry", "value": f"inverted square frustum {b['top_side']*1e3:g} / {b['bottom_side']*1e3:g} mm, {b['height']*1e3:g} mm high",
         "why": f"105-cell tray cell; {counts['particles']} spheres of 1 mm fill it at a plausible packing fraction (the paper gives no size)"},
        {"item": "block filling", "value": f"random loose cloud poured under gravity, friction x{b['fill_friction_factor']:g} during the fill, struck off at the rim",
         "why": "reaches the paper's particle count; Table 1 friction applies in every puncture"},
        {"item": "cone indenter", "value": f"{c['included_angle']:g} deg included angle, {c['base_diameter']*1e3:g} mm base, {c['shank_height']*1e3:g} mm shank",
         "why": "the paper gives no probe geometry"},
        {"item": "force protocol", "value": f"cone reaction averaged per {p['output_interval']*1e3:g} ms, smoothed over {p['smoothing_stroke']*1e3:g} mm of stroke; max over the forward stroke",
         "why": "DEM force noise would otherwise inflate the maximum; raw and 10 Hz-sampled maxima are reported too"},
        _time_step_row(puncture_spec_from_config(cfg), timings["dt_s"].tolist() if len(timings) else [],
                       int(timings["restarts"].sum()) if len(timings) else 0),
        {"item": "bond model switches", "value": f"normal stress {p['normal_stress']}, bond damping {p['bond_damping_ratio']:g}, normal-force clamp {p['clamp_normal_force']}",
         "why": "EDEM-parity defaults (see docs/validation.md)"},
        {"item": "'dynamic friction' of Table 1", "value": "EDEM rolling friction (standard, constant torque)", "why": "EDEM pairs have e, μs, μr only"},
        {"item": "stroke", "value": f"{p['depth_fraction']:g} x the block's measured height, counted from the {p['trigger_force']:g} N trigger", "why": "paper"},
    ]))

    # ---------------------------------------------------------------- specimen
    sec = page.section("Specimen (Fig. 3)")
    stats = [read_json(s) for s in inputs["blocks"]] if isinstance(inputs["blocks"], list) else [read_json(inputs["blocks"])]
    srows = []
    for s in stats:
        row = {"seed": s["seed"], "particles": s["particles"], "packing_fraction": s["packing_fraction"],
               "mean_coordination": s["mean_coordination"]}
        row.update({f"bonds at Rc={k} mm": v for k, v in s["bonds_by_contact_radius_mm"].items()})
        srows.append(row)
    srows.append({"seed": "paper", "particles": counts["particles"], "packing_fraction": np.nan,
                  "mean_coordination": np.nan, "bonds at Rc=1.6 mm": counts["bonds"]})
    _table(sec, pd.DataFrame(srows), caption="Specimens: count, packing fraction, coordination and the bonds that form per contact radius, "
                                           f"beside the paper's {counts['particles']} particles / {counts['bonds']} bonds.")
    for d in runs:
        for png, cap in (("block.png", "Block and its bond network (Fig. 3 analogue)"),
                         ("cut.png", "Mid-plane cut after the puncture, broken bonds red (Fig. 5 analogue)"),
                         ("stages.png", "Puncture stages a–c (Fig. 5 a–d analogue)")):
            if (Path(d) / png).is_file():
                sec.figure((Path(d) / png).read_bytes(), caption=f"{cap}: {d}", width="48%")

    # ---------------------------------------------------------------- Table 3
    sec = page.section("Table 3: two-level factorial design and responses")
    scr = pd.read_csv(inputs["screening"])
    # match design points by value, rounded (floating-point SI values never compare exactly)
    merged = table3_beside_paper(scr, paper, names)
    extra = [c for c in ("bonds_broken_at_max", "lost_particles_at_max", "dt_s") if c in merged]
    show = _display(merged[["run"] + names + ["max_force_n", "paper_max_force_n", "ratio_ours_to_paper",
                                              "bonds_formed", "bonds_broken"] + extra], names)
    _table(sec, show, caption="Our DEM response (max puncture force, N) beside the paper's EDEM value at the same design point; "
                            "bonds broken and particles lost up to the force maximum, and the time step of each run.")
    ok = merged["paper_max_force_n"].notna()
    if ok.sum() >= 3:
        r = float(np.corrcoef(merged.loc[ok, "max_force_n"], merged.loc[ok, "paper_max_force_n"])[0, 1])
        sec.text(f"Pearson correlation with the paper's responses over {int(ok.sum())} points: r = {r:.3f}; "
                 f"median ratio ours/paper {merged.loc[ok, 'ratio_ours_to_paper'].median():.3f}.")
    screening_runs = [d for d in runs if "/screening/" in str(d)]
    sec.figure(_png_curves(screening_runs, "Screening runs (Fig. 2b analogue)"), caption="Force–displacement curves of the screening runs.")

    # ---------------------------------------------------------------- Table 4
    sec = page.section("Table 4: screening ANOVA (Minitab convention)")
    an = read_json(inputs["anova"])
    _table(sec, pd.DataFrame(an["anova"]), caption="Ours: main-effects model in coded units, adjusted SS.")
    _table(sec, pd.DataFrame(an["coefficients"]), caption="Ours: effects and coded coefficients.")
    _table(sec, paper.table4, caption="Paper Table 4 as printed.")
    sec.text(f"Significant here (α = {an['alpha']}): {', '.join(an['significant']) or 'none'}; ranking by |T|: {', '.join(an['ranking'])}. "
             f"The paper found X2, X6 (p < 0.01) and X3 (p < 0.05).")
    sec.figure(Path(inputs["pareto"]).read_bytes(), caption="Pareto chart of standardised effects.", width="60%")
    screening_diagnostics(sec, cfg, scr, an, read_json(inputs["path"]), alpha, figures)

    # ---------------------------------------------------------------- Table 5
    sec = page.section("Table 5: steepest ascent")
    asc = pd.read_csv(inputs["ascent"])
    asc["relative_error_percent"] = 100 * (asc["max_force_n"] - target).abs() / target
    _table(sec, _display(asc[["run"] + names + ["max_force_n", "relative_error_percent"]], names),
              caption=f"Ours: path on {', '.join(best['moving'])}; best step {best['best']['step'] if 'step' in best['best'] else best['best']}.")
    _table(sec, _paper_display(paper.table5), caption="Paper Table 5.")
    sec.figure(figures.ascent_path_chart(list(asc["run"]), list(asc["relative_error_percent"]),
                                         best=best["best"].get("step"), responses=list(asc["max_force_n"]),
                                         target=target, response_label="max force [N]"),
               caption="Relative error along the path.", width="60%")
    path = read_json(inputs["path"])
    if path.get("notes"):
        sec.note(" ".join(path["notes"]))

    # ---------------------------------------------------------------- Table 6/7
    sec = page.section("Tables 6 and 7: Box–Behnken levels, design and responses")
    lv = best["bbd"]["levels"]
    scale = np.array([display_unit(n)[0] for n in lv["names"]])
    t6 = pd.DataFrame({"factor": lv["names"], "unit": [display_unit(n)[1] for n in lv["names"]],
                       "low (-1)": np.asarray(lv["low"]) * scale, "high (+1)": np.asarray(lv["high"]) * scale})
    t6["centre (0)"] = 0.5 * (t6["low (-1)"] + t6["high (+1)"])
    _table(sec, t6, caption=f"Ours; {best['bbd'].get('note', '')}")
    reversed_note = reversed_levels_note(lv)
    if reversed_note:
        sec.note(reversed_note, kind="warning")
    _table(sec, _paper_display(paper.table6), caption="Paper Table 6.")
    bbd = pd.read_csv(inputs["bbd"])
    _table(sec, _display(bbd, names), caption="Ours: Box–Behnken runs.")
    if model.get("specimen_effect"):
        _table(sec, *specimen_table(model["specimen_effect"]))
    _table(sec, paper.table7, caption="Paper Table 7.")

    # ---------------------------------------------------------------- Table 8
    sec = page.section("Table 8: quadratic model ANOVA (Design-Expert convention)")
    _table(sec, pd.DataFrame(model["anova"]), caption="Ours: Type III partial SS, coded factors.")
    if reversed_note:
        sec.note(reversed_note, kind="warning")
    _table(sec, pd.DataFrame([model["fit_statistics"]]), caption="Ours: fit statistics.")
    _table(sec, paper.table8, caption="Paper Table 8 as printed (see the replay audit for its inconsistencies).")
    sec.pre("Coded:  " + model["coded_equation"]["text"] + "\nActual: " + (model["actual_equation"] or {}).get("text", ""))
    if model.get("notes"):
        sec.note(" ".join(model["notes"]))
    fit = QuadraticResult.from_dict(model)  # the model fit_bbd wrote, not a second fit
    scale, units = surface_axes(lv["names"])
    for label, png in figures.response_surfaces(fit, display_scale=scale, units=units, kind="surface",
                                                response_label="max puncture force [N]"):
        sec.figure(png, caption=f"Response surface {label} (Fig. 4 analogue).", width="32%")

    # ---------------------------------------------------------------- optimum
    sec = page.section("Optimisation to the target force")

    def shown(k, v):
        scale, unit = display_unit(k)
        return f"{v * scale:.4g} {unit}"

    _table(sec, pd.DataFrame([{"factor": k, "coded": opt["chosen"]["coded"][k], "natural (SI)": v,
                             "natural": shown(k, v)} for k, v in chosen.items()]),
              formats={"natural (SI)": ".6g"},
              caption=f"Chosen by rule '{opt['chosen']['rule']}': predicted {opt['chosen']['predicted']:.4f} N, D = {opt['chosen']['desirability']:.3f}.")
    _table(sec, solutions_table(pd.DataFrame(opt["solutions"]).head(10), list(chosen)),
              caption="Ranked solutions (multi-start Nelder–Mead, deduplicated).")
    unc = read_json(inputs["uncertainty"]) if inputs.get("uncertainty") and Path(inputs["uncertainty"]).is_file() else None
    band_caption = (f"; hatched between dashed lines: the predicted force within {unc['band']['low']:.3f}–"
                    f"{unc['band']['high']:.3f} N (the target ± the prediction-interval half-width at the optimum)"
                    if unc else "")
    sec.figure(Path(inputs["level_set"]).read_bytes(), caption="The level set ŷ = target in coded units: every point on it is a D = 1 solution"
               + band_caption + ".", width="70%")
    if reversed_note:
        sec.note(reversed_note, kind="warning")
    if opt.get("notes"):
        sec.note(" ".join(opt["notes"]))
    if unc:
        sentences, tables = uncertainty_tables(unc)
        sec = sec.section("Parameter uncertainty: what the data determine")
        for frame, caption in tables:
            _table(sec, frame, caption=caption)
        for s in sentences:
            sec.text(s)

    # ---------------------------------------------------------------- verification
    sec = page.section("Verification (Fig. 5e analogue)")
    ver = pd.read_csv(inputs["verify"])
    _table(sec, ver[["run", "block_seed", "max_force_n", "max_force_unsmoothed_n", "max_force_sampled_10hz_n"]],
           caption=f"{len(ver)} DEM runs at the optimum, each on a specimen of a new seed.")
    sec.note(verification_banner(tt, alpha))
    if other_ttest:
        sec.text(other_seed_sentence(read_other_seed_ttest(other_ttest, target, float(cfg["verify"]["equivalence_margin"]),
                                                           alpha), alpha))
    pv = paper.published["verification"]
    _table(sec, pd.DataFrame([one]), caption=f"One-sample t-test against the measured {target:g} N (SPSS fields). "
                                             f"Paper: mean {pv['mean_n']:g} N, error {pv['relative_error_percent']:g} %, P = {pv['p_value']:g}.")
    for frame, caption in verification_tables(tt):
        _table(sec, frame, caption=caption)
    if tt.get("features"):
        _table(sec, *feature_verification_table(tt["features"], float(cfg["verify"]["equivalence_margin"])))
    sec.figure(figures.verification_chart(list(ver["max_force_n"]), target), caption="Simulated replicates beside the measured mean.", width="50%")
    curves_section(sec, [d for d in runs if "/verify/" in str(d)], measured)

    # ---------------------------------------------------------------- the paper's optimum
    sec = page.section("Our DEM at the paper's optimum")
    po = read_json(Path(inputs["paper_optimum"]) / "result.json")
    _table(sec, pd.DataFrame([{
        "max_force_n": po["max_force_n"], "max_force_unsmoothed_n": po["max_force_unsmoothed_n"],
        "max_force_sampled_10hz_n": po["max_force_sampled_10hz_n"],
        f"ratio to the measured {target:g} N": po["max_force_n"] / target,
        "paper's EDEM at it [N]": paper.published["verification"]["mean_n"],
        "bonds_formed": po["bonds_formed"], "bonds_broken": po["bonds_broken"], "block_seed": po["block_seed"],
        "dt_s": po["dt_s"]}]),
        caption="The paper's calibrated set (table 'Calibrated parameters', column 'paper') punctured once on "
                "the base specimen: what our model makes of it, beside the paper's own EDEM mean of three "
                "runs. Not an input to the calibration.")
    sec.figure(_png_curves([inputs["paper_optimum"]], "At the paper's optimum"),
               caption="Force–displacement curve at the paper's optimum.", width="60%")

    # ---------------------------------------------------------------- replay + provenance
    sec = page.section("Paper replay audit")
    audit = pd.read_csv(inputs["audit"])
    verdict_col = "verdict" if "verdict" in audit else audit.columns[-1]
    sec.text(f"{len(audit)} published numbers recomputed from the paper's own data; "
             f"{int((audit[verdict_col].astype(str) == 'agrees').sum())} agree to the printed precision. "
             "The disagreements are listed below, each with its explanation; the whole audit is in a run's "
             "results/paper_replay/audit.csv and replay.html (plugcal replay-paper writes them too).")
    bad = audit[verdict_col].astype(str) == "disagrees"
    _table(sec, audit[bad], numeric_text=True, highlight=[True] * int(bad.sum()),
           caption="Published numbers that do not agree with the paper's own data (every row here disagrees, so every row is highlighted).")

    sec = page.section("Provenance")
    _table(sec, timings, caption=(
        "Time step and wall time per DEM job (result.json and Snakemake benchmark files). "
        "restarts: times the stability monitor stopped the run and it was rerun from the "
        f"start at {RESTART_DT_FACTOR:g} x dt (the time step shown is the one that completed); "
        "largest contact ω·dt: the largest omega*dt of any contact in the run (the monitor's "
        "limit is options.max_contact_stability); DEM wall time: the puncture itself, every "
        "attempt; job wall time: the whole job, loading and writing included."))
    sec.table(_versions(), caption=f"Software; git commit {_git_commit()}; machine {platform.node()} ({platform.machine()}).")
    sec.pre(yaml.safe_dump(json.loads(json.dumps(cfg)), sort_keys=False))
    return page.write(out_path)
