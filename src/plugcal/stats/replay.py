"""Replay of the paper's statistics from its own tables, with an audit of every number.

:func:`replay` recomputes Table 4 from Table 3, the steepest-climbing path and its
relative errors (Table 5), Table 8 and both regression equations from Table 7, the
optimum for 4.633 N and the verification t-test;
:func:`plugcal.report.replay.replay_paper` writes

``audit.csv``
    one row per published number: ``section, item, published, recomputed, difference,
    decimals, verdict, explanation`` (verdict ``agrees`` = equal after rounding the
    recomputed value to the printed precision; ``disagrees``; ``derived`` = a check with no
    printed counterpart);
``replay.json``
    the recomputed analyses (same shapes as ``plugcal analyze``) plus the findings;
``replay.html``
    a self-contained page with the paper-vs-ours tables and figures.

The paper is treated as a peer's result to be checked: disagreements are explained where
the data allow an explanation (see ``findings`` in replay.json).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..doe.ascent import bbd_levels_from_path, best_step, steepest_ascent_path
from ..doe.boxbehnken import box_behnken
from ..doe.coding import FactorLevels
from ..doe.factorial import check_defining_relation, fractional_factorial
from ..doe.runorder import standard_order_of_rows
from .equations import evaluate, expand_to_actual, term_label
from .optimize import optimize_to_target
from .paper import BBD_FACTORS, COLUMNS, load_paper_tables
from .quadratic import fit_quadratic
from .screening import screening_anova
from .verification import p_value_for_sd, relative_error_percent, sd_for_p_value

AUDIT_COLUMNS = ["section", "item", "published", "recomputed", "difference", "decimals", "verdict", "explanation"]
_LABEL_EXPS = {
    "Intercept": (0, 0, 0), "X2": (1, 0, 0), "X3": (0, 1, 0), "X6": (0, 0, 1),
    "X2*X3": (1, 1, 0), "X2*X6": (1, 0, 1), "X3*X6": (0, 1, 1),
    "X2^2": (2, 0, 0), "X3^2": (0, 2, 0), "X6^2": (0, 0, 2),
}


def _decimals(value) -> int:
    """Printed decimals of a published number (from its shortest repr)."""
    text = repr(float(value))
    if "e" in text or "E" in text:
        mant, exp = text.lower().split("e")
        dec = len(mant.split(".")[1]) if "." in mant and mant.split(".")[1] != "0" else 0
        return max(dec - int(exp), 0)
    frac = text.split(".")[1] if "." in text else ""
    return 0 if frac == "0" else len(frac)


class Audit:
    """Collects audit rows."""

    def __init__(self):
        self.rows: list[dict] = []

    def number(self, section, item, published, recomputed, decimals=None, explanation="", qualifier=None, tol=None):
        """Compare a printed number with ours; agrees if ours rounds to it (or within ``tol``)."""
        if published is None or (isinstance(published, float) and math.isnan(published)):
            return self.derived(section, item, recomputed, explanation or "not printed in the paper")
        published = float(published)
        recomputed = float(recomputed)
        d = _decimals(published) if decimals is None else int(decimals)
        if qualifier == "<":
            ok = recomputed < published
        elif tol is not None:
            ok = abs(recomputed - published) <= tol
        else:
            ok = abs(recomputed - published) <= 0.5 * 10.0 ** (-d) * (1 + 1e-9) + 1e-12
        self.rows.append({
            "section": section, "item": item,
            "published": (qualifier or "") + f"{published:.{d}f}" if qualifier else published,
            "recomputed": recomputed, "difference": recomputed - published, "decimals": d,
            "verdict": "agrees" if ok else "disagrees", "explanation": "" if ok else explanation,
        })
        return ok

    def text(self, section, item, published, recomputed, ok, explanation=""):
        self.rows.append({
            "section": section, "item": item, "published": published, "recomputed": recomputed,
            "difference": None, "decimals": None, "verdict": "agrees" if ok else "disagrees",
            "explanation": "" if ok else explanation,
        })

    def derived(self, section, item, recomputed, explanation):
        self.rows.append({
            "section": section, "item": item, "published": None, "recomputed": recomputed,
            "difference": None, "decimals": None, "verdict": "derived", "explanation": explanation,
        })

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=AUDIT_COLUMNS)


def _screening(T, audit: Audit, findings: list[str]):
    lv = T.screening_levels()
    runs = T.screening_runs()
    factors = list(COLUMNS)
    coded = lv.frame_to_coded(runs)
    rel = check_defining_relation(coded, ["ABCE", "BCDF", "ADEF"], names=factors)
    for w, ok in rel.items():
        audit.derived("Table 3", f"defining word I = {w} holds in all 16 runs", ok,
                      "Table 3 is the 2^(6-2) fraction E = +ABC, F = +BCD" if ok else "Table 3 is NOT this fraction")
    design = fractional_factorial(6, ("ABC", "BCD"), names=factors)
    std = standard_order_of_rows(coded, design.coded, factors)
    audit.derived("Table 3", "StdOrder of the printed runs 1..16", " ".join(map(str, std)),
                  "the printed order is a run order (randomised) of the standard-order design")
    res = screening_anova(runs, factors, "F", alpha=T.published["screening"].get("alpha", 0.05), levels=lv)
    t4 = T.table4.set_index("source")
    ours = res.anova.set_index("Source")
    for src in t4.index:
        osrc = "Error" if src == "Residual" else src
        row, orow = t4.loc[src], ours.loc[osrc]
        sec = "Table 4"
        audit.number(sec, f"{src} DF", row["df"], orow["DF"], 0)
        audit.number(sec, f"{src} Sum of squares", row["sum_of_squares"], orow["Adj SS"], 3,
                     "Model SS printed 1 unit off in the 3rd decimal" if src == "Model" else "")
        audit.number(sec, f"{src} Mean square", row["mean_square"], orow["Adj MS"], 3)
        if not pd.isna(row["f_value"]):
            audit.number(sec, f"{src} F-value", row["f_value"], orow["F-Value"], 2)
        if not pd.isna(row["p_value"]):
            q = row["p_qualifier"] if isinstance(row["p_qualifier"], str) else None
            dec = 4 if q else 3
            ok = audit.number(
                sec, f"{src} P-value (printed {row['p_value_printed']})", row["p_value"], orow["P-Value"], dec,
                f"recomputed p = {orow['P-Value']:.2e} is not < 0.0001 (F = {orow['F-Value']:.2f} on (1, 9) df gives "
                f"p = {orow['P-Value']:.5f}; Minitab would print 0.000); the ** mark (p < 0.01) is still right",
                qualifier=q,
            )
            if not ok:
                findings.append(f"Table 4: the P-value of {src} is printed '<0.0001' but F = 37.11 on (1, 9) df gives p = {orow['P-Value']:.5f}.")
    audit.derived("Table 4", "Total row (not printed)", ours.loc["Total", "Adj SS"], "Minitab prints Total = Model + Error; the paper omits it")
    sig_pub = sorted(T.published["screening"]["significant"])
    audit.text("Table 4", "significant factors (alpha 0.05)", ", ".join(sig_pub), ", ".join(sorted(res.significant)), sorted(res.significant) == sig_pub)
    hs = sorted(f for f in factors if res.anova.set_index("Source").loc[f, "P-Value"] < 0.01)
    audit.text("Table 4", "extremely significant factors (p < 0.01)", ", ".join(sorted(T.published["screening"]["highly_significant"])), ", ".join(hs),
               hs == sorted(T.published["screening"]["highly_significant"]))
    for term, s in res.fit_statistics.items():
        audit.derived("Table 4", f"model summary {term} (not printed)", s, "Minitab's Model Summary, not reported in the paper")
    return res, lv


def _ascent(T, screening, lv, audit: Audit, findings: list[str]):
    pub = T.published["ascent"]
    target = float(T.published["physical_reference"]["max_force_n"])
    coefs = {f: screening.coef(f) for f in screening.factors}
    path = steepest_ascent_path(
        coefs, lv, significant=list(pub["increments"]), n_steps=len(T.table5), mode="fixed_increment",
        increments=pub["increments"], start=pub["start"], intercept=screening.coef("Constant"), target=target,
    )
    prop = steepest_ascent_path(coefs, lv, significant=list(pub["increments"]), n_steps=len(T.table5), mode="proportional",
                                intercept=screening.coef("Constant"), target=target, base_step=0.5)
    t5 = T.table5
    for f in path.moving:
        col = COLUMNS[f]
        same = bool(np.allclose(path.steps[f].to_numpy(), t5[col].to_numpy(), rtol=1e-9))
        audit.text("Table 5", f"{f} path values (fixed increments {pub['increments'][f]:g}, direction from the sign of its effect)",
                   " ".join(f"{v:g}" for v in t5[col]), " ".join(f"{v:g}" for v in path.steps[f]), same,
                   "path does not follow fixed increments in the effect direction")
    for f, r in path.textbook_ratio.items():
        audit.derived("Table 5", f"{f}: (dx/dx_base)/(b/b_base) of the paper's path", r,
                      "1 on the textbook steepest-ascent path; the paper's equal natural increments are not proportional to the coded effects")
    bs = best_step(t5["max_force_n"].to_numpy(), target)
    implied = []
    for i, row in t5.iterrows():
        e = float(row["relative_error_percent"])
        fs = float(row["max_force_n"])
        ours = relative_error_percent(target, fs)
        # F_P implied by the printed error: |F_P - F_S| / F_P = e  ->  F_P = F_S / (1 -+ e)
        fp = fs / (1 - e / 100) if fs < target else fs / (1 + e / 100)
        implied.append(fp)
        audit.number("Table 5", f"step {int(row['step'])} relative error (%) with F_P = {target:g} N", e, ours, 2,
                     f"the printed value is reproduced with F_P = 4.630 N ({relative_error_percent(4.630, fs):.2f} %); "
                     f"F_P implied by the printed error = {fp:.4f} N")
        audit.number("Table 5", f"step {int(row['step'])} relative error (%), hypothesis F_P = 4.630 N", e,
                     relative_error_percent(4.630, fs), 2, "not reproduced by F_P = 4.630 N either")
    spread = max(implied) - min(implied)
    findings.append(
        "Table 5: the relative errors were computed with F_P = 4.630 N, not the 4.633 N reported as the physical reference "
        f"(the printed errors imply F_P = {min(implied):.4f}..{max(implied):.4f} N); the choice of step 5 is unaffected."
    )
    audit.number("Table 5", "best step (smallest relative error)", pub["best_step"], bs.best, 0)
    bbd = bbd_levels_from_path(path, bs.best)
    t6 = T.table6.set_index("coded_level")
    for f in path.moving:
        audit.text("Table 6", f"{f} levels -1/0/+1 = steps {bbd.low_step}/{bbd.center_step}/{bbd.high_step}",
                   " ".join(f"{t6.loc[c, COLUMNS[f]]:g}" for c in (-1, 0, 1)),
                   " ".join(f"{v:g}" for v in (bbd.levels.low[path.moving.index(f)], path.point(bbd.center_step)[f], bbd.levels.high[path.moving.index(f)])),
                   bool(np.allclose([t6.loc[-1, COLUMNS[f]], t6.loc[1, COLUMNS[f]]], [bbd.levels.low[path.moving.index(f)], bbd.levels.high[path.moving.index(f)]])))
    return path, prop, bs, bbd, spread


def _bbd(T, audit: Audit, findings: list[str]):
    lv = T.bbd_levels()
    runs = T.bbd_runs()
    factors = list(BBD_FACTORS)
    std = box_behnken(3, center=5, names=factors)
    a = sorted(map(tuple, runs[factors].to_numpy().tolist()))
    b = sorted(map(tuple, std[factors].to_numpy().tolist()))
    audit.derived("Table 7", "runs = Box-Behnken k=3 with 5 centre points (as a set)", a == b, "Table 7 is the 17-run BBD in a run order")
    model = fit_quadratic(runs, factors, "F", levels=lv, data_units="coded")
    t8 = T.table8.set_index("source")
    ours = model.anova.set_index("Source")
    for src in t8.index:
        row, orow = t8.loc[src], ours.loc[src]
        audit.number("Table 8", f"{src} df", row["df"], orow["df"], 0)
        expl = ""
        if src == "Model":
            expl = (f"Model SS = Cor Total - Residual = {orow['Sum of Squares']:.4f} (1.675); the printed MS 0.186 = 1.675/9 "
                    "and F 17.32 use the correct value, so 1.670 is a typo/truncation")
        else:
            expl = (f"recomputed {orow['Sum of Squares']:.5f} rounds to {orow['Sum of Squares']:.3f}: one unit off in the last printed "
                    "digit; the printed F-value agrees with the recomputed SS, so this is a rounding slip in the paper")
        audit.number("Table 8", f"{src} Sum of squares", row["sum_of_squares"], orow["Sum of Squares"], 3, expl)
        audit.number("Table 8", f"{src} Mean square", row["mean_square"], orow["Mean Square"], 3,
                     expl.replace("Model SS", "Model MS") if src != "Model" else "")
        if not pd.isna(row["f_value"]):
            audit.number("Table 8", f"{src} F-value", row["f_value"], orow["F-value"], 2)
        if not pd.isna(row["p_value"]):
            audit.number("Table 8", f"{src} p-value", row["p_value"], orow["p-value"], 4)
        if isinstance(row.get("significance"), str) or src not in ("Residual", "Lack of Fit", "Model"):
            mark = row["significance"] if isinstance(row["significance"], str) else ""
            p = orow["p-value"]
            ours_mark = "**" if p < 0.01 else ("*" if p < 0.05 else "")
            audit.text("Table 8", f"{src} significance mark", mark or "(none)", ours_mark or "(none)", mark == ours_mark, "mark inconsistent with p")
    lof, pe = ours.loc["Lack of Fit"], ours.loc["Pure Error"]
    audit.derived("Table 8", "Lack of Fit F-value / p-value (not printed)", f"F = {lof['F-value']:.3f}, p = {lof['p-value']:.4f}",
                  "Design-Expert prints these; lack of fit is not significant")
    audit.derived("Table 8", "Pure Error row (not printed)", f"SS = {pe['Sum of Squares']:.4f}, df = {int(pe['df'])}, MS = {pe['Mean Square']:.4f}",
                  "from the 5 centre replicates; Residual = Lack of Fit + Pure Error")
    audit.derived("Table 8", "Cor Total (not printed)", ours.loc["Cor Total", "Sum of Squares"], "")
    # column order: values match their labels (MS = SS/df) although printed as MS | df | SS
    t = T.table8
    consistent = bool(np.all(np.abs(t["sum_of_squares"] / t["df"] - t["mean_square"]) <= 0.0006 + 0.0005 / t["df"]))
    audit.derived("Table 8", "printed columns consistent with their labels (MS = SS/df in every row)", consistent,
                  "the columns are printed in the unusual order 'Mean square, df, Sum of squares' but are NOT swapped: "
                  "MS = SS/df holds in every row, including Residual (0.075/7 = 0.011) and Lack of Fit (0.012/3 = 0.004)")
    findings.append(
        "Table 8: apart from the Model SS (1.670 printed, 1.675 recomputed) every printed SS, MS, F and p agrees with a "
        "Type III fit of Table 7; the columns are printed in the order MS, df, SS but the values match their labels "
        "(Residual 0.075/7 = 0.011, Lack of Fit 0.012/3 = 0.004), so they are not swapped. The Pure Error row "
        f"(SS {pe['Sum of Squares']:.4f}, df 4) and the lack-of-fit test (F = {lof['F-value']:.2f}, p = {lof['p-value']:.3f}) are missing."
    )
    fs = model.fit_statistics
    pub = T.published["bbd_fit"]
    audit.number("Table 8 text", "R-squared", pub["r_squared"], fs["R-squared"], 3)
    audit.number("Table 8 text", "Adjusted R-squared", pub["adjusted_r_squared"], fs["Adjusted R-squared"], 3)
    audit.number("Table 8 text", "C.V. %", pub["cv_percent"], fs["C.V. %"], 2)
    audit.text("Table 8 text", "model p-value < 0.001", "< 0.001", f"{ours.loc['Model', 'p-value']:.5f}", ours.loc["Model", "p-value"] < 0.001)
    for k in ("Std. Dev.", "Mean", "Predicted R-squared", "PRESS", "Adeq Precision"):
        audit.derived("Table 8 text", f"{k} (not printed)", fs[k], "Design-Expert fit statistic")
    return model, lv


def _eq2(T, model, audit: Audit, findings: list[str]):
    eq = T.published["eq2"]
    units = eq["units"]
    scale = np.array([float(units[f]) for f in BBD_FACTORS])
    pub = {_LABEL_EXPS[k]: float(v) for k, v in eq["coefficients"].items()}
    lv = model.levels
    disp = FactorLevels(tuple(BBD_FACTORS), tuple(np.asarray(lv.low) / scale), tuple(np.asarray(lv.high) / scale))
    ours = expand_to_actual(model.coded_coefficients, disp.center, disp.half_range)
    # hypothesis found by inspection: Design-Expert ranges entered as steps 4 and 5 (-1 = 5.7, +1 = 7.3; 1.7 / 1.9 mm)
    step45 = FactorLevels(tuple(BBD_FACTORS), tuple(disp.low), tuple(disp.center))
    alt = expand_to_actual(model.coded_coefficients, step45.center, step45.half_range)
    n_ok_alt = 0
    for label, e in _LABEL_EXPS.items():
        ok = audit.number(
            "Eq. 2", f"coefficient of {label} (X2, X3 in 1e6 N/m^3, X6 in mm), Table 6 coding", pub[e], ours[e], 2,
            f"with Design-Expert ranges -1 = step 4, +1 = step 5 (5.7/7.3e6 N/m^3, 1.7/1.9 mm) the same coded fit gives {alt[e]:.4f}",
        )
        dec = _decimals(pub[e])
        ok_alt = abs(round(alt[e], dec) - pub[e]) <= 0.5 * 10 ** (-dec) + 1e-9
        n_ok_alt += ok_alt
        audit.number("Eq. 2", f"coefficient of {label}, hypothesis: ranges entered as steps 4..5", pub[e], alt[e], 2,
                     "last printed digit differs (rounding in the paper)")
    xd = lv.to_natural(model.data_coded) / scale
    pred = evaluate(pub, xd)
    rms = float(np.sqrt(np.mean((pred - model.fit.y) ** 2)))
    audit.derived("Eq. 2", "RMS of (Eq. 2 as printed - Table 7 response) at the 17 design points of Table 6 (N)", rms,
                  f"Eq. 2 predicts {evaluate(pub, [disp.center])[0]:.3f} N at the design centre where the 5 replicates average "
                  f"{model.fit.y[np.all(model.data_coded == 0, axis=1)].mean():.3f} N: Eq. 2 does not describe Table 7 in Table 6 units")
    findings.append(
        f"Eq. 2 does not fit Table 7 in the units of Table 6 (RMS error {rms:.2f} N at the design points). It is reproduced, to the "
        f"printed precision in {n_ok_alt} of 10 coefficients (the other two differ by one unit in the last digit), by expanding the "
        "correct coded fit with coded -1/+1 = 5.7/7.3e6 N/m^3 and 1.7/1.9 mm, i.e. steps 4 and 5 of Table 5 instead of "
        "steps 4 and 6: the factor ranges in Design-Expert appear to have been entered wrongly."
    )
    return ours, alt, step45, rms


def _optimum(T, model, step45, audit: Audit, findings: list[str], seed: int):
    pub = T.published["optimum"]
    target = float(pub["target_n"])
    lv = model.levels
    opt = optimize_to_target(model, target, seed=seed)
    near = optimize_to_target(model, target, seed=seed, rule="nearest_to", nearest_to={f: pub[f] for f in BBD_FACTORS})
    x_pub = np.array([float(pub[f]) for f in BBD_FACTORS])
    xc = lv.to_coded(x_pub)
    y_pub = float(model.predict(xc)[0])
    pi = model.prediction(xc)
    scale = np.array([float(T.published["eq2"]["units"][f]) for f in BBD_FACTORS])
    xc45 = step45.to_coded(x_pub / scale)
    y45 = float(model.predict(xc45)[0])
    # the published coordinates are rounded (7.3, 6.775 x1e6 N/m^3, 1.813 mm): allow for it
    half_unit = np.array([0.05e6, 0.0005e6, 0.0005e-3])

    def tol_for(levels_si):
        g = np.abs(model.gradient(levels_si.to_coded(x_pub)))
        return float(np.sum(g * half_unit / np.abs(levels_si.half_range))) + 0.0005

    lv45_si = FactorLevels(tuple(BBD_FACTORS), tuple(np.asarray(step45.low) * scale), tuple(np.asarray(step45.high) * scale))
    audit.number("Optimum", "predicted force at the published optimum (Table 6 coding), N", target, y_pub, 3,
                 f"the published point is coded ({', '.join(f'{v:+.3f}' for v in xc)}) in Table 6 units, where the Table 7 model "
                 f"predicts {y_pub:.3f} N (95 % PI {pi['pi_low']:.3f}..{pi['pi_high']:.3f}), not 4.633 N", tol=tol_for(lv))
    audit.number("Optimum", "predicted force at the published optimum if ranges were entered as steps 4..5, N", target, y45, 3,
                 "", tol=tol_for(lv45_si))
    audit.derived("Optimum", "coded distance from the published optimum to the level set y_hat = 4.633 N (Table 6 coding)",
                  near.chosen["distance_to_reference"],
                  "nearest level-set point: " + ", ".join(f"{f} = {near.chosen['natural'][f]:.4g}" for f in BBD_FACTORS) + " (SI)")
    for f in BBD_FACTORS:
        audit.derived("Optimum", f"{f} of our chosen optimum (rule: nearest to the design centre, SI)", opt.chosen["natural"][f],
                      "one point of the level set y_hat = 4.633 N; any point of the level set has D = 1")
    findings.append(
        f"Optimum: in Table 6 units the published point (7.3e6, 6.775e6 N/m^3, 1.813 mm) lies at coded "
        f"({', '.join(f'{v:+.3f}' for v in xc)}) where the model predicts {y_pub:.3f} N, not 4.633 N. With the mis-entered "
        f"ranges (steps 4..5) the same point is coded ({', '.join(f'{v:+.3f}' for v in xc45)}) and predicts {y45:.4f} N = 4.633 N, "
        "so the optimum came from the mis-coded model. The point actually simulated is predicted at "
        f"{y_pub:.3f} N by the correct model, closer to the verification mean 4.72 N than 4.633 N is. "
        f"Our level-set solution nearest the design centre is X2 = {opt.chosen['natural']['X2']:.4g}, X3 = {opt.chosen['natural']['X3']:.4g} N/m^3, "
        f"X6 = {opt.chosen['natural']['X6'] * 1e3:.4g} mm."
    )
    return opt, near, {"coded_table6": xc, "predicted_table6": y_pub, "prediction": pi, "coded_steps45": xc45, "predicted_steps45": y45}


def _verification(T, model, audit: Audit, findings: list[str]):
    v = T.published["verification"]
    ref = float(T.published["physical_reference"]["max_force_n"])
    mean, n, p = float(v["mean_n"]), int(v["n_replicates"]), float(v["p_value"])
    audit.number("Verification", "relative error (%) of the mean 4.72 N vs 4.633 N (Eq. 1)", v["relative_error_percent"],
                 relative_error_percent(ref, mean), 2)
    s_req = sd_for_p_value(mean, ref, n, p)
    s_lo, s_hi = sd_for_p_value(mean - 0.005, ref, n, p), sd_for_p_value(mean + 0.005, ref, n, p)
    s_pe = float(np.sqrt(model.anova.set_index("Source").loc["Pure Error", "Mean Square"]))
    p_pe = p_value_for_sd(mean, ref, n, s_pe)
    audit.derived("Verification", "SD of the 3 replicates needed for P = 0.799 (one-sample t, df 2), N", s_req,
                  f"{s_lo:.3f}..{s_hi:.3f} N for a mean rounded from 4.715..4.725 N; that is a CV of {100 * s_req / mean:.1f} %, "
                  f"{s_req / s_pe:.1f} x the SD of the paper's own 5 BBD centre replicates ({s_pe:.3f} N)")
    audit.derived("Verification", "P of the one-sample t-test if the replicates spread like the BBD centre points", p_pe,
                  f"with s = {s_pe:.3f} N: t = {(mean - ref) / (s_pe / math.sqrt(n)):.2f}, df = {n - 1}")
    # SPSS independent test with 10 physical replicates: common SD needed
    from scipy import optimize as _opt, stats as _st

    def p_ind(s):
        se = s * math.sqrt(1 / n + 1 / 10)
        return 2 * _st.t.sf(abs(mean - ref) / se, n + 10 - 2) - p

    s_ind = float(_opt.brentq(p_ind, 1e-4, 10.0))
    audit.derived("Verification", "common SD needed for P = 0.799 in a pooled two-sample test (3 vs 10 replicates), N", s_ind,
                  "if SPSS compared the 3 simulations with the 10 physical tests instead")
    findings.append(
        f"Verification: the relative error 1.88 % agrees with mean 4.72 N. P = 0.799 (one-sample t-test, n = 3) needs a replicate SD of "
        f"{s_req:.3f} N (CV {100 * s_req / mean:.0f} %), about {s_req / s_pe:.1f} x the SD of the paper's own centre-point replicates "
        f"({s_pe:.3f} N), which would give P = {p_pe:.3f}. P = 0.799 is not consistent with a mean of 4.72 N for a plausible spread; "
        "in any case p > 0.05 is not evidence of equivalence (an equivalence test or a prediction interval would be needed)."
    )
    return {"sd_required": s_req, "sd_required_range": [s_lo, s_hi], "sd_pure_error": s_pe, "p_with_pure_error_sd": p_pe, "sd_required_two_sample": s_ind}


@dataclass
class PaperReplay:
    """The paper's statistics recomputed from its own tables (:func:`replay`).

    Attributes
    ----------
    tables : PaperTables
        The transcribed tables the replay read.
    screening : ScreeningResult
        Table 4 recomputed from Table 3.
    path : AscentPath
        The paper's steepest-climbing path (Table 5).
    best : BestStep
        Its relative errors (Eq. 1) and best step.
    model : QuadraticResult
        Table 8 and Eq. 2 recomputed from Table 7.
    optimum, nearest : OptimizationResult
        Our optimum for 4.633 N (rule ``center``) and the level-set point nearest the
        published optimum.
    published_point : dict
        The published optimum in natural and coded units.
    audit : DataFrame
        One row per published number (the columns of ``audit.csv``).
    findings : list of str
        The explained disagreements.
    doc : dict
        Everything above as JSON-ready mappings (``replay.json``).
    """

    tables: object
    screening: object
    path: object
    best: object
    model: object
    optimum: object
    nearest: object
    published_point: dict
    audit: pd.DataFrame
    findings: list
    doc: dict

    @property
    def counts(self) -> dict:
        """``n_agree``, ``n_disagree``, ``n_derived``: the audit's verdicts counted."""
        return dict(self.doc["summary"])


