"""Verification statistics: relative error (paper Eq. 1), SPSS-style t-tests, and what they
can show: a TOST equivalence test, the power of both tests, a prediction interval.

SPSS One-Sample T Test: t = (mean - mu0)/(s/sqrt(n)), df = n-1, Sig. (2-tailed), Mean
Difference and the CI *of the difference*. SPSS Independent-Samples T Test: Levene's test
on absolute deviations from the group **mean** (SPSS T-TEST; scipy's default is the
median), then the "Equal variances assumed" (pooled) and "not assumed" (Welch) rows.
The tests are statsmodels' (``DescrStatsW.ttest_mean``, ``CompareMeans.ttest_ind``, the TOST
``DescrStatsW.ttost_mean``, ``statsmodels.stats.power.TTestPower``), Levene's is scipy's;
written here are only the SPSS layout and the exact TOST power (Owen 1965), which
statsmodels does not give.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

# Eq. (1) is defined with the best-step rule it serves first (doe sits below stats)
from ..doe.ascent import relative_error_percent
from ..errors import PlugcalError
from ..summary import text_summary


def _sample(values, what: str, min_n: int = 2) -> np.ndarray:
    x = np.asarray(values, float).ravel()
    if len(x) < min_n:
        raise PlugcalError(f"{what}: at least {min_n} values are needed, got {len(x)}")
    if not np.all(np.isfinite(x)):
        raise PlugcalError(f"{what}: missing or non-finite value")
    return x


class _Flat:
    """``to_dict`` / ``from_dict`` for a dataclass of plain fields (the JSON of ttest.json)."""

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: Mapping):
        """Rebuild the object from :meth:`to_dict` output (its part of ``results/verify/ttest.json``)."""
        return cls(**{f.name: d[f.name] for f in fields(cls)})


@dataclass
class OneSampleTTest(_Flat):
    """SPSS "One-Sample Test" table (plus the "One-Sample Statistics" line).

    Attributes
    ----------
    n, mean, std, se_mean : sample statistics (std with ddof = 1)
    test_value : float
        mu0, the physical reference.
    t, df, sig_two_tailed : float, int, float
    mean_difference : float
    ci_low, ci_high : float
        CI of the difference at ``confidence``.
    confidence : float
    relative_error_percent : float
        Eq. (1) with F_S = the sample mean.
    """

    n: int
    mean: float
    std: float
    se_mean: float
    test_value: float
    t: float
    df: int
    sig_two_tailed: float
    mean_difference: float
    ci_low: float
    ci_high: float
    confidence: float
    relative_error_percent: float

    def summary(self) -> str:
        """The test as text, in SPSS's One-Sample Statistics and One-Sample Test fields."""
        items = {f.name: getattr(self, f.name) for f in fields(self)}
        return text_summary(f"One-sample t-test against {self.test_value:g}", items)


def one_sample_ttest(values: Sequence[float], test_value: float, confidence: float = 0.95) -> OneSampleTTest:
    """One-sample t-test of replicate simulations against a reference value, SPSS fields
    (statsmodels ``DescrStatsW.ttest_mean`` and ``tconfint_mean``).

    Raises
    ------
    PlugcalError
        Fewer than 2 values, non-finite values, or zero spread (t undefined).
    """
    from statsmodels.stats.weightstats import DescrStatsW

    x = _sample(values, "one-sample t-test")
    m, s = float(x.mean()), float(x.std(ddof=1))
    if s == 0.0:
        raise PlugcalError("one-sample t-test: the replicates are identical (zero standard deviation)")
    d = DescrStatsW(x)
    t, p, df = d.ttest_mean(float(test_value))
    # SPSS gives the CI of the difference mean - test value, not of the mean
    lo, hi = d.tconfint_mean(alpha=1.0 - confidence)
    return OneSampleTTest(
        n=len(x), mean=m, std=s, se_mean=float(d.std_mean), test_value=float(test_value), t=float(t), df=int(df),
        sig_two_tailed=float(p), mean_difference=m - float(test_value), ci_low=float(lo) - float(test_value),
        ci_high=float(hi) - float(test_value), confidence=float(confidence),
        relative_error_percent=relative_error_percent(test_value, m),
    )


