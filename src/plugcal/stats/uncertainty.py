"""How well the calibration data determine each calibrated parameter (issue 22, item 3).

Two views of the uncertainty of the point chosen on the fitted response surface
(a :class:`~plugcal.stats.quadratic.QuadraticResult`, coded units):

* the **prediction band**: every point of the design box whose predicted force lies within
  target ± h, h the half-width of the prediction interval of one new run at the chosen
  optimum (t(1 - alpha/2, df_resid) x se_pred). Per factor, its range over that set (jointly,
  the other factors free in the box) and along the factor alone (the others at the
  calibrated values), as a share of the design range;
* a **parametric bootstrap** of the specimen-to-specimen variance: responses resampled as
  fitted value + N(0, s^2) (s the model's residual SD, or the pure-error SD of the
  replicated points), the Box-Behnken refitted on the same design matrix and the
  optimisation rule re-run on each refit; the (1 - level) percentile interval of each
  calibrated factor.

A factor is *determined* when its range over the band covers less than ``threshold`` (half)
of the design range; *determined given the others* when only the range along it alone is
that narrow (the target fixes a combination of the factors, not each one); otherwise *not
determined*. Units: coded (-1..+1) and natural (SI) as the model's levels; forces in N.
"""

from __future__ import annotations

import dataclasses
from typing import Mapping, Sequence

import numpy as np

from ..errors import PlugcalError
from .ols import fit_ols, pure_error
from .optimize import _nearest_on_level_set, level_set_points
from .quadratic import QuadraticResult

VERDICTS = ("determined", "determined given the others", "not determined")


def band_half_width(model: QuadraticResult, x_coded: Sequence[float], alpha: float | None = None) -> float:
    """Half-width [N] of the prediction interval of one new run at ``x_coded``."""
    p = model.prediction(np.asarray(x_coded, float), alpha=alpha)
    return float(p["pi_high"] - p["mean"])


def _verdict(joint_share: float, alone_share: float, threshold: float) -> str:
    if joint_share < threshold:
        return VERDICTS[0]
    if alone_share < threshold:
        return VERDICTS[1]
    return VERDICTS[2]


def prediction_band_ranges(model: QuadraticResult, target: float, chosen_coded: Sequence[float],
                           half_width: float | None = None, alpha: float | None = None, n_grid: int = 41,
                           threshold: float = 0.5) -> dict:
    """Per factor, the range of the set {x in [-1, 1]^k : |y_hat(x) - target| <= h}.

    Parameters
    ----------
    model : QuadraticResult
    target : float
        Target force [N].
    chosen_coded : sequence of float
        The calibrated point (coded).
    half_width : float, optional
        h [N]; default the PI half-width at ``chosen_coded`` (:func:`band_half_width`).
    alpha : float, optional
        PI level (default the model's).
    n_grid : int
        Grid points per factor for the joint set (coded resolution 2/(n_grid - 1)) and
        ten times as many along a factor alone.
    threshold : float
        Share of the design range below which a range counts as narrow.

    Returns
    -------
    dict
        ``target``, ``half_width``, ``low``, ``high`` (the band [N]), ``alpha``, ``grid``,
        ``share_of_box`` (fraction of the grid inside the band), ``threshold`` and
        ``factors``: one dict per factor with ``factor``, ``chosen_coded``,
        ``joint_min_coded``/``joint_max_coded``, ``alone_min_coded``/``alone_max_coded``,
        the same ``_natural`` (SI, min <= max) where the model has levels,
        ``joint_share``/``alone_share`` (of the design range) and ``verdict``.
    """
    k = len(model.factors)
    x0 = np.asarray(chosen_coded, float)
    a = model.alpha if alpha is None else float(alpha)
    h = band_half_width(model, x0, a) if half_width is None else float(half_width)
    g = np.linspace(-1.0, 1.0, int(n_grid))
    mesh = np.array(np.meshgrid(*[g] * k, indexing="ij")).reshape(k, -1).T
    inside = np.abs(model.predict(mesh) - target) <= h
    pts = mesh[inside]
    g1 = np.linspace(-1.0, 1.0, 10 * (int(n_grid) - 1) + 1)
    rows = []
    for j, f in enumerate(model.factors):
        line = np.repeat(x0[None, :], len(g1), axis=0)
        line[:, j] = g1
        on = g1[np.abs(model.predict(line) - target) <= h]
        jmin, jmax = (float(pts[:, j].min()), float(pts[:, j].max())) if len(pts) else (x0[j], x0[j])
        amin, amax = (float(on.min()), float(on.max())) if len(on) else (x0[j], x0[j])
        row = {"factor": f, "chosen_coded": float(x0[j]), "joint_min_coded": jmin, "joint_max_coded": jmax,
               "alone_min_coded": amin, "alone_max_coded": amax,
               "joint_share": (jmax - jmin) / 2.0, "alone_share": (amax - amin) / 2.0}
        if model.levels is not None:
            c, hr = float(model.levels.center[j]), float(model.levels.half_range[j])
            for kind, lo, hi in (("joint", jmin, jmax), ("alone", amin, amax)):
                v = sorted((c + hr * lo, c + hr * hi))
                row[f"{kind}_min_natural"], row[f"{kind}_max_natural"] = v
        row["verdict"] = _verdict(row["joint_share"], row["alone_share"], threshold)
        rows.append(row)
    return {"target": float(target), "half_width": h, "low": float(target) - h, "high": float(target) + h,
            "alpha": a, "grid": int(n_grid), "share_of_box": float(inside.mean()), "threshold": float(threshold),
            "factors": rows}