def replay(paper_dir: str | Path | None = None, seed: int = 0) -> PaperReplay:
    """Recompute the paper's statistics from its tables and audit every published number.

    Parameters
    ----------
    paper_dir : path, optional
        Transcribed tables (default ``config/paper``).
    seed : int
        Seed of the optimiser.

    Returns
    -------
    PaperReplay
        The recomputed analyses, the audit and the findings; :func:`plugcal.report.replay.replay_paper`
        writes them with the HTML page.
    """
    T = load_paper_tables(paper_dir)
    audit = Audit()
    findings: list[str] = []
    scr, lv6 = _screening(T, audit, findings)
    path, prop, bs, bbd, _ = _ascent(T, scr, lv6, audit, findings)
    model, lv = _bbd(T, audit, findings)
    ours_eq, alt_eq, step45, rms = _eq2(T, model, audit, findings)
    opt, near, pub_pt = _optimum(T, model, step45, audit, findings, seed)
    ver = _verification(T, model, audit, findings)
    frame = audit.frame()
    counts = frame["verdict"].value_counts().to_dict()
    doc = {
        "paper_dir": str(T.paper_dir),
        "summary": {"n_agree": counts.get("agrees", 0), "n_disagree": counts.get("disagrees", 0), "n_derived": counts.get("derived", 0)},
        "findings": findings,
        "screening": scr.to_dict(),
        "ascent": {"paper_path": path.to_dict(), "textbook_path": prop.to_dict(), "best_step": bs.to_dict(), "bbd_levels": bbd.to_dict()},
        "bbd": model.to_dict(),
        "eq2": {
            "published": {term_label(e, BBD_FACTORS): v for e, v in ((_LABEL_EXPS[k], float(c)) for k, c in T.published["eq2"]["coefficients"].items())},
            "ours_table6_display_units": {term_label(e, BBD_FACTORS): v for e, v in ours_eq.items()},
            "ours_if_ranges_steps_4_5_display_units": {term_label(e, BBD_FACTORS): v for e, v in alt_eq.items()},
            "rms_published_vs_table7_n": rms,
            "display_units": T.published["eq2"]["units"],
        },
        "optimum": {"ours": opt.to_dict(max_level_set=100), "nearest_to_published": near.chosen, "published_point": pub_pt},
        "verification": ver,
    }
    return PaperReplay(tables=T, screening=scr, path=path, best=bs, model=model, optimum=opt, nearest=near,
                       published_point=pub_pt, audit=frame, findings=findings, doc=doc)
