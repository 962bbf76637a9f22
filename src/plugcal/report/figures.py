"""Matplotlib (Agg) figures for the statistics pages and the report; the chart functions
return PNG bytes (:func:`feature_curves_figure` the figure itself, :func:`feature_marks`
the coordinates it marks).

Natural-unit axes are labelled in display units (x10^6 N/m^3, mm) only here, via the
``display_scale`` / ``units`` arguments; the data passed in are SI.
"""

from __future__ import annotations

import io
import itertools
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> bytes:
    plt = _plt()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def pareto_chart(terms: Sequence[str], t_values: Sequence[float], t_critical: float, alpha: float = 0.05, title: str = "") -> bytes:
    """Pareto chart of standardised effects |T| with the t(1 - alpha/2, df_E) line (Minitab style)."""
    plt = _plt()
    t = np.abs(np.asarray(t_values, float))
    order = np.argsort(t)  # largest at the top
    fig, ax = plt.subplots(figsize=(6, 0.45 * len(t) + 1.2))
    colors = ["#2a6" if t[i] > t_critical else "#89a" for i in order]
    ax.barh([terms[i] for i in order], t[order], color=colors)
    ax.axvline(t_critical, color="#c33", ls="--", lw=1.2, label=f"t(1 - alpha/2, df) = {t_critical:.3f}")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_xlabel("Standardized effect |T| [-]")
    ax.set_title(title or f"Pareto chart of the standardized effects (alpha = {alpha:g})", fontsize=10)
    return _png(fig)


def ascent_path_chart(steps: Sequence[int], relative_error_percent: Sequence[float], best: int | None = None,
                      responses: Sequence[float] | None = None, target: float | None = None, response_label: str = "Response") -> bytes:
    """Relative error (%) along the ascent path, best step marked; responses on a twin axis."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(steps, relative_error_percent, "o-", color="#c33", label="relative error e (%)")
    ax.set_xlabel("Path step (number)")
    ax.set_ylabel("Relative error e (%)", color="#c33")
    if best is not None:
        i = list(steps).index(best)
        ax.plot([best], [relative_error_percent[i]], "s", ms=12, mfc="none", mec="k", label=f"best step {best}")
    if responses is not None:
        ax2 = ax.twinx()
        ax2.plot(steps, responses, "^--", color="#36a", label=response_label)
        ax2.set_ylabel(response_label, color="#36a")
        if target is not None:
            ax2.axhline(target, color="#36a", lw=0.8, ls=":")
    ax.legend(loc="upper center", fontsize=8)
    ax.set_title("Steepest-ascent path", fontsize=10)
    return _png(fig)


def _axis_label(name, levels, j, display_scale, units):
    if levels is None:
        return f"{name} (coded)"
    unit = (units or {}).get(name, "")
    return f"{name} [{unit}]" if unit else name


def response_surfaces(model, display_scale: Mapping[str, float] | None = None, units: Mapping[str, str] | None = None,
                      n: int = 41, kind: str = "contour", response_label: str | None = None) -> list[tuple[str, bytes]]:
    """One contour (``kind="contour"``) or 3-D surface (``"surface"``) per factor pair,
    other factors at the centre. Returns ``[(pair label, png), ...]``.

    ``response_label`` labels the z-axis (surface) or colour bar (contour) with its unit,
    e.g. ``"max puncture force [N]"``; default the model's response name."""
    zlabel = response_label or model.response
    plt = _plt()
    k = len(model.factors)
    out = []
    g = np.linspace(-1, 1, n)
    for i, j in itertools.combinations(range(k), 2):
        A, B = np.meshgrid(g, g)
        pts = np.zeros((n * n, k))
        pts[:, i] = A.ravel()
        pts[:, j] = B.ravel()
        Z = model.predict(pts).reshape(n, n)
        xa, xb = A, B
        if model.levels is not None:
            nat = model.levels.to_natural(pts)
            si = (display_scale or {})
            xa = (nat[:, i] / si.get(model.factors[i], 1.0)).reshape(n, n)
            xb = (nat[:, j] / si.get(model.factors[j], 1.0)).reshape(n, n)
        la = _axis_label(model.factors[i], model.levels, i, display_scale, units)
        lb = _axis_label(model.factors[j], model.levels, j, display_scale, units)
        if kind == "surface":
            fig = plt.figure(figsize=(5.5, 4.5))
            ax = fig.add_subplot(projection="3d")
            ax.plot_surface(xa, xb, Z, cmap="viridis", linewidth=0)
            ax.set_zlabel(zlabel)
        else:
            fig, ax = plt.subplots(figsize=(5.2, 4.2))
            cs = ax.contourf(xa, xb, Z, levels=15, cmap="viridis")
            ax.contour(xa, xb, Z, levels=15, colors="k", linewidths=0.3)
            fig.colorbar(cs, ax=ax, label=zlabel)
        ax.set_xlabel(la)
        ax.set_ylabel(lb)
        others = [model.factors[m] for m in range(k) if m not in (i, j)]
        ax.set_title(f"{model.response} vs {model.factors[i]}, {model.factors[j]}" + (f" ({', '.join(others)} at centre)" if others else ""), fontsize=9)
        out.append((f"{model.factors[i]}-{model.factors[j]}", _png(fig)))
    return out