@dataclass
class TTestRow:
    """One row of SPSS's "t-test for Equality of Means"."""

    label: str
    t: float
    df: float
    sig_two_tailed: float
    mean_difference: float
    se_difference: float
    ci_low: float
    ci_high: float


@dataclass
class IndependentTTest:
    """SPSS "Independent Samples Test": Levene (mean-centred) + pooled and Welch rows.

    Attributes
    ----------
    n1, mean1, std1, n2, mean2, std2 : group statistics (group 1 = simulations)
    levene_f, levene_sig : float
    equal_variances_assumed, equal_variances_not_assumed : TTestRow
    confidence : float
    relative_error_percent : float
        Eq. (1) with F_P = mean2 (physical), F_S = mean1.
    """

    n1: int
    mean1: float
    std1: float
    n2: int
    mean2: float
    std2: float
    levene_f: float
    levene_sig: float
    equal_variances_assumed: TTestRow
    equal_variances_not_assumed: TTestRow
    confidence: float
    relative_error_percent: float

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: Mapping) -> "IndependentTTest":
        """Rebuild the test from :meth:`to_dict` output (``independent`` of ``ttest.json``)."""
        rows = {"equal_variances_assumed", "equal_variances_not_assumed"}
        return cls(**{f.name: TTestRow(**d[f.name]) if f.name in rows else d[f.name] for f in fields(cls)})

    def summary(self) -> str:
        """The test as text: group statistics, Levene's test and SPSS's two t-test rows."""
        items = {f.name: getattr(self, f.name) for f in fields(self) if not isinstance(getattr(self, f.name), TTestRow)}
        rows = pd.DataFrame([asdict(self.equal_variances_assumed), asdict(self.equal_variances_not_assumed)])
        return text_summary("Independent-samples t-test (simulations vs physical)", items,
                            [("t-test for Equality of Means", rows)])


def independent_ttest(sim: Sequence[float], phys: Sequence[float], confidence: float = 0.95) -> IndependentTTest:
    """Independent-samples t-test of simulations (group 1) vs physical replicates (group 2):
    Levene's test (scipy, mean-centred) and statsmodels ``CompareMeans.ttest_ind`` pooled and
    Welch, with ``tconfint_diff`` for the CIs of the difference [N]."""
    from statsmodels.stats.weightstats import CompareMeans

    a = _sample(sim, "independent t-test (simulations)")
    b = _sample(phys, "independent t-test (physical replicates)")
    if a.var(ddof=1) == 0.0 and b.var(ddof=1) == 0.0:
        raise PlugcalError("independent t-test: both groups have zero spread")
    lev = stats.levene(a, b, center="mean")
    cm = CompareMeans.from_data(a, b)
    m1, m2 = float(a.mean()), float(b.mean())

    def row(label, usevar, se):
        # usevar "pooled": SPSS's "Equal variances assumed"; "unequal": Welch-Satterthwaite df
        t, p, df = cm.ttest_ind(usevar=usevar)
        lo, hi = cm.tconfint_diff(alpha=1.0 - confidence, usevar=usevar)
        return TTestRow(label, float(t), float(df), float(p), m1 - m2, float(se), float(lo), float(hi))

    return IndependentTTest(
        n1=len(a), mean1=m1, std1=float(a.std(ddof=1)), n2=len(b), mean2=m2, std2=float(b.std(ddof=1)),
        levene_f=float(lev.statistic), levene_sig=float(lev.pvalue),
        equal_variances_assumed=row("Equal variances assumed", "pooled", cm.std_meandiff_pooledvar),
        equal_variances_not_assumed=row("Equal variances not assumed", "unequal", cm.std_meandiff_separatevar),
        confidence=float(confidence), relative_error_percent=relative_error_percent(m2, m1),
    )


def sd_for_p_value(mean: float, test_value: float, n: int, p_value: float) -> float:
    """Sample standard deviation s for which a one-sample test of ``mean`` vs ``test_value``
    with ``n`` values gives two-tailed ``p_value`` (used to audit a published P).

    s = |mean - mu0| * sqrt(n) / t*, with t* = t_{n-1} quantile at 1 - p/2.
    """
    if not 0.0 < p_value < 1.0:
        raise PlugcalError(f"p-value must be in (0, 1), got {p_value}")
    t_star = stats.t.isf(p_value / 2, n - 1)
    return float(abs(mean - test_value) * np.sqrt(n) / t_star)


