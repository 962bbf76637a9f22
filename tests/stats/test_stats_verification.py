"""Verification statistics against closed-form formulas, scipy, statsmodels and published
worked examples (Minitab's one-sample equivalence test, Chow, Shao & Wang's sample size)."""

import math

import numpy as np
import pytest
from scipy import stats

from plugcal.errors import PlugcalError
from plugcal.stats.verification import (
    equivalence_test, independent_ttest, one_sample_ttest, p_value_for_sd, prediction_interval_of_mean,
    relative_error_percent, sd_for_p_value, tost_power, verification_power,
)


def test_relative_error_eq1():
    assert relative_error_percent(4.633, 4.72) == pytest.approx(abs(4.633 - 4.72) / 4.633 * 100)
    assert round(relative_error_percent(4.633, 4.72), 2) == 1.88
    with pytest.raises(PlugcalError):
        relative_error_percent(0.0, 1.0)


def test_one_sample_closed_form():
    x = np.array([4.61, 4.70, 4.85])
    r = one_sample_ttest(x, 4.633)
    m, s, n = x.mean(), x.std(ddof=1), 3
    # SPSS's fields by their closed forms (the test is statsmodels' DescrStatsW.ttest_mean)
    t = (m - 4.633) / (s / math.sqrt(n))
    assert r.t == pytest.approx(t, rel=1e-12) and r.df == 2 and r.se_mean == pytest.approx(s / math.sqrt(n), rel=1e-12)
    assert r.sig_two_tailed == pytest.approx(2 * stats.t.sf(abs(t), 2), rel=1e-12)
    q = stats.t.ppf(0.975, 2)
    ci = (m - 4.633 - q * s / math.sqrt(3), m - 4.633 + q * s / math.sqrt(3))
    assert (r.ci_low, r.ci_high) == pytest.approx(ci, rel=1e-12)
    ref = stats.ttest_1samp(x, 4.633)
    assert r.t == pytest.approx(ref.statistic) and r.sig_two_tailed == pytest.approx(ref.pvalue)
    with pytest.raises(PlugcalError):
        one_sample_ttest([4.7, 4.7, 4.7], 4.633)
    with pytest.raises(PlugcalError):
        one_sample_ttest([4.7], 4.633)


def test_independent_pooled_welch_levene():
    a = np.array([4.61, 4.70, 4.85])
    b = np.array([4.5, 4.7, 4.6, 4.9, 4.4, 4.65, 4.8, 4.55, 4.7, 4.63])
    r = independent_ttest(a, b)
    # the rows are statsmodels' CompareMeans: against scipy and the closed forms
    pooled = stats.ttest_ind(a, b, equal_var=True)
    welch = stats.ttest_ind(a, b, equal_var=False)
    assert r.equal_variances_assumed.t == pytest.approx(pooled.statistic, rel=1e-12)
    assert r.equal_variances_assumed.sig_two_tailed == pytest.approx(pooled.pvalue, rel=1e-12)
    assert r.equal_variances_assumed.df == 11
    sp2 = (2 * a.var(ddof=1) + 9 * b.var(ddof=1)) / 11
    se_p = math.sqrt(sp2 * (1 / 3 + 1 / 10))
    d, q = a.mean() - b.mean(), stats.t.ppf(0.975, 11)
    assert r.equal_variances_assumed.se_difference == pytest.approx(se_p, rel=1e-12)
    assert (r.equal_variances_assumed.ci_low, r.equal_variances_assumed.ci_high) == pytest.approx((d - q * se_p, d + q * se_p), rel=1e-12)
    assert r.equal_variances_not_assumed.t == pytest.approx(welch.statistic, rel=1e-12)
    assert r.equal_variances_not_assumed.sig_two_tailed == pytest.approx(welch.pvalue, rel=1e-12)
    v1, v2 = a.var(ddof=1) / 3, b.var(ddof=1) / 10
    assert r.equal_variances_not_assumed.df == pytest.approx((v1 + v2) ** 2 / (v1**2 / 2 + v2**2 / 9), rel=1e-12)
    assert r.equal_variances_not_assumed.se_difference == pytest.approx(math.sqrt(v1 + v2), rel=1e-12)
    # Levene on deviations from the mean = one-way ANOVA of |x - mean|
    za, zb = np.abs(a - a.mean()), np.abs(b - b.mean())
    assert r.levene_f == pytest.approx(stats.f_oneway(za, zb).statistic)