def refit(model: QuadraticResult, y) -> QuadraticResult:
    """The model refitted to responses ``y`` (the response's unit, N) on its own design
    matrix (no new design)."""
    return dataclasses.replace(model, fit=fit_ols(model.fit.X, y, model.fit.terms))


def quadratic_form(model: QuadraticResult) -> tuple[float, np.ndarray, np.ndarray]:
    """``(c, b, A)`` with y_hat(x) = c + b'x + x'Ax in coded units (A symmetric)."""
    k = len(model.factors)
    c, b, A = 0.0, np.zeros(k), np.zeros((k, k))
    for e, beta in zip(model.exponents, model.fit.beta):
        e = np.asarray(e)
        idx = np.flatnonzero(e)
        if e.sum() == 0:
            c = float(beta)
        elif e.sum() == 1:
            b[idx[0]] = beta
        elif len(idx) == 1:  # x_j^2
            A[idx[0], idx[0]] = beta
        else:  # x_i x_j
            A[idx[0], idx[1]] = A[idx[1], idx[0]] = beta / 2.0
    return c, b, A


def _nearest_by_lagrange(model: QuadraticResult, target: float, ref: np.ndarray, bounds: float) -> np.ndarray | None:
    """min |x - ref| s.t. y_hat(x) = target by the Lagrange condition (I + lam A) x = ref - lam b/2,
    x(lam) by the eigen-decomposition of A and the root in lam nearest 0 on the interval where
    I + lam A is positive definite (the global minimum of the distance); None if it lies
    outside the box or no root is found there."""
    from scipy import optimize

    c, b, A = quadratic_form(model)
    mu, V = np.linalg.eigh(A)
    rb, bb = V.T @ ref, V.T @ b
    lo = max([-1.0 / m for m in mu if m > 0], default=-1e6) + 1e-9
    hi = min([-1.0 / m for m in mu if m < 0], default=1e6) - 1e-9

    def x_of(lam):
        return V @ ((rb - 0.5 * lam * bb) / (1.0 + lam * mu))

    def phi(lam):
        x = x_of(lam)
        return c + b @ x + x @ A @ x - target

    lam = np.concatenate([-np.geomspace(1e-8, -lo, 150)[::-1], [0.0], np.geomspace(1e-8, hi, 150)]) \
        if lo < 0 < hi else np.linspace(lo, hi, 301)
    f = np.array([phi(v) for v in lam])
    best = None
    for i in np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0):
        r = optimize.brentq(phi, lam[i], lam[i + 1], xtol=1e-15) if f[i] != f[i + 1] else lam[i]
        x = x_of(r)
        d = float(np.linalg.norm(x - ref))
        if best is None or d < best[1]:
            best = (x, d)
    if best is None or np.max(np.abs(best[0])) > bounds + 1e-12:
        return None
    return best[0]


