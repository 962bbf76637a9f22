"""The paper's transcribed values where the layers below :mod:`plugcal.stats` need them.

Every number taken from Bai et al. (2023) has one home, the files of ``config/paper``
(sources cited in each file and in its README). :mod:`plugcal.stats.paper` loads all of
them for the statistics; this module reads the few that the engine and specimen layers
use — Table 1 (materials and contact coefficients) and the block model's particle and
bond counts from the text — so that no layer repeats them as literals.
"""

from __future__ import annotations

from pathlib import Path

from .errors import PlugcalError
from .io import read_yaml

TABLE1_FILE = "table1_material.yaml"


def default_paper_dir() -> Path:
    """``config/paper`` of the checkout (walks up from this file); falls back to ./config/paper."""
    here = Path(__file__).resolve()
    for parent in here.parents:
        cand = parent / "config" / "paper"
        if (cand / "table3_screening_runs.csv").is_file():
            return cand
    return Path("config/paper")


def read_table1(paper_dir: str | Path | None = None) -> dict:
    """Table 1 and the model text as transcribed (``table1_material.yaml``), SI units."""
    d = Path(paper_dir) if paper_dir is not None else default_paper_dir()
    path = d / TABLE1_FILE
    if not path.is_file():
        raise PlugcalError(f"{path}: the paper's Table 1 is missing")
    return read_yaml(path)


def table1_materials(paper_dir: str | Path | None = None) -> tuple[dict, list]:
    """Table 1 as the config's ``materials`` mapping and ``interactions`` list.

    Returns
    -------
    materials : dict
        ``{"substrate": {"density" [kg/m³], "youngs" [Pa], "poisson" [-]}, "steel": ...}``.
    interactions : list of dict
        ``{"pair", "restitution", "static_friction", "rolling_friction"}`` for the
        substrate–substrate and substrate–steel pairs [-].

    Notes
    -----
    The paper prints a "dynamic friction" coefficient; EDEM's third contact coefficient
    is rolling friction, so that is what it becomes here (``docs/puncture.md``).
    """
    t = read_table1(paper_dir)

    def material(m):
        return {"density": float(m["density_kg_per_m3"]), "youngs": float(m["elastic_modulus_pa"]),
                "poisson": float(m["poisson_ratio"])}

    def pair(names, c):
        return {"pair": list(names), "restitution": float(c["restitution"]),
                "static_friction": float(c["static_friction"]), "rolling_friction": float(c["dynamic_friction"])}

    materials = {"substrate": material(t["substrate_block"]), "steel": material(t["stainless_steel"])}
    interactions = [pair(("substrate", "substrate"), t["contact"]["block_block"]),
                    pair(("substrate", "steel"), t["contact"]["steel_block"])]
    return materials, interactions


def block_model_counts(paper_dir: str | Path | None = None) -> dict:
    """The paper's block model from its text: ``particles`` and ``bonds`` [-], ``radius_m`` [m]."""
    p = read_table1(paper_dir)["particle"]
    return {"particles": int(p["count"]), "bonds": int(p["bonds"]), "radius_m": float(p["radius_m"])}
