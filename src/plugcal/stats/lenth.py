"""Screening diagnostics of an unreplicated two-level design: every contrast's effect, Lenth's
pseudo standard error with its margins of error, and the half-normal plot's coordinates.

Lenth (1989), "Quick and easy analysis of unreplicated factorials", Technometrics 31(4),
469-473: for m effects c_1..c_m,

    s0  = 1.5 median |c_j|
    PSE = 1.5 median { |c_j| : |c_j| < 2.5 s0 }
    ME  = t(0.975, d) PSE,   SME = t(gamma, d) PSE,   d = m / 3,   gamma = (1 + 0.95^(1/m)) / 2

An effect beyond ME is active at the 5 % level one at a time, beyond SME simultaneously.
The effects are those of the saturated model: every one of the n - 1 contrast columns of the
design (:meth:`plugcal.doe.FractionalFactorial.contrast_columns`), each named by its alias
chain, so the pure-error-free screening ANOVA's error term is seen effect by effect.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pandas as pd
from scipy import stats

from ..errors import PlugcalError


@dataclass
class LenthResult:
    """Lenth's PSE and margins of error for a set of effects (same unit as the effects).

    Attributes
    ----------
    m : int
        Number of effects.
    s0 : float
        1.5 x the median absolute effect.
    pse : float
        Pseudo standard error.
    df : float
        d = m / 3, the degrees of freedom of the t quantiles.
    alpha : float
    me, sme : float
        Margin of error and simultaneous margin of error.
    """

    m: int
    s0: float
    pse: float
    df: float
    alpha: float
    me: float
    sme: float


def lenth_pse(effects: Sequence[float], alpha: float = 0.05) -> LenthResult:
    """Lenth's (1989) pseudo standard error, ME and SME of ``effects`` (any unit; effects,
    not coefficients, in Lenth's and Montgomery's examples).

    Raises
    ------
    PlugcalError
        Fewer than 3 effects, non-finite values, or all effects zero.
    """
    c = np.abs(np.asarray(effects, float).ravel())
    if len(c) < 3 or not np.all(np.isfinite(c)):
        raise PlugcalError(f"Lenth's PSE needs at least 3 finite effects, got {len(c)}")
    s0 = 1.5 * float(np.median(c))
    if s0 == 0.0:
        raise PlugcalError("Lenth's PSE: the median absolute effect is zero")
    pse = 1.5 * float(np.median(c[c < 2.5 * s0]))
    m = len(c)
    d = m / 3.0
    gamma = 0.5 * (1.0 + (1.0 - alpha) ** (1.0 / m))
    return LenthResult(m=m, s0=s0, pse=pse, df=d, alpha=float(alpha),
                       me=float(stats.t.ppf(1.0 - alpha / 2.0, d) * pse), sme=float(stats.t.ppf(gamma, d) * pse))


def saturated_effects(design, coded: pd.DataFrame, response: Sequence[float], max_alias_order: int | None = 3) -> pd.DataFrame:
    """Effect of every contrast of ``design`` (a :class:`~plugcal.doe.FractionalFactorial`)
    for the runs ``coded`` (coded factor columns by name, any order) and ``response``.

    Returns
    -------
    DataFrame
        One row per contrast, largest |effect| first: ``contrast`` (the chain's first word in
        design letters), ``chain`` (in factor names, words up to ``max_alias_order`` letters),
        ``effect`` (mean at +1 minus mean at -1, the response's unit), ``abs_effect``,
        ``half_normal_quantile`` (Phi^-1(0.5 + 0.5 (i - 0.5)/m) for the i-th smallest).
    """
    y = np.asarray(response, float).ravel()
    cols = design.contrast_columns(coded)
    if len(y) != len(cols):
        raise PlugcalError(f"saturated effects: {len(y)} responses for {len(cols)} runs")
    chains = design.contrast_chains()
    rows = []
    for chain, (name, x) in zip(chains, cols.items()):
        shown = [w for w in chain if max_alias_order is None or len(w.lstrip("-")) <= max_alias_order] or chain[:1]
        plus, minus = y[x > 0], y[x < 0]
        rows.append({"contrast": name, "chain": design.chain_in_names(shown),
                     "effect": float(plus.mean() - minus.mean())})
    out = pd.DataFrame(rows)
    out["abs_effect"] = out["effect"].abs()
    out = out.sort_values("abs_effect", kind="stable").reset_index(drop=True)
    m = len(out)
    out["half_normal_quantile"] = stats.norm.ppf(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m)
    return out.iloc[::-1].reset_index(drop=True)


def error_shares(effects: pd.DataFrame, model_terms: Sequence[str]) -> pd.DataFrame:
    """Share of the main-effects model's error sum of squares carried by each contrast that
    is not a model term: SS_j = n effect_j^2 / 4 for a +-1 column of n runs, so the share is
    effect_j^2 / sum of effect^2 over the non-model contrasts [-].

    ``model_terms`` are contrast names in design letters (``"A"``, ...) that the model fits.
    """
    rest = effects[~effects["contrast"].isin(list(model_terms))].copy()
    sq = rest["effect"] ** 2
    rest["error_share"] = sq / float(sq.sum()) if float(sq.sum()) > 0 else np.nan
    return rest[["contrast", "chain", "effect", "error_share"]].reset_index(drop=True)


__all__ = ["LenthResult", "error_shares", "lenth_pse", "saturated_effects"]
