"""Numerical optimisation of a fitted response surface to a target (Derringer-Suich).

Design-Expert's recipe: a target desirability d(y_hat), a multi-start Nelder-Mead simplex
in the coded design box, and a ranked, de-duplicated list of solutions. With a single
target response every point of the level set {x : y_hat(x) = T} has D = 1, so the
solutions are not unique: this module reports that set (:func:`level_set_points`) and
picks one point by a documented rule:

``center`` (default)
    the D = 1 point nearest (Euclidean, coded units) to the design centre;
``nearest_to``
    the D = 1 point nearest to a given point;
``first``
    Design-Expert's "solution #1" analogue: the first solution of the ranked list.

Everything is deterministic given ``seed``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import optimize

from ..errors import PlugcalError
from ..summary import text_summary
from .quadratic import QuadraticResult
# its home is stats.desirability (with the composite D); imported here for the optimiser
# and for the callers that import it from here
from .desirability import target_desirability  # noqa: F401

RULES = ("center", "nearest_to", "first")


@dataclass
class OptimizationResult:
    """Solutions of ``y_hat = target`` in the coded box.

    Attributes
    ----------
    target, low, high : float
        Target and desirability limits (default limits: observed response min / max).
    solutions : DataFrame
        Ranked, de-duplicated solutions: ``Number``, coded ``<f>`` columns, natural
        ``<f>_natural`` columns (if levels), ``predicted``, ``desirability``,
        ``distance_to_center`` (coded).
    level_set : DataFrame
        Points exactly on y_hat = T inside the box (same columns, no Number).
    chosen : dict
        ``rule``, ``coded`` {f: x}, ``natural`` {f: X} or None, ``predicted``,
        ``desirability``, ``distance_to_center``, ``distance_to_reference`` (nearest_to).
    prediction : dict
        :meth:`QuadraticResult.prediction` at the chosen point (CI/PI).
    seed, n_starts : int
    notes : list of str
    level_set_total : int or None
        Points of the whole level set when ``level_set`` holds only the first of them (a
        result loaded from :meth:`to_dict` output); None: ``level_set`` is all of it.
    """

    target: float
    low: float
    high: float
    solutions: pd.DataFrame = field(repr=False)
    level_set: pd.DataFrame = field(repr=False)
    chosen: dict
    prediction: dict
    seed: int
    n_starts: int
    notes: list[str]
    level_set_total: int | None = None

    def to_dict(self, max_level_set: int | None = 200) -> dict:
        ls = self.level_set if max_level_set is None else self.level_set.head(max_level_set)
        return {
            "goal": "target",
            "target": self.target,
            "low": self.low,
            "high": self.high,
            "seed": self.seed,
            "n_starts": self.n_starts,
            "chosen": self.chosen,
            "prediction": self.prediction,
            "solutions": self.solutions.to_dict(orient="records"),
            "level_set": ls.to_dict(orient="records"),
            "level_set_total_points": len(self.level_set) if self.level_set_total is None else self.level_set_total,
            "notes": self.notes,
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "OptimizationResult":
        """Rebuild the result from :meth:`to_dict` output (e.g. ``results/optimum/optimum.json``).

        The level set is the one stored: :meth:`to_dict` keeps its first 200 points by
        default (``level_set_total_points`` says how many there were).
        """
        if d.get("goal") != "target":
            raise PlugcalError(f"not a target optimisation (goal {d.get('goal')!r})")
        return cls(target=float(d["target"]), low=float(d["low"]), high=float(d["high"]),
                   solutions=pd.DataFrame(d["solutions"]), level_set=pd.DataFrame(d["level_set"]),
                   chosen=dict(d["chosen"]), prediction=dict(d["prediction"]), seed=int(d["seed"]),
                   n_starts=int(d["n_starts"]), notes=list(d["notes"]),
                   level_set_total=int(d["level_set_total_points"]))

    def summary(self) -> str:
        """The optimisation as text: the chosen point, its prediction and the ranked solutions."""
        ch, pr = self.chosen, self.prediction
        items = {"target": self.target, "desirability limits": (self.low, self.high), "rule": ch["rule"],
                 "seed": self.seed, "starts": self.n_starts, "level-set points": len(self.level_set),
                 "chosen (coded)": ch["coded"]}
        if ch.get("natural"):
            items["chosen (natural, SI)"] = ch["natural"]
        items.update({"predicted": ch["predicted"], "desirability": ch["desirability"],
                      f"{100 * (1 - pr['alpha']):g}% CI": (pr["ci_low"], pr["ci_high"]),
                      f"{100 * (1 - pr['alpha']):g}% PI": (pr["pi_low"], pr["pi_high"])})
        return text_summary("Optimisation to a target (desirability)", items,
                            [("Ranked solutions (first 10)", self.solutions.head(10))], notes=self.notes)


def level_set_points(model: QuadraticResult, target: float, n_grid: int = 11, bounds: float = 1.0) -> np.ndarray:
    """Points of {x in [-b, b]^k : y_hat(x) = target}, exactly (quadratic roots).

    For each factor j in turn, the other factors run over an ``n_grid`` grid and y_hat is a
    polynomial of degree <= 2 in x_j, solved in closed form; roots inside the box are kept.

    Returns
    -------
    ndarray, shape (m, k), coded units (possibly empty).
    """
    k = len(model.factors)
    grid = np.linspace(-bounds, bounds, int(n_grid))
    pts = []
    for j in range(k):
        others = [i for i in range(k) if i != j]
        mesh = np.array(np.meshgrid(*[grid] * len(others), indexing="ij")).reshape(len(others), -1).T if others else np.zeros((1, 0))
        for row in mesh:
            x = np.zeros(k)
            x[others] = row
            # y(t) = c0 + c1 t + c2 t^2 from three evaluations (exact for degree <= 2)
            xs = np.repeat(x[None, :], 3, axis=0)
            xs[:, j] = [-1.0, 0.0, 1.0]
            ym, y0, yp = model.predict(xs) - target
            c0, c1, c2 = y0, (yp - ym) / 2, (yp + ym) / 2 - y0
            if abs(c2) < 1e-14:
                roots = [] if abs(c1) < 1e-14 else [-c0 / c1]
            else:
                disc = c1 * c1 - 4 * c2 * c0
                if disc < 0:
                    roots = []
                else:
                    sq = np.sqrt(disc)
                    roots = [(-c1 - sq) / (2 * c2), (-c1 + sq) / (2 * c2)]
            for r in roots:
                if -bounds - 1e-12 <= r <= bounds + 1e-12:
                    p = x.copy()
                    p[j] = np.clip(r, -bounds, bounds)
                    pts.append(p)
    if not pts:
        return np.zeros((0, k))
    arr = np.unique(np.round(np.array(pts), 10), axis=0)
    return arr


def _nearest_on_level_set(model, target, ref, starts, bounds):
    """min |x - ref|^2 s.t. y_hat(x) = target, x in box (SLSQP from several starts)."""
    best = None
    cons = {"type": "eq", "fun": lambda x: model.predict(x)[0] - target, "jac": lambda x: model.gradient(x)}
    for x0 in starts:
        res = optimize.minimize(
            lambda x: float(np.sum((x - ref) ** 2)), x0, jac=lambda x: 2 * (x - ref), method="SLSQP",
            bounds=[(-bounds, bounds)] * len(ref), constraints=[cons], options={"ftol": 1e-14, "maxiter": 500},
        )
        x = np.clip(res.x, -bounds, bounds)
        if abs(model.predict(x)[0] - target) < 1e-9:
            dist = float(np.linalg.norm(x - ref))
            if best is None or dist < best[1] - 1e-12:
                best = (x, dist)
    return best


def optimize_to_target(
    model: QuadraticResult,
    target: float,
    low: float | None = None,
    high: float | None = None,
    weight_low: float = 1.0,
    weight_high: float = 1.0,
    n_starts: int = 60,
    seed: int = 0,
    rule: str = "center",
    nearest_to: Mapping[str, float] | Sequence[float] | None = None,
    nearest_to_units: str = "natural",
    dedup_tol: float = 0.02,
    bounds: float = 1.0,
    n_grid: int = 11,
    alpha: float | None = None,
) -> OptimizationResult:
    """Find factor settings whose predicted response equals ``target``.

    Parameters
    ----------
    model : QuadraticResult
    target : float
        Target response (e.g. the physical reference 4.633 N).
    low, high : float, optional
        Desirability limits L, U; default the observed response minimum and maximum
        (Design-Expert's default).
    weight_low, weight_high : float
        Desirability weights (default 1: linear ramps).
    n_starts : int
        Nelder-Mead starts: the design points plus seeded uniform random points in the box.
    seed : int
    rule : {"center", "nearest_to", "first"}
        Which D = 1 solution to choose (see module docstring).
    nearest_to : mapping or sequence, optional
        Reference point for ``rule="nearest_to"``, natural (SI) units by default.
    nearest_to_units : {"natural", "coded"}
    dedup_tol : float
        Solutions closer than this (coded Euclidean distance) are duplicates.
    bounds : float
        Coded half-width of the search box (1 = the design's +-1 range).
    n_grid : int
        Grid size for :func:`level_set_points`.
    alpha : float, optional
        Level of the CI/PI at the chosen point (default the model's).
    """
    if rule not in RULES:
        raise PlugcalError(f"rule must be one of {', '.join(RULES)}, got {rule!r}")
    y = model.fit.y
    low = float(np.min(y)) if low is None else float(low)
    high = float(np.max(y)) if high is None else float(high)
    target = float(target)
    if not low < target < high:
        raise PlugcalError(
            f"target {target:g} is outside the desirability limits [{low:g}, {high:g}] "
            "(by default the observed response range)"
        )
    k = len(model.factors)
    rng = np.random.default_rng(int(seed))
    design_pts = np.unique(np.clip(model.data_coded, -bounds, bounds), axis=0) if model.data_coded is not None else np.zeros((0, k))
    n_random = max(int(n_starts) - len(design_pts), 0)
    starts = np.vstack([design_pts, rng.uniform(-bounds, bounds, size=(n_random, k))])

    def objective(x):
        yh = model.predict(np.clip(x, -bounds, bounds))[0]
        d = target_desirability([yh], low, target, high, weight_low, weight_high)[0]
        if d > 0:
            return 1.0 - d
        # a "tail" off the D = 0 plateau so the simplex can move (Design-Expert adds one too)
        return 1.0 + min(abs(yh - low), abs(yh - high)) / (high - low)

    sols = []
    for x0 in starts:
        res = optimize.minimize(objective, x0, method="Nelder-Mead", bounds=[(-bounds, bounds)] * k,
                                options={"xatol": 1e-9, "fatol": 1e-12, "maxiter": 4000})
        x = np.clip(res.x, -bounds, bounds)
        # polish onto the level set along the gradient (Newton steps), staying in the box
        for _ in range(20):
            r = model.predict(x)[0] - target
            if abs(r) < 1e-12:
                break
            g = model.gradient(x)
            gg = float(g @ g)
            if gg == 0:
                break
            x = np.clip(x - r * g / gg, -bounds, bounds)
        sols.append(x)
    sols = np.array(sols)
    yhat = model.predict(sols)
    d = target_desirability(yhat, low, target, high, weight_low, weight_high)
    dist0 = np.linalg.norm(sols, axis=1)
    order = np.lexsort((dist0, -np.round(d, 9)))
    kept = []
    for i in order:
        if all(np.linalg.norm(sols[i] - sols[j]) > dedup_tol for j in kept):
            kept.append(i)
    notes: list[str] = []

    def table(points, number=True):
        pts = np.atleast_2d(points)
        df = pd.DataFrame(pts, columns=model.factors)
        if model.levels is not None:
            nat = model.levels.to_natural(pts) if len(pts) else np.zeros((0, k))
            for j, f in enumerate(model.factors):
                df[f + "_natural"] = nat[:, j]
        yy = model.predict(pts) if len(pts) else np.zeros(0)
        df["predicted"] = yy
        df["desirability"] = target_desirability(yy, low, target, high, weight_low, weight_high) if len(pts) else yy
        df["distance_to_center"] = np.linalg.norm(pts, axis=1) if len(pts) else yy
        if number:
            df.insert(0, "Number", np.arange(1, len(df) + 1))
        return df

    solutions = table(sols[kept])
    level_set = table(level_set_points(model, target, n_grid=n_grid, bounds=bounds), number=False)
    if solutions.empty or solutions["desirability"].max() < 1 - 1e-9:
        notes.append("no point of the design box reaches the target exactly (max D < 1)")

    ref = np.zeros(k)
    ref_coded = None
    if rule == "nearest_to":
        if nearest_to is None:
            raise PlugcalError("rule 'nearest_to' needs a reference point")
        if isinstance(nearest_to, Mapping):
            missing = [f for f in model.factors if f not in nearest_to]
            if missing:
                raise PlugcalError(f"nearest_to: no value for {', '.join(missing)}")
            vals = np.array([float(nearest_to[f]) for f in model.factors])
        else:
            vals = np.asarray(nearest_to, float)
        if nearest_to_units == "natural":
            if model.levels is None:
                raise PlugcalError("nearest_to in natural units needs factor levels")
            vals = model.levels.to_coded(vals)
        ref = ref_coded = vals
    if rule == "first":
        x_best = sols[kept[0]]
    else:
        cand = np.vstack([sols[kept], level_set[model.factors].to_numpy(float)]) if len(level_set) else sols[kept]
        on = np.abs(model.predict(cand) - target) < 1e-9
        cand = cand[on]
        if len(cand) == 0:
            x_best = sols[kept[0]]
            notes.append("no exact D = 1 point found: chose the highest-desirability solution")
        else:
            near = cand[np.argsort(np.linalg.norm(cand - ref, axis=1))[:8]]
            found = _nearest_on_level_set(model, target, ref, near, bounds)
            x_best = found[0] if found is not None else near[0]
    yb = float(model.predict(x_best)[0])
    chosen = {
        "rule": rule,
        "coded": dict(zip(model.factors, map(float, x_best))),
        "natural": None if model.levels is None else dict(zip(model.factors, map(float, model.levels.to_natural(x_best)))),
        "predicted": yb,
        "desirability": float(target_desirability([yb], low, target, high, weight_low, weight_high)[0]),
        "distance_to_center": float(np.linalg.norm(x_best)),
        "distance_to_reference": None if ref_coded is None else float(np.linalg.norm(x_best - ref_coded)),
        "reference_coded": None if ref_coded is None else dict(zip(model.factors, map(float, ref_coded))),
    }
    n_d1 = int(np.sum(solutions["desirability"] > 1 - 1e-9))
    if n_d1 > 1:
        notes.append(f"{n_d1} distinct D = 1 solutions: the target defines a level set, the choice is by rule '{rule}'")
    pred = model.prediction(x_best, alpha=alpha)
    return OptimizationResult(
        target=target, low=low, high=high, solutions=solutions, level_set=level_set, chosen=chosen,
        prediction=pred, seed=int(seed), n_starts=len(starts), notes=notes,
    )