def test_sd_for_p_inverts_p_for_sd():
    s = sd_for_p_value(4.72, 4.633, 3, 0.799)
    assert p_value_for_sd(4.72, 4.633, 3, s) == pytest.approx(0.799)
    assert s == pytest.approx(0.519, abs=5e-4)


# ---------------------------------------------------------------- issue 22: TOST, power, PI
def _sample_with(mean, sd, n, seed=0):
    """n values with exactly this mean and sample SD (ddof = 1)."""
    z = np.random.default_rng(seed).normal(size=n)
    return mean + sd * (z - z.mean()) / z.std(ddof=1)


@pytest.mark.parametrize("case", [
    # Minitab 'One-Sample Equivalence Test' output, as printed in the TOSTER validation file
    # (Lakens, TOSTValidation.Rmd, examples 3.1 and 3.2): N = 100, Target 0; here shifted by a
    # reference R so that the relative margin 0.05 is the printed interval (t is shift-invariant).
    dict(mean=-0.3, sd=1.0, bound=0.5, t_lower=2.0, p_lower=0.024, t_upper=-8.0, p_upper=0.000,
         ci=(-0.46604, None), equivalent=True),
    dict(mean=1.0, sd=1.2, bound=0.8, t_lower=15.0, p_lower=0.000, t_upper=1.6667, p_upper=0.951,
         ci=(None, 1.1992), equivalent=False),
])
def test_tost_reproduces_minitabs_one_sample_equivalence_examples(case):
    ref = case["bound"] / 0.05  # the reference R with R * 0.05 = the printed bound
    x = ref + _sample_with(case["mean"], case["sd"], 100)
    e = equivalence_test(x, ref, margin=0.05, alpha=0.05)
    assert (e.low - ref, e.high - ref) == pytest.approx((-case["bound"], case["bound"]))
    assert e.df == 99
    assert e.t_lower == pytest.approx(case["t_lower"], abs=5e-5)
    assert e.t_upper == pytest.approx(case["t_upper"], abs=5e-5)
    assert round(e.p_lower, 3) == case["p_lower"] and round(e.p_upper, 3) == case["p_upper"]
    assert e.p_value == max(e.p_lower, e.p_upper) and e.equivalent is case["equivalent"]
    # Minitab's CI for equivalence is the 90 % CI of the difference, extended to include 0
    lo, hi = case["ci"]
    if lo is not None:
        assert round(e.ci_low - ref, 5) == lo
    if hi is not None:
        assert round(e.ci_high - ref, 4) == hi


def test_tost_is_the_90_percent_ci_inside_the_bounds_and_refuses_bad_input():
    x = [4.959172354617196, 4.480640049332747, 4.420114625392722]  # reports/results/ttest.json
    e = equivalence_test(x, 4.633, 0.05)
    q = stats.t.ppf(0.95, 2)
    m, se = np.mean(x), np.std(x, ddof=1) / math.sqrt(3)
    assert (e.ci_low, e.ci_high) == pytest.approx((m - q * se, m + q * se))
    assert e.equivalent == (e.low < e.ci_low and e.ci_high < e.high) is False
    # the number: at +-2 % the equivalence p is 0.34
    assert round(equivalence_test(x, 4.633, 0.02).p_value, 2) == 0.34
    with pytest.raises(PlugcalError):
        equivalence_test(x, 4.633, 0.0)
    with pytest.raises(PlugcalError):
        equivalence_test([4.6, 4.6, 4.6], 4.633)