def level_set_contours(model, target: float, chosen_coded: Sequence[float] | None = None, reference_coded: Sequence[float] | None = None,
                       n: int = 61, response_label: str | None = None, band: tuple[float, float] | None = None) -> bytes:
    """The target level set y_hat = T in coded units: for 3 factors, slices of the first two
    factors at several values of the third; for 2 factors a single panel. ``response_label``
    (e.g. ``"max puncture force [N]"``) labels the colour bar; default the response name.
    ``band`` = (low, high) [response units], e.g. the target +- the prediction-interval
    half-width: the points with low <= y_hat <= high are hatched, its edges dashed."""
    plt = _plt()
    k = len(model.factors)
    g = np.linspace(-1, 1, n)
    A, B = np.meshgrid(g, g)
    if k == 2:
        slices = [None]
    else:
        # slices of the third factor exactly through the marked points, and at -1, 0, +1
        # where no marked slice is near (-0.01 beside 0.00 would be the same picture twice)
        slices = []
        for v in [float(p[2]) for p in (chosen_coded, reference_coded) if p is not None]:
            if not any(abs(v - w) < 1e-3 for w in slices):
                slices.append(v)
        slices += [v for v in (-1.0, 0.0, 1.0) if not any(abs(v - w) < 0.1 for w in slices)]
        slices.sort()
    others_at_centre = k > 3
    fig, axes = plt.subplots(1, len(slices), figsize=(3.4 * len(slices) + 1.0, 3.6), squeeze=False,
                             sharey=True, constrained_layout=True)
    for ax, s in zip(axes[0], slices):
        pts = np.zeros((n * n, k))
        pts[:, 0], pts[:, 1] = A.ravel(), B.ravel()
        if s is not None:
            pts[:, 2] = s
        Z = model.predict(pts).reshape(n, n)
        cs = ax.contourf(A, B, Z, levels=12, cmap="viridis", alpha=0.8)
        if band is not None:
            ax.contourf(A, B, Z, levels=[band[0], band[1]], colors="none", hatches=["///"])
            ax.contour(A, B, Z, levels=[band[0], band[1]], colors="w", linewidths=1.2, linestyles="--")
        ax.contour(A, B, Z, levels=[target], colors="r", linewidths=2)
        if chosen_coded is not None and (s is None or abs(chosen_coded[2] - s) < 1e-3):
            ax.plot(chosen_coded[0], chosen_coded[1], "w*", ms=12, mec="k")
        if reference_coded is not None and (s is None or abs(reference_coded[2] - s) < 1e-3):
            ax.plot(reference_coded[0], reference_coded[1], "kx", ms=9)
        ax.set_xlabel(f"{model.factors[0]} (coded)")
        if ax is axes[0][0]:
            ax.set_ylabel(f"{model.factors[1]} (coded)")
        ax.set_title(f"{model.factors[2]} = {s:+.2f}" if s is not None else "", fontsize=9)
    fig.colorbar(cs, ax=axes[0].tolist(), label=response_label or model.response, shrink=0.8)
    marks = [m for m, p in (("* chosen", chosen_coded), ("x reference", reference_coded)) if p is not None]
    if band is not None:
        marks.append(f"hatched: {band[0]:.3g} to {band[1]:.3g} (prediction band)")
    fig.suptitle(f"Level set {model.response} = {target:g} (red)" + "".join(f"; {m}" for m in marks)
                 + ("; further factors at the centre" if others_at_centre else ""), fontsize=10)
    return _png(fig)


