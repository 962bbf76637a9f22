"""The report's force–displacement figure with the curve features marked (issue 23, item 5),
without a workflow run: synthetic curves whose features are known, where the marks land, the
table in display units, a run directory read back, the measured curves as the report gets them."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from plugcal import pipeline
from plugcal.errors import PlugcalError
from plugcal.report.calibration import feature_table, verification_curve
from plugcal.report.figures import (FeatureCurve, feature_curves_chart, feature_curves_figure,
                                    feature_marks)
from plugcal.specimen.features import curve_features

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "docs" / "data" / "measured_curves_example.csv"
STIFF, RESID = (0.0, 2.0e-3), (2.0e-3, 5.0e-3)     # the schema's default windows [m]


def triangle(peak_n=5.0, residual_n=2.0, end_m=12e-3, measured=False, label="run 001"):
    """F = 1000 N/m x d up to the peak at 5 mm, down to ``residual_n`` at 6 mm, then flat
    to ``end_m``: peak (5 mm, ``peak_n``), secant 0-2 mm of slope peak_n/5 mm, work
    peak_n x 5 mm / 2, residual over 7-10 mm ``residual_n`` (NaN when the curve ends before)."""
    d = np.round(np.arange(0.0, end_m + 1e-12, 1e-4), 12)
    rise = peak_n / 5e-3
    f = np.where(d <= 5e-3, rise * d, np.where(d <= 6e-3, peak_n - (peak_n - residual_n) * (d - 5e-3) / 1e-3,
                                                residual_n))
    feats = curve_features(d, f, STIFF, RESID)
    return FeatureCurve(label=label, displacement_m=d, force_n=f, features=feats, stiffness_window_m=STIFF,
                        residual_window_m=RESID, measured=measured)


def test_the_features_of_the_synthetic_curve_are_the_known_ones():
    c = triangle()
    assert c.features["peak_force_n"] == pytest.approx(5.0)
    assert c.features["peak_displacement_m"] == pytest.approx(5e-3)
    assert c.features["work_to_peak_j"] == pytest.approx(12.5e-3)
    assert c.features["initial_stiffness_n_per_m"] == pytest.approx(1000.0)
    assert c.features["residual_force_n"] == pytest.approx(2.0)


def test_marks_lie_at_the_features_data_coordinates():
    m = feature_marks(triangle())
    assert m["peak"] == pytest.approx((5e-3, 5.0))
    (a, fa), (b, fb) = m["stiffness"]
    assert (a, fa, b, fb) == pytest.approx((0.0, 0.0, 2e-3, 2.0))      # the secant, on the curve at both ends
    assert m["residual"] == pytest.approx((7e-3, 10e-3, 2.0))          # 2-5 mm after the peak at 5 mm
    # a curve ending at 9 mm: the residual window leaves it, so it has no mark; a stiffness
    # window from 1 mm starts on the curve at F(1 mm) = 1 N
    short = triangle(end_m=9e-3)
    assert np.isnan(short.features["residual_force_n"]) and feature_marks(short)["residual"] is None
    late = FeatureCurve("w", short.displacement_m, short.force_n,
                        curve_features(short.displacement_m, short.force_n, (1e-3, 3e-3), RESID), (1e-3, 3e-3), RESID)
    (a, fa), (b, fb) = feature_marks(late)["stiffness"]
    assert (a, fa, b, fb) == pytest.approx((1e-3, 1.0, 3e-3, 3.0))


def test_the_figure_draws_each_mark_there_in_mm_and_returns_a_png():
    sim, meas = triangle(), triangle(peak_n=4.0, residual_n=1.5, measured=True, label="c.csv:A1")
    fig = feature_curves_figure([sim, meas], "t")
    ax = fig.axes[0]
    lines = {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}
    assert set(lines) == {f"{k}: {c.label}" for k in ("peak", "stiffness", "residual") for c in (sim, meas)}

    def xy(gid):
        # x then y, flat: [mm ...] + [N ...]
        return [*lines[gid].get_xdata(), *lines[gid].get_ydata()]

    assert xy("peak: run 001") == pytest.approx([5.0, 5.0])             # mm, N
    assert xy("stiffness: run 001") == pytest.approx([0.0, 2.0, 0.0, 2.0])
    assert xy("residual: run 001") == pytest.approx([7.0, 10.0, 2.0, 2.0])
    assert xy("peak: c.csv:A1") == pytest.approx([5.0, 4.0])
    assert xy("stiffness: c.csv:A1") == pytest.approx([0.0, 2.0, 0.0, 1.6])
    assert lines["peak: c.csv:A1"].get_marker() == "s" and lines["peak: run 001"].get_marker() == "o"
    assert "[mm]" in ax.get_xlabel() and "[N]" in ax.get_ylabel()
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[:2] == ["run 001", "c.csv:A1"] and any("stiffness" in t for t in legend)
    import matplotlib.pyplot as plt

    plt.close(fig)
    png = feature_curves_chart([sim, meas])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width = int.from_bytes(png[16:20], "big")
    assert width <= 1280          # the report page's browser test allows nothing wider


def test_the_feature_table_is_in_display_units_with_the_measured_mean_and_sd():
    a = triangle(measured=True, label="A1")
    b = triangle(peak_n=4.0, measured=True, label="A2")
    table = feature_table([triangle(), a, b])
    assert list(table.columns) == ["curve", "peak force [N]", "displacement at the peak [mm]", "work to the peak [mJ]",
                                   "initial stiffness [N/mm]", "residual force [N]"]
    first = table.iloc[0]
    assert (first["peak force [N]"], first["displacement at the peak [mm]"], first["work to the peak [mJ]"],
            first["initial stiffness [N/mm]"], first["residual force [N]"]) == pytest.approx((5.0, 5.0, 12.5, 1.0, 2.0))
    # one DEM run: no mean row for it; two measured replicates: mean ± SD (n - 1)
    assert list(table["curve"]) == ["run 001", "A1", "A2", "measured replicates: mean ± SD"]
    last = table.iloc[-1]
    sd = float(np.std([5.0, 4.0], ddof=1))
    assert last["peak force [N]"] == f"4.5 ± {sd:.2g}"
    assert last["work to the peak [mJ]"] == f"{(12.5 + 10.0) / 2:.4g} ± {np.std([12.5, 10.0], ddof=1):.2g}"
    assert last["displacement at the peak [mm]"] == "5 ± 0"
    # a feature undefined on one replicate leaves its mean blank
    short = feature_table([a, triangle(end_m=9e-3, measured=True, label="A3")])
    assert pd.isna(short.iloc[-1]["residual force [N]"])


def test_a_verification_run_directory_gives_its_feature_series(tmp_path):
    c = triangle()
    run = tmp_path / "verify" / "runs" / "002"
    run.mkdir(parents=True)
    # before the trigger the displacement is negative; the return stroke runs back up
    d = np.concatenate([[-2e-4, -1e-4], c.displacement_m, c.displacement_m[-2::-1][:3]])
    f = np.concatenate([[0.0, 0.0], c.force_n, [1.0, 0.5, 0.2]])
    pd.DataFrame({"t_s": np.arange(len(d)), "displacement_m": d, "force_n": f + 0.1,
                  "force_smoothed_n": f}).to_csv(run / "force_displacement.csv", index=False)
    (run / "result.json").write_text(json.dumps({
        "features": c.features, "block_seed": 20230619,
        "puncture": {"peak_series": "smoothed", "stiffness_window_start": STIFF[0], "stiffness_window_end": STIFF[1],
                     "residual_window_start": RESID[0], "residual_window_end": RESID[1], "cone": {}}}))
    got = verification_curve(run)
    assert got.label == "verification run 002 (seed 20230619)" and not got.measured
    np.testing.assert_allclose(got.displacement_m, c.displacement_m)
    np.testing.assert_allclose(got.force_n, c.force_n)            # the smoothed column, forward stroke only
    assert feature_marks(got)["peak"] == pytest.approx((5e-3, 5.0))
    (run / "result.json").write_text(json.dumps({"block_seed": 1, "puncture": {}}))
    with pytest.raises(PlugcalError, match="result.json: no curve features"):
        verification_curve(run)


def test_measured_curves_reach_the_report_with_the_features_the_targets_use():
    curves = pipeline.measured_feature_curves([EXAMPLE], {})
    table, _ = pipeline.measured_features([EXAMPLE], {})
    assert [c.label for c in curves] == list(table["replicate"]) and all(c.measured for c in curves)
    assert [c.features["peak_force_n"] for c in curves] == pytest.approx(list(table["peak_force_n"]))
    assert curves[0].stiffness_window_m == STIFF and curves[0].residual_window_m == RESID


def test_equal_values_have_no_spread_in_the_table():
    # the quick run's peaks all at the stroke's end, 3.3 mm: 3.3 ± 5.3e-16 was printed
    d = np.array([0.0, 1.1e-3, 2.2e-3, 3.3e-3])
    curves = [FeatureCurve(f"r{k}", d, d * (1000 + k), curve_features(d, d * (1000 + k), STIFF, RESID), STIFF, RESID)
              for k in range(3)]
    assert feature_table(curves).iloc[-1]["displacement at the peak [mm]"] == "3.3 ± 0"
