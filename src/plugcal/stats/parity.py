"""Our DEM beside the paper's own EDEM runs: agreement measures over its published points.

The paper publishes 39 EDEM responses at known parameters (Tables 3, 5 and 7;
:meth:`~plugcal.stats.paper.PaperTables.design_points`). Given our force at each of them,
:func:`parity_summary` says how far the two models agree: Pearson r on log force (the
pattern, whatever the scale), the median ratio ours/paper (the scale), and which factors
the main-effects ANOVA of our 16 Table 3 responses finds significant (to set beside the
paper's Table 4: X2, X3, X6).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..errors import PlugcalError

#: the columns of ``paper_points.csv``: the point (SI units), both forces and the
#: run's bond statistics
POINT_COLUMNS = ["table", "run", "X1", "X2", "X3", "X4", "X5", "X6", "ours_n", "paper_n",
                 "bonds_formed", "bonds_broken_at_max", "lost_particles"]
FACTORS = ["X1", "X2", "X3", "X4", "X5", "X6"]


def parity_summary(points: pd.DataFrame, alpha: float = 0.05, paper=None) -> dict:
    """Agreement of our forces with the paper's over any subset of its three tables.

    Parameters
    ----------
    points : DataFrame
        :data:`POINT_COLUMNS` (more columns are ignored); ``particles`` too if bonds per
        particle and the lost fraction are wanted.
    alpha : float
        Significance level of the screening ANOVA.
    paper : PaperTables, optional
        For Table 2's levels (loaded if not given).

    Returns
    -------
    dict
        ``points``; per table and over all (``all``, ``table3`` ...): ``median_ratio``
        and ``r_log`` (Pearson r of log forces; absent for fewer than 3 distinct paper
        values); with all 16 Table 3 points, ``significant`` and ``p_values`` of the
        main-effects ANOVA of our responses; ``bonds_per_particle`` and
        ``lost_fraction_max`` where ``particles`` is given.
    """
    missing = [c for c in POINT_COLUMNS if c not in points.columns]
    if missing:
        raise PlugcalError(f"paper points: missing column(s) {', '.join(missing)}")
    if not (points["ours_n"] > 0).all() or not (points["paper_n"] > 0).all():
        raise PlugcalError("paper points: every force must be > 0 for a log comparison")
    out: dict = {"points": int(len(points))}
    ratio = points["ours_n"] / points["paper_n"]
    groups = [("all", points)] + [(f"table{int(t)}", g) for t, g in points.groupby("table")]
    for name, part in groups:
        entry = {"points": int(len(part)), "median_ratio": float(np.median(ratio.loc[part.index]))}
        if part["paper_n"].nunique() >= 3:
            entry["r_log"] = float(np.corrcoef(np.log(part["ours_n"]), np.log(part["paper_n"]))[0, 1])
        out[name] = entry
    t3 = points[points["table"] == 3].sort_values("run")
    if len(t3) == 16:
        out.update(screening_of_table3(t3, alpha, paper))
    if "particles" in points.columns:
        out["bonds_per_particle"] = float(np.median(2.0 * points["bonds_formed"] / points["particles"]))
        out["lost_fraction_max"] = float((points["lost_particles"] / points["particles"]).max())
    return out


def screening_of_table3(t3: pd.DataFrame, alpha: float = 0.05, paper=None) -> dict:
    """Main-effects ANOVA (Minitab's, as Table 4) of our responses at Table 3's 16 points.

    Returns ``{"significant": [...], "p_values": {factor: p}}``.
    """
    from .paper import load_paper_tables
    from .screening import screening_anova

    paper = load_paper_tables() if paper is None else paper
    data = t3[FACTORS].assign(F=t3["ours_n"].to_numpy())
    res = screening_anova(data, FACTORS, "F", alpha=alpha, levels=paper.screening_levels())
    anova = res.anova.set_index("Source")
    return {"significant": list(res.significant),
            "p_values": {f: float(anova.loc[f, "P-Value"]) for f in FACTORS}}
