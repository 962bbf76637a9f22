"""Screening diagnostics: Lenth's PSE against a published worked example, and the alias
chains of the 2^(6-2) screening fraction against a hand-derived list."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from plugcal.doe import fractional_factorial
from plugcal.errors import PlugcalError
from plugcal.stats.lenth import error_shares, lenth_pse, saturated_effects

# Montgomery, Design and Analysis of Experiments (8th ed., 2013), Example 6.2: the filtration
# rate of a chemical product, an unreplicated 2^4 (A temperature, B pressure, C formaldehyde
# concentration, D stirring rate), responses in standard order (Table 6.10)...
FILTRATION = [45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96]
# ... its effect estimates (Table 6.11) ...
EFFECTS = {"A": 21.625, "B": 3.125, "C": 9.875, "D": 14.625, "AB": 0.125, "AC": -18.125, "AD": 16.625,
           "BC": 2.375, "BD": -0.375, "CD": -1.125, "ABC": 1.875, "ABD": 4.125, "ACD": -1.625,
           "BCD": -2.625, "ABCD": 1.375}
# ... and Lenth's method applied to them (Section 6.5 there): s0 = 1.5 x 2.625 = 3.9375,
# PSE = 1.5 x 1.75 = 2.625, ME = t(0.025, 5) PSE = 2.571 x 2.625 = 6.75, SME = 5.219 x 2.625 = 13.70;
# consequently A, AC, AD, D (> SME = 13.70) and C (9.875 > ME) stand out, the other ten do not.
PRINTED = {"s0": 3.9375, "pse": 2.625, "me": 6.75, "sme": 13.70}


def test_lenth_reproduces_montgomerys_filtration_rate_example():
    design = fractional_factorial(4, ())  # the full 2^4
    eff = saturated_effects(design, design.coded, FILTRATION)
    got = dict(zip(eff["contrast"], eff["effect"]))
    assert got == pytest.approx(EFFECTS, abs=1e-12)          # the printed effects, exactly
    r = lenth_pse(eff["effect"])
    assert r.m == 15 and r.df == 5
    assert r.s0 == pytest.approx(PRINTED["s0"], abs=1e-12)
    assert r.pse == pytest.approx(PRINTED["pse"], abs=1e-12)
    assert round(r.me, 2) == PRINTED["me"] and round(r.sme, 2) == PRINTED["sme"]
    assert sorted(eff.loc[eff["abs_effect"] > r.me, "contrast"]) == ["A", "AC", "AD", "C", "D"]
    assert sorted(eff.loc[eff["abs_effect"] > r.sme, "contrast"]) == ["A", "AC", "AD", "D"]
    assert eff["abs_effect"].nsmallest(10).max() < r.me
    # half-normal coordinates: the i-th smallest |effect| at Phi^-1(0.5 + 0.5 (i - 0.5)/m)
    q = eff["half_normal_quantile"].to_numpy()[::-1]
    assert q == pytest.approx(stats.norm.ppf(0.5 + 0.5 * (np.arange(1, 16) - 0.5) / 15))


def test_lenth_refuses_what_it_cannot_estimate():
    with pytest.raises(PlugcalError):
        lenth_pse([1.0, 2.0])
    with pytest.raises(PlugcalError):
        lenth_pse([0.0, 0.0, 0.0, 5.0])


# I = ABCE = BCDF = ADEF (E = ABC, F = BCD), derived by hand: each effect times each word,
# squared letters cancelling. Main effects are aliased with three-factor interactions only
# (resolution IV); the 15 two-factor interactions fall into 7 chains; two chains hold only
# three-factor interactions.
HAND = [
    ["A", "BCE", "DEF", "ABCDF"], ["B", "ACE", "CDF", "ABDEF"], ["C", "ABE", "BDF", "ACDEF"],
    ["D", "AEF", "BCF", "ABCDE"], ["E", "ABC", "ADF", "BCDEF"], ["F", "ADE", "BCD", "ABCEF"],
    ["AB", "CE", "ACDF", "BDEF"], ["AC", "BE", "ABDF", "CDEF"], ["AD", "EF", "ABCF", "BCDE"],
    ["AE", "BC", "DF", "ABCDEF"], ["AF", "DE", "ABCD", "BCEF"], ["BD", "CF", "ABEF", "ACDE"],
    ["BF", "CD", "ABDE", "ACEF"], ["ABD", "ACF", "BEF", "CDE"], ["ABF", "ACD", "BDE", "CEF"],
]


def test_alias_chains_of_the_screening_fraction_against_the_hand_derived_list():
    names = ["X1", "X2", "X3", "X4", "X5", "X6"]
    design = fractional_factorial(6, ("ABC", "BCD"), names=names)
    assert design.defining_relation() == "I = ABCE = ADEF = BCDF"
    assert design.contrast_chains() == HAND
    assert design.chain_in_names(["AF", "DE"]) == "X1·X6 = X4·X5"
    # every chain is one column: the aliased words' product columns are that column
    cols = design.contrast_columns(design.coded)
    letters = dict(zip("ABCDEF", names))
    for chain in HAND:
        for word in chain:
            prod = np.prod([design.coded[letters[c]] for c in word], axis=0)
            assert (prod == cols[chain[0]]).all(), (chain, word)
    assert (cols.T @ cols).to_numpy() == pytest.approx(16 * np.eye(15))


def test_the_effects_agree_with_the_screening_anova_and_the_error_shares_add_up():
    from plugcal.stats.screening import screening_anova

    names = ["X1", "X2", "X3", "X4", "X5", "X6"]
    design = fractional_factorial(6, ("ABC", "BCD"), names=names)
    y = np.random.default_rng(3).normal(10, 1, 16) + 2 * design.coded["X1"] + design.coded["X1"] * design.coded["X6"]
    eff = saturated_effects(design, design.coded, y)
    res = screening_anova(design.coded.assign(y=y), names, "y", data_units="coded")
    coef = res.coefficients.set_index("Term")
    for letter, name in zip("ABCDEF", names):
        assert float(eff.set_index("contrast").loc[letter, "effect"]) == pytest.approx(coef.loc[name, "Effect"])
    shares = error_shares(eff, list("ABCDEF"))
    assert len(shares) == 9 and shares["error_share"].sum() == pytest.approx(1.0)
    # the error SS of the main-effects model is the sum of the other chains' SS (n e^2 / 4)
    error_ss = float(res.anova.set_index("Source").loc["Error", "Adj SS"])
    assert error_ss == pytest.approx(16 * float((shares["effect"] ** 2).sum()) / 4)
    assert shares.iloc[0]["contrast"] == "AF"   # the planted X1·X6 = X4·X5 interaction
