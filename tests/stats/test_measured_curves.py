"""Measured puncture curves (plugcal.stats.measured_curves + pipeline.measured_features): the
documented example file against the formula that generated it, and the layout's variants.
The refused curves are cases of the bad-input corpus (tests/badinput/cases.yaml)."""

import math
from pathlib import Path

import numpy as np
import pytest

from plugcal.errors import PlugcalError
from plugcal.pipeline import measured_features, target_goals
from plugcal.stats.measured_curves import read_curve_file, read_measured_curves, replicate_spread

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "data" / "measured_curves_example.csv"
#: the example's generating parameters (its header): Fp [N], dp [mm], Fr [N]
GEN = {"A1": (4.52, 7.8, 2.4), "A2": (4.71, 8.4, 2.6), "A3": (4.66, 8.1, 2.5)}


def test_the_example_file_gives_the_features_of_its_formula():
    table, spread = measured_features([EXAMPLE], {})
    assert list(table["replicate"]) == [f"{EXAMPLE.name}:{k}" for k in GEN]
    for (_, row), (fp, dp, fr) in zip(table.iterrows(), GEN.values()):
        # the peak is a sample (dp is a multiple of the 0.3 mm step), read in mm, returned in m
        assert row["peak_force_n"] == pytest.approx(fp, abs=5e-4)
        assert row["peak_displacement_m"] == pytest.approx(dp * 1e-3, rel=1e-12)
        # the work to the peak: the integral of 0.34 + (Fp - 0.34) sin(pi d / 2 dp) over [0, dp]
        work = (0.34 * dp + (fp - 0.34) * 2 * dp / np.pi) * 1e-3
        assert row["work_to_peak_j"] == pytest.approx(work, rel=2e-3)
        # the secant slope over the default window 0..2 mm
        k = (fp - 0.34) * np.sin(np.pi * 2.0 / (2 * dp)) / 2e-3
        assert row["initial_stiffness_n_per_m"] == pytest.approx(k, rel=2e-3)
        # the mean of Fr + (Fp - Fr) exp(-u / 1.5 mm) over u in [2, 5] mm after the peak
        res = fr + (fp - fr) * 1.5 * (np.exp(-2 / 1.5) - np.exp(-5 / 1.5)) / 3.0
        assert row["residual_force_n"] == pytest.approx(res, rel=5e-3)
    # the spread by hand: 4.52, 4.71, 4.66 N -> mean 4.63, deviations -0.11, 0.08, 0.03
    peak = spread["peak_force_n"]
    assert peak["mean"] == pytest.approx(4.63, abs=1e-9) and peak["n"] == 3
    assert peak["sd"] == pytest.approx(math.sqrt((0.11**2 + 0.08**2 + 0.03**2) / 2), abs=1e-9)
    assert peak["se"] == pytest.approx(peak["sd"] / math.sqrt(3))


def test_one_pair_per_file_and_a_shorter_replicate(tmp_path):
    a = tmp_path / "a.csv"
    a.write_text("# header block\n# of the export\ndisplacement_mm,force_n\n0,0.34\n1,2.0\n2,1.0\n3,0.5\n")
    b = tmp_path / "b.csv"
    b.write_text("displacement_mm_x,force_n_x,displacement_mm_y,force_n_y\n0,0.34,0,0.34\n"
                 "1,3.0,1,2.5\n2,1.0,2,0.5\n3,0.8,,\n")
    curves = read_measured_curves([a, b])
    assert [c.label for c in curves] == ["a.csv:1", "b.csv:x", "b.csv:y"]
    np.testing.assert_allclose(curves[2].displacement_m, [0.0, 1e-3, 2e-3])       # mm -> m
    np.testing.assert_allclose(curves[1].force_n, [0.34, 3.0, 1.0, 0.8])


def test_features_with_the_punctures_windows(tmp_path):
    a = tmp_path / "a.csv"
    a.write_text("displacement_mm_1,force_n_1,displacement_mm_2,force_n_2\n"
                 "0,0,0,0\n1,1,1,2\n2,2,2,4\n3,1,3,2\n4,1,4,2\n")
    table, spread = measured_features([a], {"stiffness_window_start": 0.5e-3, "stiffness_window_end": 1.5e-3,
                                            "residual_window_start": 1e-3, "residual_window_end": 2e-3})
    assert list(table["initial_stiffness_n_per_m"]) == pytest.approx([1000.0, 2000.0])
    assert list(table["residual_force_n"]) == pytest.approx([1.0, 2.0])
    assert spread["residual_force_n"]["sd"] == pytest.approx(math.sqrt(0.5))