def test_tost_power_against_chow_shao_wang_and_simulation():
    # Chow, Shao & Wang (2008), Sample Size Calculation in Clinical Research, Example 3.1.4:
    # one-sample equivalence, alpha 0.05, power 0.8, sigma 0.1, margin 0.05, true difference 0:
    # n = 35 by their normal-approximation formula n = (z_a + z_{b/2})^2 sigma^2 / delta^2.
    z = stats.norm.ppf
    assert math.ceil((z(0.95) + z(0.9)) ** 2 * (0.1 / 0.05) ** 2) == 35
    # the exact (t-based) power crosses 0.8 one specimen later: 36
    assert tost_power(0.0, 0.1, 35, 0.05) < 0.8 < tost_power(0.0, 0.1, 36, 0.05)
    # statsmodels' one-sided t power gives the approximation P1 + P2 - 1
    from statsmodels.stats.power import TTestPower
    one_sided = TTestPower().power(effect_size=0.5, nobs=36, alpha=0.05, alternative="larger")
    assert tost_power(0.0, 0.1, 36, 0.05) == pytest.approx(2 * one_sided - 1, abs=1e-6)
    # Monte Carlo at a small n with a true offset, where the approximation is poor
    rng = np.random.default_rng(1)
    n, sd, margin, offset, sims = 8, 1.0, 0.9, 0.2, 40000
    x = rng.normal(offset, sd, (sims, n))
    half = stats.t.ppf(0.95, n - 1) * x.std(axis=1, ddof=1) / math.sqrt(n)
    hit = ((x.mean(axis=1) - half > -margin) & (x.mean(axis=1) + half < margin)).mean()
    assert tost_power(offset, sd, n, margin) == pytest.approx(hit, abs=4 * math.sqrt(hit * (1 - hit) / sims))


def test_verification_power_and_the_prediction_interval():
    x = [4.959172354617196, 4.480640049332747, 4.420114625392722]
    p = verification_power(x, 4.633, 0.05)
    sd = np.std(x, ddof=1)
    # the t-test's power from the noncentral t directly: P(|T| > t*) with ncp = delta sqrt(n) / sd
    ncp, tq = 0.05 * 4.633 * math.sqrt(3) / sd, stats.t.ppf(0.975, 2)
    assert p.ttest_power == pytest.approx(stats.nct.sf(tq, 2, ncp) + stats.nct.cdf(-tq, 2, ncp), rel=1e-6)
    assert p.margin == pytest.approx(0.23165) and p.sd == pytest.approx(sd)
    assert p.tost_power == pytest.approx(tost_power(0.0, sd, 3, 0.23165))
    assert tost_power(0.0, sd, p.n_for_tost_power_80 - 1, 0.23165) < 0.8 <= tost_power(0.0, sd, p.n_for_tost_power_80, 0.23165)
    # the PI (statsmodels' observation interval of the intercept-only OLS) in closed form,
    # Hahn & Meeker's t s sqrt(1/n + 1/m): one new specimen, then the mean of m = n new
    m = np.mean(x)
    pi = prediction_interval_of_mean(x, n_new=1)
    assert (pi["low"], pi["high"]) == pytest.approx((m - tq * sd * math.sqrt(4 / 3), m + tq * sd * math.sqrt(4 / 3)), rel=1e-12)
    pm = prediction_interval_of_mean(x)
    assert pm["n_new"] == 3 and pm["high"] - pm["mean"] == pytest.approx(tq * sd * math.sqrt(2 / 3), rel=1e-12)
    assert pm["mean"] - pm["low"] == pytest.approx(tq * sd * math.sqrt(2 / 3), rel=1e-12)


def test_the_welch_row_against_statsmodels():
    from statsmodels.stats.weightstats import ttest_ind

    a = np.array([4.61, 4.70, 4.85])
    b = np.array([4.5, 4.7, 4.6, 4.9, 4.4, 4.65, 4.8, 4.55, 4.7, 4.63])
    t, p, df = ttest_ind(a, b, usevar="unequal")
    w = independent_ttest(a, b).equal_variances_not_assumed
    assert (w.t, w.sig_two_tailed, w.df) == pytest.approx((t, p, df))
