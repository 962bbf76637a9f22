"""The specimen in a Box–Behnken of DEM runs: one surface per specimen, the spread measured apart.

A DEM run is deterministic: on one specimen (one particle packing) the same parameters give
the same force to the last digit, so replicated centre points on that specimen carry no
error. The workflow therefore runs the second and later centre points on new specimens
(``bbd.replicate_specimens``). Pooled into one regression with the edge runs, which are
all on the base specimen, those runs make the pure error the specimen-to-specimen variance,
and the base specimen's own level (its offset from the mean specimen) enters only through
the centre: it is confounded with the quadratic terms, which contrast the edges with the
centre.

The analysis here (``bbd.specimen_analysis: blocked``) treats the specimen as a random
block:

* the surface's shape comes from the runs on the base specimen alone (for the 17-run
  design: the 12 edges and one centre, 10 coefficients, 3 residual df, the misfit of the
  quadratic on that specimen);
* the base specimen's offset, its centre force minus the mean centre force of all the
  specimens, is removed from its runs, so the surface's level is the mean specimen's (in
  a Box–Behnken with one centre point per specimen the intercept is then exactly that
  mean);
* the centre forces of the specimens give the specimen-to-specimen SD (n − 1 df): the pure
  error against which the lack of fit (the whole residual) is tested.

``pooled`` is the regression of all runs as they are (the published analysis until
2026-12-22).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Sequence

import numpy as np
import pandas as pd

from ..doe.coding import FactorLevels
from ..errors import PlugcalError

SEED_COLUMN = "block_seed"


@dataclass(frozen=True)
class SpecimenEffect:
    """The centre point on several specimens, and the base specimen's place among them.

    Attributes
    ----------
    base_seed : int
        Seed of the specimen that carries the other runs.
    centre_seeds : list of int
        Seed of each centre run (the base specimen's first).
    centre_values : list of float
        The response of each centre run [response unit].
    centre_mean, base_centre : float
        Mean of ``centre_values``; the base specimen's centre response (the mean of its
        centre runs, which a deterministic DEM makes identical).
    offset : float
        ``base_centre - centre_mean``: subtracted from every run on the base specimen.
    sd : float
        Sample SD of ``centre_values`` (ddof 1): the specimen-to-specimen spread.
    df : int
        ``len(centre_values) - 1``.
    n_base_runs : int
        Runs on the base specimen (the fitted runs).
    """

    base_seed: int
    centre_seeds: list
    centre_values: list
    centre_mean: float
    base_centre: float
    offset: float
    sd: float
    df: int
    n_base_runs: int

    @property
    def pure_error(self) -> tuple[float, int]:
        """``(SS, df)`` of the centre forces about their mean."""
        return self.sd ** 2 * self.df, self.df

    def to_dict(self) -> dict:
        return {"analysis": "blocked"} | asdict(self)

    def note(self, response: str) -> str:
        return (f"{response}: surface fitted on the {self.n_base_runs} runs on the base specimen "
                f"(seed {self.base_seed}), whose offset {self.offset:+.4g} from the centre mean of "
                f"{len(self.centre_values)} specimens ({self.centre_mean:.4g}) is removed from its runs; "
                f"pure error: the specimen-to-specimen SD of the centre point, {self.sd:.4g} ({self.df} df), "
                "not a replicate of a fitted run (bbd.specimen_analysis: blocked)")


def specimen_effect(data: pd.DataFrame, factors: Sequence[str], response: str, base_seed: int,
                    levels: FactorLevels | None = None, seed_column: str = SEED_COLUMN) -> SpecimenEffect:
    """The centre runs' spread across specimens and the base specimen's offset.

    Parameters
    ----------
    data : DataFrame
        The Box–Behnken runs: factor columns (natural with ``levels``, else coded), the
        response and ``seed_column``.
    factors : sequence of str
    response : str
    base_seed : int
        The specimen of the non-centre runs.
    levels : FactorLevels, optional
        To code natural factor columns.

    Raises
    ------
    PlugcalError
        If a column is missing, no centre run is on the base specimen, a non-centre run is on
        another specimen, or fewer than two specimens carry the centre point.
    """
    missing = [c for c in [*factors, response, seed_column] if c not in data]
    if missing:
        raise PlugcalError(f"the Box-Behnken responses have no column {', '.join(missing)}")
    frame = levels.subset(list(factors)).frame_to_coded(data) if levels is not None else data
    x = frame[list(factors)].to_numpy(float)
    y = data[response].to_numpy(float)
    seeds = data[seed_column].to_numpy(int)
    centre = np.all(np.abs(x) < 1e-9, axis=1)
    base = seeds == int(base_seed)
    strays = sorted(set(seeds[~centre & ~base].tolist()))
    if strays:
        raise PlugcalError(f"edge runs on specimens {strays}, not the base specimen {base_seed}: "
                           "the blocked analysis needs every non-centre run on one specimen")
    if not np.any(centre & base):
        raise PlugcalError(f"no centre run on the base specimen {base_seed}: its offset cannot be measured")
    others = centre & ~base
    if not np.any(others):
        raise PlugcalError("the centre point is on the base specimen only: no specimen-to-specimen spread "
                           "(bbd.replicate_specimens: true runs it on new specimens; or bbd.specimen_analysis: pooled)")
    base_centre = float(np.mean(y[centre & base]))
    values = [base_centre] + [float(v) for v in y[others]]
    mean = float(np.mean(values))
    return SpecimenEffect(
        base_seed=int(base_seed), centre_seeds=[int(base_seed)] + [int(s) for s in seeds[others]],
        centre_values=values, centre_mean=mean, base_centre=base_centre, offset=base_centre - mean,
        sd=float(np.std(values, ddof=1)), df=len(values) - 1, n_base_runs=int(base.sum()),
    )


def on_base_specimen(data: pd.DataFrame, effect: SpecimenEffect, response: str,
                     seed_column: str = SEED_COLUMN) -> pd.DataFrame:
    """The runs on the base specimen with its offset removed from ``response``."""
    out = data[data[seed_column].to_numpy(int) == effect.base_seed].copy()
    out[response] = out[response].to_numpy(float) - effect.offset
    return out


__all__ = ["SpecimenEffect", "specimen_effect", "on_base_specimen"]
