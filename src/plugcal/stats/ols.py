"""Ordinary least squares on an explicit design matrix (numpy), with the extras DOE needs.

statsmodels' formula layer is bypassed on purpose: the design matrix is built column by
column (so a squared term can never silently vanish, see statsmodels/patsy ``A**2``
pitfalls) and every quantity Minitab / Design-Expert print - partial SS, PRESS, leverage,
pure error - is computed here from the same matrices.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import PlugcalError


@dataclass
class OLSFit:
    """Result of :func:`fit_ols`.

    Attributes
    ----------
    terms : list of str
        Column labels of the design matrix (first is usually the intercept).
    beta : ndarray
        Least-squares coefficients.
    fitted, resid : ndarray
    n, p, df_resid : int
    sse, mse, sst : float
        Residual SS, residual mean square (nan if df_resid = 0), corrected total SS.
    cov_unscaled : ndarray
        (X'X)^-1.
    leverage : ndarray
        Hat-matrix diagonal h_ii.
    """

    X: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    terms: list[str]
    beta: np.ndarray
    fitted: np.ndarray = field(repr=False)
    resid: np.ndarray = field(repr=False)
    n: int
    p: int
    df_resid: int
    sse: float
    mse: float
    sst: float
    cov_unscaled: np.ndarray = field(repr=False)
    leverage: np.ndarray = field(repr=False)

    @property
    def se(self) -> np.ndarray:
        """Standard errors of the coefficients, sqrt(MSE * diag((X'X)^-1))."""
        return np.sqrt(self.mse * np.diag(self.cov_unscaled))

    def partial_ss(self, j: int) -> float:
        """Type III (partial) SS of the single column j: beta_j^2 / [(X'X)^-1]_jj."""
        return float(self.beta[j] ** 2 / self.cov_unscaled[j, j])

    @property
    def press(self) -> float:
        """PRESS = sum (e_i / (1 - h_ii))^2; inf if some h_ii = 1 (a point fitted exactly)."""
        one_minus_h = 1.0 - self.leverage
        if np.any(one_minus_h < 1e-10):
            return float("inf")
        return float(np.sum((self.resid / one_minus_h) ** 2))

    def x0_variance(self, x0: np.ndarray) -> float:
        """x0' (X'X)^-1 x0 for a model row x0."""
        x0 = np.asarray(x0, float)
        return float(x0 @ self.cov_unscaled @ x0)

    @classmethod
    def from_solution(cls, X, y, terms: Sequence[str], beta, cov_unscaled) -> "OLSFit":
        """The fit with the given coefficients and (X'X)^-1, every other field derived.

        :func:`fit_ols` solves for ``beta`` and ``cov_unscaled`` and ends here;
        :meth:`~plugcal.stats.quadratic.QuadraticResult.from_dict` rebuilds a stored model
        here from them, with the same arithmetic, so that a loaded model predicts to the
        last digit as the fitted one did, without fitting again.
        """
        X = np.asarray(X, float)
        y = np.asarray(y, float)
        beta = np.asarray(beta, float)
        cov = np.asarray(cov_unscaled, float)
        n, p = X.shape
        sst = float(np.sum((y - y.mean()) ** 2))
        fitted = X @ beta
        resid = y - fitted
        sse = float(resid @ resid)
        df_resid = n - p
        mse = sse / df_resid
        leverage = np.einsum("ij,jk,ik->i", X, cov, X)
        return cls(
            X=X, y=y, terms=list(terms), beta=beta, fitted=fitted, resid=resid, n=n, p=p,
            df_resid=df_resid, sse=sse, mse=mse, sst=sst, cov_unscaled=cov, leverage=leverage,
        )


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
    sst = float(np.sum((y - y.mean()) ** 2))
    if sst <= 0.0:
        raise PlugcalError("the response is constant: nothing to analyse")
    cov = np.linalg.inv(X.T @ X)
    beta = cov @ (X.T @ y)
    return OLSFit.from_solution(X, y, terms, beta, cov)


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
    """Variance inflation factors of the non-intercept columns 1..p-1 of X.

    VIF_j = 1/(1 - R_j^2), R_j^2 from regressing column j on the other columns
    (intercept included), i.e. the diagonal of the inverse correlation matrix.
    """
    Z = np.asarray(X, float)[:, 1:]
    Zc = Z - Z.mean(axis=0)
    norms = np.sqrt(np.sum(Zc**2, axis=0))
    R = (Zc.T @ Zc) / np.outer(norms, norms)
    return np.diag(np.linalg.inv(R))
