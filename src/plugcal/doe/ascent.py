"""Steepest ascent ("steepest climbing") paths, best-step selection by the relative error
(paper Eq. 1, :func:`relative_error_percent`) and BBD levels.

Two path modes, both in the direction that brings the response toward the target:

``fixed_increment`` (the paper's convention, common in DEM-calibration papers)
    every significant factor moves by a fixed natural-unit increment per step, in the
    sign direction of its coded effect (times +1 if the response must rise, -1 if it
    must fall); non-significant factors stay at their mid-level.
``proportional`` (textbook; Myers, Montgomery & Anderson-Cook, *Response Surface
Methodology*, 3rd ed., Sec. 5.2)
    coded step ``dx_j = b_j / (|b_i| / dx_i)`` with base factor ``i`` = largest ``|b|``
    (or a chosen one) and base step ``dx_i`` in coded units; natural step
    ``dX_j = dx_j * h_j``.

Steps are numbered 1..n and step ``m`` sits at ``start + (m - 1) * increment``: the
paper's step 1 (X2 = X3 = 0.9e6 N/m^3, X6 = 1.1 mm) is *not* the screening centre, so the
start point is an explicit argument (default: the screening centre).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from ..errors import PlugcalError
from ..summary import text_summary
from .coding import FactorLevels

MODES = ("fixed_increment", "proportional")
EDGE_RULES = ("shift", "extend", "error")


def relative_error_percent(reference: float, simulated: float) -> float:
    """Paper Eq. (1): e = |F_P - F_S| / F_P * 100 (percent).

    Parameters
    ----------
    reference : float
        Physical reference value F_P (N), non-zero.
    simulated : float
        Simulated value F_S (N).
    """
    reference = float(reference)
    if reference == 0.0 or not np.isfinite(reference):
        raise PlugcalError(f"relative error needs a finite non-zero reference, got {reference}")
    return abs(reference - float(simulated)) / abs(reference) * 100.0


@dataclass
class AscentPath:
    """A steepest-ascent path in natural (SI) units.

    Attributes
    ----------
    mode : str
        ``"fixed_increment"`` or ``"proportional"``.
    factors : list of str
        All factors of the screening design, in column order.
    moving : list of str
        Factors that move along the path (the significant ones).
    sense : int
        +1 if the response must increase (ascent), -1 if it must decrease.
    increment : dict
        Signed natural-unit step per moving factor (SI units).
    start : dict
        Natural value of every factor at step 1 (SI units).
    steps : DataFrame
        ``Step`` (1-based), one natural-unit column per factor, and ``<name>_coded`` columns
        in the screening design's coded units.
    textbook_ratio : dict
        ``(dx_j/dx_i)/(b_j/b_i)`` per moving factor relative to the base factor ``i``
        (largest |b|): 1 on the textbook path; far from 1 flags a fixed-increment path
        that does not follow the gradient.
    notes : list of str
    """

    mode: str
    factors: list[str]
    moving: list[str]
    sense: int
    increment: dict[str, float]
    start: dict[str, float]
    steps: pd.DataFrame = field(repr=False)
    textbook_ratio: dict[str, float]
    notes: list[str]

    def point(self, step: int) -> dict[str, float]:
        """Natural values of all factors at path step ``step`` (may extrapolate beyond 1..n)."""
        return {f: self.start[f] + (step - 1) * self.increment.get(f, 0.0) for f in self.factors}

    @classmethod
    def from_dict(cls, d: Mapping) -> "AscentPath":
        """Rebuild a path from :meth:`to_dict` output (e.g. a JSON file of a previous stage)."""
        return cls(mode=d["mode"], factors=list(d["factors"]), moving=list(d["moving"]), sense=int(d["sense"]),
                   increment=dict(d["increment"]), start=dict(d["start"]), steps=pd.DataFrame(d["steps"]),
                   textbook_ratio=dict(d["textbook_ratio"]), notes=list(d["notes"]))

    def to_dict(self) -> dict:
        return {
            "mode": self.mode,
            "factors": self.factors,
            "moving": self.moving,
            "sense": self.sense,
            "increment": self.increment,
            "start": self.start,
            "steps": self.steps.to_dict(orient="records"),
            "textbook_ratio": self.textbook_ratio,
            "notes": self.notes,
        }

    def summary(self) -> str:
        """The path as text: its mode, direction, increments and steps (natural units)."""
        items = {"mode": self.mode, "sense": "ascent (+1)" if self.sense > 0 else "descent (-1)",
                 "moving": self.moving, "increment per step (SI)": self.increment,
                 "textbook ratio": self.textbook_ratio}
        return text_summary("Steepest-ascent path", items, [("Steps", self.steps)], notes=self.notes)


def steepest_ascent_path(
    coefficients: Mapping[str, float],
    levels: FactorLevels,
    significant: Sequence[str],
    n_steps: int = 6,
    mode: str = "fixed_increment",
    increments: Mapping[str, float] | None = None,
    start: Mapping[str, float] | None = None,
    direction: str = "toward_target",
    intercept: float | None = None,
    target: float | None = None,
    base_factor: str | None = None,
    base_step: float = 1.0,
) -> AscentPath:
    """Build a steepest-ascent path.

    Parameters
    ----------
    coefficients : mapping
        Coded first-order coefficients ``b_j`` (= effect/2) per factor, from the screening fit.
    levels : FactorLevels
        Screening levels of all factors (SI units); non-moving factors sit at their centre.
    significant : sequence of str
        The factors that move.
    n_steps : int
        Number of path steps (>= 1).
    mode : {"fixed_increment", "proportional"}
    increments : mapping, optional
        ``fixed_increment`` only: positive natural-unit step per moving factor (SI units).
    start : mapping, optional
        Natural values of the moving factors at step 1 (SI units); default the centre.
    direction : {"toward_target", "ascent", "descent"}
        ``toward_target`` needs ``intercept`` (the fitted response at the centre, b0) and
        ``target``: ascent if b0 < target, else descent.
    intercept, target : float, optional
        See ``direction``.
    base_factor : str, optional
        ``proportional`` only: base factor (default the largest |b|).
    base_step : float
        ``proportional`` only: step of the base factor in coded units (default 1).

    Returns
    -------
    AscentPath
    """
    if mode not in MODES:
        raise PlugcalError(f"ascent mode must be one of {', '.join(MODES)}, got {mode!r}")
    moving = list(significant)
    if not moving:
        raise PlugcalError("steepest ascent needs at least one significant factor")
    for f in moving:
        if f not in levels.names:
            raise PlugcalError(f"significant factor {f} has no screening levels")
        if f not in coefficients:
            raise PlugcalError(f"no coefficient for significant factor {f}")
    if int(n_steps) < 1:
        raise PlugcalError(f"n_steps must be >= 1, got {n_steps}")
    if direction == "toward_target":
        if intercept is None or target is None:
            raise PlugcalError("direction 'toward_target' needs the centre response (intercept) and a target")
        sense = 1 if float(intercept) < float(target) else -1
    elif direction == "ascent":
        sense = 1
    elif direction == "descent":
        sense = -1
    else:
        raise PlugcalError(f"direction must be toward_target, ascent or descent, got {direction!r}")

    b = {f: float(coefficients[f]) for f in moving}
    h = dict(zip(levels.names, levels.half_range))
    centre = dict(zip(levels.names, levels.center))
    base = base_factor or max(moving, key=lambda f: abs(b[f]))
    if base not in moving:
        raise PlugcalError(f"base factor {base} is not among the moving factors")
    if b[base] == 0.0:
        raise PlugcalError(f"base factor {base} has a zero coefficient: no gradient direction")
    notes: list[str] = []

    if mode == "fixed_increment":
        if increments is None:
            raise PlugcalError("fixed_increment mode needs an increment for each moving factor")
        inc = {}
        for f in moving:
            if f not in increments:
                raise PlugcalError(f"no increment given for moving factor {f}")
            step = abs(float(increments[f]))
            if step == 0.0:
                raise PlugcalError(f"increment of {f} is zero")
            sgn = np.sign(b[f]) if b[f] != 0 else 1.0
            if b[f] == 0:
                notes.append(f"{f} has a zero coefficient; moved upward by convention")
            inc[f] = float(sense * sgn * step)
    else:
        scale = abs(b[base]) / float(base_step)
        inc = {f: float(sense * b[f] / scale * h[f]) for f in moving}

    st = {f: float(centre[f]) for f in levels.names}
    if start is not None:
        for f, v in start.items():
            if f not in moving:
                raise PlugcalError(f"start value given for {f}, which does not move")
            st[f] = float(v)

    # (dx_j/dx_i)/(b_j/b_i), dx in screening coded units: 1 on the gradient path
    dx = {f: inc[f] / h[f] for f in moving}
    ratio = {}
    for f in moving:
        ratio[f] = float((dx[f] / dx[base]) / (b[f] / b[base])) if b[f] != 0 else float("inf")
    if mode == "fixed_increment":
        off = [f for f in moving if not (0.5 <= ratio[f] <= 2.0)]
        if off:
            notes.append(
                "fixed increments deviate from the gradient direction by more than a factor of 2 for "
                + ", ".join(f"{f} (ratio {ratio[f]:.3g})" for f in off)
                + f" (base factor {base})"
            )

    rows = []
    for m in range(1, int(n_steps) + 1):
        row = {"Step": m}
        for f in levels.names:
            row[f] = st[f] + (m - 1) * inc.get(f, 0.0)
        rows.append(row)
    steps = pd.DataFrame(rows)
    coded = levels.to_coded(steps[list(levels.names)].to_numpy(float))
    for j, f in enumerate(levels.names):
        steps[f + "_coded"] = coded[:, j]
    return AscentPath(
        mode=mode,
        factors=list(levels.names),
        moving=moving,
        sense=sense,
        increment=inc,
        start=st,
        steps=steps,
        textbook_ratio=ratio,
        notes=notes,
    )


@dataclass
class BestStep:
    """The path step whose response is closest to the target (paper Eq. 1).

    Attributes
    ----------
    table : DataFrame
        ``Step``, ``response``, ``relative_error_percent`` (e = |F_P - F_S|/F_P * 100).
    best : int
        1-based step number with the smallest relative error (first one on ties).
    best_relative_error_percent : float
    target : float
    """

    table: pd.DataFrame
    best: int
    best_relative_error_percent: float
    target: float

    @property
    def step(self) -> int:
        """Alias of :attr:`best`."""
        return self.best

    def to_dict(self) -> dict:
        return {
            "target": self.target,
            "best": self.best,
            "step": self.best,
            "best_relative_error_percent": self.best_relative_error_percent,
            "table": self.table.to_dict(orient="records"),
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "BestStep":
        """Rebuild the selection from :meth:`to_dict` output (``best`` of ``results/ascent/best.json``)."""
        return cls(table=pd.DataFrame(d["table"]), best=int(d["best"]),
                   best_relative_error_percent=float(d["best_relative_error_percent"]), target=float(d["target"]))

    def summary(self) -> str:
        """The selection as text: each step's response and relative error (Eq. 1)."""
        items = {"target": self.target, "best step": self.best,
                 "relative error at it [%]": self.best_relative_error_percent}
        return text_summary("Best path step (paper Eq. 1)", items, [("Steps", self.table)])


