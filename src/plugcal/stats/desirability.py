"""Derringer–Suich desirability functions, as Design-Expert's numerical optimisation uses
them (Derringer & Suich 1980, J. Quality Technology 12:214; Myers, Montgomery &
Anderson-Cook, *Response Surface Methodology*, section 7.3; Design-Expert's help,
"Optimization: desirability").

Each response y_i gets an individual desirability d_i in [0, 1]; for the goal "target is
best" with lower limit L, target T, upper limit U and shape exponents (Design-Expert's
"weights") s, t:

    d = ((y - L) / (T - L))^s   on [L, T]
    d = ((U - y) / (U - T))^t   on [T, U]
    d = 0                        outside [L, U]

The composite desirability is their geometric mean weighted by the importances r_i
(Design-Expert's "+" to "+++++", 1..5):

    D = (prod_i d_i^r_i)^(1 / sum_i r_i)

With one response D = d, whatever its importance. All values are dimensionless; y, L, T
and U are in the response's own unit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import PlugcalError


def target_desirability(y, low: float, target: float, high: float, weight_low: float = 1.0, weight_high: float = 1.0):
    """Derringer-Suich two-sided target desirability.

    d = ((y - L)/(T - L))^w1 on [L, T], ((U - y)/(U - T))^w2 on [T, U], 0 outside.
    """
    if not low < target < high:
        raise PlugcalError(f"target desirability needs low < target < high, got {low}, {target}, {high}")
    y = np.asarray(y, float)
    d = np.zeros_like(y)
    lo = (y >= low) & (y <= target)
    hi = (y > target) & (y <= high)
    d[lo] = ((y[lo] - low) / (target - low)) ** weight_low
    d[hi] = ((high - y[hi]) / (high - target)) ** weight_high
    return d


def composite_desirability(d, importance) -> np.ndarray:
    """D = (prod d_i^r_i)^(1/sum r_i) per row.

    Parameters
    ----------
    d : array_like, shape (n, m) or (m,)
        Individual desirabilities of m responses at n points [-].
    importance : sequence of float, length m
        Importances r_i > 0 (Design-Expert: 1..5).

    Returns
    -------
    ndarray, shape (n,)
    """
    d = np.atleast_2d(np.asarray(d, float))
    r = np.asarray(importance, float)
    if r.shape != (d.shape[1],) or np.any(r <= 0):
        raise PlugcalError(f"composite desirability: {d.shape[1]} responses need as many importances > 0, "
                           f"got {list(r)}")
    # the product of the powers (not exp of a weighted mean log): with one response the
    # exponent is 1.0 and D is d itself, bit for bit
    return np.prod(d ** (r / r.sum()), axis=1)


@dataclass(frozen=True)
class Goal:
    """The goal "target is best" of one response (units of the response).

    Attributes
    ----------
    target, low, high : float
        T and the limits L < T < U (d = 0 outside).
    weight_low, weight_high : float
        Shape exponents s, t (1: linear ramps).
    importance : float
        r (Design-Expert: 1..5).
    """

    target: float
    low: float
    high: float
    weight_low: float
    weight_high: float
    importance: float

    def desirability(self, y) -> np.ndarray:
        return target_desirability(y, self.low, self.target, self.high, self.weight_low, self.weight_high)
