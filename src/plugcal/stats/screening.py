"""Screening ANOVA of a two-level factorial, as Minitab 19 prints it (coded units).

Model: y = b0 + sum_j b_j x_j (+ optional two-factor interactions) with x_j = -1/+1.
Effect = 2 Coef; Adj SS of a term = its partial (Type III) SS, which equals the
sequential SS in an orthogonal design; Error = residual; T = Coef / SE Coef and
T^2 = F. Model summary S, R-sq, R-sq(adj), R-sq(pred) (PRESS). If the design has
replicated runs, the Error row is split into Lack-of-Fit and Pure Error as Minitab does.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from ..doe.coding import FactorLevels
from ..errors import PlugcalError
from ..summary import text_summary
from .equations import coefficients_table, expand_to_actual, format_equation
from .ols import fit_ols, pure_error, vif

ANOVA_COLUMNS = ["Source", "DF", "Adj SS", "Adj MS", "F-Value", "P-Value"]
COEF_COLUMNS = ["Term", "Effect", "Coef", "SE Coef", "T-Value", "P-Value", "VIF"]


@dataclass
class ScreeningResult:
    """Main-effects (screening) analysis of a two-level design.

    Attributes
    ----------
    factors : list of str
    terms : list of str
        Model terms (factors, then any ``A*B`` interactions).
    response : str
    n : int
    alpha : float
    anova : DataFrame
        Columns :data:`ANOVA_COLUMNS`; rows Model, each term, Error, [Lack-of-Fit,
        Pure Error], Total.
    coefficients : DataFrame
        Columns :data:`COEF_COLUMNS` plus ``Significant``; first row ``Constant``.
    fit_statistics : dict
        Minitab's Model Summary: ``S``, ``R-sq``, ``R-sq(adj)``, ``R-sq(pred)`` (fractions,
        Minitab prints x100 %), ``PRESS``.
    df_error : int
    t_critical : float
        t(1 - alpha/2, df_error): the Pareto reference line.
    significant : list of str
        Terms with P < alpha.
    ranking : list of str
        Terms by decreasing |T|.
    coded_equation, uncoded_equation : dict
        ``{"text": str, "coefficients": [{"term", "exponents", "coefficient"}]}``;
        ``uncoded_equation`` is None without natural levels.
    levels : FactorLevels or None
    notes : list of str
    """

    factors: list[str]
    terms: list[str]
    response: str
    n: int
    alpha: float
    anova: pd.DataFrame = field(repr=False)
    coefficients: pd.DataFrame = field(repr=False)
    fit_statistics: dict
    df_error: int
    t_critical: float
    significant: list[str]
    ranking: list[str]
    coded_equation: dict
    uncoded_equation: dict | None
    levels: FactorLevels | None
    notes: list[str]

    def coef(self, term: str) -> float:
        """Coded coefficient of a term (``"Constant"`` for b0)."""
        row = self.coefficients.set_index("Term").loc[term]
        return float(row["Coef"])

    def to_dict(self) -> dict:
        return {
            "analysis": "screening",
            "factors": self.factors,
            "terms": self.terms,
            "response": self.response,
            "n_runs": self.n,
            "alpha": self.alpha,
            "anova": self.anova.to_dict(orient="records"),
            "coefficients": self.coefficients.to_dict(orient="records"),
            "fit_statistics": self.fit_statistics,
            "df_error": self.df_error,
            "t_critical": self.t_critical,
            "significant": self.significant,
            "ranking": self.ranking,
            "coded_equation": self.coded_equation,
            "actual_equation": self.uncoded_equation,
            "levels": None if self.levels is None else self.levels.to_dict(),
            "notes": self.notes,
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "ScreeningResult":
        """Rebuild the analysis from :meth:`to_dict` output (e.g. ``results/screening/anova.json``)."""
        if d.get("analysis") != "screening":
            raise PlugcalError(f"not a screening analysis (analysis {d.get('analysis')!r})")
        return cls(
            factors=list(d["factors"]), terms=list(d["terms"]), response=d["response"], n=int(d["n_runs"]),
            alpha=float(d["alpha"]), anova=pd.DataFrame(d["anova"]), coefficients=pd.DataFrame(d["coefficients"]),
            fit_statistics=dict(d["fit_statistics"]), df_error=int(d["df_error"]), t_critical=float(d["t_critical"]),
            significant=list(d["significant"]), ranking=list(d["ranking"]), coded_equation=d["coded_equation"],
            uncoded_equation=d["actual_equation"],
            levels=None if d.get("levels") is None else FactorLevels.from_dict(d["levels"]), notes=list(d["notes"]),
        )

    def summary(self) -> str:
        """The analysis as text (Minitab's ANOVA, coded coefficients and model summary)."""
        items = {"response": self.response, "runs": self.n, "alpha": self.alpha, "df error": self.df_error,
                 "t critical": self.t_critical, "significant": self.significant or "none", "ranking by |T|": self.ranking}
        items.update(self.fit_statistics)
        eqs = [f"coded: {self.coded_equation['text']}"]
        if self.uncoded_equation:
            eqs.append(f"uncoded (SI): {self.uncoded_equation['text']}")
        return text_summary("Screening analysis (main effects)", items,
                            [("Analysis of Variance", self.anova), ("Coded Coefficients", self.coefficients)],
                            notes=eqs + list(self.notes))


def _interaction_exps(term: str, factors: Sequence[str]) -> tuple[int, ...]:
    parts = term.split("*")
    if len(parts) != 2 or any(p not in factors for p in parts) or parts[0] == parts[1]:
        raise PlugcalError(f"interaction {term!r} must be NAME*NAME of two different factors")
    return tuple(1 if f in parts else 0 for f in factors)


def screening_anova(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    alpha: float = 0.05,
    levels: FactorLevels | None = None,
    interactions: Sequence[str] = (),
    data_units: str = "natural",
) -> ScreeningResult:
    """Minitab-style ANOVA and coded coefficients of a two-level (fractional) factorial.

    Parameters
    ----------
    data : DataFrame
        One row per run; factor columns in coded units (-1/+1), or in natural units if
        ``levels`` is given.
    factors : sequence of str
        Factor columns.
    response : str
        Response column.
    alpha : float
        Significance level for ``significant`` and the Pareto line (0 < alpha < 1).
    levels : FactorLevels, optional
        Natural low/high of each factor: converts the data to coded units and enables the
        uncoded equation.
    interactions : sequence of str
        Optional two-factor terms ``"A*B"`` (default: main effects only).
    data_units : {"natural", "coded"}
        With ``levels``: whether the factor columns are natural (converted) or already coded.

    Raises
    ------
    PlugcalError
        Non-two-level columns, too few runs, collinear (aliased) columns, bad alpha.
    """
    if not 0.0 < float(alpha) < 1.0:
        raise PlugcalError(f"alpha must be between 0 and 1, got {alpha}")
    factors = list(factors)
    if data_units not in ("natural", "coded"):
        raise PlugcalError(f"data_units must be 'natural' or 'coded', got {data_units!r}")
    convert = levels is not None and data_units == "natural"
    frame = levels.subset(factors).frame_to_coded(data) if convert else data
    x = frame[factors].to_numpy(float)
    y = frame[response].to_numpy(float)
    for j, f in enumerate(factors):
        bad = x[~np.isclose(np.abs(x[:, j]), 1.0, atol=1e-6), j]
        if bad.size:
            raise PlugcalError(
                f"factor {f}: screening needs two-level columns coded -1/+1 (found {bad[0]:g}); "
                "centre points are not supported in the screening analysis"
                + ("" if levels is not None else "; give --levels for natural units")
            )
    x = np.sign(x)
    k = len(factors)
    exps = [tuple(int(i == j) for i in range(k)) for j in range(k)]
    exps += [_interaction_exps(t, factors) for t in interactions]
    terms = factors + [t for t in interactions]
    X = np.column_stack([np.ones(len(y))] + [np.prod(x ** np.asarray(e), axis=1) for e in exps])
    fit = fit_ols(X, y, ["Constant"] + terms)
    n, p = fit.n, fit.p
    df_e = fit.df_resid
    mse = fit.mse
    notes: list[str] = []

    res = fit.results
    rows = []
    # an exact fit (MSE = 0) has an infinite F, which statsmodels gives with a warning
    f_model, p_model = (float(res.fvalue), float(res.f_pvalue)) if mse > 0 else (np.inf, 0.0)
    rows.append(["Model", p - 1, float(res.ess), float(res.mse_model), f_model, p_model])
    for j, t in enumerate(terms, start=1):
        ss = fit.partial_ss(j)
        fv = ss / mse if mse > 0 else np.inf
        rows.append([t, 1, ss, ss, fv, stats.f.sf(fv, 1, df_e)])
    rows.append(["Error", df_e, fit.sse, mse, np.nan, np.nan])
    ss_pe, df_pe, _ = pure_error(x, y)
    if df_pe > 0 and df_e - df_pe > 0:
        ss_lof, df_lof = fit.sse - ss_pe, df_e - df_pe
        ms_pe = ss_pe / df_pe
        f_lof = (ss_lof / df_lof) / ms_pe if ms_pe > 0 else np.inf
        rows.append(["Lack-of-Fit", df_lof, ss_lof, ss_lof / df_lof, f_lof, stats.f.sf(f_lof, df_lof, df_pe)])
        rows.append(["Pure Error", df_pe, ss_pe, ms_pe, np.nan, np.nan])
    rows.append(["Total", n - 1, fit.sst, np.nan, np.nan, np.nan])
    anova = pd.DataFrame(rows, columns=ANOVA_COLUMNS)

    se = fit.se
    tvals, pvals = res.tvalues, res.pvalues
    vifs = np.concatenate([[np.nan], vif(X)])
    coef = pd.DataFrame(
        {
            "Term": ["Constant"] + terms,
            "Effect": np.concatenate([[np.nan], 2 * fit.beta[1:]]),
            "Coef": fit.beta,
            "SE Coef": se,
            "T-Value": tvals,
            "P-Value": pvals,
            "VIF": vifs,
        }
    )
    coef["Significant"] = [None] + [bool(pv < alpha) for pv in pvals[1:]]
    press = fit.press
    summary = {
        "S": float(np.sqrt(mse)),
        "R-sq": float(res.rsquared),
        "R-sq(adj)": float(res.rsquared_adj),
        "R-sq(pred)": (1 - press / fit.sst) if np.isfinite(press) else None,
        "PRESS": press if np.isfinite(press) else None,
    }
    if not np.isfinite(press):
        notes.append("a run has leverage 1, so PRESS and R-sq(pred) are undefined")
    t_crit = float(stats.t.ppf(1 - alpha / 2, df_e))
    significant = [t for t, pv in zip(terms, pvals[1:]) if pv < alpha]
    ranking = [terms[i] for i in np.argsort(-np.abs(tvals[1:]), kind="stable")]

    coded = {tuple([0] * k): float(fit.beta[0])}
    coded.update({e: float(b) for e, b in zip(exps, fit.beta[1:])})
    coded_eq = {"text": format_equation(coded, factors, response), "coefficients": coefficients_table(coded, factors)}
    uncoded_eq = None
    if levels is not None:
        lv = levels.subset(factors)
        actual = expand_to_actual(coded, lv.center, lv.half_range)
        uncoded_eq = {"text": format_equation(actual, factors, response), "coefficients": coefficients_table(actual, factors)}
    return ScreeningResult(
        factors=factors, terms=terms, response=response, n=n, alpha=float(alpha), anova=anova,
        coefficients=coef, fit_statistics=summary, df_error=df_e, t_critical=t_crit,
        significant=significant, ranking=ranking, coded_equation=coded_eq,
        uncoded_equation=uncoded_eq, levels=None if levels is None else levels.subset(factors), notes=notes,
    )
