"""The specimen in the Box–Behnken (issue 22, item 5): one surface per specimen, the spread apart.

References are independent of the code under test: a known quadratic truth with known
specimen offsets (a deterministic DEM on one specimen adds nothing else), least squares by
``numpy.linalg.lstsq`` on a model matrix written out by hand, and the F distribution of scipy.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from plugcal import pipeline
from plugcal.doe import box_behnken
from plugcal.errors import PlugcalError
from plugcal.io import to_jsonable
from plugcal.report.calibration import specimen_table
from plugcal.stats.quadratic import QuadraticResult, fit_quadratic
from plugcal.stats.specimens import on_base_specimen, specimen_effect
from plugcal.stats.uncertainty import bootstrap_optimum

ROOT = Path(__file__).resolve().parents[2]
NAMES = ["A", "B", "C"]
BASE = 7
# truth in coded units: b0, A, B, C, AB, AC, BC, A^2, B^2, C^2
TRUTH = np.array([4.0, -1.4, -1.0, -0.15, 0.3, -0.07, 0.06, 0.19, 0.04, 0.09])
BASE_OFFSET = 0.25
OTHER_OFFSETS = [-0.10, 0.20, -0.30, 0.05]


def as_json(obj):
    return json.loads(json.dumps(to_jsonable(obj)))


def by_hand(x):
    a, b, c = x.T
    return np.column_stack([np.ones(len(x)), a, b, c, a * b, a * c, b * c, a * a, b * b, c * c])


def design(noise_sd=0.0, seed=0):
    """17 runs: the 12 edges and the first centre on the base specimen, the other four
    centres each on a new specimen; every run is the truth plus its specimen's offset
    (plus, with ``noise_sd``, a run-to-run part)."""
    d = box_behnken(3, center=5, names=NAMES)
    x = d[NAMES].to_numpy(float)
    offsets = np.r_[np.full(13, BASE_OFFSET), OTHER_OFFSETS]
    y = by_hand(x) @ TRUTH + offsets + np.random.default_rng(seed).normal(0.0, noise_sd, 17)
    return pd.DataFrame({**{n: x[:, j] for j, n in enumerate(NAMES)}, "y": y,
                         "block_seed": [BASE] * 13 + [101, 102, 103, 104]})


def blocked_fit(data):
    eff = specimen_effect(data, NAMES, "y", BASE)
    res = fit_quadratic(on_base_specimen(data, eff, "y"), NAMES, "y", data_units="coded",
                        external_pure_error=eff.pure_error)
    return eff, res


def test_the_blocked_surface_is_the_truth_at_the_mean_specimen_and_pooling_bends_it():
    eff, res = blocked_fit(design())
    mean_offset = np.mean([BASE_OFFSET, *OTHER_OFFSETS])
    assert eff.offset == pytest.approx(BASE_OFFSET - mean_offset, abs=1e-12)
    assert res.fit.beta[0] == pytest.approx(TRUTH[0] + mean_offset, abs=1e-12)
    np.testing.assert_allclose(res.fit.beta[1:], TRUTH[1:], atol=1e-12)
    # all 17 in one fit: the base specimen's offset (0.25 against a mean of 0.02) leaks
    # into the quadratic terms, which contrast the (base) edges with the (mixed) centre
    pooled = fit_quadratic(design(), NAMES, "y", data_units="coded")
    bias = pooled.fit.beta[7:] - TRUTH[7:]
    assert np.all(np.abs(bias) > 0.1), bias
    np.testing.assert_allclose(pooled.fit.beta[1:7], TRUTH[1:7], atol=1e-12)


def test_the_lack_of_fit_is_the_whole_residual_against_the_specimen_spread():
    data = design(noise_sd=0.05, seed=3)
    eff, res = blocked_fit(data)
    base = data[data.block_seed == BASE]
    coef, *_ = np.linalg.lstsq(by_hand(base[NAMES].to_numpy()), base["y"].to_numpy() - eff.offset, rcond=None)
    sse = float(np.sum((base["y"].to_numpy() - eff.offset - by_hand(base[NAMES].to_numpy()) @ coef) ** 2))
    centres = np.r_[data["y"].iloc[12], data["y"].iloc[13:]]
    ss_pe = float(np.sum((centres - centres.mean()) ** 2))
    rows = res.anova.set_index("Source")
    assert rows.loc["Residual", "df"] == 3 and rows.loc["Residual", "Sum of Squares"] == pytest.approx(sse, rel=1e-10)
    assert rows.loc["Lack of Fit", "df"] == 3 and rows.loc["Pure Error", "df"] == 4
    assert rows.loc["Pure Error", "Sum of Squares"] == pytest.approx(ss_pe, rel=1e-12)
    f = (sse / 3) / (ss_pe / 4)
    assert rows.loc["Lack of Fit", "F-value"] == pytest.approx(f, rel=1e-10)
    assert rows.loc["Lack of Fit", "p-value"] == pytest.approx(stats.f.sf(f, 3, 4), rel=1e-9)
    np.testing.assert_allclose(res.fit.beta, coef, rtol=1e-10, atol=1e-12)
    assert eff.sd == pytest.approx(np.std(centres, ddof=1), rel=1e-12)


def test_the_specimen_effect_round_trips_and_sets_the_bootstrap_pure_error():
    data = design(noise_sd=0.05, seed=4)
    eff, res = blocked_fit(data)
    res.specimen_effect = eff.to_dict()
    back = QuadraticResult.from_dict(as_json(res.to_dict()))
    assert back.specimen_effect == eff.to_dict()
    assert back.to_dict()["specimen_effect"]["centre_values"] == eff.centre_values
    draws = bootstrap_optimum(back, 4.0, [0.0, 0.0, 0.0], n_draws=3, sd="pure_error")
    assert draws["sd"] == pytest.approx(eff.sd, rel=1e-12)
    # a fit of all runs as they are writes no such section
    assert "specimen_effect" not in fit_quadratic(data, NAMES, "y", data_units="coded").to_dict()


@pytest.mark.parametrize("seeds, expect", [
    ([BASE] * 12 + [101] * 5, "no centre run on the base specimen 7"),
    ([BASE] * 17, "the centre point is on the base specimen only"),
    ([BASE] * 11 + [9] + [BASE] + [101, 102, 103, 104], "edge runs on specimens [9]"),
])
def test_a_design_the_blocked_analysis_cannot_read_is_refused_in_one_line(seeds, expect):
    data = design().assign(block_seed=seeds)
    with pytest.raises(PlugcalError) as err:
        specimen_effect(data, NAMES, "y", BASE)
    assert expect in str(err.value) and "\n" not in str(err.value)


@pytest.fixture(scope="module")
def cfg():
    import yaml

    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.mark.parametrize("published", ["results", "results_seed2"])
def test_the_stage_on_the_published_runs_levels_the_surface_at_the_centre_mean(cfg, published, tmp_path):
    """On the published Box–Behnken runs (17, five centre specimens) the blocked surface's
    intercept is the centre mean of the five specimens, and ``pooled`` is the plain fit."""
    pub = ROOT / "reports" / published
    runs = pd.read_csv(pub / "bbd_responses.csv")
    seed = int(runs["block_seed"].iloc[0])
    blocked = pipeline.fit_bbd_stage(cfg | {"seed": seed}, pub / "best.json", pub / "bbd_responses.csv",
                                     tmp_path / "blocked.json")
    centre = runs[[c for c in runs if c.endswith("_coded")]].abs().sum(axis=1) == 0
    assert blocked.fit.beta[0] == pytest.approx(runs.loc[centre, "max_force_n"].mean(), rel=1e-12)
    assert blocked.n == 13 and blocked.specimen_effect["df"] == 4
    assert blocked.notes[0].startswith("max_force_n: surface fitted on the 13 runs on the base specimen")
    table, caption = specimen_table(blocked.specimen_effect)
    assert list(table["specimen seed"]) == [seed] + list(runs.loc[centre, "block_seed"].iloc[1:])
    assert f"mean {runs.loc[centre, 'max_force_n'].mean():.4f} N" in caption and "13 runs" in caption
    pooled_cfg = cfg | {"seed": seed, "bbd": {**cfg["bbd"], "specimen_analysis": "pooled"}}
    pooled = pipeline.fit_bbd_stage(pooled_cfg, pub / "best.json", pub / "bbd_responses.csv", tmp_path / "pooled.json")
    lv = pipeline._bbd_levels(pub / "best.json")
    plain = fit_quadratic(runs, list(lv.names), "max_force_n", levels=lv, alpha=0.05)
    assert as_json(pooled.to_dict()) == as_json(plain.to_dict()) and pooled.n == 17
