"""Experiment configs: the one schema of the workflow and the CLI, and the start-up checks.

``workflow/schemas/config.schema.yaml`` is the contract of a config: the workflow checks
its merged config with it when it starts (``workflow/rules/common.smk`` calls
:func:`check_workflow_config`), and ``plugcal block`` / ``plugcal puncture`` check their
``--config`` with it too (:func:`read_cli_config`; there the top-level keys are optional).
On top of the schema: no NaN or infinity anywhere, and the design ranges must make
sense (:func:`check_design`), so a bad range stops the workflow at start-up with its
factor and bound, not inside the first DEM job.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

from .errors import PlugcalError
from .validation import find_nonfinite, first_error, schema_message, value_at, where

#: the schema of a config (in the checkout: the package is installed in development mode)
SCHEMA_PATH = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


@functools.lru_cache(maxsize=1)
def load_schema() -> dict:
    """The config schema as a mapping."""
    from .io import read_yaml

    if not SCHEMA_PATH.is_file():
        raise PlugcalError(f"config schema not found: {SCHEMA_PATH} (plugcal runs from its checkout)")
    return read_yaml(SCHEMA_PATH)


def _line_of(path, keys) -> int | None:
    """Line (1-based) of the key path ``keys`` in the YAML file ``path``, if it is there."""
    import yaml

    try:
        node = yaml.compose(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None
    line = None
    for key in keys:
        if isinstance(node, yaml.MappingNode):
            match = [(k, v) for k, v in node.value if k.value == str(key)]
            if not match:
                return line
            line, node = match[0][0].start_mark.line + 1, match[0][1]
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
            line = node.start_mark.line + 1
        else:
            return line
    return line


def _has(data, keys) -> bool:
    for key in keys:
        if isinstance(data, dict) and key in data:
            data = data[key]
        elif isinstance(data, list) and isinstance(key, int) and key < len(data):
            data = data[key]
        else:
            return False
    return True


def _source_of(keys, files) -> str:
    """``file`` or ``file, line N``: the last of ``files`` that sets the key path ``keys``."""
    from .io import read_yaml

    for path in reversed(list(files)):
        try:
            data = read_yaml(path)
        except PlugcalError:
            continue
        # a key an error points into may be missing (required): name the deepest that exists
        for n in range(len(keys), 0, -1):
            if _has(data, keys[:n]):
                line = _line_of(path, keys[:n])
                return f"{path}, line {line}" if line else str(path)
    return str(list(files)[-1]) if files else "config"


def validate_config(cfg, source="config", partial=False, files=()) -> None:
    """Check a parsed config against the schema; raise a one-line :class:`PlugcalError`.

    Parameters
    ----------
    cfg : object
        The parsed config.
    source : str
        Names the config in messages when ``files`` does not.
    partial : bool
        The top-level keys are optional (a CLI config with only a ``block`` section).
    files : sequence of path
        The files the config was merged from; a message then names the one (and the line)
        that sets the offending key.
    """
    if not isinstance(cfg, dict):
        raise PlugcalError(f"{source}: the config must be a mapping of keys, got {type(cfg).__name__}")
    schema = load_schema()
    if partial:
        schema = {k: v for k, v in schema.items() if k != "required"}
    err = first_error(schema, cfg)
    if err is not None:
        keys = list(err.absolute_path)
        if err.validator == "additionalProperties":
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            keys += extra[:1]
        at = _source_of(keys, files) if files else source
        raise PlugcalError(f"{at}: {schema_message(err, where(err.absolute_path) or 'top level')}")
    bad = find_nonfinite(cfg)
    if bad is not None:
        at = _source_of(list(bad), files) if files else source
        raise PlugcalError(f"{at}: {where(bad)}: must be a finite number, got {value_at(cfg, bad)!r}")


def read_cli_config(path) -> dict:
    """``--config`` of ``plugcal block`` / ``puncture``: read and check it ({} without one)."""
    from .io import read_yaml

    if not path:
        return {}
    cfg = read_yaml(path)
    validate_config(cfg, source=str(path), partial=True)
    return cfg


def check_design(cfg, source="config", locate=None) -> None:
    """The semantic checks of the design a schema cannot make.

    Every bond parameter has exactly one factor; each factor's low is below its high and
    both are inside the parameter's physical range; every screening run is a valid point;
    the ascent's start and increments name factors of the design. ``locate(keys)``, if
    given, names the file (and line) of a key path in messages instead of ``source``.
    """
    from .specimen.puncture import FACTOR_KEYS, FACTOR_LIMITS

    factors = cfg["factors"]
    seen_names, seen_keys = {}, {}
    for k, f in enumerate(factors):
        label = f"{locate(['factors', k]) if locate else source}: factors[{k}] ({f['name']}, {f['key']})"
        if f["name"] in seen_names:
            raise PlugcalError(f"{label}: factor name {f['name']} is also factors[{seen_names[f['name']]}]")
        if f["key"] in seen_keys:
            raise PlugcalError(f"{label}: parameter {f['key']} is also varied by factors[{seen_keys[f['key']]}]")
        seen_names[f["name"]], seen_keys[f["key"]] = k, k
        lo, hi = FACTOR_LIMITS[f["key"]]
        for bound in ("low", "high"):
            if not lo <= f[bound] <= hi:
                raise PlugcalError(f"{label}: {bound} = {f[bound]:g} is outside the physical range "
                                   f"[{lo:g}, {hi:g}] of {f['key']} (SI units: m, N/m^3, Pa)")
        if not f["low"] < f["high"]:
            raise PlugcalError(f"{label}: low = {f['low']:g} must be below high = {f['high']:g}")
    missing = [key for key in FACTOR_KEYS if key not in seen_keys]
    if missing:
        raise PlugcalError(f"{source}: factors: no factor sets the bond parameter {missing[0]} "
                           f"(every one of {', '.join(FACTOR_KEYS)} needs a factor)")
    names = set(seen_names)
    ascent = cfg.get("ascent") or {}
    for key in ("start", "increments", "paper_start"):
        for name in ascent.get(key) or {}:
            if name not in names:
                raise PlugcalError(f"{source}: ascent.{key}.{name}: not a factor of the design "
                                   f"(factors: {', '.join(sorted(names))})")
    for name in ascent.get("paper_factors") or []:
        if name not in names:
            raise PlugcalError(f"{source}: ascent.paper_factors: {name} is not a factor of the design")
    n_factors = ascent.get("n_factors")
    if n_factors is not None and n_factors > len(factors):
        raise PlugcalError(f"{source}: ascent.n_factors = {n_factors} exceeds the {len(factors)} factors")
    _check_screening_points(cfg, locate(["screening"]) if locate else source)


#: the paper's screening design, the only one ``run_order: paper`` can order (its Table 3)
PAPER_SCREENING = {"factors": ["X1", "X2", "X3", "X4", "X5", "X6"], "generators": ["ABC", "BCD"]}


def _check_screening_points(cfg, source) -> None:
    from . import pipeline
    from .specimen.puncture import BondParams

    sc = cfg["screening"]
    names = [f["name"] for f in cfg["factors"]]
    if sc["run_order"] == "paper" and (names != PAPER_SCREENING["factors"]
                                       or list(sc["generators"]) != PAPER_SCREENING["generators"]):
        raise PlugcalError(f"{source}: screening.run_order: 'paper' orders the paper's design only "
                           f"(factors {', '.join(PAPER_SCREENING['factors'])}, generators "
                           f"{', '.join(PAPER_SCREENING['generators'])}); got factors {', '.join(names)}, "
                           f"generators {', '.join(sc['generators'])}: use run_order standard or random")
    try:
        table = pipeline.screening_table(cfg)
    except PlugcalError as exc:
        raise PlugcalError(f"{source}: screening.generators: {exc}") from None
    for run in table["run"]:
        BondParams.from_mapping(pipeline.point_of(table, cfg, int(run)),
                                where=f"{source}: screening run {int(run)}")


def check_workflow_config(config, files=(), user_files=(), log=None) -> None:
    """The workflow's start-up check of its merged config (``workflow/rules/common.smk``).

    Parameters
    ----------
    config : dict
        The merged config, before Snakemake fills in the schema's defaults.
    files : sequence of path
        Every config file merged, in order (messages name the one setting a bad key).
    user_files : sequence of path
        The ``--configfile`` files: the keys they leave to ``config/config.yaml`` that
        define the experiment (``target_force``, ``seed``) are stated in the log.
    log : callable, optional
        Where the notes go (default: stderr).
    """
    log = log or (lambda msg: print(msg, file=sys.stderr))
    validate_config(config, files=files)
    source = str(list(files)[-1]) if files else "config"
    from .io import read_yaml

    defaults = [str(f) for f in files if f not in user_files] or ["the workflow's default config"]
    for key in ("target_force", "seed"):
        if user_files and not any(isinstance(d := read_yaml(f), dict) and key in d for f in user_files):
            log(f"plugcal: note: {key} = {config[key]} is inherited from {', '.join(defaults)} "
                f"(not set in {', '.join(map(str, user_files))})")
    check_design(_with_defaults(config), source,
                 locate=(lambda keys: _source_of(keys, files)) if files else None)
    check_targets(config, source)
    check_compare_with(_with_defaults(config), _source_of(["report", "compare_with"], files) if files else source)


def check_targets(cfg, source="config") -> None:
    """``targets:`` before any job: every listed feature has a target, and the measured
    curves (when given) are readable, and every listed feature is defined on each."""
    from .pipeline import target_goals
    from .specimen.setup import puncture_spec_from_config

    try:
        # the feature windows, which the schema cannot order (start < end)
        puncture_spec_from_config({"puncture": dict(cfg.get("puncture") or {})})
        if not (cfg.get("targets") or {}):
            return          # today's calibration: the peak alone, its target target_force
        target_goals(cfg)
    except PlugcalError as exc:
        raise PlugcalError(f"{source}: {exc}") from None


def check_compare_with(cfg, source="config") -> None:
    """``report.compare_with`` before any job: the other published result's ``ttest.json``
    exists, holds a verification and tested this run's ``target_force``
    (:func:`plugcal.report.calibration.read_other_seed_ttest`, which the report calls too),
    so a bad file stops the workflow here and not after every DEM job, in the report."""
    from .pipeline import alpha_of, compare_with_ttest
    from .report.calibration import read_other_seed_ttest

    path = compare_with_ttest(cfg)
    if path is None:
        return
    try:
        read_other_seed_ttest(path, float(cfg["target_force"]), float(cfg["verify"]["equivalence_margin"]),
                              alpha_of(cfg))
    except PlugcalError as exc:
        raise PlugcalError(f"{source}: report.compare_with: {exc}") from None


def _with_defaults(config) -> dict:
    """A copy of ``config`` with the schema's defaults of the design sections filled in."""
    import copy

    schema = load_schema()["properties"]
    cfg = copy.deepcopy(config)
    for section in ("screening", "ascent", "bbd", "verify"):
        props = schema.get(section, {}).get("properties", {})
        sub = cfg.setdefault(section, {})
        for key, spec in props.items():
            if "default" in spec:
                sub.setdefault(key, copy.deepcopy(spec["default"]))
    return cfg


def main(argv=None) -> int:
    """``python -m plugcal.config FILE...``: the workflow's start-up check of config files.

    Reads the files itself (Snakemake's own reader names neither file nor line of a
    malformed YAML file), merges them in order as Snakemake does and checks the result.
    """
    from .io import read_yaml

    files = list(sys.argv[1:] if argv is None else argv)
    try:
        if not files:
            raise PlugcalError("usage: python -m plugcal.config CONFIG.yaml [MORE.yaml ...]")
        merged: dict = {}
        for path in files:
            data = read_yaml(path)
            if not isinstance(data, dict):
                raise PlugcalError(f"{path}: the config must be a mapping of keys")
            _merge(merged, data)
        check_workflow_config(merged, files=files, user_files=files[1:])
    except PlugcalError as exc:
        print(f"plugcal: error: {exc}", file=sys.stderr)
        return 2
    print(f"plugcal: config {' + '.join(files)}: valid")
    return 0


def _merge(into: dict, data: dict) -> None:
    """Snakemake's config merge: mappings recursively, everything else replaced."""
    for key, value in data.items():
        if isinstance(value, dict) and isinstance(into.get(key), dict):
            _merge(into[key], value)
        else:
            into[key] = value


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
