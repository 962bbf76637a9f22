"""Plain-text summaries of result objects, as statsmodels' ``results.summary()`` prints them.

Every result object of :mod:`plugcal.doe` and :mod:`plugcal.stats` that a stage writes to
JSON has a ``summary()`` method built on :func:`text_summary`: a title, the scalar fields
two to a line, the tables, and the notes, in a fixed width so that a summary reads the
same in a log, a terminal and a test.
"""

from __future__ import annotations

import math
from typing import Iterable, Mapping

WIDTH = 78


def format_value(value) -> str:
    """A scalar as it is shown: floats to 6 significant digits, missing values as ``--``."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "--"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return ", ".join(format_value(v) for v in value) or "--"
    if isinstance(value, Mapping):
        return ", ".join(f"{k} = {format_value(v)}" for k, v in value.items()) or "--"
    return str(value)


def text_summary(title: str, items: Mapping[str, object], tables: Iterable[tuple[str, object]] = (),
                 notes: Iterable[str] = ()) -> str:
    """A statsmodels-style text block.

    Parameters
    ----------
    title : str
        First line, centred.
    items : mapping
        Scalar fields, shown ``name: value`` two to a line (a long one on a line of its own).
    tables : iterable of (caption, DataFrame)
        Printed with ``DataFrame.to_string`` (no index, floats to 6 significant digits).
    notes : iterable of str
        Numbered at the end.

    Returns
    -------
    str
        The summary, lines of at most :data:`WIDTH` characters except for wide tables.
    """
    half = WIDTH // 2
    lines = [title.center(WIDTH).rstrip(), "=" * WIDTH]
    cells = [f"{k}: {format_value(v)}" for k, v in items.items()]
    row: list[str] = []
    for cell in cells:
        if len(cell) > half - 3:  # too wide to share a line with two spaces to spare
            if row:
                lines.append(row[0])
                row = []
            lines.append(cell)
            continue
        row.append(cell)
        if len(row) == 2:
            lines.append(row[0].ljust(half) + row[1])
            row = []
    if row:
        lines.append(row[0])
    for caption, frame in tables:
        lines += ["-" * WIDTH, caption,
                  frame.to_string(index=False, float_format=lambda x: f"{x:.6g}", na_rep="--")]
    notes = list(notes)
    if notes:
        lines += ["-" * WIDTH, "Notes:"] + [f"[{k}] {n}" for k, n in enumerate(notes, start=1)]
    lines.append("=" * WIDTH)
    return "\n".join(lines)
