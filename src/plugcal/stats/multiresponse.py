"""Multi-response optimisation: one response surface per curve feature, Design-Expert's
composite desirability, and the joint uncertainty at the chosen point (issue 23, item 3).

The search is that of :func:`plugcal.stats.optimize.optimize_to_target`, for D instead of
one d (:mod:`plugcal.stats.desirability`): multi-start Nelder–Mead in the coded box from the
design points and seeded random points, the same tail off the D = 0 plateau, a ranked and
de-duplicated list of solutions. When the targets can be met together (D = 1 on a set of
points: with m features and k factors, of dimension k − m in general), the point is chosen
on that set by the same rules, ``center`` (nearest the design centre) or ``nearest_to``;
otherwise it is the solution of highest D (ties: nearest the reference).

Joint uncertainty at the chosen point: for every feature its prediction interval at the
Bonferroni level alpha/m (so the m intervals hold together with probability >= 1 - alpha),
whether its target lies inside, and the **joint band**: the points of the box where every
feature's prediction lies within its target ± that interval's half-width; per factor, its
range over the band as a share of the design range (the multi-response counterpart of
:func:`plugcal.stats.uncertainty.prediction_band_ranges`). No bootstrap of the joint
optimum is made.

Units: coded (-1..+1) and natural (the models' levels, SI); each feature in its own SI unit.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import optimize

from ..errors import PlugcalError
from .desirability import Goal, composite_desirability
from .quadratic import QuadraticResult

RULES = ("center", "nearest_to", "first")


def goal_with_limits(model: QuadraticResult, target: float, weight_low: float, weight_high: float,
                     importance: float, low: float | None = None, high: float | None = None,
                     name: str = "response") -> Goal:
    """A :class:`Goal` whose missing limits are the observed response range of the
    model's data (Design-Expert's default), as :func:`optimize_to_target` takes them."""
    y = model.fit.y
    low = float(np.min(y)) if low is None else float(low)
    high = float(np.max(y)) if high is None else float(high)
    if not low < float(target) < high:
        raise PlugcalError(f"{name}: target {float(target):g} is outside the desirability limits "
                           f"[{low:g}, {high:g}] (by default the observed response range)")
    return Goal(target=float(target), low=low, high=high, weight_low=float(weight_low),
                weight_high=float(weight_high), importance=float(importance))


def _check(models: Mapping[str, QuadraticResult], goals: Mapping[str, Goal]) -> list[str]:
    names = list(goals)
    if not names or set(names) != set(models):
        raise PlugcalError(f"multi-response optimisation: goals {names} and models {list(models)} differ")
    factors = [models[n].factors for n in names]
    if any(f != factors[0] for f in factors):
        raise PlugcalError(f"multi-response optimisation: the models have different factors {factors}")
    return names


def optimize_multi(models: Mapping[str, QuadraticResult], goals: Mapping[str, Goal], n_starts: int = 60,
                   seed: int = 0, rule: str = "center", nearest_to: Sequence[float] | None = None,
                   dedup_tol: float = 0.02, bounds: float = 1.0, alpha: float | None = None,
                   n_grid: int | None = None) -> dict:
    """Maximise the composite desirability D of several fitted responses.

    Parameters
    ----------
    models : mapping name -> QuadraticResult
        One fitted surface per feature, on the same factors (coded units).
    goals : mapping name -> Goal
        The target-is-best goal of each (:func:`goal_with_limits`).
    n_starts, seed, rule, dedup_tol, bounds
        As :func:`plugcal.stats.optimize.optimize_to_target`.
    nearest_to : sequence of float, optional
        Reference point (coded) for ``rule="nearest_to"``.
    alpha : float, optional
        Family level of the joint uncertainty (default the first model's).
    n_grid : int, optional
        Grid points per factor of the joint band (default: about 2e5 points in all).

    Returns
    -------
    dict
        ``goal`` ("multi_target"), ``responses`` (name -> goal settings), ``seed``,
        ``n_starts``, ``chosen`` (``rule``, ``coded``, ``natural``, ``predicted_features``,
        ``desirability_features``, ``desirability`` (D), ``distance_to_center``),
        ``solutions`` (records), ``joint_uncertainty`` and ``notes``.
    """
    if rule not in RULES:
        raise PlugcalError(f"rule must be one of {', '.join(RULES)}, got {rule!r}")
    names = _check(models, goals)
    first = models[names[0]]
    k = len(first.factors)
    r = [goals[n].importance for n in names]

    def predict(x):
        return np.column_stack([models[n].predict(x) for n in names])

    def dmat(yy):
        return np.column_stack([goals[n].desirability(yy[:, i]) for i, n in enumerate(names)])

    def D(x):
        return composite_desirability(dmat(predict(x)), r)

    def objective(x):
        xc = np.clip(x, -bounds, bounds)
        yy = predict(xc)
        dd = dmat(yy)
        val = composite_desirability(dd, r)[0]
        if val > 0:
            return 1.0 - val
        # the tail of optimize_to_target, summed over the responses off their ramps
        tail = sum(min(abs(yy[0, i] - goals[n].low), abs(yy[0, i] - goals[n].high)) / (goals[n].high - goals[n].low)
                   for i, n in enumerate(names) if dd[0, i] == 0)
        return 1.0 + tail

    rng = np.random.default_rng(int(seed))
    design_pts = (np.unique(np.clip(first.data_coded, -bounds, bounds), axis=0)
                  if first.data_coded is not None else np.zeros((0, k)))
    starts = np.vstack([design_pts, rng.uniform(-bounds, bounds, size=(max(int(n_starts) - len(design_pts), 0), k))])
    targets = np.array([goals[n].target for n in names])

    def project(x):
        """Gauss–Newton minimum-norm steps onto {y_hat_i = T_i} in the box, if it converges."""
        for _ in range(30):
            res = predict(x)[0] - targets
            if np.max(np.abs(res)) < 1e-12:
                return x
            J = np.vstack([models[n].gradient(x) for n in names])
            x = np.clip(x - np.linalg.pinv(J) @ res, -bounds, bounds)
        return x

    sols = []
    for x0 in starts:
        res = optimize.minimize(objective, x0, method="Nelder-Mead", bounds=[(-bounds, bounds)] * k,
                                options={"xatol": 1e-9, "fatol": 1e-12, "maxiter": 4000})
        x = np.clip(res.x, -bounds, bounds)
        xp = project(x.copy())
        sols.append(xp if D(xp)[0] >= D(x)[0] else x)
    sols = np.array(sols)
    dd = D(sols)
    order = np.lexsort((np.linalg.norm(sols, axis=1), -np.round(dd, 9)))
    kept = []
    for i in order:
        if all(np.linalg.norm(sols[i] - sols[j]) > dedup_tol for j in kept):
            kept.append(i)
    notes: list[str] = []
    ref = np.zeros(k) if nearest_to is None else np.asarray(nearest_to, float)
    if rule == "nearest_to" and nearest_to is None:
        raise PlugcalError("rule 'nearest_to' needs a reference point")
    cand = sols[kept]
    best_d = float(D(cand[:1])[0])
    if rule == "first":
        x_best = cand[0]
    elif best_d > 1 - 1e-9:
        on = cand[D(cand) > 1 - 1e-9]
        x_best = _nearest_meeting_all(models, names, targets, ref, on[np.argsort(np.linalg.norm(on - ref, axis=1))[:8]],
                                      bounds)
        if x_best is None:
            x_best = on[np.argmin(np.linalg.norm(on - ref, axis=1))]
    else:
        notes.append(f"the targets cannot be met together in the design box: max D = {best_d:.4f} < 1")
        top = cand[np.round(D(cand), 9) >= np.round(best_d, 9)]
        x_best = top[np.argmin(np.linalg.norm(top - ref, axis=1))]
    n_d1 = int(np.sum(D(cand) > 1 - 1e-9))
    if n_d1 > 1:
        notes.append(f"{n_d1} distinct D = 1 solutions: the targets define a set, the choice is by rule '{rule}'")

    def table(points):
        pts = np.atleast_2d(points)
        df = pd.DataFrame(pts, columns=first.factors)
        if first.levels is not None:
            nat = first.levels.to_natural(pts)
            for j, f in enumerate(first.factors):
                df[f + "_natural"] = nat[:, j]
        yy = predict(pts)
        d_each = dmat(yy)
        for i, n in enumerate(names):
            df[f"predicted_{n}"] = yy[:, i]
            df[f"d_{n}"] = d_each[:, i]
        df["desirability"] = composite_desirability(d_each, r)
        df["distance_to_center"] = np.linalg.norm(pts, axis=1)
        df.insert(0, "Number", np.arange(1, len(df) + 1))
        return df

    y_best = predict(x_best)[0]
    d_best = dmat(predict(x_best))[0]
    chosen = {
        "rule": rule,
        "coded": dict(zip(first.factors, map(float, x_best))),
        "natural": None if first.levels is None else dict(zip(first.factors, map(float, first.levels.to_natural(x_best)))),
        "predicted_features": dict(zip(names, map(float, y_best))),
        "desirability_features": dict(zip(names, map(float, d_best))),
        "desirability": float(composite_desirability(d_best, r)[0]),
        "distance_to_center": float(np.linalg.norm(x_best)),
        "reference_coded": None if nearest_to is None else dict(zip(first.factors, map(float, ref))),
    }
    return {"goal": "multi_target", "responses": {n: vars(goals[n]).copy() for n in names}, "seed": int(seed),
            "n_starts": len(starts), "chosen": chosen, "solutions": table(cand).to_dict(orient="records"),
            "joint_uncertainty": joint_uncertainty(models, goals, x_best, alpha=alpha, n_grid=n_grid, bounds=bounds),
            "notes": notes}


def _nearest_meeting_all(models, names, targets, ref, starts, bounds):
    """min |x - ref|^2 s.t. y_hat_i(x) = T_i for every i, in the box (SLSQP from ``starts``)."""
    cons = {"type": "eq", "fun": lambda x: np.array([models[n].predict(x)[0] for n in names]) - targets,
            "jac": lambda x: np.vstack([models[n].gradient(x) for n in names])}
    best = None
    for x0 in starts:
        res = optimize.minimize(lambda x: float(np.sum((x - ref) ** 2)), x0, jac=lambda x: 2 * (x - ref),
                                method="SLSQP", bounds=[(-bounds, bounds)] * len(ref), constraints=[cons],
                                options={"ftol": 1e-14, "maxiter": 500})
        x = np.clip(res.x, -bounds, bounds)
        if np.max(np.abs(cons["fun"](x))) < 1e-9:
            dist = float(np.linalg.norm(x - ref))
            if best is None or dist < best[1] - 1e-12:
                best = (x, dist)
    return None if best is None else best[0]


def joint_uncertainty(models: Mapping[str, QuadraticResult], goals: Mapping[str, Goal], x_coded,
                      alpha: float | None = None, n_grid: int | None = None, bounds: float = 1.0,
                      threshold: float = 0.5) -> dict:
    """Simultaneous (Bonferroni) prediction intervals at ``x_coded`` and the joint band
    (module docstring).

    Returns
    -------
    dict
        ``alpha`` (family), ``alpha_each`` (alpha/m), ``features``: per feature ``target``,
        the prediction (``mean``, ``pi_low``, ``pi_high``, ``half_width``) and
        ``target_inside``; ``band``: ``grid``, ``share_of_box`` and per factor
        ``min_coded``/``max_coded`` (``_natural`` with levels), ``share`` of the design
        range and ``determined`` (share < ``threshold``); None when no grid point is in it.
    """
    names = list(goals)
    first = models[names[0]]
    k = len(first.factors)
    a = float(first.alpha if alpha is None else alpha)
    a_each = a / len(names)
    x = np.asarray(x_coded, float)
    feats, half = {}, {}
    for n in names:
        p = models[n].prediction(x, alpha=a_each)
        half[n] = float(p["pi_high"] - p["mean"])
        feats[n] = {"target": goals[n].target, "mean": p["mean"], "pi_low": p["pi_low"], "pi_high": p["pi_high"],
                    "half_width": half[n], "target_inside": bool(p["pi_low"] <= goals[n].target <= p["pi_high"])}
    n_grid = int(n_grid or max(5, min(41, round(2e5 ** (1.0 / k)))))
    axis = np.linspace(-bounds, bounds, n_grid)
    grid = np.array(np.meshgrid(*[axis] * k, indexing="ij")).reshape(k, -1).T
    inside = np.ones(len(grid), bool)
    for n in names:
        inside &= np.abs(models[n].predict(grid) - goals[n].target) <= half[n]
    band = None
    if inside.any():
        pts = grid[inside]
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        rows = []
        for j, f in enumerate(first.factors):
            row = {"factor": f, "min_coded": float(lo[j]), "max_coded": float(hi[j]),
                   "share": float((hi[j] - lo[j]) / (2 * bounds))}
            if first.levels is not None:
                nat = first.levels.to_natural(np.vstack([lo, hi]))
                row.update({"min_natural": float(nat[0, j]), "max_natural": float(nat[1, j])})
            row["determined"] = row["share"] < threshold
            rows.append(row)
        band = {"grid": n_grid, "share_of_box": float(inside.mean()), "threshold": threshold, "factors": rows}
    return {"alpha": a, "alpha_each": a_each, "features": feats, "band": band}
