"""A small generic builder for self-contained HTML pages (Jinja2).

A :class:`Page` has a title, optional intro notes and a list of :class:`Section`\\ s;
sections hold paragraphs, notes, DataFrame tables, inline PNG figures (base64 data
URIs) and nested subsections. The output has no external links, scripts or CSS files,
so a single ``.html`` file can be archived, mailed or attached to a Snakemake report.

Example
-------
>>> page = Page("Screening analysis")
>>> sec = page.section("ANOVA")
>>> sec.table(frame, caption="Table 4 (recomputed)", digits=4)
>>> sec.figure(png_bytes, caption="Pareto chart")
>>> page.write("out/analysis.html")
"""

from __future__ import annotations

import base64
import html as _html
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import pandas as pd

TEMPLATE_DIR = Path(__file__).parent / "templates"
NOTE_KINDS = ("info", "warning", "error", "ok")


def format_value(value: Any, digits: int = 4, sci_below: float = 1e-3, sci_above: float = 1e6) -> str:
    """Format one cell: floats to ``digits`` significant digits, E-notation for tiny/huge
    magnitudes, empty string for None/NaN, booleans as yes/no.

    Between ``10**digits`` and ``sci_above`` a float is rounded to a whole number
    (63957.0 bonds -> "63957"): ``g`` formatting would switch to E-notation there."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return ""
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        if v != 0 and (abs(v) < sci_below or abs(v) >= sci_above):
            return f"{v:.{max(digits - 1, 0)}e}"
        if abs(v) >= 10 ** digits:
            return f"{v:.0f}"
        return f"{v:.{digits}g}" if abs(v) >= 1 else f"{v:.{digits}f}".rstrip("0").rstrip(".") or "0"
    return str(value)


@dataclass
class Block:
    """One rendered element of a section (kind: text, note, table, figure, pre)."""

    kind: str
    data: dict


@dataclass
class Section:
    """A titled part of a page. Methods return ``self`` so calls can be chained."""

    title: str
    blocks: list[Block] = field(default_factory=list)
    subsections: list["Section"] = field(default_factory=list)
    anchor: str = ""

    def text(self, paragraph: str) -> "Section":
        """A paragraph of plain text (escaped)."""
        self.blocks.append(Block("text", {"text": paragraph}))
        return self

    def note(self, message: str, kind: str = "info") -> "Section":
        """A highlighted note; kind one of info, warning, error, ok."""
        if kind not in NOTE_KINDS:
            raise ValueError(f"note kind must be one of {NOTE_KINDS}")
        self.blocks.append(Block("note", {"text": message, "kind": kind}))
        return self

    def pre(self, text: str) -> "Section":
        """Preformatted text (equations, command lines)."""
        self.blocks.append(Block("pre", {"text": text}))
        return self

    def table(
        self,
        frame: pd.DataFrame,
        caption: str = "",
        digits: int = 4,
        formats: dict[str, str] | None = None,
        highlight: Sequence[bool] | None = None,
        max_rows: int | None = 500,
    ) -> "Section":
        """A DataFrame as an HTML table.

        Parameters
        ----------
        frame : DataFrame
        caption : str
        digits : int
            Significant digits for float cells (see :func:`format_value`).
        formats : dict, optional
            Column -> Python format spec (e.g. ``{"P-Value": ".4f"}``), overriding ``digits``.
        highlight : sequence of bool, optional
            Rows to highlight (e.g. disagreements in an audit).
        max_rows : int, optional
            Truncate long tables (a note says how many rows were left out).
        """
        formats = formats or {}
        shown = frame if max_rows is None else frame.head(max_rows)
        rows = []
        # row tuples keep each column's dtype (iterrows casts a row of ints and floats to
        # float, and a seed of 20230618 became "2.023e+07")
        for r in shown.itertuples(index=False, name=None):
            cells = []
            for col, v in zip(frame.columns, r):
                if col in formats and isinstance(v, (float, int, np.floating, np.integer)) and not (isinstance(v, float) and math.isnan(v)):
                    cells.append(format(v, formats[col]))
                else:
                    cells.append(format_value(v, digits))
            rows.append(cells)
        hl = list(highlight)[: len(rows)] if highlight is not None else [False] * len(rows)
        self.blocks.append(
            Block(
                "table",
                {
                    "caption": caption,
                    "columns": [str(c) for c in frame.columns],
                    "rows": rows,
                    "highlight": hl,
                    "omitted": max(len(frame) - len(shown), 0),
                },
            )
        )
        return self

    def figure(self, png: bytes, caption: str = "", width: str = "") -> "Section":
        """An inline PNG figure (base64 data URI); ``width`` e.g. ``"60%"``."""
        uri = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
        self.blocks.append(Block("figure", {"src": uri, "caption": caption, "width": width}))
        return self

    def comparison(
        self,
        paper: pd.DataFrame,
        ours: pd.DataFrame,
        key: str,
        columns: Sequence[str],
        caption: str = "",
        rtol: float | None = None,
        atol: float | None = None,
        digits: int = 4,
    ) -> "Section":
        """Side-by-side "paper vs ours" table (see :func:`comparison_frame`)."""
        frame = comparison_frame(paper, ours, key, columns, rtol=rtol, atol=atol)
        flags = [not bool(v) for v in frame["agrees"]] if "agrees" in frame else None
        return self.table(frame, caption=caption, digits=digits, highlight=flags)

    def section(self, title: str) -> "Section":
        """Add and return a subsection."""
        sub = Section(title)
        self.subsections.append(sub)
        return sub


def comparison_frame(
    paper: pd.DataFrame,
    ours: pd.DataFrame,
    key: str,
    columns: Sequence[str],
    rtol: float | None = None,
    atol: float | None = None,
) -> pd.DataFrame:
    """Join two tables on ``key`` and put ``<col> (paper)`` beside ``<col> (ours)``.

    With ``rtol``/``atol`` an ``agrees`` column is added (True when every compared
    numeric pair is within tolerance; missing values are ignored).
    """
    left = paper[[key] + [c for c in columns if c in paper.columns]].rename(columns={c: f"{c} (paper)" for c in columns})
    right = ours[[key] + [c for c in columns if c in ours.columns]].rename(columns={c: f"{c} (ours)" for c in columns})
    merged = left.merge(right, on=key, how="outer", sort=False)
    ordered = [key]
    for c in columns:
        for side in ("paper", "ours"):
            name = f"{c} ({side})"
            if name in merged.columns:
                ordered.append(name)
    merged = merged[ordered]
    if rtol is not None or atol is not None:
        ok = []
        for _, r in merged.iterrows():
            good = True
            for c in columns:
                a, b = r.get(f"{c} (paper)"), r.get(f"{c} (ours)")
                try:
                    a, b = float(a), float(b)
                except (TypeError, ValueError):
                    continue
                if math.isnan(a) or math.isnan(b):
                    continue
                if not math.isclose(a, b, rel_tol=rtol or 0.0, abs_tol=atol or 0.0):
                    good = False
            ok.append(good)
        merged["agrees"] = ok
    return merged


@dataclass
class Page:
    """A self-contained HTML page.

    Parameters
    ----------
    title : str
    subtitle : str, optional
    """

    title: str
    subtitle: str = ""
    sections: list[Section] = field(default_factory=list)
    intro: list[Block] = field(default_factory=list)
    footer: str = ""

    def section(self, title: str) -> Section:
        """Add and return a top-level section."""
        sec = Section(title, anchor=f"s{len(self.sections) + 1}")
        self.sections.append(sec)
        return sec

    def note(self, message: str, kind: str = "info") -> "Page":
        """A note under the title."""
        self.intro.append(Block("note", {"text": message, "kind": kind}))
        return self

    def render(self) -> str:
        """The page as an HTML string."""
        import jinja2

        env = jinja2.Environment(
            loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
            autoescape=jinja2.select_autoescape(["html", "j2"]),
            trim_blocks=True,
            lstrip_blocks=True,
        )
        return env.get_template("page.html.j2").render(page=self)

    def write(self, path: str | Path) -> Path:
        """Render and write atomically."""
        from ..io import atomic_write_text

        return atomic_write_text(path, self.render())


def escape(text: str) -> str:
    """HTML-escape a string (for callers composing raw snippets)."""
    return _html.escape(text)