def choose_on_level_set(model: QuadraticResult, target: float, reference_coded: Sequence[float] | None = None,
                        starts: Sequence[Sequence[float]] = (), n_grid: int = 7, bounds: float = 1.0) -> np.ndarray | None:
    """The point of y_hat = target in the box nearest ``reference_coded`` (default the
    centre): the rule ``center`` / ``nearest_to`` of :func:`~plugcal.stats.optimize.optimize_to_target`.

    First in closed form (the Lagrange condition, :func:`quadratic_form`); when that point
    leaves the box, by the optimiser's own projection (SLSQP) from ``starts`` and the
    level-set points nearest the reference. ``None`` if the box holds no such point."""
    k = len(model.factors)
    ref = np.zeros(k) if reference_coded is None else np.asarray(reference_coded, float)
    x = _nearest_by_lagrange(model, target, ref, bounds)
    if x is not None:
        return x
    cand = level_set_points(model, target, n_grid=n_grid, bounds=bounds)
    near = cand[np.argsort(np.linalg.norm(cand - ref, axis=1))[:4]] if len(cand) else np.zeros((0, k))
    st = [np.asarray(s, float) for s in starts] + list(near)
    if not st:
        return None
    found = _nearest_on_level_set(model, target, ref, st, bounds)
    return None if found is None else found[0]