def test_target_goals_take_the_measured_means_and_the_peak_from_target_force():
    cfg = {"target_force": 4.633, "targets": {"features": ["peak_force_n", "peak_displacement_m", "work_to_peak_j"],
                                              "measured_curves": [str(EXAMPLE)],
                                              "desirability": {"work_to_peak_j": {"target": 0.025, "importance": 5}}}}
    goals = target_goals(cfg)
    assert goals["peak_force_n"]["target"] == 4.633 and goals["peak_force_n"]["source"] == "target_force"
    assert goals["peak_displacement_m"]["target"] == pytest.approx(8.1e-3)
    assert goals["work_to_peak_j"]["target"] == 0.025 and goals["work_to_peak_j"]["importance"] == 5
    assert goals["work_to_peak_j"]["measured"]["n"] == 3


def test_spread_refuses_one_replicate_and_an_undefined_feature():
    with pytest.raises(PlugcalError, match="needs at least 2"):
        replicate_spread({"a": 1.0}, "peak_force_n")
    with pytest.raises(PlugcalError, match="residual_force_n is undefined for replicate b"):
        replicate_spread({"a": 1.0, "b": math.nan}, "residual_force_n")


@pytest.mark.parametrize("text, match", [
    ("displacement_mm,force_n,extra\n0,1,2\n", "3 columns; expected pairs"),
    ("displacement_mm_a,force_n_b\n0,1\n1,2\n2,1\n", "name different replicates"),
    ("displacement_mm_a,force_n_a,displacement_mm_a,force_n_a\n", "replicate 'a' appears twice"),
    ("displacement_mm,force_n\n0,1\n1,inf\n2,1\n", "non-finite value 'inf'"),
    ("displacement_mm,force_n\n0,1\n1,2\n", r"2 sample\(s\); a curve needs at least 3"),
    ("displacement_mm,force_n\n-1,0.3\n0,2\n1,1\n", "starts at -1 mm"),
    ("displacement_mm_a,force_n_a,displacement_mm_b,force_n_b\n0,1,0,1\n1,2,,\n2,1,2,1\n", "value '2' after the replicate's end"),
    ("# only comments\n", "no header line"),
])
def test_bad_files(tmp_path, text, match):
    p = tmp_path / "c.csv"
    p.write_text(text)
    with pytest.raises(PlugcalError, match=match):
        read_curve_file(p)


def test_responses_csv_gains_the_features_after_todays_columns(tmp_path):
    """collect_responses: today's columns first and unchanged, then the five features; a
    result.json without features (written before them) leaves them empty."""
    import json

    import pandas as pd

    from plugcal.pipeline import collect_responses
    from plugcal.specimen.features import FEATURES

    base = {"max_force_n": 4.5, "displacement_at_max_m": 8e-3, "max_force_unsmoothed_n": 4.8,
            "max_force_sampled_10hz_n": 4.4, "bonds_formed": 10, "bonds_broken": 3, "dt_s": 1e-5,
            "steps": 100, "wall_seconds": 1.0}
    feats = {"peak_force_n": 4.5, "peak_displacement_m": 8e-3, "work_to_peak_j": 0.02,
             "initial_stiffness_n_per_m": 900.0, "residual_force_n": None}
    for run, res in (("001", {**base, "features": feats}), ("002", base)):
        (tmp_path / run).mkdir()
        (tmp_path / run / "result.json").write_text(json.dumps(res))
    pd.DataFrame({"run": [1, 2], "X1": [1e-3, 2e-3]}).to_csv(tmp_path / "design.csv", index=False)
    collect_responses(tmp_path / "design.csv", [tmp_path / "001", tmp_path / "002"], tmp_path / "r.csv")
    out = pd.read_csv(tmp_path / "r.csv")
    assert list(out.columns[-5:]) == list(FEATURES)
    assert list(out.columns[:3]) == ["run", "X1", "max_force_n"]
    assert out.loc[0, "peak_force_n"] == out.loc[0, "max_force_n"] == 4.5
    assert out.loc[0, "work_to_peak_j"] == 0.02 and math.isnan(out.loc[0, "residual_force_n"])
    assert out.loc[1, FEATURES].isna().all()