def best_step(responses: Sequence[float], target: float, steps: Sequence[int] | None = None) -> BestStep:
    """Pick the step with the smallest relative error to ``target`` (paper Eq. 1).

    Parameters
    ----------
    responses : sequence of float
        Response at each path step (e.g. maximum puncture force, N).
    target : float
        Physical reference value F_P (same unit, non-zero).
    steps : sequence of int, optional
        Step numbers (default 1..n).
    """
    y = np.asarray(responses, float)
    if y.ndim != 1 or len(y) == 0:
        raise PlugcalError("best_step needs a non-empty 1-D sequence of responses")
    if not np.all(np.isfinite(y)):
        raise PlugcalError("best_step: a path response is missing or not finite")
    steps = np.arange(1, len(y) + 1) if steps is None else np.asarray(steps, int)
    err = np.array([relative_error_percent(target, v) for v in y])
    i = int(np.argmin(err))
    table = pd.DataFrame({"Step": steps, "response": y, "relative_error_percent": err})
    return BestStep(table=table, best=int(steps[i]), best_relative_error_percent=float(err[i]), target=float(target))


@dataclass
class BBDLevels:
    """Box-Behnken levels taken from an ascent path: -1/0/+1 = steps k-1/k/k+1.

    Attributes
    ----------
    levels : FactorLevels
        Natural low (-1) and high (+1) per moving factor (SI units); centre = step k.
    best_step, low_step, high_step, center_step : int
        Path step numbers (``low_step`` may be 0 and ``high_step`` n+1 with ``edge="extend"``).
    adjusted : bool
        True if the best step was at an end of the path and the rule moved or extended the window.
    note : str
    """

    levels: FactorLevels
    best_step: int
    low_step: int
    center_step: int
    high_step: int
    adjusted: bool
    note: str

    def to_dict(self) -> dict:
        return {
            "levels": self.levels.to_dict(),
            "best_step": self.best_step,
            "low_step": self.low_step,
            "center_step": self.center_step,
            "high_step": self.high_step,
            "adjusted": self.adjusted,
            "note": self.note,
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "BBDLevels":
        """Rebuild the levels from :meth:`to_dict` output (``bbd`` of ``results/ascent/best.json``)."""
        return cls(levels=FactorLevels.from_dict(d["levels"]), best_step=int(d["best_step"]),
                   low_step=int(d["low_step"]), center_step=int(d["center_step"]), high_step=int(d["high_step"]),
                   adjusted=bool(d["adjusted"]), note=d["note"])

    def summary(self) -> str:
        """The levels as text: the path steps they come from and each factor's -1/0/+1 (SI)."""
        lv = self.levels
        table = pd.DataFrame({"factor": list(lv.names), "low (-1)": lv.low, "centre (0)": lv.center,
                              "high (+1)": lv.high})
        items = {"best step": self.best_step, "steps -1/0/+1": (self.low_step, self.center_step, self.high_step),
                 "adjusted": self.adjusted}
        return text_summary("Box-Behnken levels from the path", items, [("Levels (SI)", table)], notes=[self.note])


def bbd_levels_from_path(path: AscentPath, best: int, edge: str = "shift") -> BBDLevels:
    """Box-Behnken levels from the best path step ``best`` (1-based).

    Parameters
    ----------
    path : AscentPath
    best : int
        Step with the smallest relative error (:func:`best_step`).
    edge : {"shift", "extend", "error"}
        What to do when ``best`` is the first or last step: ``shift`` uses the three
        nearest simulated steps (the centre is then *not* the best step); ``extend`` keeps
        the centre at ``best`` and extrapolates one increment beyond the path (an
        untested level; checked to stay positive); ``error`` raises.

    Notes
    -----
    With a decreasing factor (negative increment) the -1 level (step k-1) is numerically
    larger than +1; :class:`FactorLevels` allows ``low > high``.
    """
    if edge not in EDGE_RULES:
        raise PlugcalError(f"edge rule must be one of {', '.join(EDGE_RULES)}, got {edge!r}")
    n = len(path.steps)
    best = int(best)
    if not 1 <= best <= n:
        raise PlugcalError(f"best step {best} is outside the path 1..{n}")
    centre, adjusted, note = best, False, f"levels -1/0/+1 = path steps {best - 1}/{best}/{best + 1}"
    if best in (1, n):
        if edge == "error":
            raise PlugcalError(f"best step {best} is at the end of the path (1..{n}); extend the path")
        if edge == "shift":
            if n < 3:
                raise PlugcalError(f"a path of {n} steps cannot give three levels")
            centre = 2 if best == 1 else n - 1
            adjusted = True
            note = (
                f"best step {best} is at the end of the path; window shifted to steps "
                f"{centre - 1}/{centre}/{centre + 1} (centre is not the best step)"
            )
        else:
            adjusted = True
            note = (
                f"best step {best} is at the end of the path; one level extrapolated to step "
                f"{best - 1 if best == 1 else best + 1} (not simulated on the path)"
            )
    lo_pt, hi_pt = path.point(centre - 1), path.point(centre + 1)
    for f in path.moving:
        if edge == "extend" and (lo_pt[f] <= 0 or hi_pt[f] <= 0):
            raise PlugcalError(f"extrapolated BBD level of {f} is not positive ({min(lo_pt[f], hi_pt[f]):g})")
    levels = FactorLevels(
        names=tuple(path.moving),
        low=tuple(lo_pt[f] for f in path.moving),
        high=tuple(hi_pt[f] for f in path.moving),
    )
    return BBDLevels(
        levels=levels,
        best_step=best,
        low_step=centre - 1,
        center_step=centre,
        high_step=centre + 1,
        adjusted=adjusted,
        note=note,
    )
