"""Reading a user's DOE table (CSV) for the ``plugcal analyze`` commands.

Every problem becomes a one-line :class:`~plugcal.errors.PlugcalError` naming the file,
column and row, so the command line never shows a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from ..errors import PlugcalError
from ..io import refuse_duplicate_columns


def parse_factor_list(text: str) -> list[str]:
    """``"A,B,C"`` -> ``["A", "B", "C"]`` (no empty or duplicate names)."""
    names = [t.strip() for t in (text or "").split(",")]
    if not names or any(not n for n in names):
        raise PlugcalError(f"--factors: malformed list {text!r} (expected NAME,NAME,...)")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise PlugcalError(f"--factors: {', '.join(dup)} listed twice")
    return names


def read_doe_csv(path: str | Path, factors: Sequence[str], response: str) -> pd.DataFrame:
    """Read the factor and response columns of a CSV file as floats.

    Raises
    ------
    PlugcalError
        Missing file, unreadable CSV, missing column, empty cell or a non-numeric cell.
    """
    path = Path(path)
    if not path.is_file():
        raise PlugcalError(f"file not found: {path}")
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True, comment="#")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise PlugcalError(f"{path}: not a readable CSV table ({str(exc).splitlines()[0]})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    refuse_duplicate_columns(path)
    if response in factors:
        raise PlugcalError(f"--response {response} is also listed in --factors")
    needed = list(factors) + [response]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise PlugcalError(f"{path}: missing column(s) {', '.join(missing)} (columns are {', '.join(frame.columns)})")
    out = {}
    for col in needed:
        values = []
        for i, cell in enumerate(frame[col].tolist()):
            text = str(cell).strip()
            try:
                v = float(text)
            except ValueError:
                what = "empty cell" if not text else f"non-numeric cell {text!r}"
                raise PlugcalError(f"{path}: {what} in column {col}, row {i + 1}") from None
            if not np.isfinite(v):
                raise PlugcalError(f"{path}: non-finite value {text!r} in column {col}, row {i + 1}")
            values.append(v)
        out[col] = values
    data = pd.DataFrame(out)
    if data.empty:
        raise PlugcalError(f"{path}: no data rows")
    return data


def read_replicates_csv(path: str | Path, column: str) -> list[float]:
    """Read one numeric column of replicate measurements (e.g. the 10 physical puncture tests, N)."""
    return read_doe_csv(path, [], column)[column].tolist()
