"""Build the specimen and puncture objects from the ``materials``/``block``/``puncture``
sections of a plugcal config (validated mappings, SI units).

The materials are built by :mod:`plugcal.dem.material_config` (the engine's benchmarks
need them too); :func:`materials_from_config` here is its entry point beside the others."""

from __future__ import annotations

from dataclasses import fields

from ..errors import PlugcalError
from .block import BlockSpec
from .puncture import ConeSpec, PunctureSpec


def _build(cls, data, where):
    data = dict(data or {})
    names = {f.name for f in fields(cls)}
    unknown = set(data) - names
    if unknown:
        raise PlugcalError(f"{where}: unknown key {sorted(unknown)[0]!r}")
    try:
        return cls(**data)
    except TypeError as exc:
        raise PlugcalError(f"{where}: {exc}") from None


def materials_from_config(cfg):
    """``(materials, interactions)`` engine objects from ``cfg['materials']``/``['interactions']``
    (the paper's Table 1 where they are missing); see
    :func:`plugcal.dem.material_config.materials_from_config`."""
    # imported here: the engine package loads numba, which the statistics need not
    from ..dem.material_config import materials_from_config as build

    return build(cfg)


def block_spec_from_config(cfg) -> BlockSpec:
    """:class:`BlockSpec` from ``cfg['block']``."""
    spec = _build(BlockSpec, cfg.get("block"), "block")
    spec.validate()
    return spec


def puncture_spec_from_config(cfg) -> PunctureSpec:
    """:class:`PunctureSpec` from ``cfg['puncture']`` (with its ``cone`` mapping)."""
    data = dict(cfg.get("puncture") or {})
    cone = _build(ConeSpec, data.pop("cone", None), "puncture.cone")
    if isinstance(cone.offset, list):
        cone = ConeSpec(**{**cone.__dict__, "offset": tuple(cone.offset)})
    spec = _build(PunctureSpec, {**data, "cone": cone}, "puncture")
    spec.validate()
    return spec
