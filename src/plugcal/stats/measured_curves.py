"""Reading measured puncture curves: a texture analyser's force–displacement export.

Layout (``docs/data/measured_curves.md``, example ``docs/data/measured_curves_example.csv``):

* lines starting with ``#`` are comments: the export's header block (instrument, test
  settings, sample name) may stay in the file;
* the first other line is the header: column pairs ``displacement_mm<label>``,
  ``force_n<label>``, one pair per replicate, in that order (``<label>`` optional, e.g.
  ``displacement_mm_A1,force_n_A1``); one file may hold one pair or several, and several
  files may be given;
* every other line holds numbers: the displacement of the probe from the trigger point
  [mm] (the export's "Distance", counted from the trigger force) and the force [N]; a
  replicate shorter than the others leaves both of its cells empty at the end;
* the forward stroke only: the displacement increases from row to row (cut the return
  stroke off the export).

The units are converted at this edge: the arrays returned are in metres and newtons.
Every problem is a one-line :class:`~plugcal.errors.PlugcalError` naming the file, line
and column. The features of each curve and their spread are computed by the pipeline
(:func:`plugcal.pipeline.measured_features`) with :mod:`plugcal.specimen.features`, the
code a DEM run uses.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..errors import PlugcalError

#: column name prefixes of a pair (the units are in the names: mm and N)
DISPLACEMENT, FORCE = "displacement_mm", "force_n"
#: fewest samples a measured curve must have (a rise, a peak and a fall)
MIN_SAMPLES = 3


@dataclass(frozen=True)
class MeasuredCurve:
    """One measured replicate: ``label`` (``file:label``), forward stroke in SI units."""

    label: str
    displacement_m: np.ndarray
    force_n: np.ndarray


def _label(header: str, prefix: str) -> str:
    return header[len(prefix):].strip(" _:-.")


def read_curve_file(path: str | Path) -> list[MeasuredCurve]:
    """The replicates of one export (module docstring for the layout).

    Raises
    ------
    PlugcalError
        Missing file, no header, a header that is not ``displacement_mm…, force_n…``
        pairs, a text or non-finite cell, an empty cell before the end of a replicate,
        fewer than :data:`MIN_SAMPLES` samples, a displacement below 0 or no peak (a
        displacement that does not increase is refused with the features,
        :func:`plugcal.specimen.features.check_curve`).
    """
    path = Path(path)
    if not path.is_file():
        raise PlugcalError(f"measured curve file not found: {path}")
    try:
        lines = path.read_text(encoding="utf-8-sig").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise PlugcalError(f"{path}: not a readable text file ({exc})") from None
    rows = [(n, r) for n, r in zip(range(1, len(lines) + 1), csv.reader(lines))
            if r and not r[0].lstrip().startswith("#") and any(c.strip() for c in r)]
    if not rows:
        raise PlugcalError(f"{path}: no header line (expected displacement_mm,force_n)")
    (hline, header), data = rows[0], rows[1:]
    header = [h.strip() for h in header]
    if len(header) % 2:
        raise PlugcalError(f"{path}, line {hline}: {len(header)} columns; expected pairs "
                           f"{DISPLACEMENT}…,{FORCE}… (one pair per replicate)")
    labels = []
    for k in range(0, len(header), 2):
        d_name, f_name = header[k], header[k + 1]
        if not d_name.startswith(DISPLACEMENT) or not f_name.startswith(FORCE):
            raise PlugcalError(f"{path}, line {hline}: columns {k + 1}-{k + 2} are {d_name!r}, {f_name!r}; "
                               f"expected {DISPLACEMENT}<label>, {FORCE}<label> (displacement [mm], force [N])")
        if _label(d_name, DISPLACEMENT) != _label(f_name, FORCE):
            raise PlugcalError(f"{path}, line {hline}: {d_name!r} and {f_name!r} name different replicates")
        label = _label(d_name, DISPLACEMENT) or str(k // 2 + 1)
        if label in labels:
            raise PlugcalError(f"{path}, line {hline}: replicate {label!r} appears twice")
        labels.append(label)
    values = [[] for _ in header]
    ended = [False] * len(labels)
    for n, row in data:
        if len(row) > len(header) and any(c.strip() for c in row[len(header):]):
            raise PlugcalError(f"{path}, line {n}: {len(row)} cells but {len(header)} columns")
        row = [c.strip() for c in row] + [""] * (len(header) - len(row))
        for j, name in enumerate(labels):
            pair = row[2 * j], row[2 * j + 1]
            if pair == ("", ""):
                ended[j] = True          # this replicate is shorter than the others
                continue
            for col, text in zip((2 * j, 2 * j + 1), pair):
                what = None
                if not text or ended[j]:
                    what = "empty cell" if not text else f"value {text!r} after the replicate's end"
                else:
                    try:
                        v = float(text)
                    except ValueError:
                        what = f"non-numeric cell {text!r}"
                    else:
                        if not math.isfinite(v):
                            what = f"non-finite value {text!r}"
                if what:
                    raise PlugcalError(f"{path}, line {n}: {what} in column {header[col]}")
                values[col].append(v)
    curves = []
    for j, name in enumerate(labels):
        d, f = np.array(values[2 * j]) * 1e-3, np.array(values[2 * j + 1])   # mm -> m at the edge
        where = f"{path}: replicate {name}"
        if len(d) < MIN_SAMPLES:
            raise PlugcalError(f"{where}: {len(d)} sample(s); a curve needs at least {MIN_SAMPLES}")
        # an increasing displacement is checked by specimen.features.check_curve, the
        # check every curve passes (the pipeline computes the features with it)
        if d[0] < 0:
            raise PlugcalError(f"{where}: displacement starts at {d[0] * 1e3:g} mm; it is counted "
                               f"from the trigger point (>= 0)")
        if int(np.argmax(f)) == len(f) - 1:
            raise PlugcalError(f"{where}: no peak (the force still rises at the last sample, "
                               f"{d[-1] * 1e3:g} mm)")
        curves.append(MeasuredCurve(label=f"{path.name}:{name}", displacement_m=d, force_n=f))
    return curves


def read_measured_curves(paths: Sequence[str | Path], min_replicates: int = 2) -> list[MeasuredCurve]:
    """Every replicate of every file, in order; at least ``min_replicates`` of them (the
    spread of a feature needs two)."""
    curves = [c for p in paths for c in read_curve_file(p)]
    if len(curves) < min_replicates:
        raise PlugcalError(f"measured curves {', '.join(map(str, paths)) or '(none)'}: {len(curves)} "
                           f"replicate(s); the spread of a feature needs at least {min_replicates}")
    return curves


def replicate_spread(values: Mapping[str, float], feature: str) -> dict:
    """Mean, standard deviation (n − 1), standard error and range of one feature over the
    replicates ``{label: value}`` [the feature's SI unit].

    Raises
    ------
    PlugcalError
        Fewer than 2 replicates, or a replicate where the feature is undefined (NaN: a
        window of it leaves the curve).
    """
    bad = [k for k, v in values.items() if not math.isfinite(v)]
    if bad:
        raise PlugcalError(f"{feature} is undefined for replicate {bad[0]} (a window of it leaves "
                           f"the curve: check puncture.stiffness_window_* / residual_window_*)")
    x = np.array(list(values.values()), float)
    if len(x) < 2:
        raise PlugcalError(f"{feature}: {len(x)} replicate(s); its spread needs at least 2")
    sd = float(np.std(x, ddof=1))
    return {"mean": float(x.mean()), "sd": sd, "se": sd / math.sqrt(len(x)), "n": len(x),
            "min": float(x.min()), "max": float(x.max()), "replicates": dict(values)}
