"""Dependencies run only downward: every ``plugcal`` import, at module level or inside a
function, goes to the importer's own package or to a lower layer (issue 21, item 2).

The layers, bottom first::

    errors < io, paper_data, summary, validation, interrupts < dem, doe < stats, specimen < report < pipeline
           < entry points (cli, __main__, workflow_step, config, every ``*.commands`` module)

Packages on one layer do not import each other either (``dem`` is not built on ``doe``,
``stats`` not on ``specimen``), except on the base layer and among the entry points. A new top-level module fails the test until it is given a
layer here.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "plugcal"

#: top-level module or package of plugcal -> layer (higher may import lower)
LAYERS = {
    "__init__": 0, "errors": 0,
    "io": 1, "paper_data": 1, "summary": 1, "validation": 1, "interrupts": 1,
    "dem": 2, "doe": 2,
    "stats": 3, "specimen": 3,
    "report": 4,
    "pipeline": 5,
    # config checks a config against the schema and the pipeline's designs: an entry point
    "cli": 6, "__main__": 6, "workflow_step": 6, "config": 6,
    # the rerun triggers of the workflow's rules (workflow/rules/common.smk: code_of)
    "workflow_code": 6,
}
ENTRY = 6
#: layers whose modules may import each other: the small base modules (paper_data reads
#: with io) and the entry points (__main__ runs cli)
FLAT = {1, ENTRY}


def module_name(path: Path, root: Path = SRC) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def is_module(name: str, root: Path = SRC) -> bool:
    """Whether ``plugcal.a.b`` is a module or package file under ``root``'s parent."""
    rel = Path(*name.split("."))
    return (root.parent / rel).with_suffix(".py").is_file() or (root.parent / rel / "__init__.py").is_file()


def imports_of(path: Path, root: Path = SRC) -> list[tuple[int, str]]:
    """``(line, module)`` of every plugcal import in a file, resolved to absolute names
    (``from . import bench`` names the module ``plugcal.dem.bench``, not the package)."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names if a.name.split(".")[0] == "plugcal"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "plugcal":
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                out.append((node.lineno, sub if is_module(sub, root) else target))
    return out


def layer(name: str) -> tuple[str, int]:
    """``(top-level part, layer)`` of a module name ``plugcal.x.y``."""
    parts = name.split(".")
    top = parts[1] if len(parts) > 1 else "__init__"
    if parts[-1] == "commands":
        return top, ENTRY
    if top not in LAYERS:
        raise KeyError(top)
    return top, LAYERS[top]


def violations(files, root: Path = SRC) -> list[str]:
    bad = []
    for path in files:
        me = module_name(path, root)
        my_top, my_layer = layer(me)
        for line, target in imports_of(path, root):
            top, their_layer = layer(target)
            same_package = top == my_top and their_layer <= my_layer
            flat = their_layer == my_layer and my_layer in FLAT
            if not (same_package or flat or their_layer < my_layer):
                bad.append(f"{path.relative_to(root.parent)}:{line}: {me} (layer {my_layer}) imports "
                           f"{target} (layer {their_layer})")
    return bad


FILES = sorted(SRC.rglob("*.py"))


def test_every_top_level_module_has_a_layer():
    unknown = sorted({module_name(p).split(".")[1] for p in FILES if "." in module_name(p)} - set(LAYERS))
    assert not unknown, f"give these a layer in tests/test_layers.py: {unknown}"


def test_no_import_runs_up_the_layers():
    assert len(FILES) > 50          # the walk found the package
    assert violations(FILES) == []


@pytest.mark.parametrize("source, offender", [
    # an upward import inside a function, as stats.pages had (stats -> report)
    ("def f():\n    from ..report import figures\n", "plugcal.report.figures"),
    # a sideways import between packages of one layer (dem -> doe)
    ("from ..doe.coding import FactorLevels\n", "plugcal.doe.coding"),
    # an engine module importing the pipeline with an absolute import
    ("import plugcal.pipeline\n", "plugcal.pipeline"),
])
def test_the_walk_catches_an_upward_import(tmp_path, source, offender):
    pkg = tmp_path / "plugcal"
    for sub in ("dem", "doe", "report"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "pipeline.py").write_text("")
    (pkg / "report" / "figures.py").write_text("")
    (pkg / "doe" / "coding.py").write_text("")
    bad = pkg / "dem" / "bad.py"
    bad.write_text(source)
    found = violations([bad], root=pkg)
    assert len(found) == 1 and offender in found[0]
    # from a layer above the same module may be imported
    (pkg / "cli.py").write_text(f"import {offender}\n")
    assert violations([pkg / "cli.py"], root=pkg) == []


def test_relative_imports_resolve_to_modules():
    """``from . import bench`` in ``dem/commands.py`` is the module ``plugcal.dem.bench``;
    ``from .. import __version__`` in ``specimen/block.py`` is the package itself."""
    cmd = {t for _, t in imports_of(SRC / "dem" / "commands.py")}
    assert "plugcal.dem.bench" in cmd
    block = {t for _, t in imports_of(SRC / "specimen" / "block.py")}
    assert "plugcal" in block and "plugcal.paper_data" in block
