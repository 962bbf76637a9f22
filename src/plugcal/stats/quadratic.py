"""Response-surface (quadratic) model and ANOVA as Design-Expert 13 prints it.

"Factor coding is Coded. Sum of squares is Type III - Partial": every single-df term's
SS is its extra SS given all other terms, beta_j^2 / [(X'X)^-1]_jj. Rows Model, terms,
Residual, Lack of Fit, Pure Error, Cor Total; fit statistics Std. Dev., Mean, C.V. %,
R-squared, Adjusted / Predicted R-squared (PRESS), Adeq Precision; the coded equation and
the equation in actual units by exact expansion (:mod:`plugcal.stats.equations`).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from ..doe.coding import FactorLevels
from ..errors import PlugcalError
from ..summary import text_summary
from .equations import coefficients_table, evaluate, expand_to_actual, format_equation, term_label
from .ols import OLSFit, fit_ols, pure_error, vif

ANOVA_COLUMNS = ["Source", "Sum of Squares", "df", "Mean Square", "F-value", "p-value", "Significance"]
COEF_COLUMNS = ["Term", "Coefficient Estimate", "df", "Standard Error", "95% CI Low", "95% CI High", "VIF"]
MODEL_ORDERS = ("linear", "2fi", "quadratic")


def model_exponents(k: int, order: str = "quadratic") -> list[tuple[int, ...]]:
    """Model monomials in Design-Expert order: 1, A, B, ..., AB, AC, ..., A^2, B^2, ..."""
    if order not in MODEL_ORDERS:
        raise PlugcalError(f"model must be one of {', '.join(MODEL_ORDERS)}, got {order!r}")
    exps = [tuple([0] * k)]
    exps += [tuple(int(i == j) for i in range(k)) for j in range(k)]
    if order in ("2fi", "quadratic"):
        exps += [tuple(int(i in pair) for i in range(k)) for pair in itertools.combinations(range(k), 2)]
    if order == "quadratic":
        exps += [tuple(2 * int(i == j) for i in range(k)) for j in range(k)]
    return exps


def model_matrix(x_coded, exps) -> np.ndarray:
    """Design matrix with one column per monomial (coded units)."""
    x = np.atleast_2d(np.asarray(x_coded, float))
    return np.column_stack([np.prod(x ** np.asarray(e, float), axis=1) for e in exps])


@dataclass
class QuadraticResult:
    """A fitted response-surface model in coded units.

    Attributes
    ----------
    factors : list of str
    response : str
    order : str
        ``"quadratic"`` (default), ``"2fi"`` or ``"linear"``.
    exponents : list of tuple
        Model monomials (see :mod:`plugcal.stats.equations`).
    terms : list of str
        Labels, e.g. ``X2``, ``X2*X3``, ``X2^2`` (first ``Intercept``).
    n : int
    anova : DataFrame
        Columns :data:`ANOVA_COLUMNS`.
    coefficients : DataFrame
        Columns :data:`COEF_COLUMNS` (coded units).
    fit_statistics : dict
        ``Std. Dev.``, ``Mean``, ``C.V. %``, ``R-squared``, ``Adjusted R-squared``,
        ``Predicted R-squared``, ``PRESS``, ``Adeq Precision`` (None where undefined).
    coded_equation, actual_equation : dict or None
        ``{"text", "coefficients": [{"term", "exponents", "coefficient"}]}``; the actual one
        needs ``levels`` and is in the levels' units (SI).
    levels : FactorLevels or None
    alpha : float
    notes : list of str
    fit : OLSFit
    data_coded : ndarray, shape (n, k)
        The fitted design points (coded).
    specimen_effect : dict or None
        With a surface fitted on one specimen (:mod:`plugcal.stats.specimens`): the base
        specimen's offset [response unit] removed from its runs, and the specimen-to-specimen
        SD of the centre point that is the pure error; None for a fit of all runs as they are.
    """

    factors: list[str]
    response: str
    order: str
    exponents: list[tuple[int, ...]]
    terms: list[str]
    n: int
    anova: pd.DataFrame = field(repr=False)
    coefficients: pd.DataFrame = field(repr=False)
    fit_statistics: dict
    coded_equation: dict
    actual_equation: dict | None
    levels: FactorLevels | None
    alpha: float
    notes: list[str]
    fit: OLSFit = field(repr=False)
    data_coded: np.ndarray = field(repr=False, default=None)
    specimen_effect: dict | None = None

    @property
    def coded_coefficients(self) -> dict[tuple[int, ...], float]:
        return {e: float(b) for e, b in zip(self.exponents, self.fit.beta)}

    def predict(self, x_coded) -> np.ndarray:
        """Predicted response at coded points, shape (n, k) or (k,)."""
        return model_matrix(x_coded, self.exponents) @ self.fit.beta

    def gradient(self, x_coded) -> np.ndarray:
        """d y_hat / d x (coded units) at one point."""
        x = np.asarray(x_coded, float)
        g = np.zeros(len(self.factors))
        for e, b in zip(self.exponents, self.fit.beta):
            for j, ej in enumerate(e):
                if ej:
                    ee = np.asarray(e, float)
                    ee[j] -= 1
                    g[j] += b * ej * np.prod(x**ee)
        return g

    def predict_natural(self, x_natural) -> np.ndarray:
        """Predicted response at natural (SI) points; needs ``levels``."""
        if self.levels is None:
            raise PlugcalError("natural-unit prediction needs factor levels")
        return self.predict(self.levels.to_coded(x_natural))

    def prediction(self, x_coded, alpha: float | None = None, n_future: int = 1) -> dict:
        """Point prediction with confidence and prediction intervals (Design-Expert "Point Prediction"),
        from statsmodels' ``get_prediction(...).summary_frame(alpha)``.

        Parameters
        ----------
        x_coded : array_like, shape (k,)
        alpha : float, optional
            Two-sided level (default the model's alpha).
        n_future : int
            Number of future runs averaged for the PI (1 = single run; Design-Expert's
            confirmation uses n).

        Returns
        -------
        dict
            ``mean``, ``se_mean``, ``ci_low``, ``ci_high``, ``se_pred``, ``pi_low``, ``pi_high``
            (the response's unit), ``df``, ``alpha``, ``n_future``.
        """
        a = self.alpha if alpha is None else float(alpha)
        # statsmodels divides the residual variance of the new observation by its weight:
        # weight m is the mean of m future runs, variance MSE (1/m + x0'(X'X)^-1 x0)
        pred = self.fit.results.get_prediction(model_matrix(x_coded, self.exponents), weights=n_future)
        frame = pred.summary_frame(alpha=a).iloc[0]
        return {
            "mean": float(frame["mean"]), "se_mean": float(frame["mean_se"]),
            "ci_low": float(frame["mean_ci_lower"]), "ci_high": float(frame["mean_ci_upper"]),
            "se_pred": float(pred.se_obs[0]), "pi_low": float(frame["obs_ci_lower"]),
            "pi_high": float(frame["obs_ci_upper"]), "df": self.fit.df_resid, "alpha": a, "n_future": int(n_future),
        }

    def actual_equation_in(self, levels: FactorLevels, response: str | None = None) -> dict:
        """The actual-units equation for another unit system (e.g. display units x1e6, mm)."""
        lv = levels.subset(self.factors)
        actual = expand_to_actual(self.coded_coefficients, lv.center, lv.half_range)
        return {"text": format_equation(actual, self.factors, response or self.response), "coefficients": coefficients_table(actual, self.factors)}

    def to_dict(self) -> dict:
        return {
            "analysis": "rsm",
            "model": self.order,
            "factors": self.factors,
            "response": self.response,
            "n_runs": self.n,
            "alpha": self.alpha,
            "factor_coding": "Coded",
            "sum_of_squares": "Type III - Partial",
            "anova": self.anova.to_dict(orient="records"),
            "coefficients": self.coefficients.to_dict(orient="records"),
            "fit_statistics": self.fit_statistics,
            "coded_equation": self.coded_equation,
            "actual_equation": self.actual_equation,
            "levels": None if self.levels is None else self.levels.to_dict(),
            "notes": self.notes,
            # what from_dict needs to predict, give intervals and start an optimiser as the
            # fitted object did: the coded design points, the responses, b and (X'X)^-1
            "data": {"coded": self.data_coded, "response": self.fit.y},
            "fit": {"beta": self.fit.beta, "cov_unscaled": self.fit.cov_unscaled},
        } | ({} if self.specimen_effect is None else {"specimen_effect": self.specimen_effect})

    @classmethod
    def from_dict(cls, d: Mapping) -> "QuadraticResult":
        """Rebuild a fitted model from :meth:`to_dict` output (e.g. ``results/bbd/model.json``).

        Nothing is fitted again: the coefficients and (X'X)^-1 are the stored ones, and
        statsmodels' results are built on them as :func:`fit_quadratic` builds them
        (:meth:`OLSFit.from_solution`), so the loaded model predicts, gives intervals and
        optimises to the last digit as the fitted one.

        Raises
        ------
        PlugcalError
            If ``d`` is not an ``rsm`` analysis or lacks the ``data``/``fit`` sections
            (written by plugcal before models round-tripped).
        """
        if d.get("analysis") != "rsm":
            raise PlugcalError(f"not a response-surface model (analysis {d.get('analysis')!r})")
        missing = [k for k in ("data", "fit") if k not in d]
        if missing:
            raise PlugcalError(f"the model has no {' or '.join(missing)} section: it was written before "
                               "models round-tripped; fit it again (snakemake -R fit_bbd)")
        factors = list(d["factors"])
        order = d["model"]
        exps = model_exponents(len(factors), order)
        terms = [term_label(e, factors) for e in exps]
        x = np.asarray(d["data"]["coded"], float).reshape(-1, len(factors))
        fit = OLSFit.from_solution(model_matrix(x, exps), d["data"]["response"], terms, d["fit"]["beta"],
                                   d["fit"]["cov_unscaled"])
        return cls(
            factors=factors, response=d["response"], order=order, exponents=exps, terms=terms, n=int(d["n_runs"]),
            anova=pd.DataFrame(d["anova"], columns=ANOVA_COLUMNS),
            coefficients=pd.DataFrame(d["coefficients"]), fit_statistics=dict(d["fit_statistics"]),
            coded_equation=d["coded_equation"], actual_equation=d["actual_equation"],
            levels=None if d.get("levels") is None else FactorLevels.from_dict(d["levels"]),
            alpha=float(d["alpha"]), notes=list(d["notes"]), fit=fit, data_coded=x,
            specimen_effect=d.get("specimen_effect"),
        )

    def summary(self) -> str:
        """The fit as text (Design-Expert's ANOVA, fit statistics, coefficients, equations)."""
        items = {"response": self.response, "model": self.order, "runs": self.n, "alpha": self.alpha,
                 "factors": self.factors, "coding": "coded, Type III partial SS"}
        items.update(self.fit_statistics)
        eqs = [f"coded: {self.coded_equation['text']}"]
        if self.actual_equation:
            eqs.append(f"actual (SI): {self.actual_equation['text']}")
        return text_summary("Response-surface model", items,
                            [("ANOVA", self.anova), ("Coefficients (coded factors)", self.coefficients)],
                            notes=eqs + list(self.notes))


def fit_quadratic(
    data: pd.DataFrame,
    factors: Sequence[str],
    response: str,
    levels: FactorLevels | None = None,
    alpha: float = 0.05,
    order: str = "quadratic",
    data_units: str = "natural",
    external_pure_error: tuple[float, int] | None = None,
) -> QuadraticResult:
    """Fit a full quadratic (or 2FI / linear) model in coded units, Design-Expert style.

    Parameters
    ----------
    data : DataFrame
        Factor columns in coded units, or natural units when ``levels`` is given.
    factors : sequence of str
    response : str
    levels : FactorLevels, optional
        Natural low (-1) / high (+1) per factor (SI units): converts the data and gives the
        actual-units equation.
    alpha : float
        Level for "significant" and the coefficient CIs.
    order : {"quadratic", "2fi", "linear"}
    data_units : {"natural", "coded"}
        With ``levels``: whether the factor columns are natural (converted) or already coded.
    external_pure_error : (float, int), optional
        ``(SS, df)`` of a pure error measured outside the fitted runs (the centre point on
        several specimens, :mod:`plugcal.stats.specimens`), for data without replicated
        points: the whole residual is then the lack of fit, tested against it.

    Notes
    -----
    Without replicated design points (and no ``external_pure_error``) there is no pure
    error: the Lack of Fit and Pure Error rows are omitted and a note says so; the model is
    still fitted.
    """
    if not 0.0 < float(alpha) < 1.0:
        raise PlugcalError(f"alpha must be between 0 and 1, got {alpha}")
    factors = list(factors)
    k = len(factors)
    if k < 1:
        raise PlugcalError("at least one factor is needed")
    if data_units not in ("natural", "coded"):
        raise PlugcalError(f"data_units must be 'natural' or 'coded', got {data_units!r}")
    convert = levels is not None and data_units == "natural"
    frame = levels.subset(factors).frame_to_coded(data) if convert else data
    x = frame[factors].to_numpy(float)
    y = frame[response].to_numpy(float)
    exps = model_exponents(k, order)
    terms = [term_label(e, factors) for e in exps]
    X = model_matrix(x, exps)
    fit = fit_ols(X, y, terms)
    n, p, df_r, mse = fit.n, fit.p, fit.df_resid, fit.mse
    notes: list[str] = []

    def sig(pv):
        return None if pv is None or not np.isfinite(pv) else ("significant" if pv < alpha else "not significant")

    res = fit.results
    rows = []
    pm = float(res.f_pvalue)
    rows.append(["Model", float(res.ess), p - 1, float(res.mse_model), float(res.fvalue), pm, sig(pm)])
    for j in range(1, p):
        ss = fit.partial_ss(j)
        fv = ss / mse
        pv = float(stats.f.sf(fv, 1, df_r))
        rows.append([terms[j], ss, 1, ss, fv, pv, sig(pv)])
    rows.append(["Residual", fit.sse, df_r, mse, np.nan, np.nan, None])
    ss_pe, df_pe, n_distinct = pure_error(x, y)
    df_lof = df_r - df_pe
    if external_pure_error is not None:
        if df_pe:
            raise PlugcalError("a pure error measured outside the fit needs data without replicated points")
        ss_pe, df_pe = float(external_pure_error[0]), int(external_pure_error[1])
        if df_pe < 1:
            raise PlugcalError(f"the external pure error needs at least 1 df, got {df_pe}")
        df_lof = df_r
    if df_pe == 0:
        notes.append("no replicated design points: no pure error, so lack of fit cannot be tested; the model is still fitted")
    elif df_lof == 0:
        notes.append("lack of fit has 0 df (as many distinct points as parameters): only pure error is shown")
        rows.append(["Pure Error", ss_pe, df_pe, ss_pe / df_pe, np.nan, np.nan, None])
    else:
        ss_lof = fit.sse if external_pure_error is not None else fit.sse - ss_pe
        ms_lof, ms_pe = ss_lof / df_lof, ss_pe / df_pe
        if ms_pe > 0:
            fl = ms_lof / ms_pe
            pl = float(stats.f.sf(fl, df_lof, df_pe))
        else:
            fl, pl = np.inf, 0.0
            notes.append("pure error is zero (identical replicates): lack-of-fit F is infinite")
        rows.append(["Lack of Fit", ss_lof, df_lof, ms_lof, fl, pl, sig(pl)])
        rows.append(["Pure Error", ss_pe, df_pe, ms_pe, np.nan, np.nan, None])
    rows.append(["Cor Total", fit.sst, n - 1, np.nan, np.nan, np.nan, None])
    anova = pd.DataFrame(rows, columns=ANOVA_COLUMNS)

    ci = res.conf_int(alpha=alpha)
    coef = pd.DataFrame(
        {
            "Term": terms,
            "Coefficient Estimate": fit.beta,
            "df": 1,
            "Standard Error": fit.se,
            "95% CI Low": ci[:, 0],
            "95% CI High": ci[:, 1],
            "VIF": np.concatenate([[np.nan], vif(X)]),
        }
    )
    if alpha != 0.05:
        coef = coef.rename(columns={"95% CI Low": f"{100 * (1 - alpha):g}% CI Low", "95% CI High": f"{100 * (1 - alpha):g}% CI High"})
    press = fit.press
    sd = float(np.sqrt(mse))
    mean = float(np.mean(y))
    # Adeq Precision: range of predictions over the design points / sqrt(mean prediction variance)
    v_bar = p * mse / n
    adeq = float((fit.fitted.max() - fit.fitted.min()) / np.sqrt(v_bar)) if v_bar > 0 else None
    stats_ = {
        "Std. Dev.": sd,
        "Mean": mean,
        "C.V. %": 100 * sd / mean if mean != 0 else None,
        "R-squared": float(res.rsquared),
        "Adjusted R-squared": float(res.rsquared_adj),
        "Predicted R-squared": (1 - press / fit.sst) if np.isfinite(press) else None,
        "PRESS": press if np.isfinite(press) else None,
        "Adeq Precision": adeq,
    }
    if not np.isfinite(press):
        notes.append("a run has leverage 1: PRESS and Predicted R-squared are undefined")
    elif stats_["Adjusted R-squared"] - stats_["Predicted R-squared"] > 0.2:
        notes.append("Predicted R-squared is not within 0.2 of Adjusted R-squared (Design-Expert's rule of thumb)")
    coded = {e: float(b) for e, b in zip(exps, fit.beta)}
    coded_eq = {"text": format_equation(coded, factors, response), "coefficients": coefficients_table(coded, factors)}
    actual_eq = None
    lv = None
    if levels is not None:
        lv = levels.subset(factors)
        actual = expand_to_actual(coded, lv.center, lv.half_range)
        actual_eq = {"text": format_equation(actual, factors, response), "coefficients": coefficients_table(actual, factors)}
    return QuadraticResult(
        factors=factors, response=response, order=order, exponents=exps, terms=terms, n=n,
        anova=anova, coefficients=coef, fit_statistics=stats_, coded_equation=coded_eq,
        actual_equation=actual_eq, levels=lv, alpha=float(alpha), notes=notes, fit=fit, data_coded=x,
    )


def actual_coefficients_array(result: QuadraticResult, levels: FactorLevels | None = None) -> dict:
    """Actual-unit coefficients as ``{exponents: value}`` (SI by default)."""
    lv = (levels or result.levels)
    if lv is None:
        raise PlugcalError("actual-unit coefficients need factor levels")
    lv = lv.subset(result.factors)
    return expand_to_actual(result.coded_coefficients, lv.center, lv.half_range)


__all__ = ["QuadraticResult", "fit_quadratic", "model_exponents", "model_matrix", "evaluate", "actual_coefficients_array"]
