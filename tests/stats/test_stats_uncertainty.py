"""Parameter uncertainty of the calibrated point (issue 22, item 3) on synthetic quadratics
with a known truth: a factor that does not matter is not determined, a steep one is, and
its bootstrap interval shrinks as the noise falls."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from plugcal.doe.boxbehnken import box_behnken
from plugcal.stats.optimize import optimize_to_target
from plugcal.stats.quadratic import fit_quadratic
from plugcal.stats.uncertainty import (bootstrap_optimum, choose_on_level_set, parameter_uncertainty,
                                       prediction_band_ranges, quadratic_form, refit)

F = ["A", "B", "C"]


def synthetic(truth, sd, seed=1):
    """A Box-Behnken (3 factors, 5 centres) with responses truth(x) + N(0, sd^2), fitted."""
    d = box_behnken(3, center=5, names=F)
    x = d[F].to_numpy(float)
    y = truth(x) + np.random.default_rng(seed).normal(0, sd, len(x))
    return fit_quadratic(pd.DataFrame(x, columns=F).assign(y=y), F, "y", data_units="coded")


def steep_a(x):  # force rises 2 N per coded unit of A; B and C do nothing
    return 5.0 + 2.0 * x[:, 0]


def test_the_quadratic_form_reproduces_the_model():
    m = synthetic(lambda x: 4 + x[:, 0] - 0.5 * x[:, 1] + 0.3 * x[:, 0] * x[:, 2] - 0.4 * x[:, 1] ** 2, 0.05)
    c, b, A = quadratic_form(m)
    x = np.random.default_rng(0).uniform(-1, 1, (20, 3))
    assert np.allclose(c + x @ b + np.einsum("ij,jk,ik->i", x, A, x), m.predict(x), atol=1e-12)


def test_the_fast_rule_chooses_the_optimisers_point():
    """The bootstrap's re-choice (closed form) is the optimiser's rule 'center' (SLSQP)."""
    m = synthetic(lambda x: 4 + x[:, 0] - 0.5 * x[:, 1] + 0.3 * x[:, 0] * x[:, 2] - 0.4 * x[:, 1] ** 2, 0.05)
    opt = optimize_to_target(m, 4.4, n_starts=20, seed=0)
    x = choose_on_level_set(m, 4.4)
    assert np.allclose(x, [opt.chosen["coded"][f] for f in F], atol=1e-6)
    assert m.predict(x)[0] == pytest.approx(4.4, abs=1e-9)


def test_refit_equals_a_fresh_fit():
    m = synthetic(steep_a, 0.1)
    y = m.fit.y + 0.3
    again = fit_quadratic(pd.DataFrame(m.data_coded, columns=F).assign(y=y), F, "y", data_units="coded")
    assert np.allclose(refit(m, y).fit.beta, again.fit.beta, atol=1e-12)


def test_a_factor_that_does_not_matter_is_not_determined_and_a_steep_one_is():
    m = synthetic(steep_a, 0.1)
    target = 5.3
    x0 = choose_on_level_set(m, target)
    u = parameter_uncertainty(m, target, x0, n_draws=200, seed=3)
    assert u["verdicts"]["A"] == "determined"
    assert u["verdicts"]["B"] == "not determined" and u["verdicts"]["C"] == "not determined"
    band = {r["factor"]: r for r in u["band"]["factors"]}
    # the truth: |2 a + 5 - 5.3| <= h  <=>  a in 0.15 +- h/2 (the fitted slope is close to 2)
    h = u["band"]["half_width"]
    assert band["A"]["joint_max_coded"] - band["A"]["joint_min_coded"] == pytest.approx(h, abs=0.1)
    assert band["B"]["joint_share"] == 1.0 and band["C"]["alone_share"] == 1.0
    # the rule pins B and C at the centre, so their bootstrap interval is narrow: the verdict
    # comes from the band, not from the rule's stability
    boot = {r["factor"]: r for r in u["bootstrap"]["factors"]}
    assert boot["A"]["low_coded"] < 0.15 < boot["A"]["high_coded"]
    assert u["bootstrap"]["n_failed"] == 0


def test_the_steep_factors_interval_shrinks_as_the_noise_falls():
    widths = []
    for sd in (0.2, 0.05, 0.0125):
        m = synthetic(steep_a, sd)
        x0 = choose_on_level_set(m, 5.3)
        boot = bootstrap_optimum(m, 5.3, x0, n_draws=200, seed=3, sd=sd)
        a = boot["factors"][0]
        widths.append(a["high_coded"] - a["low_coded"])
        assert a["covers_most"] is False
        band = prediction_band_ranges(m, 5.3, x0)
        assert band["factors"][0]["verdict"] == "determined"
    assert widths[0] > widths[1] > widths[2] > 0
    # the percentile interval scales with the noise: about 2 x 1.645 x sd / (slope 2) x se factor
    assert widths[0] / widths[2] == pytest.approx(16, rel=0.35)


def test_the_bootstrap_is_seeded_and_uses_the_named_sd():
    m = synthetic(steep_a, 0.1)
    x0 = choose_on_level_set(m, 5.3)
    a = bootstrap_optimum(m, 5.3, x0, n_draws=50, seed=7)
    b = bootstrap_optimum(m, 5.3, x0, n_draws=50, seed=7)
    assert a == b and a["sd"] == pytest.approx(np.sqrt(m.fit.mse))
    pe = bootstrap_optimum(m, 5.3, x0, n_draws=20, seed=7, sd="pure_error")
    yc = m.fit.y[np.all(m.data_coded == 0, axis=1)]
    assert pe["sd"] == pytest.approx(np.std(yc, ddof=1))