def bootstrap_optimum(model: QuadraticResult, target: float, chosen_coded: Sequence[float], rule: str = "center",
                      reference_coded: Sequence[float] | None = None, n_draws: int = 500, seed: int = 0,
                      sd: str | float = "residual", level: float = 0.90, threshold: float = 0.5) -> dict:
    """Parametric bootstrap of the calibrated point: refit on resampled responses, re-choose.

    Parameters
    ----------
    model : QuadraticResult
    target : float
        Target force [N].
    chosen_coded : sequence of float
        The calibrated point (coded); a start of every re-choice.
    rule : {"center", "nearest_to"}
        The optimisation rule (``optimise.rule``); ``nearest_to`` needs ``reference_coded``.
    n_draws : int
    seed : int
    sd : {"residual", "pure_error"} or float
        The specimen-to-specimen SD [N] of the resampled responses: the model's residual SD
        sqrt(MSE), the pure-error SD of its replicated points, or a number.
    level : float
        Coverage of the percentile interval (0.90: the 5th and 95th percentiles).
    threshold : float
        Share of the design range above which an interval "covers most of it".

    Returns
    -------
    dict
        ``n_draws``, ``n_failed`` (draws with no point on the target in the box), ``seed``,
        ``sd_source``, ``sd``, ``level``, ``rule``, ``threshold`` and ``factors``: per factor
        ``factor``, ``chosen_coded``, ``low_coded``/``high_coded`` (percentiles),
        ``sd_coded``, the ``_natural`` ones (SI, low <= high), ``share`` (of the design range)
        and ``covers_most`` (share >= threshold).
    """
    if rule not in ("center", "nearest_to"):
        raise PlugcalError(f"the bootstrap re-runs the rules center and nearest_to, not {rule!r}")
    if rule == "nearest_to" and reference_coded is None:
        raise PlugcalError("rule 'nearest_to' needs a reference point")
    if isinstance(sd, str):
        if sd == "residual":
            s = float(np.sqrt(model.fit.mse))
        elif sd == "pure_error":
            # a surface fitted on one specimen: the centre point's spread across specimens
            eff = model.specimen_effect
            ss, df, _ = (pure_error(model.data_coded, model.fit.y) if eff is None
                         else (eff["sd"] ** 2 * eff["df"], eff["df"], None))
            if df == 0:
                raise PlugcalError("no replicated design points: no pure-error SD to resample with")
            s = float(np.sqrt(ss / df))
        else:
            raise PlugcalError(f"sd must be 'residual', 'pure_error' or a number, got {sd!r}")
        source = sd
    else:
        s, source = float(sd), "given"
    x0 = np.asarray(chosen_coded, float)
    ref = None if rule == "center" else reference_coded
    rng = np.random.default_rng(int(seed))
    fitted = model.fit.fitted
    draws, failed = [], 0
    for _ in range(int(n_draws)):
        m = refit(model, fitted + rng.normal(0.0, s, size=len(fitted)))
        x = choose_on_level_set(m, target, ref, starts=[x0])
        if x is None:
            failed += 1
        else:
            draws.append(x)
    arr = np.array(draws).reshape(-1, len(model.factors))
    q = 100 * (1 - level) / 2
    rows = []
    for j, f in enumerate(model.factors):
        lo, hi = (np.percentile(arr[:, j], [q, 100 - q]) if len(arr) else (np.nan, np.nan))
        row = {"factor": f, "chosen_coded": float(x0[j]), "low_coded": float(lo), "high_coded": float(hi),
               "sd_coded": float(np.std(arr[:, j], ddof=1)) if len(arr) > 1 else float("nan"),
               "share": float(hi - lo) / 2.0}
        if model.levels is not None:
            c, hr = float(model.levels.center[j]), float(model.levels.half_range[j])
            row["low_natural"], row["high_natural"] = sorted((c + hr * lo, c + hr * hi))
            row["chosen_natural"] = c + hr * float(x0[j])
        row["covers_most"] = bool(row["share"] >= threshold)
        rows.append(row)
    return {"n_draws": int(n_draws), "n_failed": failed, "seed": int(seed), "sd_source": source, "sd": s,
            "level": float(level), "rule": rule, "threshold": float(threshold), "factors": rows}


def parameter_uncertainty(model: QuadraticResult, target: float, chosen_coded: Sequence[float] | Mapping[str, float],
                          rule: str = "center", reference_coded: Sequence[float] | None = None, n_draws: int = 500,
                          seed: int = 0, sd: str | float = "residual", level: float = 0.90,
                          threshold: float = 0.5, alpha: float | None = None, n_grid: int = 41) -> dict:
    """Both views and the verdict per factor (what the ``optimise`` stage writes to
    ``results/optimum/uncertainty.json``).

    Returns
    -------
    dict
        ``band`` (:func:`prediction_band_ranges`), ``bootstrap`` (:func:`bootstrap_optimum`)
        and ``verdicts``: ``{factor: verdict}`` from the band (:data:`VERDICTS`), a factor
        whose bootstrap interval covers most of its range being ``not determined`` whatever
        the band says.
    """
    if isinstance(chosen_coded, Mapping):
        chosen_coded = [float(chosen_coded[f]) for f in model.factors]
    band = prediction_band_ranges(model, target, chosen_coded, alpha=alpha, n_grid=n_grid, threshold=threshold)
    boot = bootstrap_optimum(model, target, chosen_coded, rule=rule, reference_coded=reference_coded,
                             n_draws=n_draws, seed=seed, sd=sd, level=level, threshold=threshold)
    verdicts = {}
    for b, r in zip(band["factors"], boot["factors"]):
        verdicts[b["factor"]] = VERDICTS[2] if r["covers_most"] else b["verdict"]
    return {"target": float(target), "band": band, "bootstrap": boot, "verdicts": verdicts}


__all__ = ["VERDICTS", "band_half_width", "prediction_band_ranges", "refit", "quadratic_form", "choose_on_level_set",
           "bootstrap_optimum", "parameter_uncertainty"]
