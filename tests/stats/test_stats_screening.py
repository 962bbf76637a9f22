"""Screening ANOVA against published numbers.

* Montgomery & Runger, Applied Statistics and Probability for Engineers, 3rd ed., Example 14-8
  (Table 14-28, p. 557-558): published coefficients 27.3125, 6.9375 (A), 17.8125 (B), 5.9375 (AB).
* The paper's Table 4 (Minitab 19, main-effects ANOVA of its Table 3): a printed ANOVA with
  DF, SS, MS, F and P that we reproduce to the printed precision.
"""

import numpy as np
import pytest
from scipy import stats

from plugcal.errors import PlugcalError
from plugcal.stats.paper import COLUMNS
from plugcal.stats.screening import screening_anova


def test_injection_molding_published_coefficients(injection_molding):
    r = screening_anova(injection_molding, list("ABCDEF"), "shrinkage", interactions=["A*B"])
    c = r.coefficients.set_index("Term")
    assert c.loc["Constant", "Coef"] == pytest.approx(27.3125)
    assert c.loc["A", "Coef"] == pytest.approx(6.9375)
    assert c.loc["B", "Coef"] == pytest.approx(17.8125)
    assert c.loc["A*B", "Coef"] == pytest.approx(5.9375)
    assert c.loc["A", "Effect"] == pytest.approx(13.875) and c.loc["B", "Effect"] == pytest.approx(35.625)
    # SS_j = N * effect^2 / 4 in an orthogonal two-level design
    a = r.anova.set_index("Source")
    assert a.loc["A", "Adj SS"] == pytest.approx(16 * 13.875**2 / 4)
    assert r.ranking[:3] == ["B", "A", "A*B"]


def test_paper_table4_reproduced(paper):
    r = screening_anova(paper.screening_runs(), list(COLUMNS), "F", levels=paper.screening_levels())
    a = r.anova.set_index("Source")
    t4 = paper.table4.set_index("source")
    for src in ["Model", "X1", "X2", "X3", "X4", "X5", "X6"]:
        assert a.loc[src, "DF"] == t4.loc[src, "df"]
        assert round(a.loc[src, "Adj SS"], 3) == pytest.approx(t4.loc[src, "sum_of_squares"], abs=1e-9)
        assert round(a.loc[src, "F-Value"], 2) == pytest.approx(t4.loc[src, "f_value"], abs=1e-9)
    assert a.loc["Error", "DF"] == 9 and round(a.loc["Error", "Adj SS"], 3) == 4.152
    assert round(a.loc["Error", "Adj MS"], 3) == 0.461
    assert r.significant == ["X2", "X3", "X6"]
    assert r.ranking[:3] == ["X2", "X6", "X3"]
    assert r.t_critical == pytest.approx(stats.t.ppf(0.975, 9)) and round(r.t_critical, 3) == 2.262
    c = r.coefficients.set_index("Term")
    assert np.allclose(c["T-Value"].iloc[1:] ** 2, a.loc[list(COLUMNS), "F-Value"])  # T^2 = F
    assert a.loc["Model", "Adj SS"] + a.loc["Error", "Adj SS"] == pytest.approx(a.loc["Total", "Adj SS"])
    # uncoded equation reproduces the coded predictions
    from plugcal.stats.equations import evaluate

    coded = {tuple(d["exponents"]): d["coefficient"] for d in r.coded_equation["coefficients"]}
    actual = {tuple(d["exponents"]): d["coefficient"] for d in r.uncoded_equation["coefficients"]}
    nat = paper.screening_runs()[list(COLUMNS)].to_numpy()
    assert np.allclose(evaluate(actual, nat), evaluate(coded, paper.screening_levels().to_coded(nat)))


def test_pred_r2_is_leave_one_out(paper):
    r = screening_anova(paper.screening_runs(), list(COLUMNS), "F", levels=paper.screening_levels())
    x = paper.screening_levels().to_coded(paper.screening_runs()[list(COLUMNS)].to_numpy())
    y = paper.screening_runs()["F"].to_numpy()
    X = np.column_stack([np.ones(16), x])
    press = 0.0
    for i in range(16):
        m = np.arange(16) != i
        b = np.linalg.lstsq(X[m], y[m], rcond=None)[0]
        press += (y[i] - X[i] @ b) ** 2
    assert r.fit_statistics["PRESS"] == pytest.approx(press)
    assert r.fit_statistics["R-sq(pred)"] == pytest.approx(1 - press / np.sum((y - y.mean()) ** 2))


def test_statsmodels_agrees(paper):
    import statsmodels.api as sm

    x = paper.screening_levels().to_coded(paper.screening_runs()[list(COLUMNS)].to_numpy())
    y = paper.screening_runs()["F"].to_numpy()
    m = sm.OLS(y, sm.add_constant(x)).fit()
    r = screening_anova(paper.screening_runs(), list(COLUMNS), "F", levels=paper.screening_levels())
    assert np.allclose(r.coefficients["Coef"], m.params) and np.allclose(r.coefficients["SE Coef"], m.bse)
    assert np.allclose(r.coefficients["P-Value"], m.pvalues)
    assert r.fit_statistics["R-sq(adj)"] == pytest.approx(m.rsquared_adj)


def test_screening_rejects_bad_input(injection_molding):
    bad = injection_molding.astype(float)
    bad.loc[0, "A"] = 0.5
    with pytest.raises(PlugcalError, match="two-level"):
        screening_anova(bad, list("ABCDEF"), "shrinkage")
    with pytest.raises(PlugcalError, match="too few runs"):
        screening_anova(injection_molding.head(6), list("ABCDEF"), "shrinkage")
    dup = injection_molding.assign(G=injection_molding["A"])
    with pytest.raises(PlugcalError, match="collinear"):
        screening_anova(dup, list("ABCDEFG"), "shrinkage")
    with pytest.raises(PlugcalError, match="alpha"):
        screening_anova(injection_molding, list("ABCDEF"), "shrinkage", alpha=1.5)