def verification_chart(simulated: Sequence[float], reference: float, physical_sd: float | None = None,
                       physical: Sequence[float] | None = None, unit: str = "N", label: str = "Maximum puncture force") -> bytes:
    """Simulated replicates beside the physical reference (mean +- sd if given)."""
    plt = _plt()
    sim = np.asarray(simulated, float)
    fig, ax = plt.subplots(figsize=(4.5, 3.6))
    ax.plot(np.zeros(len(sim)) + 1, sim, "o", color="#36a", label="simulated replicates")
    ax.errorbar([1.15], [sim.mean()], yerr=[sim.std(ddof=1)] if len(sim) > 1 else None, fmt="s", color="#36a", capsize=4, label="simulated mean +- sd")
    if physical is not None:
        ph = np.asarray(physical, float)
        ax.plot(np.zeros(len(ph)), ph, "o", color="#a63", alpha=0.6, label="physical replicates")
    ax.errorbar([0.15], [reference], yerr=[physical_sd] if physical_sd else None, fmt="D", color="#a63", capsize=4,
                label="physical mean" + (" +- sd" if physical_sd else ""))
    ax.set_xticks([0, 1], ["physical", "simulated"])
    ax.set_xlim(-0.6, 1.6)
    ax.set_ylabel(f"{label} [{unit}]")
    ax.legend(fontsize=7)
    return _png(fig)


def half_normal_plot(labels: Sequence[str], effects: Sequence[float], pse: float, me: float, sme: float,
                     unit: str = "N", title: str = "") -> bytes:
    """Half-normal plot of the effects (Daniel 1959) with Lenth's (1989) PSE, ME and SME.

    x: |effect| [``unit``]; y: half-normal quantile Phi^-1(0.5 + 0.5 (i - 0.5)/m) of the i-th
    smallest [-]. Inactive effects lie near the line |effect| = PSE x quantile; ME and SME
    are drawn as vertical lines; effects beyond ME are labelled in red.
    """
    from scipy import stats

    plt = _plt()
    e = np.abs(np.asarray(effects, float))
    order = np.argsort(e, kind="stable")
    m = len(e)
    q = stats.norm.ppf(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m)
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(e[order], q, "o", color="#36a", label="effects")
    top = max(e.max(), sme) * 1.08
    qq = np.linspace(0, q[-1] * 1.05, 20)
    ax.plot(pse * qq, qq, "-", color="#888", lw=1, label=f"PSE = {pse:.3g} {unit} (slope 1/PSE)")
    ax.axvline(me, color="#c90", ls="--", lw=1.2, label=f"ME = {me:.3g} {unit}")
    ax.axvline(sme, color="#c33", ls=":", lw=1.4, label=f"SME = {sme:.3g} {unit}")
    for rank, i in enumerate(order):
        if rank >= m - 4 or e[i] > me:  # the largest few, and every effect beyond ME
            ax.annotate(labels[i], (e[i], q[rank]), textcoords="offset points", xytext=(4, -3), fontsize=7,
                        color="#c33" if e[i] > me else "#333")
    ax.set_xlim(0, top)
    ax.set_xlabel(f"|effect| [{unit}]")
    ax.set_ylabel("half-normal quantile [-]")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(title or "Half-normal plot of the effects (Lenth's method)", fontsize=10)
    return _png(fig)


# ---------------------------------------------------------------- force–displacement curves with features
#: display edge of the curve features (issue 23, item 5): (column head with unit, multiplier
#: from SI); mm and mJ because a texture analyser's export and the figure's axis are in mm
FEATURE_DISPLAY = {
    "peak_force_n": ("peak force [N]", 1.0),
    "peak_displacement_m": ("displacement at the peak [mm]", 1e3),
    "work_to_peak_j": ("work to the peak [mJ]", 1e3),
    "initial_stiffness_n_per_m": ("initial stiffness [N/mm]", 1e-3),
    "residual_force_n": ("residual force [N]", 1.0),
}


@dataclass(frozen=True, eq=False)
class FeatureCurve:
    """One force–displacement curve with the features computed from it (SI throughout).

    Attributes
    ----------
    label : str
        Legend and table name, e.g. ``"verification run 001"`` or ``"c.csv:A1"``.
    displacement_m : ndarray
        Displacement from the trigger point [m], the series the features were computed on.
    force_n : ndarray
        Force on the indenter at those displacements [N].
    features : mapping
        :data:`plugcal.specimen.features.FEATURES` -> value [SI] (NaN where undefined).
    stiffness_window_m, residual_window_m : (float, float)
        The windows the features used [m] (the residual's counted from the peak).
    measured : bool
        A measured replicate (drawn in grey, square peak marker) rather than a DEM run.
    """

    label: str
    displacement_m: np.ndarray
    force_n: np.ndarray
    features: Mapping[str, float]
    stiffness_window_m: tuple[float, float]
    residual_window_m: tuple[float, float]
    measured: bool = False


