"""Scene files: YAML → validated :class:`~plugcal.dem.model.Scene`, and the ``dem run`` driver.

The file format is described in ``docs/scene-format.md``. Validation happens in three
layers, each raising :class:`~plugcal.errors.PlugcalError` with a one-line message that
names the offending key, column or row:

1. a JSON schema (:data:`SCHEMA`): unknown keys, missing keys, wrong types, ranges;
2. the particle table (CSV file or inline ``list``): numbers, radii, materials;
3. cross references (materials of particles, walls and interactions; tracked ids),
   then the model dataclasses and :class:`~plugcal.dem.Simulation` itself (stable
   ``dt``, domain).

:func:`run_scene` writes the output directory atomically: on any error nothing is left.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..errors import PlugcalError
from ..validation import check_finite, first_error, schema_message, where

_NUM = {"type": "number"}
_POS = {"type": "number", "exclusiveMinimum": 0}
_NONNEG = {"type": "number", "minimum": 0}
_FRACTION = {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1}
_VEC3 = {"type": "array", "items": _NUM, "minItems": 3, "maxItems": 3}

_WALL_COMMON = {
    "type": {"enum": ["plane", "cone", "frustum_mould"]},
    "material": {"type": "string"},
    "name": {"type": "string"},
    "velocity": {"type": "array",
                 "items": {"type": "array", "items": _NUM, "minItems": 4, "maxItems": 4}},
    "active": {"type": "array", "minItems": 2, "maxItems": 2,
               "items": {"anyOf": [_NONNEG, {"type": "null"}]}},
}

#: per wall type: (schema properties, required keys)
WALL_TYPES = {
    "plane": ({"point": _VEC3, "normal": _VEC3}, ["point", "normal"]),
    "cone": ({"apex": _VEC3, "axis": _VEC3,
              "half_angle": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 90},
              "height": _POS, "shank_height": _NONNEG},
             ["apex", "axis", "half_angle", "height"]),
    "frustum_mould": ({"bottom_center": _VEC3, "bottom_side": _POS, "top_side": _POS,
                       "height": _POS},
                      ["bottom_center", "bottom_side", "top_side", "height"]),
}

PARTICLE_COLUMNS = ("x", "y", "z", "r", "vx", "vy", "vz", "wx", "wy", "wz", "fixed",
                    "contact_radius", "material")
_REQUIRED_COLUMNS = ("x", "y", "z", "r")

_PARTICLE_ROW = {
    "type": "object", "additionalProperties": False, "required": list(_REQUIRED_COLUMNS),
    "properties": {**{c: _NUM for c in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz")},
                   "r": _POS, "contact_radius": _POS, "fixed": {"type": ["boolean", "integer"]},
                   "material": {"type": "string"}},
}

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["duration", "materials", "interactions", "particles"],
    "properties": {
        "dt": {"anyOf": [_POS, {"const": "auto"}]},
        "duration": _POS,
        "gravity": _VEC3,
        "materials": {
            "type": "object", "minProperties": 1,
            "additionalProperties": {
                "type": "object", "additionalProperties": False,
                "required": ["density", "youngs", "poisson"],
                "properties": {"density": _POS, "youngs": _POS,
                               "poisson": {"type": "number", "exclusiveMinimum": -1,
                                           "exclusiveMaximum": 0.5}}}},
        "interactions": {
            "type": "array", "minItems": 1,
            "items": {
                "type": "object", "additionalProperties": False,
                "required": ["pair", "restitution", "static_friction"],
                "properties": {
                    "pair": {"type": "array", "items": {"type": "string"}, "minItems": 2,
                             "maxItems": 2},
                    "restitution": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                    "static_friction": _NONNEG, "rolling_friction": _NONNEG}}},
        "particles": {
            "type": "object", "additionalProperties": False,
            "oneOf": [{"required": ["file"]}, {"required": ["list"]}],
            "properties": {"file": {"type": "string"},
                           "list": {"type": "array", "minItems": 1, "items": _PARTICLE_ROW},
                           "material": {"type": "string"}, "contact_radius": _POS}},
        "bonds": {
            "type": "object", "additionalProperties": False,
            "required": ["normal_stiffness", "tangential_stiffness", "critical_normal_stress",
                         "critical_tangential_stress", "radius"],
            "properties": {"formation_time": _NONNEG, "normal_stiffness": _POS,
                           "tangential_stiffness": _POS, "critical_normal_stress": _POS,
                           "critical_tangential_stress": _POS, "radius": _POS,
                           "normal_stress": {"enum": ["signed", "absolute", "legacy_api"]},
                           "damping_ratio": _NONNEG,
                           "lifetime": {"enum": ["stress", "contact"]},
                           "moments": {"enum": ["applied", "not_applied"]},
                           "shear_velocity": {"enum": ["contact_point", "centres"]},
                           "formation_radius": {"anyOf": [_POS, {"type": "null"}]}}},
        "walls": {"type": "array",
                  "items": {"type": "object", "required": ["type", "material"],
                            "properties": {"type": _WALL_COMMON["type"]}}},
        "domain": {"type": "object", "additionalProperties": False, "required": ["lo", "hi"],
                   "properties": {"lo": _VEC3, "hi": _VEC3}},
        "options": {"type": "object", "additionalProperties": False,
                    "properties": {"clamp_normal_force": {"type": "boolean"},
                                   "max_overlap_fraction": _POS,
                                   "skin": {"anyOf": [_POS, {"type": "null"}]},
                                   "lost_particles": {"enum": ["error", "remove"]},
                                   "threads": {"type": "integer", "minimum": 1},
                                   "auto_dt_bond_fraction": _FRACTION,
                                   "auto_dt_rayleigh_fraction": _FRACTION,
                                   "max_contact_stability": _NONNEG}},
        "output": {"type": "object", "additionalProperties": False,
                   "properties": {"interval": _POS,
                                  "track": {"type": "array",
                                            "items": {"type": "integer", "minimum": 0}},
                                  "vtk": {"type": "boolean"}, "vtk_interval": _POS}},
    },
}


def _wall_schema(kind):
    props, required = WALL_TYPES[kind]
    return {"type": "object", "additionalProperties": False,
            "required": ["type", "material"] + required,
            "properties": {**_WALL_COMMON, **props}}


def _message(err, prefix=()) -> str:
    """One line naming the key for a jsonschema ValidationError."""
    return _message_at(err, where(list(prefix) + list(err.absolute_path)))


def _message_at(err, at) -> str:
    text = _message_body(err, at or "scene")
    return text[len("scene: "):] if not at and text.startswith("scene: ") else text


def _message_body(err, at) -> str:
    if err.validator == "oneOf" and at.endswith("particles"):
        return f"{at}: give exactly one of 'file' (a CSV) or 'list' (inline rows)"
    return schema_message(err, at)


def validate(data, source="scene") -> None:
    """Check a parsed scene mapping against :data:`SCHEMA` (and the per-type wall schemas)."""
    if not isinstance(data, dict):
        raise PlugcalError(f"{source}: a scene must be a mapping of keys, got {type(data).__name__}")
    err = first_error(SCHEMA, data)
    if err is not None:
        raise PlugcalError(f"{source}: {_message(err)}")
    for k, wall in enumerate(data.get("walls") or []):
        err = first_error(_wall_schema(wall["type"]), wall)
        if err is not None:
            raise PlugcalError(f"{source}: {_message(err, ['walls', k])}")
    # NaN passes every comparison of a schema (.nan in YAML): refuse it by key
    check_finite(data, source)


# ------------------------------------------------------------------ particles

def _parse_bool(text, where):
    t = str(text).strip().lower()
    if t in ("1", "true", "yes"):
        return True
    if t in ("0", "false", "no", ""):
        return False
    raise PlugcalError(f"{where}: expected 0/1 or true/false, got {text!r}")


def _read_particle_csv(path: Path, label: str) -> list[dict]:
    """Rows of a particle CSV as dicts of numbers (empty optional cells omitted)."""
    if not path.is_file():
        raise PlugcalError(f"particles.file: file not found: {path}")
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise PlugcalError(f"{label}: the file is empty") from None
        for col in header:
            if col not in PARTICLE_COLUMNS:
                raise PlugcalError(f"{label}: unknown column {col!r} "
                                   f"(allowed: {', '.join(PARTICLE_COLUMNS)})")
        if len(set(header)) != len(header):
            raise PlugcalError(f"{label}: duplicate column in the header")
        for col in _REQUIRED_COLUMNS:
            if col not in header:
                raise PlugcalError(f"{label}: missing required column {col!r}")
        rows = []
        for line_no, cells in enumerate(reader, start=2):
            if not cells or all(not c.strip() for c in cells):
                continue
            where = f"{label}: line {line_no} (particle {len(rows)})"
            if len(cells) != len(header):
                raise PlugcalError(f"{where}: {len(cells)} cells, the header has {len(header)}")
            row = {"_where": where}
            for col, text in zip(header, cells):
                text = text.strip()
                if col == "material":
                    if text:
                        row[col] = text
                    continue
                if col == "fixed":
                    row[col] = _parse_bool(text, f"{where}, column 'fixed'")
                    continue
                if text == "":
                    if col in _REQUIRED_COLUMNS:
                        raise PlugcalError(f"{where}, column {col!r}: empty cell")
                    continue
                try:
                    value = float(text)
                except ValueError:
                    raise PlugcalError(f"{where}, column {col!r}: {text!r} is not a number") from None
                if not math.isfinite(value):
                    raise PlugcalError(f"{where}, column {col!r}: {text!r} is not finite")
                row[col] = value
            rows.append(row)
    if not rows:
        raise PlugcalError(f"{label}: no particle rows")
    return rows


def _particles(spec: dict, base: Path, materials: dict, source: str):
    from .model import Particles

    if "file" in spec:
        path = (base / spec["file"]).resolve() if not Path(spec["file"]).is_absolute() else Path(spec["file"])
        rows = _read_particle_csv(path, f"particles file {spec['file']}")
    else:
        rows = [dict(r, _where=f"{source}: particles.list[{k}]", _inline=True)
                for k, r in enumerate(spec["list"])]
    default_mat = spec.get("material")
    if default_mat is not None and default_mat not in materials:
        raise PlugcalError(f"{source}: particles.material: unknown material {default_mat!r} "
                           f"(known: {', '.join(materials)})")
    if default_mat is None:
        if len(materials) > 1 and any("material" not in r for r in rows):
            raise PlugcalError(f"{source}: particles.material: missing (several materials are "
                               "defined and some particles have no material)")
        default_mat = next(iter(materials))
    default_cr = spec.get("contact_radius")
    n = len(rows)
    x = np.empty((n, 3))
    v = np.zeros((n, 3))
    w = np.zeros((n, 3))
    r = np.empty(n)
    cr = np.empty(n)
    fixed = np.zeros(n, bool)
    mats = np.empty(n, dtype=object)
    for k, row in enumerate(rows):
        where = row["_where"]

        def col(name, where=where, inline=row.get("_inline", False)):
            return f"{where}.{name}" if inline else f"{where}, column {name!r}"

        x[k] = (row["x"], row["y"], row["z"])
        r[k] = row["r"]
        if not r[k] > 0:
            raise PlugcalError(f"{col('r')}: radius must be > 0, got {r[k]:g}")
        v[k] = (row.get("vx", 0.0), row.get("vy", 0.0), row.get("vz", 0.0))
        w[k] = (row.get("wx", 0.0), row.get("wy", 0.0), row.get("wz", 0.0))
        fixed[k] = bool(row.get("fixed", False))
        c = row.get("contact_radius", default_cr if default_cr is not None else r[k])
        if not c >= r[k]:
            raise PlugcalError(f"{col('contact_radius')}: must be >= the radius "
                               f"{r[k]:g}, got {c:g}")
        cr[k] = c
        m = row.get("material", default_mat)
        if m not in materials:
            raise PlugcalError(f"{col('material')}: unknown material {m!r} "
                               f"(known: {', '.join(materials)})")
        mats[k] = m
    return Particles(x=x, r=r, v=v, w=w, contact_radius=cr, material=mats, fixed=fixed)


# ---------------------------------------------------------------------- scene

def _wall(spec, k, materials, source):
    from .model import Cone, FrustumMould, Plane

    if spec["material"] not in materials:
        raise PlugcalError(f"{source}: walls[{k}].material: unknown material {spec['material']!r} "
                           f"(known: {', '.join(materials)})")
    common = {"material": spec["material"], "name": spec.get("name", f"wall{k}")}
    if "velocity" in spec:
        times = [row[0] for row in spec["velocity"]]
        if times != sorted(times):
            raise PlugcalError(f"{source}: walls[{k}].velocity: rows must be in increasing t_start")
        common["velocity"] = [tuple(float(c) for c in row) for row in spec["velocity"]]
    if "active" in spec:
        t_on, t_off = spec["active"]
        t_on = 0.0 if t_on is None else float(t_on)
        t_off = math.inf if t_off is None else float(t_off)
        if not t_off > t_on:
            raise PlugcalError(f"{source}: walls[{k}].active: t_off must exceed t_on")
        common["active"] = (t_on, t_off)
    kind = spec["type"]
    try:
        if kind == "plane":
            return Plane(point=spec["point"], normal=spec["normal"], **common)
        if kind == "cone":
            return Cone(apex=spec["apex"], axis=spec["axis"], half_angle=spec["half_angle"],
                        height=spec["height"], shank_height=spec.get("shank_height", 0.0), **common)
        return FrustumMould(bottom_center=spec["bottom_center"], bottom_side=spec["bottom_side"],
                            top_side=spec["top_side"], height=spec["height"], **common)
    except PlugcalError as exc:
        raise PlugcalError(f"{source}: walls[{k}]: {exc}") from None


def scene_from_dict(data: dict, base: str | Path = ".", source: str = "scene"):
    """Build a :class:`~plugcal.dem.model.Scene` from a parsed scene mapping.

    ``base`` is the directory that relative particle-file paths are resolved against.
    """
    from .model import BondModel, Interaction, Material, Options, Output, Scene

    validate(data, source)
    base = Path(base)
    try:
        materials = {name: Material(name, **props) for name, props in data["materials"].items()}
    except PlugcalError as exc:
        raise PlugcalError(f"{source}: materials: {exc}") from None
    interactions = []
    seen = set()
    for k, it in enumerate(data["interactions"]):
        a, b = it["pair"]
        for name in (a, b):
            if name not in materials:
                raise PlugcalError(f"{source}: interactions[{k}].pair: unknown material {name!r} "
                                   f"(known: {', '.join(materials)})")
        key = frozenset((a, b))
        if key in seen:
            raise PlugcalError(f"{source}: interactions[{k}].pair: duplicate pair [{a}, {b}]")
        seen.add(key)
        interactions.append(Interaction(a, b, it["restitution"], it["static_friction"],
                                        it.get("rolling_friction", 0.0)))
    particles = _particles(data["particles"], base, materials, source)
    walls = [_wall(w, k, materials, source) for k, w in enumerate(data.get("walls") or [])]
    names = [w.name for w in walls]
    for k, name in enumerate(names):
        if names.index(name) != k:
            raise PlugcalError(f"{source}: walls[{k}].name: duplicate wall name {name!r}")
    used = set(particles.material) | {w.material for w in walls}
    for a in sorted(set(particles.material)):
        for b in sorted(used):
            if frozenset((a, b)) not in seen:
                raise PlugcalError(f"{source}: interactions: no entry for the pair [{a}, {b}]")
    bonds = None
    if data.get("bonds") is not None:
        try:
            bonds = BondModel(**data["bonds"])
        except PlugcalError as exc:
            raise PlugcalError(f"{source}: {exc}") from None
    opt = data.get("options") or {}
    options = Options(**opt)
    out = dict(data.get("output") or {})
    n = len(particles)
    for t in out.get("track", []):
        if t >= n:
            raise PlugcalError(f"{source}: output.track: particle id {t} does not exist "
                               f"(the scene has {n} particles, ids 0..{n - 1})")
    if "vtk_interval" in out and "interval" in out:
        ratio = out["vtk_interval"] / out["interval"]
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise PlugcalError(f"{source}: output.vtk_interval must be a whole multiple of "
                               f"output.interval ({out['interval']:g} s)")
    output = Output(**out)
    domain = None
    if data.get("domain") is not None:
        domain = (data["domain"]["lo"], data["domain"]["hi"])
        if not all(h > lo for lo, h in zip(*domain)):
            raise PlugcalError(f"{source}: domain: every hi must exceed lo")
    return Scene(materials=list(materials.values()), interactions=interactions,
                 particles=particles, walls=walls, bonds=bonds,
                 gravity=tuple(data.get("gravity", (0.0, 0.0, -9.81))),
                 dt=data.get("dt", "auto"), duration=float(data["duration"]), domain=domain,
                 options=options, output=output)


_FLOAT_RE = (r"^[-+]?(?:[0-9][0-9_]*)?(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"
             r"|^[-+]?(?:[0-9][0-9_]*)\.[0-9_]*$|^[-+]?\.[0-9_]+$")


def _yaml_loader():
    """SafeLoader that also reads YAML 1.2 floats such as ``1.25e6`` and ``7e10``.

    PyYAML follows YAML 1.1, where a float needs a dot and a signed exponent, so
    ``youngs: 1.25e6`` would silently become the *string* "1.25e6".
    """
    import re

    import yaml

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(_FLOAT_RE),
                                 list("-+0123456789."))
    return Loader


def read_scene_yaml(path: str | Path):
    """Parse a scene file (missing file or malformed YAML → :class:`PlugcalError`)."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise PlugcalError(f"scene file not found: {path}")
    try:
        return yaml.load(path.read_text(encoding="utf-8"), Loader=_yaml_loader())  # noqa: S506
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise PlugcalError(f"{path.name}: malformed YAML{where}") from None


