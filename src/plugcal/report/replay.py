"""The paper replay written out: ``audit.csv``, ``replay.json`` and ``replay.html``.

The numbers come from :func:`plugcal.stats.replay.replay`; this module only writes them
and renders the page, so that the statistics layer writes no HTML.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..io import atomic_directory, atomic_write_csv, atomic_write_json, atomic_write_text
from ..stats.replay import PaperReplay, replay
from . import figures
from .html import Page


def replay_paper(out_dir: str | Path, paper_dir: str | Path | None = None, seed: int = 0) -> dict:
    """Recompute the paper's statistics from its tables and write the audit to ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Output directory, written atomically (``audit.csv``, ``replay.json``, ``replay.html``).
    paper_dir : path, optional
        Transcribed tables (default ``config/paper``).
    seed : int
        Seed of the optimiser.

    Returns
    -------
    dict
        ``n_agree``, ``n_disagree``, ``n_derived``, ``findings`` and the output paths.
    """
    r = replay(paper_dir, seed=seed)
    html = replay_page(r)
    with atomic_directory(out_dir) as tmp:
        atomic_write_csv(tmp / "audit.csv", r.audit)
        atomic_write_json(tmp / "replay.json", r.doc)
        atomic_write_text(tmp / "replay.html", html)
    out = Path(out_dir)
    return {**r.counts, "findings": r.findings, "audit": str(out / "audit.csv"), "json": str(out / "replay.json"),
            "html": str(out / "replay.html")}


def replay_page(r: PaperReplay) -> str:
    """The self-contained HTML page of a :class:`~plugcal.stats.replay.PaperReplay`:
    every recomputed table beside the printed one, the figures and the audit."""
    T, scr, path, bs, model = r.tables, r.screening, r.path, r.best, r.model
    opt, pub_pt, audit_frame, findings = r.optimum, r.published_point, r.audit, r.findings
    page = Page("Replay of the paper's statistics", subtitle="Every published number beside the one recomputed from the paper's own tables")
    sec = page.section("Findings")
    for f in findings:
        sec.note(f, "warning")
    c = audit_frame["verdict"].value_counts().to_dict()
    sec.text(f"{c.get('agrees', 0)} published numbers agree to the printed precision, {c.get('disagrees', 0)} do not; "
             f"{c.get('derived', 0)} further checks have no printed counterpart.")
    sec = page.section("Screening (Tables 3 and 4)")
    sec.table(scr.anova, caption="Recomputed Table 4 (Minitab layout)", formats={"P-Value": ".5f"})
    sec.table(T.table4, caption="Table 4 as printed")
    coef = scr.coefficients.iloc[1:]
    sec.figure(figures.pareto_chart(list(coef["Term"]), list(coef["T-Value"]), scr.t_critical, scr.alpha), width="55%")
    sec = page.section("Steepest climbing (Table 5)")
    sec.table(bs.table, caption="Relative error with F_P = 4.633 N")
    sec.figure(figures.ascent_path_chart(list(bs.table["Step"]), list(bs.table["relative_error_percent"]), bs.best,
                                         list(bs.table["response"]), bs.target, "max force [N]"), width="55%")
    for n in path.notes:
        sec.note(n)
    sec = page.section("Box-Behnken (Tables 7 and 8, Eq. 2)")
    sec.table(model.anova, caption="Recomputed Table 8 (Design-Expert layout, Type III)", formats={"p-value": ".4f"})
    sec.table(T.table8, caption="Table 8 as printed")
    sec.table(pd.DataFrame([model.fit_statistics]), caption="Fit statistics")
    sec.pre("Coded: " + model.coded_equation["text"] + "\nActual (SI): " + model.actual_equation["text"])
    scale = T.display_scale()
    units = {"X2": "x10^6 N/m^3", "X3": "x10^6 N/m^3", "X6": "mm"}
    for label, png in figures.response_surfaces(model, display_scale=scale, units=units):
        sec.figure(png, caption=label, width="32%")
    sec = page.section("Optimum for 4.633 N")
    sec.table(opt.solutions.head(15), caption="Ranked D = 1 solutions (multi-start Nelder-Mead)")
    sec.figure(figures.level_set_contours(model, opt.target, [opt.chosen["coded"][f] for f in model.factors], list(pub_pt["coded_table6"])),
               caption="Level set y_hat = 4.633 N; * our choice (nearest the centre), x the published optimum in Table 6 coding")
    sec = page.section("Audit")
    sec.table(audit_frame, caption="audit.csv", highlight=[v == "disagrees" for v in audit_frame["verdict"]], max_rows=None)
    return page.render()
