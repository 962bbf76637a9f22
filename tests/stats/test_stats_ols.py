"""The least-squares core (:mod:`plugcal.stats.ols`) against statsmodels and against the
normal equations it replaced, on Myers & Montgomery's Example 7.5 Box-Behnken (the published
ANOVA is checked in test_stats_quadratic.py) and Montgomery & Runger's Example 14-8.

What is still written by hand is checked against what statsmodels gives for it: the partial
SS of a column against the Wald F of ``results.f_test``, the leverages and PRESS against
``get_influence()`` of a fresh fit. What statsmodels computes now (coefficients, SE, MSE,
R^2, adjusted R^2, the intervals at a point, VIF) is checked against the closed forms that
computed them before, to 1e-12 relative: the published numbers did not move.
"""

import numpy as np
import pytest
import statsmodels.api as sm
from scipy import stats

from plugcal.doe import FactorLevels
from plugcal.stats.ols import fit_ols, vif
from plugcal.stats.quadratic import fit_quadratic, model_matrix
from plugcal.stats.screening import screening_anova

VISC_LEVELS = FactorLevels(("A", "B", "C"), (150.0, 5.0, 15.0), (200.0, 10.0, 25.0))


@pytest.fixture(scope="module")
def visc(viscosity_bbd):
    return fit_quadratic(viscosity_bbd, ["A", "B", "C"], "viscosity", levels=VISC_LEVELS, data_units="coded")


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def test_partial_ss_is_mse_times_the_wald_f_of_one_coefficient(visc):
    fit = visc.fit
    for j in range(1, fit.p):
        wald = fit.results.f_test(np.eye(fit.p)[j])
        assert fit.partial_ss(j) == pytest.approx(float(wald.fvalue) * fit.mse, rel=1e-12), fit.terms[j]
        row = visc.anova.set_index("Source").loc[fit.terms[j]]
        assert row["p-value"] == pytest.approx(float(wald.pvalue), rel=1e-10), fit.terms[j]


def test_leverage_and_press_against_get_influence(visc, viscosity_bbd):
    fresh = sm.OLS(viscosity_bbd["viscosity"].to_numpy(float), visc.fit.X).fit().get_influence()
    assert rel(visc.fit.leverage, fresh.hat_matrix_diag) < 1e-12
    press = float(np.sum(fresh.resid_press ** 2))
    assert visc.fit.press == pytest.approx(press, rel=1e-12)
    assert visc.fit_statistics["PRESS"] == pytest.approx(press, rel=1e-12)


def test_the_statsmodels_fit_equals_the_normal_equations(visc, viscosity_bbd):
    """The solver that wrote the published files: b = (X'X)^-1 X'y and the closed forms."""
    X, y = visc.fit.X, viscosity_bbd["viscosity"].to_numpy(float)
    n, p = X.shape
    cov = np.linalg.inv(X.T @ X)
    beta = cov @ (X.T @ y)
    resid = y - X @ beta
    mse = resid @ resid / (n - p)
    sst = np.sum((y - y.mean()) ** 2)
    assert rel(visc.fit.beta, beta) < 1e-12 and rel(visc.fit.cov_unscaled[np.abs(cov) > 1e-12], cov[np.abs(cov) > 1e-12]) < 1e-12
    assert visc.fit.mse == pytest.approx(mse, rel=1e-12) and visc.fit.sst == pytest.approx(sst, rel=1e-12)
    assert rel(visc.fit.se, np.sqrt(mse * np.diag(cov))) < 1e-12
    fs = visc.fit_statistics
    assert fs["R-squared"] == pytest.approx(1 - (n - p) * mse / sst, rel=1e-12)
    assert fs["Adjusted R-squared"] == pytest.approx(1 - mse / (sst / (n - 1)), rel=1e-12)
    a = visc.anova.set_index("Source").loc["Model"]
    assert a["Sum of Squares"] == pytest.approx(sst - (n - p) * mse, rel=1e-12)
    assert a["F-value"] == pytest.approx((sst - (n - p) * mse) / (p - 1) / mse, rel=1e-12)
    t = stats.t.ppf(0.975, n - p)
    coef = visc.coefficients
    assert rel(coef["95% CI Low"], beta - t * np.sqrt(mse * np.diag(cov))) < 1e-12
    assert rel(coef["95% CI High"], beta + t * np.sqrt(mse * np.diag(cov))) < 1e-12


