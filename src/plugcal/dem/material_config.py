"""Engine materials and contact pairs from the ``materials``/``interactions`` sections of
a plugcal config (validated mappings, SI units).

Without those sections the paper's Table 1 applies, read from ``config/paper``
(:func:`plugcal.paper_data.table1_materials`). It lives in the engine package, not with
the specimen, because the engine's own benchmarks (:mod:`plugcal.dem.bench`) run on the
paper's substrate too.
"""

from __future__ import annotations

from ..errors import PlugcalError
from ..paper_data import table1_materials


def materials_from_config(cfg):
    """``(materials, interactions)`` as engine objects from ``cfg['materials']``/``['interactions']``.

    Parameters
    ----------
    cfg : mapping
        A plugcal config; either section missing or empty means the paper's Table 1.

    Returns
    -------
    materials : list of Material
        Density [kg/m³], Young's modulus [Pa], Poisson ratio [-] per named material.
    interactions : list of Interaction
        Restitution, static and rolling friction [-] per material pair.

    Raises
    ------
    PlugcalError
        An unknown or missing key, a pair that is not two names, or no ``substrate`` or
        ``steel`` material (the puncture test needs both).
    """
    from .model import Interaction, Material

    paper_materials, paper_interactions = table1_materials()
    mats = cfg.get("materials") or paper_materials
    inters = cfg.get("interactions") or paper_interactions
    materials = [Material(name=name, **_check_keys(v, {"density", "youngs", "poisson"}, f"materials.{name}"))
                 for name, v in mats.items()]
    for need in ("substrate", "steel"):
        if need not in mats:
            raise PlugcalError(f"materials: the puncture test needs a material named {need!r}")
    interactions = []
    for k, it in enumerate(inters):
        it = dict(it)
        pair = it.pop("pair", None)
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise PlugcalError(f"interactions[{k}].pair must be a list of two material names")
        _check_keys(it, {"restitution", "static_friction", "rolling_friction"}, f"interactions[{k}]")
        interactions.append(Interaction(pair[0], pair[1], **it))
    return materials, interactions


def _check_keys(data, allowed, where):
    if not isinstance(data, dict):
        raise PlugcalError(f"{where}: expected a mapping")
    unknown = set(data) - allowed
    if unknown:
        raise PlugcalError(f"{where}: unknown key {sorted(unknown)[0]!r}")
    missing = allowed - set(data) - {"rolling_friction"}
    if missing:
        raise PlugcalError(f"{where}: missing key {sorted(missing)[0]!r}")
    return data
