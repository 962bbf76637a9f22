"""The page "Our DEM at the paper's 39 EDEM points" (stage ``paper_points``).

It sets our maximum puncture force at every published EDEM point (Tables 3, 5 and 7 of
the paper) beside the paper's: a log–log scatter with the 1:1 line, per table the Pearson
r on log force and the median ratio, and the main-effects ANOVA of our 16 Table 3
responses beside the paper's Table 4.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..io import read_json
from .html import Page

TABLE_NAMES = {3: "Table 3 (screening)", 5: "Table 5 (steepest ascent)", 7: "Table 7 (Box–Behnken)"}


def parity_scatter(points: pd.DataFrame) -> bytes:
    """Log–log scatter of ours against the paper's force, one colour per table [N]."""
    from .figures import _plt, _png

    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.2, 4.8))
    lo = 0.8 * min(points["ours_n"].min(), points["paper_n"].min())
    hi = 1.25 * max(points["ours_n"].max(), points["paper_n"].max())
    ax.plot([lo, hi], [lo, hi], color="0.3", lw=1, label="1:1")
    ax.fill_between([lo, hi], [lo / 1.15, hi / 1.15], [lo * 1.15, hi * 1.15], color="0.9",
                    label="±15 %")
    for (table, group), marker in zip(points.groupby("table"), "osD"):
        ax.scatter(group["paper_n"], group["ours_n"], marker=marker, s=28,
                   label=TABLE_NAMES.get(int(table), f"Table {table}"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("paper's EDEM maximum puncture force [N]")
    ax.set_ylabel("our maximum puncture force [N]")
    ax.legend(loc="upper left", fontsize=8)
    return _png(fig)


def agreement_table(summary: dict) -> pd.DataFrame:
    """Per table and over all: points, Pearson r on log force, median ours/paper."""
    rows = []
    for key in ["table3", "table5", "table7", "all"]:
        if key in summary:
            entry = summary[key]
            rows.append({"points": key.replace("table", "Table ") if key != "all" else "all",
                         "n": entry["points"], "Pearson r (log force)": entry.get("r_log"),
                         "median ours / paper": entry["median_ratio"]})
    return pd.DataFrame(rows)


def screening_beside_table4(summary: dict, table4: pd.DataFrame) -> pd.DataFrame:
    """P-values of our Table 3 ANOVA beside the paper's Table 4 (Minitab)."""
    t4 = table4.set_index("source")
    sig = set(summary.get("significant", []))
    rows = []
    for f, p in summary.get("p_values", {}).items():
        rows.append({"factor": f, "paper P": t4.loc[f, "p_value_printed"] if f in t4.index else "",
                     "our P": p, "ours significant": "yes" if f in sig else "no"})
    return pd.DataFrame(rows)


def render_paper_points_page(points_csv, summary_json, out_html, switches: dict | None = None) -> Path:
    """Write the page from ``paper_points.csv`` and ``paper_points.json``.

    Parameters
    ----------
    points_csv, summary_json : path
        The outputs of :func:`plugcal.pipeline.collect_paper_points`.
    out_html : path
    switches : dict, optional
        The ``puncture:`` model switches the runs used (stated on the page).
    """
    from ..stats.paper import load_paper_tables

    points = pd.read_csv(points_csv)
    summary = read_json(summary_json)
    page = Page("Our DEM at the paper's 39 EDEM points",
                subtitle="Bai et al. (2023), Tables 3, 5 and 7, on the base specimen")
    sec = page.section("Forces")
    if switches:
        sec.text("Model switches: " + ", ".join(f"{k} = {v}" for k, v in sorted(switches.items())))
    sec.figure(parity_scatter(points), caption="Each published EDEM run at its parameters; "
               "the factors a table does not vary at the mid-level of Table 2.", width="60%")
    sec.table(agreement_table(summary), caption="Agreement per table", digits=3)
    sec.table(screening_beside_table4(summary, load_paper_tables().table4),
              caption="Main-effects ANOVA of our 16 Table 3 responses beside the paper's Table 4",
              formats={"our P": ".3g"})
    shown = points.assign(ratio=points["ours_n"] / points["paper_n"])
    for col, scale in (("X1", 1e3), ("X6", 1e3), ("X2", 1e-6), ("X3", 1e-6)):
        shown[col] = shown[col] * scale
    shown = shown.rename(columns={"X1": "X1 [mm]", "X2": "X2 [10⁶ N/m³]", "X3": "X3 [10⁶ N/m³]",
                                  "X4": "X4 [Pa]", "X5": "X5 [Pa]", "X6": "X6 [mm]",
                                  "ours_n": "ours [N]", "paper_n": "paper [N]",
                                  "bonds_formed": "bonds formed",
                                  "bonds_broken_at_max": "bonds broken at the peak",
                                  "lost_particles": "particles lost"})
    sec.table(shown.drop(columns=[c for c in ("particles", "point_run") if c in shown]),
              caption="Every point", digits=4)
    return page.write(out_html)