def feature_marks(curve: FeatureCurve) -> dict:
    """Where the features of ``curve`` are drawn, in data coordinates [m, N].

    Returns
    -------
    dict
        ``peak``: ``(d, F)`` of the peak; ``stiffness``: ``((a, F(a)), (b, F(a) + k (b - a)))``,
        the secant over the stiffness window with the recorded slope k [N/m] (F(a)
        interpolated on the curve, so the segment lies on it at both ends); ``residual``:
        ``(d_peak + a, d_peak + b, mean force)``, the span the residual force is averaged
        over and its value. A mark is None where its feature is NaN (its window leaves the
        curve).
    """
    f = curve.features
    d, force = np.asarray(curve.displacement_m, float), np.asarray(curve.force_n, float)

    def defined(*keys):
        return all(np.isfinite(float(f.get(k, np.nan))) for k in keys)

    marks = {"peak": None, "stiffness": None, "residual": None}
    if defined("peak_force_n", "peak_displacement_m"):
        marks["peak"] = (float(f["peak_displacement_m"]), float(f["peak_force_n"]))
    if defined("initial_stiffness_n_per_m"):
        a, b = (float(v) for v in curve.stiffness_window_m)
        fa = float(np.interp(a, d, force))
        marks["stiffness"] = ((a, fa), (b, fa + float(f["initial_stiffness_n_per_m"]) * (b - a)))
    if defined("residual_force_n", "peak_displacement_m"):
        a, b = (float(f["peak_displacement_m"]) + float(v) for v in curve.residual_window_m)
        marks["residual"] = (a, b, float(f["residual_force_n"]))
    return marks


def feature_curves_figure(curves: Sequence[FeatureCurve], title: str = ""):
    """The matplotlib figure of :func:`feature_curves_chart` (for tests of what it draws).

    Each curve in its colour (the measured ones in greys, dashed), with its features marked:
    the peak as a marker (artist label ``peak: <label>``), the initial-stiffness secant as a
    thick segment (``stiffness: <label>``), the residual window as a shaded span with its
    mean as a line (``residual: <label>``). Axes in mm and N: SI is converted here only.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.2, 4.2))
    n_meas = sum(c.measured for c in curves)
    sim_colours = plt.get_cmap("tab10")
    grey = plt.get_cmap("Greys")
    mm = 1e3
    k_sim = k_meas = 0
    for c in curves:
        # measured replicates in greys, dashed, so the DEM runs' colours stay readable beside them
        if c.measured:
            colour, style, marker = grey(0.45 + 0.45 * k_meas / max(n_meas - 1, 1)), "--", "s"
            k_meas += 1
        else:
            colour, style, marker = sim_colours(k_sim % sim_colours.N), "-", "o"
            k_sim += 1
        ax.plot(np.asarray(c.displacement_m) * mm, c.force_n, style, lw=1.0, color=colour, label=c.label)
        m = feature_marks(c)
        if m["peak"]:
            ax.plot([m["peak"][0] * mm], [m["peak"][1]], marker, ms=7, mfc=colour, mec="k", mew=0.8,
                    ls="none", label=f"_peak: {c.label}", gid=f"peak: {c.label}")
        if m["stiffness"]:
            (a, fa), (b, fb) = m["stiffness"]
            # ticks at the window's ends: the secant lies on the curve and would not show where it stops
            ax.plot([a * mm, b * mm], [fa, fb], "-", lw=3.2, color=colour, alpha=0.55, solid_capstyle="butt",
                    marker="|", ms=11, mew=1.6, mec="k",
                    label=f"_stiffness: {c.label}", gid=f"stiffness: {c.label}")
        if m["residual"]:
            a, b, level = m["residual"]
            ax.axvspan(a * mm, b * mm, color=colour, alpha=0.08, lw=0)
            ax.plot([a * mm, b * mm], [level, level], ":", lw=2.0, color=colour,
                    label=f"_residual: {c.label}", gid=f"residual: {c.label}")
    # one legend entry per kind of mark, beside the curves' own entries
    keys = [Line2D([], [], marker="o", ls="none", mfc="w", mec="k", label="peak force (square: measured)"),
            Line2D([], [], lw=3.2, color="#888", alpha=0.55, marker="|", ms=11, mew=1.6, mec="k",
                   label="initial-stiffness secant, window ends ticked"),
            Patch(color="#888", alpha=0.25, label="residual window, its mean dotted")]
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + keys, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              title="curves and features", title_fontsize=7)
    ax.set_xlabel("displacement from the trigger point [mm]")
    ax.set_ylabel("force [N]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.set_title(title or "Force–displacement curves with their features", fontsize=10)
    return fig


def feature_curves_chart(curves: Sequence[FeatureCurve], title: str = "") -> bytes:
    """PNG of the force–displacement curves with their features marked
    (:func:`feature_curves_figure`)."""
    return _png(feature_curves_figure(curves, title))
