"""Verification feature by feature (issue 23): each calibrated feature's runs against its target
and against the measured replicates, checked against scipy's t-tests."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import stats

from plugcal import pipeline
from plugcal.stats.feature_verification import verify_features

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "docs" / "data" / "measured_curves_example.csv"

SIM = {"peak_force_n": [4.61, 4.70, 4.52, 4.66, 4.58],
       "initial_stiffness_n_per_m": [1510.0, 1480.0, 1555.0, 1462.0, 1530.0]}
MEASURED = {"peak_force_n": [4.55, 4.71, 4.64], "initial_stiffness_n_per_m": [1400.0, 1450.0, 1420.0]}
GOALS = {"peak_force_n": {"target": 4.633, "source": "target_force"},
         "initial_stiffness_n_per_m": {"target": 1423.3, "source": "mean of targets.measured_curves"}}


def tost_by_scipy(x, low, high):
    """Schuirmann's two one-sided tests: the larger of the two one-sided p-values."""
    return max(stats.ttest_1samp(x, low, alternative="greater").pvalue,
               stats.ttest_1samp(x, high, alternative="less").pvalue)


def test_each_feature_is_tested_against_its_target_and_the_measured_replicates():
    got = verify_features(SIM, GOALS, MEASURED, margin=0.05, alpha=0.05)
    assert list(got) == list(GOALS)
    for f, g in GOALS.items():
        x = np.asarray(SIM[f])
        v = got[f]
        assert v["mean"] == pytest.approx(x.mean(), rel=1e-14) and v["sd"] == pytest.approx(x.std(ddof=1), rel=1e-12)
        assert v["one_sample"]["sig_two_tailed"] == pytest.approx(stats.ttest_1samp(x, g["target"]).pvalue, rel=1e-9)
        assert v["equivalence"]["p_value"] == pytest.approx(
            tost_by_scipy(x, 0.95 * g["target"], 1.05 * g["target"]), rel=1e-9)
        assert v["welch"]["sig_two_tailed"] == pytest.approx(
            stats.ttest_ind(x, MEASURED[f], equal_var=False).pvalue, rel=1e-9)
        assert v["relative_error_percent"] == pytest.approx(abs(g["target"] - x.mean()) / g["target"] * 100, rel=1e-12)
    # the stiffness is 6 % above its target: outside a 5 % margin, inside a 10 % one
    assert not got["initial_stiffness_n_per_m"]["equivalence"]["equivalent"]
    assert verify_features(SIM, GOALS, MEASURED, margin=0.10)["initial_stiffness_n_per_m"]["equivalence"]["equivalent"]
    assert all(v["welch"] is None for v in verify_features(SIM, GOALS).values())


def test_the_verification_stage_tests_the_features_against_the_measured_curves(tmp_path):
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    table, _ = pipeline.measured_features([EXAMPLE], cfg["puncture"])
    measured = table["initial_stiffness_n_per_m"].to_numpy()
    sims = measured.mean() * np.array([0.97, 1.02, 1.05, 0.99, 1.01])
    pd.DataFrame({"run": range(1, 6), "max_force_n": SIM["peak_force_n"], "initial_stiffness_n_per_m": sims}
                 ).to_csv(tmp_path / "responses.csv", index=False)
    cfg["targets"] = {"features": ["peak_force_n", "initial_stiffness_n_per_m"], "measured_curves": [str(EXAMPLE)]}
    pipeline.verify_ttest_stage(cfg, tmp_path / "responses.csv", tmp_path / "ttest.json")
    got = json.loads((tmp_path / "ttest.json").read_text())
    st = got["features"]["initial_stiffness_n_per_m"]
    assert st["target"] == pytest.approx(measured.mean(), rel=1e-14) and st["source"] == "mean of targets.measured_curves"
    assert st["welch"]["sig_two_tailed"] == pytest.approx(stats.ttest_ind(sims, measured, equal_var=False).pvalue, rel=1e-9)
    peak = got["features"]["peak_force_n"]
    assert peak["target"] == 4.633 and peak["one_sample"] == got["one_sample"]
    # with the peak alone, ttest.json is what it was: no features section
    cfg["targets"] = {}
    pipeline.verify_ttest_stage(cfg, tmp_path / "responses.csv", tmp_path / "peak.json")
    assert "features" not in json.loads((tmp_path / "peak.json").read_text())
