"""The curve features (plugcal.specimen.features) on analytic curves whose peak, work,
slope and residual force are known in closed form, and on a DEM run: the same code gives
``max_force_n`` back as ``peak_force_n``."""

import math

import numpy as np
import pytest

from plugcal.errors import PlugcalError
from plugcal.specimen.features import FEATURES, curve_features, windows_of
from plugcal.specimen.puncture import PunctureSpec, run_puncture

MM = 1e-3


def triangle_plateau(d):
    """2000 N/m to 8 N at 4 mm, down to 2 N at 6 mm, then 2 N (piecewise linear) [N]."""
    return np.interp(d, [0.0, 4 * MM, 6 * MM, 12 * MM], [0.0, 8.0, 2.0, 2.0])


def test_piecewise_linear_curve_exact():
    d = np.arange(0, 121) * 0.1 * MM        # every 0.1 mm: the corners are samples
    f = curve_features(d, triangle_plateau(d), (0.0, 2 * MM), (2 * MM, 5 * MM))
    assert f["peak_force_n"] == pytest.approx(8.0, rel=1e-12)
    assert f["peak_displacement_m"] == pytest.approx(4 * MM, rel=1e-12)
    assert f["work_to_peak_j"] == pytest.approx(0.5 * 8.0 * 4 * MM, rel=1e-12)     # 0.016 J
    assert f["initial_stiffness_n_per_m"] == pytest.approx(2000.0, rel=1e-9)
    assert f["residual_force_n"] == pytest.approx(2.0, rel=1e-12)                  # 6..9 mm
    # a residual window across the falling flank: the exact mean of the broken line,
    # (5→2 N over 5–6 mm, then 2 N over 6–7 mm) / 2 mm = (3.5 + 2) / 2
    g = curve_features(d, triangle_plateau(d), (0.0, 2 * MM), (1 * MM, 3 * MM))
    assert g["residual_force_n"] == pytest.approx(2.75, rel=1e-12)


def test_windows_between_samples_are_interpolated():
    """A 10 Hz export at 30 mm/s: one sample every 3 mm; the window ends fall between them."""
    d = np.arange(0, 5) * 3 * MM             # 0, 3, 6, 9, 12 mm
    f = curve_features(d, triangle_plateau(d), (0.5 * MM, 2.5 * MM), (1 * MM, 2 * MM))
    # the sampled curve is the line through (0, 0), (3 mm, 6 N), (6 mm, 2 N), ...
    assert f["peak_force_n"] == pytest.approx(6.0)
    assert f["peak_displacement_m"] == pytest.approx(3 * MM)
    assert f["initial_stiffness_n_per_m"] == pytest.approx(2000.0, rel=1e-9)
    # over 4–5 mm of the sampled line 6 N -> 2 N in 3 mm: F = 6 - 4/3 (d - 3 mm)/mm, mean at 4.5 mm
    assert f["residual_force_n"] == pytest.approx(6.0 - 4.0 / 3.0 * 1.5, rel=1e-12)


def test_sine_curve_closed_form():
    A, L = 5.0, 10 * MM
    d = np.linspace(0.0, L, 20001)
    f = curve_features(d, A * np.sin(np.pi * d / L), (0.0, 1 * MM), (1 * MM, 3 * MM))
    assert f["peak_force_n"] == pytest.approx(A, rel=1e-9)
    assert f["peak_displacement_m"] == pytest.approx(L / 2, abs=L / 20000)
    assert f["work_to_peak_j"] == pytest.approx(A * L / np.pi, rel=1e-7)
    assert f["initial_stiffness_n_per_m"] == pytest.approx(A * np.sin(np.pi * 0.1) / (1 * MM), rel=1e-7)
    # after the peak F = A cos(pi u / L): the mean over u in [1, 3] mm
    mean = A * L / np.pi * (np.sin(np.pi * 0.3) - np.sin(np.pi * 0.1)) / (2 * MM)
    assert f["residual_force_n"] == pytest.approx(mean, rel=1e-7)


def test_features_undefined_outside_the_curve_and_without_a_peak():
    d = np.linspace(0.0, 3 * MM, 31)
    rising = 1000.0 * d
    f = curve_features(d, rising, (0.0, 4 * MM), (1 * MM, 2 * MM))
    assert f["peak_displacement_m"] == pytest.approx(3 * MM)
    assert math.isnan(f["initial_stiffness_n_per_m"]) and math.isnan(f["residual_force_n"])
    # one sample (a short DEM stroke at 10 Hz): the peak is defined, the rest is not
    one = curve_features([0.0], [0.4], (0.0, 1 * MM), (1 * MM, 2 * MM))
    assert one["peak_force_n"] == 0.4 and one["work_to_peak_j"] == 0.0
    assert math.isnan(one["initial_stiffness_n_per_m"])


@pytest.mark.parametrize("d, f, match", [
    ([0.0, 1e-3, 1e-3], [0.0, 1.0, 2.0], "not increasing at sample 3"),
    ([0.0, 2e-3, 1e-3], [0.0, 1.0, 2.0], "not increasing at sample 3"),
    ([0.0, 1e-3], [0.0, 1.0, 2.0], "2 displacements but 3 forces"),
    ([0.0, np.nan], [0.0, 1.0], "non-finite"),
])
def test_bad_curves(d, f, match):
    with pytest.raises(PlugcalError, match=match):
        curve_features(d, f, (0.0, 1e-3), (1e-3, 2e-3))


@pytest.mark.parametrize("window, match", [((2e-3, 1e-3), "start < end"), ((-1e-3, 1e-3), "start < end"),
                                           (("a", 1e-3), "expected two numbers")])
def test_bad_windows(window, match):
    with pytest.raises(PlugcalError, match=match):
        curve_features([0.0, 1e-3], [0.0, 1.0], window, (1e-3, 2e-3))
    with pytest.raises(PlugcalError, match="puncture.stiffness_window"):
        PunctureSpec(stiffness_window_start=2e-3, stiffness_window_end=1e-3).validate()


@pytest.mark.parametrize("series", ["smoothed", "sampled"])
def test_a_dem_run_records_the_features_of_its_peak_series(small_block, materials, series):
    from test_specimen_puncture import BASE, SPEC

    spec = PunctureSpec(**{**SPEC.__dict__, "peak_series": series, "sample_interval": 0.01,
                           "stiffness_window_end": 0.5 * MM, "residual_window_start": 0.2 * MM,
                           "residual_window_end": 0.6 * MM})
    run = run_puncture(small_block, BASE, spec, *materials)
    res, curve = run["result"], run["curve"]
    feats = res["features"]
    assert set(feats) == set(FEATURES)
    # the peak is today's response, bit for bit
    assert feats["peak_force_n"] == res["max_force_n"]
    if series == "smoothed":
        assert feats["peak_displacement_m"] == res["displacement_at_max_m"]
        fwd = curve[(curve["displacement_m"] >= 0) & (curve.index <= curve["displacement_m"].idxmax())]
        d, f = fwd["displacement_m"].to_numpy(), fwd["force_smoothed_n"].to_numpy()
    else:
        d, f = run["samples"]["displacement_m"].to_numpy(), run["samples"]["force_n"].to_numpy()
    # the same features as the code of a measured curve gives on the written curve
    again = curve_features(d, f, **windows_of(spec))
    assert again == pytest.approx(feats, nan_ok=True)
    assert feats["work_to_peak_j"] > 0 and feats["initial_stiffness_n_per_m"] > 0
