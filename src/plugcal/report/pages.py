"""HTML pages for ``plugcal analyze``: tables and inline figures from the statistics result
objects (:class:`~plugcal.stats.screening.ScreeningResult`, ``QuadraticResult``,
``OptimizationResult``)."""

from __future__ import annotations

import pandas as pd

from . import figures
from .html import Page


def screening_page(result, title: str = "Screening analysis") -> str:
    """Self-contained HTML page of a :class:`~plugcal.stats.screening.ScreeningResult`."""
    page = Page(title, subtitle=f"Response {result.response}; {result.n} runs; factors in coded units (-1/+1); alpha = {result.alpha:g}")
    for n in result.notes:
        page.note(n, "warning")
    sec = page.section("Analysis of Variance (Minitab layout)")
    sec.table(result.anova, caption="Analysis of Variance", formats={"P-Value": ".4f", "F-Value": ".2f"})
    sec = page.section("Coded Coefficients")
    sec.table(result.coefficients, caption="Coded Coefficients (Effect = 2 x Coef)", formats={"P-Value": ".4f", "T-Value": ".2f"})
    s = result.fit_statistics
    sec.table(pd.DataFrame([s]), caption="Model Summary (fractions; Minitab prints x100 %)")
    sec.text("Significant at alpha: " + (", ".join(result.significant) or "none") + ". Ranking by |T|: " + ", ".join(result.ranking) + ".")
    coef = result.coefficients.iloc[1:]
    sec = page.section("Pareto chart of standardized effects")
    sec.figure(figures.pareto_chart(list(coef["Term"]), list(coef["T-Value"]), result.t_critical, result.alpha),
               caption=f"Reference line t(1 - alpha/2, {result.df_error}) = {result.t_critical:.4f}")
    sec = page.section("Regression equations")
    sec.pre("Coded units:\n" + result.coded_equation["text"])
    if result.uncoded_equation:
        sec.pre("Uncoded (natural, SI) units:\n" + result.uncoded_equation["text"])
    return page.render()


def rsm_page(model, opt=None, title: str = "Response-surface analysis", display_scale=None, units=None) -> str:
    """Self-contained HTML page of a quadratic fit (and optional optimisation result)."""
    page = Page(title, subtitle=f"Response {model.response}; {model.n} runs; factor coding is Coded; sum of squares is Type III - Partial")
    for n in model.notes:
        page.note(n, "warning")
    sec = page.section("ANOVA (Design-Expert layout)")
    sec.table(model.anova, caption=f"ANOVA for {model.order} model", formats={"p-value": ".4f", "F-value": ".2f"})
    sec.table(pd.DataFrame([model.fit_statistics]), caption="Fit statistics")
    sec = page.section("Coefficients in terms of coded factors")
    sec.table(model.coefficients, caption="Coefficients (coded)")
    sec = page.section("Final equations")
    sec.pre("In terms of coded factors:\n" + model.coded_equation["text"])
    if model.actual_equation:
        sec.pre("In terms of actual factors (SI units):\n" + model.actual_equation["text"])
    sec = page.section("Response surfaces")
    for label, png in figures.response_surfaces(model, display_scale=display_scale, units=units):
        sec.figure(png, caption=f"Contours for the pair {label}; other factors at the centre", width="48%")
    if opt is not None:
        sec = page.section(f"Optimisation to target {opt.target:g}")
        for n in opt.notes:
            sec.note(n)
        ch = opt.chosen
        sec.text(f"Chosen by rule '{ch['rule']}': coded {ch['coded']}, natural {ch['natural']}, predicted {ch['predicted']:.6g}, D = {ch['desirability']:.4f}.")
        p = opt.prediction
        sec.table(pd.DataFrame([p]), caption="Prediction at the chosen point (CI of the mean, PI of one run)")
        sec.table(opt.solutions.head(30), caption="Ranked solutions (multi-start Nelder-Mead, de-duplicated)")
        sec.table(opt.level_set.head(60), caption=f"Points on the level set y_hat = {opt.target:g} ({len(opt.level_set)} in total)")
        if len(model.factors) >= 2:
            sec.figure(figures.level_set_contours(model, opt.target, [ch["coded"][f] for f in model.factors],
                                                  None if ch.get("reference_coded") is None else [ch["reference_coded"][f] for f in model.factors]),
                       caption="Target level set")
    return page.render()