def load_scene(path: str | Path):
    """Read and validate a scene YAML file."""
    path = Path(path)
    data = read_scene_yaml(path)
    return scene_from_dict(data, base=path.parent, source=path.name)


# ------------------------------------------------------------------------ run

def run_sampled(sim, duration=None, interval=None, callback=None):
    """Advance ``sim`` by ``duration``, calling ``callback(sim)`` at every output time.

    One ``run(until=T)`` per output time ``T = k * interval``, plus a chunk end at the
    first step at or after every wall-schedule time, so that a schedule change starts at
    that step and a snapshot can be written at each output time. (Written when
    ``Simulation.run`` still missed records and schedule breakpoints that were not
    multiples of dt, see ``tests/dem/test_dem_engine_bugs.py``; now fixed in the engine,
    the loop gives the same samples.) Records at the extra stops are dropped by
    :func:`output_records`. ``callback`` returning True stops the run.
    """
    duration = sim.scene.duration if duration is None else duration
    interval = sim.scene.output.interval if interval is None else interval
    t0 = sim.time
    t_end = t0 + duration
    dt = sim.dt
    targets = {}
    if interval and interval > 0:
        k = 1
        while t0 + k * interval < t_end - 0.5 * dt:
            targets[t0 + k * interval] = True
            k += 1
    targets[t_end] = True
    for wall in sim.scene.walls:
        for tb in wall.breakpoints():
            tb_step = math.ceil(tb / dt - 1e-9) * dt
            if t0 + 0.5 * dt < tb_step < t_end - 0.5 * dt:
                targets.setdefault(tb_step, False)
    for target in sorted(targets):
        if target <= sim.time + 0.5 * dt:
            continue
        sim.run(until=target)
        if targets[target] and callback is not None and callback(sim):
            break
    return sim


