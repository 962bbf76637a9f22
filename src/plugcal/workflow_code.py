"""The Python code a workflow rule runs, as a rerun trigger (issue 21, item 3).

Snakemake tracks the script a rule names, not the modules that script imports. Each
statistics and report rule therefore gets :func:`rule_code` of its entry point (one function
per rule in :mod:`plugcal.workflow_step`) as a ``params`` value: the ``plugcal`` code that
function can reach, one short content hash per module. An edit to that code changes the
value, and Snakemake's ``params`` rerun trigger reruns the rule and what follows it.

The walk is by ``ast``, at the granularity of top-level definitions: from a function it
follows the module-level definitions that function names, the ``plugcal`` imports in its
body and in the module's top level (``from .x import f`` reaches ``f`` of ``x``; a module
imported as a module, a star import or a name that is not a definition reaches all of
``x``), and the ``__init__`` of every package on the way. Only what is reached enters the
hash, so an edit to ``pipeline.fit_bbd_stage`` reruns ``fit_bbd`` and not the screening
analysis that shares the module. Comments count (the text is hashed, not the tree).

Not seen: code reached by name at run time (``getattr``, ``importlib``) and third-party
packages (the conda environment's concern).
"""

from __future__ import annotations

import ast
import hashlib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
ROOT = PACKAGE_DIR.name            # "plugcal"
ALL = "*"                          # the whole module is reached


@dataclass
class _Module:
    name: str
    path: Path
    text: str
    tree: ast.Module
    defs: dict = field(default_factory=dict)   # top-level def/class name -> node

    @property
    def package(self) -> str:
        return self.name if self.path.name == "__init__.py" else self.name.rpartition(".")[0]


def _path_of(name: str, root: Path) -> Path | None:
    """The file of module ``plugcal.a.b`` under ``root`` (the ``plugcal`` directory)."""
    parts = name.split(".")[1:]
    if root.joinpath(*parts, "__init__.py").is_file():
        return root.joinpath(*parts, "__init__.py")
    if parts and root.joinpath(*parts[:-1], parts[-1] + ".py").is_file():
        return root.joinpath(*parts[:-1], parts[-1] + ".py")
    return None


@lru_cache(maxsize=None)
def _load(name: str, root: Path) -> _Module | None:
    path = _path_of(name, root)
    if path is None:
        return None
    text = path.read_text()
    tree = ast.parse(text, str(path))
    defs = {n.name: n for n in tree.body
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))}
    return _Module(name, path, text, tree, defs)


def _imports(mod: _Module, nodes, root: Path):
    """``(module, name or ALL)`` of every ``plugcal`` import inside ``nodes``."""
    for node in (n for top in nodes for n in ast.walk(top)):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == ROOT:
                    yield a.name, ALL
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = mod.package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != ROOT:
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                if _path_of(sub, root) is not None:
                    yield sub, ALL                     # a module imported as a module
                else:
                    tm = _load(target, root)
                    yield target, a.name if tm is not None and a.name in tm.defs else ALL


def _top_level(mod: _Module) -> list:
    return [n for n in mod.tree.body if n not in mod.defs.values()]


def _names(nodes) -> set[str]:
    return {n.id for top in nodes for n in ast.walk(top) if isinstance(n, ast.Name)}


def reached(*entries: str, root: Path = PACKAGE_DIR) -> dict[str, set[str]]:
    """``{module: {top-level definitions reached}}`` from the entry points
    (``"plugcal.mod:function"``, or ``"plugcal.mod"`` for a whole module); the set holds
    :data:`ALL` when the whole module is reached."""
    out: dict[str, set[str]] = {}
    todo = []
    for entry in entries:
        mod_name, _, func = entry.partition(":")
        mod = _load(mod_name, root)
        if mod is None or (func and func not in mod.defs):
            raise ValueError(f"{entry}: no such module or top-level definition under {root}")
        todo.append((mod_name, func or ALL))
    while todo:
        name, what = todo.pop()
        mod = _load(name, root)
        if mod is None:
            continue
        seen = out.get(name)
        first = seen is None
        seen = out.setdefault(name, set())
        if what in seen or ALL in seen:
            continue
        seen.add(what)
        if first:
            # importing a.b.c runs the __init__ of a and a.b first, then c's top level
            parts = name.split(".")
            todo += [(".".join(parts[:k]), None) for k in range(1, len(parts))]
            nodes = _top_level(mod)
        else:
            nodes = []
        if what == ALL:
            nodes = mod.tree.body
        elif what is not None:
            nodes = nodes + [mod.defs[what]]
        todo += list(_imports(mod, nodes, root))
        todo += [(name, n) for n in _names(nodes) if n in mod.defs]
    for name in out:
        out[name].discard(None)
    return out


def _reached_text(mod: _Module, what: set[str]) -> str:
    """The module's text without the top-level definitions that were not reached."""
    if ALL in what or set(mod.defs) <= what:
        return mod.text
    lines = mod.text.splitlines(keepends=True)
    for n, node in mod.defs.items():
        if n not in what:
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            lines[first - 1: node.end_lineno] = [""] * (node.end_lineno - first + 1)
    return "".join(lines)


def rule_code(*entries: str, root: Path = PACKAGE_DIR) -> dict[str, str]:
    """``{path under src: 12-digit sha256 of the reached text}`` for a rule's entry points,
    sorted: a plain ``params`` value whose change names the module that changed."""
    root = Path(root)
    out = {}
    for name, what in sorted(reached(*entries, root=root).items()):
        mod = _load(name, root)
        key = mod.path.relative_to(root.parent).as_posix()
        out[key] = hashlib.sha256(_reached_text(mod, what).encode()).hexdigest()[:12]
    return out