def p_value_for_sd(mean: float, test_value: float, n: int, sd: float) -> float:
    """Two-tailed one-sample p-value for a sample of size n with this mean and SD."""
    t = (mean - test_value) / (sd / np.sqrt(n))
    return float(2 * stats.t.sf(abs(t), n - 1))


# ---------------------------------------------------------------- equivalence, power, prediction
@dataclass
class EquivalenceTest(_Flat):
    """TOST equivalence test of the replicates' mean against a reference (Schuirmann 1987).

    H0: mean <= low or mean >= high; H1: low < mean < high, with
    low, high = reference * (1 -/+ margin). Equivalence is shown at level ``alpha`` when both
    one-sided tests reject, i.e. when the (1 - 2 alpha) CI of the mean lies inside (low, high).
    Computed with :meth:`statsmodels.stats.weightstats.DescrStatsW.ttost_mean`.

    Attributes
    ----------
    reference : float
        Value the mean is tested against [N].
    margin : float
        Relative equivalence margin (0.05 = +-5 % of ``reference``) [-].
    low, high : float
        Equivalence bounds of the mean [N].
    n, df : int
        Replicates and degrees of freedom (n - 1).
    mean : float
        Sample mean [N].
    t_lower, p_lower : float
        One-sided test of H0: mean <= low (t [-], p [-]).
    t_upper, p_upper : float
        One-sided test of H0: mean >= high.
    p_value : float
        max(p_lower, p_upper), the TOST p-value [-].
    ci_low, ci_high : float
        (1 - 2 alpha) CI of the mean [N].
    alpha : float
    equivalent : bool
        p_value < alpha.
    """

    reference: float
    margin: float
    low: float
    high: float
    n: int
    df: int
    mean: float
    t_lower: float
    p_lower: float
    t_upper: float
    p_upper: float
    p_value: float
    ci_low: float
    ci_high: float
    alpha: float
    equivalent: bool


def equivalence_test(values: Sequence[float], reference: float, margin: float = 0.05,
                     alpha: float = 0.05) -> EquivalenceTest:
    """TOST of the mean of ``values`` [N] against ``reference`` [N] at +-``margin`` (relative).

    Raises
    ------
    PlugcalError
        Fewer than 2 values, non-finite values, zero spread, or a margin not in (0, 1).
    """
    from statsmodels.stats.weightstats import DescrStatsW

    x = _sample(values, "equivalence test")
    if not 0.0 < margin < 1.0:
        raise PlugcalError(f"equivalence test: the margin must be in (0, 1), got {margin}")
    if float(x.std(ddof=1)) == 0.0:
        raise PlugcalError("equivalence test: the replicates are identical (zero standard deviation)")
    low, high = float(reference) * (1.0 - margin), float(reference) * (1.0 + margin)
    lo, hi = sorted((low, high))
    d = DescrStatsW(x)
    p, (t1, p1, df1), (t2, p2, _) = d.ttost_mean(lo, hi)
    ci_low, ci_high = d.tconfint_mean(alpha=2.0 * alpha)
    return EquivalenceTest(reference=float(reference), margin=float(margin), low=lo, high=hi, n=len(x),
                           df=int(df1), mean=float(x.mean()), t_lower=float(t1), p_lower=float(p1),
                           t_upper=float(t2), p_upper=float(p2), p_value=float(p), ci_low=float(ci_low),
                           ci_high=float(ci_high), alpha=float(alpha), equivalent=bool(p < alpha))