def output_records(sim, interval=None):
    """The records at output times (every ``interval``, and the last), one per time."""
    interval = sim.scene.output.interval if interval is None else interval
    out = []
    for k, rec in enumerate(sim.records):
        last = k == len(sim.records) - 1
        if interval and interval > 0 and not last:
            phase = rec.time / interval
            if abs(phase - round(phase)) * interval > 0.51 * sim.dt:
                continue
        if out and abs(rec.time - out[-1].time) < 0.5 * sim.dt:
            out[-1] = rec
        else:
            out.append(rec)
    return out


def write_outputs(sim, out_dir: Path, scene_file: str | None = None) -> None:
    """Write ``wall_forces.csv``, ``particles.csv``, ``bonds.csv`` and ``summary.json``."""
    import pandas as pd

    from ..io import atomic_write_csv, atomic_write_json
    from .settings import source_hash

    records = output_records(sim)
    rows = []
    for rec in records:
        for w, name in enumerate(sim.wall_names):
            f, x = rec.wall_force[w], rec.wall_position[w]
            rows.append((rec.time, name, *f, *x))
    atomic_write_csv(out_dir / "wall_forces.csv",
                     pd.DataFrame(rows, columns=["t", "wall", "fx", "fy", "fz", "x", "y", "z"]))
    cols = ["t", "id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"]
    keep = {rec.time for rec in records}
    tracked = [block for block in sim.tracked if len(block) and block[0, 0] in keep]
    frame = pd.DataFrame(np.vstack(tracked) if tracked else np.zeros((0, 11)), columns=cols)
    frame["id"] = frame["id"].astype(int)
    frame = frame.drop_duplicates(subset=["t", "id"], keep="last")
    atomic_write_csv(out_dir / "particles.csv", frame)
    atomic_write_csv(out_dir / "bonds.csv", pd.DataFrame(
        [(rec.time, rec.bonds_intact, rec.bonds_broken) for rec in records],
        columns=["t", "intact", "broken"]))
    summary = dict(sim.summary())
    summary["engine_source_hash"] = source_hash()
    if scene_file is not None:
        summary["scene"] = str(scene_file)
    atomic_write_json(out_dir / "summary.json", summary)


