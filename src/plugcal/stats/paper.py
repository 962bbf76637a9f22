"""Loader for the paper's transcribed tables in ``config/paper`` (see its README.md).

>>> tables = load_paper_tables()
>>> tables.table3            # DataFrame, SI units
>>> tables.published["optimum"]["X3"]
6775000.0
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..doe.coding import FactorLevels
from ..errors import PlugcalError
from ..io import read_yaml
from ..paper_data import default_paper_dir, read_table1

#: factor symbol -> column name in the table files (SI units in values)
COLUMNS = {
    "X1": "x1_contact_radius_m",
    "X2": "x2_normal_stiffness_n_per_m3",
    "X3": "x3_shear_stiffness_n_per_m3",
    "X4": "x4_critical_normal_stress_pa",
    "X5": "x5_critical_shear_stress_pa",
    "X6": "x6_bond_radius_m",
}
RESPONSE = "max_force_n"
BBD_FACTORS = ("X2", "X3", "X6")


@dataclass
class PaperTables:
    """The paper's tables (DataFrames, SI units) and published scalars.

    Attributes
    ----------
    table1 : dict
    table2 : DataFrame
        factor, column, description, si_unit, low_si, high_si, display_unit, display_scale.
    table3 : DataFrame
        run + the six factor columns (:data:`COLUMNS`) + ``max_force_n``.
    table4, table8 : DataFrame
        ANOVA tables as printed.
    table5 : DataFrame
        step, X2/X3/X6 columns, ``max_force_n``, ``relative_error_percent``.
    table6 : DataFrame
        coded_level -> X2/X3/X6 columns.
    table7 : DataFrame
        run, ``x2_coded``, ``x3_coded``, ``x6_coded``, ``max_force_n``.
    published : dict
        ``published.yaml``.
    paper_dir : Path
    """

    table1: dict
    table2: pd.DataFrame = field(repr=False)
    table3: pd.DataFrame = field(repr=False)
    table4: pd.DataFrame = field(repr=False)
    table5: pd.DataFrame = field(repr=False)
    table6: pd.DataFrame = field(repr=False)
    table7: pd.DataFrame = field(repr=False)
    table8: pd.DataFrame = field(repr=False)
    published: dict
    paper_dir: Path

    def screening_levels(self) -> FactorLevels:
        """Table 2 as :class:`FactorLevels` named X1..X6 (SI units)."""
        t = self.table2
        return FactorLevels(tuple(t["factor"]), tuple(t["low_si"]), tuple(t["high_si"]), tuple(t["si_unit"]))

    def screening_runs(self) -> pd.DataFrame:
        """Table 3 with columns X1..X6 (SI) and ``F`` (N), printed run order."""
        out = pd.DataFrame({f: self.table3[c] for f, c in COLUMNS.items()})
        out["F"] = self.table3[RESPONSE]
        return out

    def bbd_levels(self) -> FactorLevels:
        """Table 6 levels -1/+1 of X2, X3, X6 (SI units)."""
        t = self.table6.set_index("coded_level")
        return FactorLevels(BBD_FACTORS, tuple(t.loc[-1, COLUMNS[f]] for f in BBD_FACTORS), tuple(t.loc[1, COLUMNS[f]] for f in BBD_FACTORS))

    def bbd_runs(self) -> pd.DataFrame:
        """Table 7 with coded columns X2, X3, X6 and ``F`` (N), printed run order."""
        t = self.table7
        return pd.DataFrame({"X2": t["x2_coded"], "X3": t["x3_coded"], "X6": t["x6_coded"], "F": t[RESPONSE]}).astype(float)

    def design_points(self) -> pd.DataFrame:
        """Every published EDEM run as a point of the six factors: Table 3's 16, Table 5's
        6 and Table 7's 17, in that order and each table's printed order.

        Returns
        -------
        DataFrame
            ``table`` (3, 5 or 7), ``run`` (the printed number), ``X1``..``X6`` in SI units
            and ``paper_n``, the published maximum puncture force [N]. The factors a table
            does not vary are at the mid-level of Table 2, as the paper's text states for
            the steepest-ascent and Box-Behnken runs; Table 7's coded levels are decoded
            with Table 6.
        """
        t2 = self.table2.set_index("factor")
        mid = {f: 0.5 * float(t2.loc[f, "low_si"] + t2.loc[f, "high_si"]) for f in COLUMNS}
        rows = []
        for _, r in self.table3.iterrows():
            rows.append({"table": 3, "run": int(r["run"]),
                         **{f: float(r[c]) for f, c in COLUMNS.items()}, "paper_n": float(r[RESPONSE])})
        for _, r in self.table5.iterrows():
            rows.append({"table": 5, "run": int(r["step"]),
                         **{f: float(r[COLUMNS[f]]) if f in BBD_FACTORS else mid[f] for f in COLUMNS},
                         "paper_n": float(r[RESPONSE])})
        levels = self.table6.set_index("coded_level")
        for _, r in self.table7.iterrows():
            coded = {f: int(r[f"{f.lower()}_coded"]) for f in BBD_FACTORS}
            rows.append({"table": 7, "run": int(r["run"]),
                         **{f: float(levels.loc[coded[f], COLUMNS[f]]) if f in coded else mid[f]
                            for f in COLUMNS},
                         "paper_n": float(r[RESPONSE])})
        return pd.DataFrame(rows)

    def display_scale(self) -> dict[str, float]:
        """SI -> display divisor per factor (1e6 for stiffness, 1e-3 for lengths)."""
        return dict(zip(self.table2["factor"], self.table2["display_scale"].astype(float)))


def _csv(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise PlugcalError(f"paper table not found: {path}")
    try:
        return pd.read_csv(path, comment="#", keep_default_na=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise PlugcalError(f"{path}: unreadable CSV ({str(exc).splitlines()[0]})") from None


def load_paper_tables(paper_dir: str | Path | None = None) -> PaperTables:
    """Load every transcribed table of the paper (SI units). See ``config/paper/README.md``."""
    d = Path(paper_dir) if paper_dir is not None else default_paper_dir()
    t = PaperTables(
        table1=read_table1(d),
        table2=_csv(d / "table2_screening_levels.csv"),
        table3=_csv(d / "table3_screening_runs.csv"),
        table4=_csv(d / "table4_screening_anova.csv"),
        table5=_csv(d / "table5_steepest_ascent.csv"),
        table6=_csv(d / "table6_bbd_levels.csv"),
        table7=_csv(d / "table7_bbd_runs.csv"),
        table8=_csv(d / "table8_bbd_anova.csv"),
        published=read_yaml(d / "published.yaml"),
        paper_dir=d,
    )
    for name, cols in {
        "table3": list(COLUMNS.values()) + [RESPONSE],
        "table7": ["x2_coded", "x3_coded", "x6_coded", RESPONSE],
        "table5": [COLUMNS[f] for f in BBD_FACTORS] + [RESPONSE, "relative_error_percent"],
    }.items():
        missing = [c for c in cols if c not in getattr(t, name).columns]
        if missing:
            raise PlugcalError(f"{d}/{name}: missing column(s) {', '.join(missing)}")
    return t


def paper_optimum_point(cfg, paper: PaperTables | None = None) -> dict:
    """The paper's calibrated parameter set as bond parameters (SI, by parameter key).

    Its Design-Expert optimum (X2, X3, X6; ``config/paper/published.yaml``) with the other
    factors at the mid-level of its Table 2, as the paper's verification ran them: the
    paper's values, whatever factor ranges the config sets.

    Parameters
    ----------
    cfg : dict
        The workflow config (its ``factors``: names and parameter keys).
    paper : PaperTables, optional
        The paper's tables, if the caller has loaded them already.

    Returns
    -------
    dict
        ``{parameter key: value}`` in SI units (m, N/m³, Pa).

    Raises
    ------
    PlugcalError
        If the config's factors are not the paper's X1–X6.
    """
    if paper is None:
        paper = load_paper_tables()
    table2 = paper.table2.set_index("factor")
    optimum = paper.published["optimum"]
    point = {}
    for f in cfg["factors"]:
        name = f["name"]
        if name not in table2.index:
            raise PlugcalError(f"factor {name!r} is not one of the paper's (Table 2: "
                               f"{', '.join(table2.index)}): no paper optimum to run")
        row = table2.loc[name]
        point[f["key"]] = float(optimum[name]) if name in optimum else 0.5 * float(row["low_si"] + row["high_si"])
    return point