def tost_power(difference: float, sd: float, n: int, margin: float, alpha: float = 0.05) -> float:
    """Exact power of the one-sample TOST: the probability [-] that n replicates with true mean
    difference ``difference`` [N] and SD ``sd`` [N] show equivalence within +-``margin`` [N].

    P = E_s[ Phi((margin - difference - t s/sqrt(n)) / (sd/sqrt(n)))
             - Phi((-margin - difference + t s/sqrt(n)) / (sd/sqrt(n))) ]^+,
    t = t(1 - alpha, n - 1), integrated over the distribution of the sample SD s
    ((n - 1) s^2 / sd^2 ~ chi^2(n - 1)); Owen's (1965) formulation. Cross-checked in the tests
    against the approximation P1 + P2 - 1 from :class:`statsmodels.stats.power.TTestPower`.
    """
    from scipy import integrate

    df = n - 1
    if df < 1 or sd <= 0 or margin <= 0:
        raise PlugcalError("TOST power: needs n >= 2, sd > 0 and margin > 0")
    tq = stats.t.ppf(1.0 - alpha, df)
    se = sd / np.sqrt(n)

    def integrand(q):  # q = chi^2(df) variate; s = sd sqrt(q/df)
        half = margin - tq * sd * np.sqrt(q / df) / np.sqrt(n)
        if half <= 0:
            return 0.0
        inside = stats.norm.cdf((half - difference) / se) - stats.norm.cdf((-half - difference) / se)
        return inside * stats.chi2.pdf(q, df)

    q_max = df * (margin * np.sqrt(n) / (tq * sd)) ** 2  # beyond it the acceptance region is empty
    value, _ = integrate.quad(integrand, 0.0, q_max, limit=200)
    return float(min(max(value, 0.0), 1.0))


@dataclass
class VerificationPower(_Flat):
    """Power of the verification's two tests at the observed SD.

    Attributes
    ----------
    n : int
        Replicates.
    sd : float
        SD assumed for the replicates: the sample SD [N].
    margin : float
        The difference of interest, the equivalence margin in newtons [N].
    alpha : float
    ttest_power : float
        Probability that the two-sided one-sample t-test rejects equality when the true mean is
        ``margin`` away from the reference (``statsmodels.stats.power.TTestPower``) [-].
    tost_power : float
        Probability that the TOST shows equivalence when the true mean equals the reference
        (:func:`tost_power`) [-].
    n_for_tost_power_80 : int or None
        Replicates needed for 80 % TOST power at this SD (None beyond 1000).
    """

    n: int
    sd: float
    margin: float
    alpha: float
    ttest_power: float
    tost_power: float
    n_for_tost_power_80: int | None


def verification_power(values: Sequence[float], reference: float, margin: float = 0.05,
                       alpha: float = 0.05) -> VerificationPower:
    """Power of the t-test and of the TOST for the replicates ``values`` [N] (SD = sample SD)."""
    from statsmodels.stats.power import TTestPower

    x = _sample(values, "verification power")
    n, sd = len(x), float(x.std(ddof=1))
    delta = abs(float(reference)) * margin
    if sd == 0.0:
        raise PlugcalError("verification power: the replicates are identical (zero standard deviation)")
    t_pow = float(TTestPower().power(effect_size=delta / sd, nobs=n, alpha=alpha, alternative="two-sided"))
    needed = next((m for m in range(2, 1001) if tost_power(0.0, sd, m, delta, alpha) >= 0.8), None)
    return VerificationPower(n=n, sd=sd, margin=delta, alpha=float(alpha), ttest_power=t_pow,
                             tost_power=tost_power(0.0, sd, n, delta, alpha), n_for_tost_power_80=needed)


def prediction_interval_of_mean(values: Sequence[float], n_new: int | None = None,
                                confidence: float = 0.95) -> dict:
    """Prediction interval [N] for the mean of ``n_new`` future replicates (default: as many
    as given): mean +- t(1 - alpha/2, n - 1) s sqrt(1/n + 1/n_new) (Hahn & Meeker, Statistical
    Intervals, 1991, sec. 4.7), as statsmodels' observation interval of the intercept-only OLS.

    Returns
    -------
    dict
        ``mean, sd, n, n_new, confidence, low, high`` (N where dimensional).
    """
    from statsmodels.regression.linear_model import OLS

    x = _sample(values, "prediction interval")
    n = len(x)
    m = n if n_new is None else int(n_new)
    if m < 1:
        raise PlugcalError(f"prediction interval: n_new must be >= 1, got {m}")
    # the intercept-only OLS: its observation interval with weight m is that of a mean of m
    frame = OLS(x, np.ones((n, 1))).fit().get_prediction(np.ones((1, 1)), weights=m) \
        .summary_frame(alpha=1.0 - confidence).iloc[0]
    return {"mean": float(frame["mean"]), "sd": float(x.std(ddof=1)), "n": n, "n_new": m,
            "confidence": float(confidence), "low": float(frame["obs_ci_lower"]), "high": float(frame["obs_ci_upper"])}


