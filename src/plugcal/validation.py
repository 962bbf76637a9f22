"""One-line messages for JSON-schema errors, and the checks a JSON schema cannot make.

Shared by the scene files (:mod:`plugcal.dem.scene`) and the experiment configs
(:mod:`plugcal.config`), so both name the offending key the same way.
"""

from __future__ import annotations

import math
from typing import Any, Iterable

from .errors import PlugcalError


def where(path: Iterable) -> str:
    """A key path as ``a.b[2].c``."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _want(schema: dict) -> str:
    if "type" in schema:
        return str(schema["type"])
    if "const" in schema:
        return repr(schema["const"])
    if "enum" in schema:
        return f"one of {schema['enum']}"
    return "a valid value"


def schema_message(err, at: str) -> str:
    """One line for a jsonschema ``ValidationError``: the key, what is allowed, what was given.

    Never the schema itself: an unknown key lists the allowed keys, a wrong value what
    the key takes.
    """
    v = err.validator
    if v == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        extra = sorted(set(err.instance) - set(allowed))
        if extra:
            return (f"{at}: unknown key {extra[0]!r}"
                    + (f" (allowed: {', '.join(allowed)})" if allowed else ""))
        return f"{at}: {err.message}"
    if v == "required":
        missing = [k for k in err.validator_value if k not in err.instance]
        return f"{at}: missing required key {missing[0]!r}"
    if v in ("type", "anyOf", "oneOf"):
        want = _want(err.schema) if v == "type" else " or ".join(_want(s) for s in err.validator_value)
        return f"{at}: expected {want}, got {err.instance!r}"
    if v in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        op = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=",
              "exclusiveMaximum": "<"}[v]
        return f"{at}: must be {op} {err.validator_value}, got {err.instance!r}"
    if v == "enum":
        return f"{at}: must be one of {err.validator_value}, got {err.instance!r}"
    if v == "const":
        return f"{at}: must be {err.validator_value!r}, got {err.instance!r}"
    if v in ("minItems", "maxItems"):
        return f"{at}: wrong number of items ({err.message})"
    if v == "pattern":
        return f"{at}: {err.instance!r} does not match the pattern {err.validator_value!r}"
    return f"{at}: {err.message}"


def first_error(schema: dict, data: Any):
    """The most relevant schema error of ``data`` (None when it is valid)."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(data), key=lambda e: (len(e.absolute_path), str(e.absolute_path)))
    return jsonschema.exceptions.best_match(errors) if errors else None


def find_nonfinite(data: Any, path: tuple = ()) -> tuple | None:
    """The key path of the first NaN or infinity in a parsed file, or None."""
    if isinstance(data, dict):
        items = ((str(k), v) for k, v in data.items())
    elif isinstance(data, (list, tuple)):
        items = enumerate(data)
    else:
        return path if isinstance(data, float) and not math.isfinite(data) else None
    for k, v in items:
        found = find_nonfinite(v, path + (k,))
        if found is not None:
            return found
    return None


def value_at(data: Any, path: Iterable) -> Any:
    """``data[p0][p1]...`` for a key path from :func:`find_nonfinite`."""
    for p in path:
        data = data[p]
    return data


def check_finite(data: Any, source: str) -> None:
    """Refuse NaN and infinities anywhere in a parsed file (``.nan`` and ``.inf`` in YAML).

    A JSON schema cannot: every comparison with NaN is false, so NaN passes a ``minimum``.
    """
    path = find_nonfinite(data)
    if path is not None:
        raise PlugcalError(f"{source}: {where(path) or 'value'}: must be a finite number, "
                           f"got {value_at(data, path)!r}")
