"""Ordinary least squares on an explicit design matrix (``statsmodels`` OLS), with the extras
DOE needs.

statsmodels' formula layer is bypassed on purpose: the callers build the design matrix
column by column (so a squared term can never silently vanish, see the patsy ``A**2``
pitfall) and :func:`fit_ols` fits it with :class:`statsmodels.regression.linear_model.OLS`,
whose results give the coefficients, their standard errors, t-tests and CIs, the residual
mean square, R^2, the model F and the intervals at a point. Here stays only what statsmodels
does not give on an explicit matrix: the Type III partial SS of one column, the leverages of
a model rebuilt from stored (X'X)^-1 and PRESS from them (cross-checked against
``results.f_test`` and ``get_influence`` in ``tests/stats/test_stats_ols.py``), and pure
error by replicate groups.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Sequence

import numpy as np
from statsmodels.regression.linear_model import OLS, OLSResults

from ..errors import PlugcalError


@dataclass
class OLSFit:
    """Result of :func:`fit_ols`: the design, the solution and statsmodels' results on them.

    What statsmodels gives is read from ``results``, which :meth:`from_solution` builds from
    ``beta`` and ``cov_unscaled`` alone, and the rest (leverage, PRESS, partial SS) is computed
    from the same two arrays, so a model rebuilt from stored coefficients gives the same
    numbers, to the last digit, as the fit that stored them.

    Attributes
    ----------
    X : ndarray, shape (n, p)
        Design matrix (coded units).
    y : ndarray, shape (n,)
        Responses (the response's unit, e.g. N).
    terms : list of str
        Column labels of the design matrix (first is usually the intercept).
    beta : ndarray, shape (p,)
        Least-squares coefficients.
    cov_unscaled : ndarray, shape (p, p)
        (X'X)^-1 (statsmodels' ``normalized_cov_params``).
    results : statsmodels.regression.linear_model.OLSResults
        The fit, for what the properties below do not list (``conf_int``, ``get_prediction``,
        ``f_test``, ...). Not serialised: rebuilt from ``beta`` and ``cov_unscaled``.
    """

    X: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    terms: list[str]
    beta: np.ndarray
    cov_unscaled: np.ndarray = field(repr=False)
    results: OLSResults = field(repr=False, compare=False)

    @property
    def n(self) -> int:
        """Number of runs."""
        return int(self.results.nobs)

    @property
    def p(self) -> int:
        """Number of parameters (columns of X)."""
        return self.X.shape[1]

    @property
    def df_resid(self) -> int:
        """Residual degrees of freedom n - p."""
        return int(self.results.df_resid)

    @property
    def fitted(self) -> np.ndarray:
        """Fitted values X beta (response unit)."""
        return self.results.fittedvalues

    @property
    def resid(self) -> np.ndarray:
        """Residuals y - X beta (response unit)."""
        return self.results.resid

    @property
    def sse(self) -> float:
        """Residual sum of squares (response unit squared)."""
        return float(self.results.ssr)

    @property
    def mse(self) -> float:
        """Residual mean square SSE / (n - p) (response unit squared)."""
        return float(self.results.mse_resid)

    @property
    def sst(self) -> float:
        """Corrected total sum of squares (response unit squared)."""
        return float(self.results.centered_tss)

    @property
    def se(self) -> np.ndarray:
        """Standard errors of the coefficients, sqrt(MSE diag((X'X)^-1))."""
        return self.results.bse

    @cached_property
    def leverage(self) -> np.ndarray:
        """Hat-matrix diagonal h_ii = x_i' (X'X)^-1 x_i [-].

        From the stored (X'X)^-1: statsmodels' ``get_influence().hat_matrix_diag`` needs the
        pseudo-inverse of a fresh fit, which a model rebuilt by :meth:`from_solution` has not.
        """
        return np.einsum("ij,jk,ik->i", self.X, self.cov_unscaled, self.X)

    def partial_ss(self, j: int) -> float:
        """Type III (partial) SS of the single column j: beta_j^2 / [(X'X)^-1]_jj.

        The extra SS of column j given all the others, which is MSE times the F of
        ``results.f_test`` of beta_j = 0; statsmodels' ``anova_lm`` would need a formula.
        """
        return float(self.beta[j] ** 2 / self.cov_unscaled[j, j])

    @property
    def press(self) -> float:
        """PRESS = sum (e_i / (1 - h_ii))^2; inf if some h_ii = 1 (a point fitted exactly)."""
        one_minus_h = 1.0 - self.leverage
        if np.any(one_minus_h < 1e-10):
            return float("inf")
        return float(np.sum((self.resid / one_minus_h) ** 2))

    @classmethod
    def from_solution(cls, X, y, terms: Sequence[str], beta, cov_unscaled) -> "OLSFit":
        """The fit with the given coefficients and (X'X)^-1, statsmodels' results built on them.

        :func:`fit_ols` solves for ``beta`` and ``cov_unscaled`` and ends here;
        :meth:`~plugcal.stats.quadratic.QuadraticResult.from_dict` rebuilds a stored model
        here from them, so that a loaded model predicts and gives intervals to the last digit
        as the fitted one did, without fitting again.
        """
        X = np.asarray(X, float)
        y = np.asarray(y, float)
        beta = np.asarray(beta, float)
        cov = np.asarray(cov_unscaled, float)
        results = OLSResults(OLS(y, X), beta, normalized_cov_params=cov)
        return cls(X=X, y=y, terms=list(terms), beta=beta, cov_unscaled=cov, results=results)


def _dependent_columns(X: np.ndarray, terms: Sequence[str]) -> str:
    """Describe the first column that is (numerically) a combination of earlier ones."""
    tol_scale = max(X.shape) * np.finfo(float).eps
    for j in range(1, X.shape[1] + 1):
        sub = X[:, :j]
        s = np.linalg.svd(sub, compute_uv=False)
        if s[-1] <= tol_scale * s[0] * 1e3:
            if j == 1:
                return f"column {terms[0]} is all zero"
            return f"{terms[j - 1]} is a linear combination of {', '.join(terms[: j - 1])}"
    return "the design matrix is rank deficient"


def fit_ols(X, y, terms: Sequence[str]) -> OLSFit:
    """Fit y = X beta by least squares.

    Raises
    ------
    PlugcalError
        Too few runs (n <= p leaves no residual degrees of freedom), non-finite values,
        a constant response, or collinear columns (named).
    """
    X = np.asarray(X, float)
    y = np.asarray(y, float)
    n, p = X.shape
    terms = list(terms)
    if len(terms) != p:
        raise ValueError("terms must label every column of X")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y))):
        raise PlugcalError("the data contain missing or non-finite values")
    if n <= p:
        raise PlugcalError(
            f"too few runs for the model: {n} runs for {p} parameters (needs at least {p + 1} "
            "to leave residual degrees of freedom)"
        )
    s = np.linalg.svd(X, compute_uv=False)
    if s[-1] <= max(n, p) * np.finfo(float).eps * s[0] * 1e3:
        raise PlugcalError(f"collinear design columns: {_dependent_columns(X, terms)}")
    if np.ptp(y) == 0.0:
        raise PlugcalError("the response is constant: nothing to analyse")
    # statsmodels' default solver: beta = pinv(X) y, (X'X)^-1 = pinv(X) pinv(X)'
    solved = OLS(y, X).fit()
    return OLSFit.from_solution(X, y, terms, solved.params, solved.normalized_cov_params)


def pure_error(points, y) -> tuple[float, int, int]:
    """Pure-error SS and df from replicated design points.

    Parameters
    ----------
    points : array, shape (n, k)
        Factor settings; rows equal to 1e-9 are replicates.
    y : array, shape (n,)

    Returns
    -------
    (ss_pe, df_pe, n_distinct)
    """
    pts = np.round(np.asarray(points, float), 9)
    y = np.asarray(y, float)
    _, inverse = np.unique(pts, axis=0, return_inverse=True)
    inverse = np.asarray(inverse).ravel()
    ss, df = 0.0, 0
    for g in np.unique(inverse):
        yy = y[inverse == g]
        ss += float(np.sum((yy - yy.mean()) ** 2))
        df += len(yy) - 1
    return ss, df, int(len(np.unique(inverse)))


def vif(X: np.ndarray) -> np.ndarray:
    """Variance inflation factors [-] of the non-intercept columns 1..p-1 of X.

    VIF_j = 1/(1 - R_j^2), R_j^2 from regressing column j on the other columns (intercept
    included): :func:`statsmodels.stats.outliers_influence.variance_inflation_factor`.
    """
    from statsmodels.stats.outliers_influence import variance_inflation_factor

    X = np.asarray(X, float)
    return np.array([variance_inflation_factor(X, j) for j in range(1, X.shape[1])])