@dataclass
class VerificationResult:
    """Everything the verification stage reports.

    Attributes
    ----------
    reference : float
        Physical reference F_P (N): the given value, or the mean of the physical replicates.
    simulated_mean : float
    relative_error_percent : float
        Eq. (1).
    one_sample : OneSampleTTest or None
        Simulations vs ``reference`` (None with fewer than 2 simulations or zero spread; see notes).
    independent : IndependentTTest or None
        Simulations vs physical replicates, when those are given.
    notes : list of str
    """

    reference: float
    simulated_mean: float
    relative_error_percent: float
    one_sample: OneSampleTTest | None
    independent: IndependentTTest | None
    notes: list

    def to_dict(self) -> dict:
        return {
            "reference": self.reference,
            "simulated_mean": self.simulated_mean,
            "relative_error_percent": self.relative_error_percent,
            "one_sample": None if self.one_sample is None else self.one_sample.to_dict(),
            "independent": None if self.independent is None else self.independent.to_dict(),
            "notes": self.notes,
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "VerificationResult":
        """Rebuild the result from :meth:`to_dict` output."""
        return cls(reference=float(d["reference"]), simulated_mean=float(d["simulated_mean"]),
                   relative_error_percent=float(d["relative_error_percent"]),
                   one_sample=None if d["one_sample"] is None else OneSampleTTest.from_dict(d["one_sample"]),
                   independent=None if d["independent"] is None else IndependentTTest.from_dict(d["independent"]),
                   notes=list(d["notes"]))

    def summary(self) -> str:
        """The verification as text: the relative error (Eq. 1) and the tests' summaries."""
        items = {"reference": self.reference, "simulated mean": self.simulated_mean,
                 "relative error [%]": self.relative_error_percent}
        parts = [text_summary("Verification", items, notes=self.notes)]
        parts += [t.summary() for t in (self.one_sample, self.independent) if t is not None]
        return "\n".join(parts)


def verify(simulated: Sequence[float], reference: float | None = None, physical: Sequence[float] | None = None,
           confidence: float = 0.95) -> VerificationResult:
    """Verification of replicate simulations against the physical test.

    Parameters
    ----------
    simulated : sequence of float
        Replicate simulated responses (N).
    reference : float, optional
        Physical reference value (N); default the mean of ``physical``.
    physical : sequence of float, optional
        Physical replicates (N): adds the SPSS independent-samples test.
    confidence : float
    """
    sim = _sample(simulated, "verification (simulations)", min_n=1)
    if reference is None:
        if physical is None:
            raise PlugcalError("verification needs a reference value or physical replicates")
        reference = float(np.mean(_sample(physical, "verification (physical replicates)")))
    notes = ["p > alpha is not evidence of equivalence; see the CI of the difference"]
    one = None
    if len(sim) >= 2 and np.std(sim) > 0:
        one = one_sample_ttest(sim, reference, confidence)
    else:
        notes.append("one-sample t-test skipped: needs at least 2 simulations with non-zero spread")
    ind = independent_ttest(sim, physical, confidence) if physical is not None and len(sim) >= 2 else None
    return VerificationResult(float(reference), float(sim.mean()), relative_error_percent(reference, sim.mean()), one, ind, notes)


__all__ = [
    "VerificationResult", "verify",
    "EquivalenceTest", "VerificationPower", "equivalence_test", "prediction_interval_of_mean", "tost_power",
    "verification_power",
    "IndependentTTest", "OneSampleTTest", "TTestRow", "independent_ttest", "one_sample_ttest",
    "p_value_for_sd", "relative_error_percent", "sd_for_p_value",
]