@pytest.mark.parametrize("n_future", [1, 3])
def test_the_point_prediction_equals_the_closed_form(visc, n_future):
    """Design-Expert's point prediction: CI mean +- t sqrt(MSE x0'(X'X)^-1 x0) and PI
    mean +- t sqrt(MSE (1/m + x0'(X'X)^-1 x0)) for the mean of m new runs."""
    x = np.array([0.3, -0.7, 0.5])
    x0 = model_matrix(x, visc.exponents)[0]
    fit = visc.fit
    v = x0 @ fit.cov_unscaled @ x0
    t = stats.t.ppf(0.975, fit.df_resid)
    got = visc.prediction(x, n_future=n_future)
    mean = x0 @ fit.beta
    se_mean, se_pred = np.sqrt(fit.mse * v), np.sqrt(fit.mse * (1 / n_future + v))
    assert got["mean"] == pytest.approx(mean, rel=1e-12) and got["df"] == 5 and got["n_future"] == n_future
    assert (got["se_mean"], got["se_pred"]) == pytest.approx((se_mean, se_pred), rel=1e-12)
    assert (got["ci_low"], got["ci_high"]) == pytest.approx((mean - t * se_mean, mean + t * se_mean), rel=1e-12)
    assert (got["pi_low"], got["pi_high"]) == pytest.approx((mean - t * se_pred, mean + t * se_pred), rel=1e-12)
    # at a design point the variance of the mean is MSE h_ii
    at_run = visc.prediction(visc.data_coded[0])
    assert at_run["se_mean"] ** 2 == pytest.approx(fit.mse * fit.leverage[0], rel=1e-12)


def test_vif_is_the_diagonal_of_the_inverse_correlation_matrix(visc, injection_molding):
    def by_correlation(X):
        Z = X[:, 1:] - X[:, 1:].mean(axis=0)
        R = (Z.T @ Z) / np.outer(np.linalg.norm(Z, axis=0), np.linalg.norm(Z, axis=0))
        return np.diag(np.linalg.inv(R))

    assert rel(vif(visc.fit.X), by_correlation(visc.fit.X)) < 1e-12
    # in the 15-run Box-Behnken the linear and interaction columns are orthogonal to all others
    # (VIF 1); each square column is 1 in 8 runs, two of them share 4, so their correlation is
    # (4/15 - (8/15)^2) / (8/15 - (8/15)^2) = -1/14 and the VIF (1 + r) / ((1 - r)(1 + 2r)) = 91/90
    got = visc.coefficients["VIF"].to_numpy()[1:]
    assert rel(got, [1.0] * 6 + [91 / 90] * 3) < 1e-12
    r = screening_anova(injection_molding, list("ABCDEF"), "shrinkage")
    assert np.allclose(r.coefficients["VIF"].to_numpy()[1:], 1.0, rtol=1e-12)    # orthogonal


def test_a_model_rebuilt_from_its_solution_gives_statsmodels_numbers(visc):
    """from_solution builds statsmodels' results from b and (X'X)^-1 alone: the same SE,
    t, p and intervals as a fresh sm.OLS fit."""
    fresh = sm.OLS(visc.fit.y, visc.fit.X).fit()
    res = visc.fit.results
    assert rel(res.bse, fresh.bse) < 1e-12 and rel(res.pvalues, fresh.pvalues) < 1e-10
    assert res.rsquared_adj == pytest.approx(fresh.rsquared_adj, rel=1e-12)
    again = fit_ols(visc.fit.X, visc.fit.y, visc.fit.terms)
    assert np.array_equal(again.beta, visc.fit.beta) and np.array_equal(again.leverage, visc.fit.leverage)
