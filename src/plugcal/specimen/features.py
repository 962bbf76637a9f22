"""Features of a puncture force–displacement curve, one definition for the measured and the
simulated curve (issue 23, items 1–2).

A texture analyser reports more than the maximum force: the slope of the first loading,
where the peak lies, the work done up to it and the force left after the block has given
way. :func:`curve_features` computes all of them from one forward stroke; the DEM run
(:func:`plugcal.specimen.puncture.run_puncture`) and the measured-curve reader of the
workflow (:mod:`plugcal.stats.measured_curves`, joined to this module by the pipeline)
call the same function, so a simulated and a measured feature differ only by their curves.

Why here: the DEM run in :mod:`plugcal.specimen` must compute them, and ``specimen`` may
not import ``stats`` (one layer, ``tests/test_layers.py``); the reader of the measured
files is a statistics/data concern and returns plain arrays, which the pipeline (above
both) passes to this module.

Definitions (SI; *d* the displacement of the indenter counted from the trigger point, the
moment the force first reached the trigger force, as a texture analyser counts it — the
paper's TMS-Pro: 0.34 N; *F* the force on the indenter; the curve is the forward stroke
only, samples ``(d_0, F_0) … (d_n, F_n)`` with ``d`` strictly increasing, and between
samples the curve is the straight line through them):

``peak_force_n``
    F_max = max F_i [N], over the whole forward stroke.
``peak_displacement_m``
    d at the first sample where F_max is reached [m].
``work_to_peak_j``
    ∫ F dd from d_0 to the peak displacement, by the trapezoidal rule over the samples
    [J = N·m] (exact for the piecewise-linear curve; d_0 = 0 in an export that starts at
    the trigger).
``initial_stiffness_n_per_m``
    (F(b) − F(a)) / (b − a) over the stroke window [a, b] of ``stiffness_window_m``, F
    interpolated linearly [N/m]: the secant slope of the first loading, defined at any
    sampling rate (a 10 Hz export at 30 mm/s has a sample every 3 mm). NaN when the window
    is not inside [d_0, d_n].
``residual_force_n``
    The mean of the interpolated force over [d_peak + a, d_peak + b], ``residual_window_m``
    = (a, b) counted from the peak displacement [N]: what the block still carries once it
    has failed. NaN when that window passes the end of the curve.

A curve whose maximum is its last sample has no peak (the force still rises at the end of
the stroke): its peak features are those of the stroke's end and its residual force is NaN;
the measured-curve reader refuses such a curve, a DEM run reports it as it is.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import PlugcalError

#: the features, by their SI-named keys (``result.json``, ``responses.csv``, ``targets:``)
FEATURES = ("peak_force_n", "peak_displacement_m", "work_to_peak_j", "initial_stiffness_n_per_m",
            "residual_force_n")
#: the feature that is today's response ``max_force_n``
PEAK = "peak_force_n"
#: unit of each feature, for tables and messages
UNITS = {"peak_force_n": "N", "peak_displacement_m": "m", "work_to_peak_j": "J",
         "initial_stiffness_n_per_m": "N/m", "residual_force_n": "N"}


def check_window(window, name: str) -> tuple[float, float]:
    """``(a, b)`` as floats with 0 <= a < b [m]; a one-line error naming ``name`` otherwise."""
    try:
        a, b = (float(v) for v in window)
    except (TypeError, ValueError):
        raise PlugcalError(f"{name}: expected two numbers [m], got {window!r}") from None
    if not (math.isfinite(a) and math.isfinite(b) and 0.0 <= a < b):
        raise PlugcalError(f"{name}: needs 0 <= start < end [m], got [{a:g}, {b:g}]")
    return a, b


def check_curve(displacement_m, force_n, where: str = "curve", min_samples: int = 1
                ) -> tuple[np.ndarray, np.ndarray]:
    """The curve as float arrays, after the checks every feature needs.

    ``min_samples`` is 1 for a DEM run (a short stroke sampled at 10 Hz may hold one sample:
    its peak is still defined, the windowed features are NaN); a measured curve asks more.

    Raises
    ------
    PlugcalError
        Arrays of different lengths, fewer than ``min_samples`` samples, a non-finite value, or a
        displacement that does not increase strictly (a return stroke or a repeated row).
    """
    d = np.asarray(displacement_m, float).ravel()
    f = np.asarray(force_n, float).ravel()
    if d.shape != f.shape:
        raise PlugcalError(f"{where}: {d.size} displacements but {f.size} forces")
    if d.size < max(1, min_samples):
        raise PlugcalError(f"{where}: {d.size} sample(s); a curve needs at least {max(1, min_samples)}")
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(f))):
        raise PlugcalError(f"{where}: a non-finite displacement or force")
    step = np.diff(d)
    if np.any(step <= 0):
        i = int(np.flatnonzero(step <= 0)[0]) + 1
        raise PlugcalError(f"{where}: displacement is not increasing at sample {i + 1} "
                           f"({d[i - 1]:g} then {d[i]:g} m): give the forward stroke only")
    return d, f


def _trapezoid(x, y) -> float:
    """∫ y dx by the trapezoidal rule (exact for the piecewise-linear curve)."""
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def _mean_over(d, f, a, b) -> float:
    """Mean of the piecewise-linear F over [a, b] inside [d_0, d_n]: its exact integral / (b − a)."""
    inner = (d > a) & (d < b)
    x = np.concatenate([[a], d[inner], [b]])
    return _trapezoid(x, np.interp(x, d, f)) / (b - a)


def curve_features(displacement_m, force_n, stiffness_window_m, residual_window_m,
                   where: str = "curve") -> dict:
    """Every feature of one forward stroke (module docstring for the definitions).

    Parameters
    ----------
    displacement_m : array_like
        Displacement from the trigger point [m], strictly increasing.
    force_n : array_like
        Force on the indenter at those displacements [N].
    stiffness_window_m : (float, float)
        Stroke window [a, b] of the initial stiffness [m from the trigger].
    residual_window_m : (float, float)
        Window [a, b] of the residual force [m after the peak displacement].
    where : str
        Names the curve in error messages.

    Returns
    -------
    dict
        :data:`FEATURES` -> float (NaN where a window leaves the curve).
    """
    d, f = check_curve(displacement_m, force_n, where)
    sa, sb = check_window(stiffness_window_m, "stiffness window")
    ra, rb = check_window(residual_window_m, "residual window")
    ipk = int(np.argmax(f))             # the first maximum
    dpk = float(d[ipk])
    work = _trapezoid(d[:ipk + 1], f[:ipk + 1])
    inside = d[0] <= sa and sb <= d[-1]
    stiffness = float((np.interp(sb, d, f) - np.interp(sa, d, f)) / (sb - sa)) if inside else math.nan
    after = ipk < len(d) - 1 and dpk + rb <= d[-1]
    residual = _mean_over(d, f, dpk + ra, dpk + rb) if after else math.nan
    return {"peak_force_n": float(f[ipk]), "peak_displacement_m": dpk, "work_to_peak_j": work,
            "initial_stiffness_n_per_m": stiffness, "residual_force_n": residual}


def windows_of(spec) -> dict:
    """The keyword windows of :func:`curve_features` from a :class:`PunctureSpec` (or any
    object with its ``stiffness_window_*``/``residual_window_*`` attributes) [m]."""
    return {"stiffness_window_m": (spec.stiffness_window_start, spec.stiffness_window_end),
            "residual_window_m": (spec.residual_window_start, spec.residual_window_end)}