def write_snapshot(sim, path: Path) -> None:
    """One ``.vtp`` snapshot: spheres (id order) and intact bonds as lines."""
    from .vtk import write_vtp

    bi, bj, intact = sim.bonds()
    write_vtp(path, sim.positions(),
              point_data={"id": np.arange(sim.n), "radius": sim.radii(),
                          "velocity": sim.velocities(),
                          "angular_velocity": sim.angular_velocities()},
              lines=np.column_stack([bi[intact], bj[intact]]) if len(bi) else None)


def run_scene(scene_path: str | Path, out: str | Path) -> dict:
    """``plugcal dem run``: load, validate, simulate and write ``out`` atomically."""
    from ..io import atomic_directory
    from .simulation import Simulation

    scene = load_scene(scene_path)
    try:
        sim = Simulation(scene)      # dt stability and domain checks happen here
    except PlugcalError as exc:
        raise PlugcalError(f"{Path(scene_path).name}: {exc}") from None
    outp = scene.output
    interval = outp.interval if outp.interval and outp.interval > 0 else scene.duration
    every = 1
    if outp.vtk and outp.vtk_interval:
        every = max(1, int(round(outp.vtk_interval / interval)))
    with atomic_directory(out) as tmp:
        count = {"k": 0, "snap": 0}
        if outp.vtk:
            (tmp / "vtk").mkdir()
            write_snapshot(sim, tmp / "vtk" / "snapshot_00000.vtp")

        def after(s):
            count["k"] += 1
            if outp.vtk and count["k"] % every == 0:
                count["snap"] += 1
                write_snapshot(s, tmp / "vtk" / f"snapshot_{count['snap']:05d}.vtp")
            return False

        run_sampled(sim, scene.duration, interval, callback=after)
        write_outputs(sim, tmp, scene_file=scene_path)
    return sim.summary()
