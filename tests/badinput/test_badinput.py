"""The bad-input corpus (``cases.yaml``, issue 20): one parametrised test over every case.

Each case runs in a fresh directory holding only its own files. It must exit non-zero
with one final line ``plugcal: error: ...`` (containing the case's ``expect``) and no
traceback, and leave the directory exactly as it was: no new file (no half-written
output, no temporary) and no file of the user's changed or removed.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from plugcal import config as plugcal_config
from plugcal.cli import main

HERE = Path(__file__).parent
REPO = HERE.parents[1]
CORPUS = yaml.safe_load((HERE / "cases.yaml").read_text(encoding="utf-8"))
CASES = CORPUS["cases"]


def _set(data, dotted, value):
    keys = [int(k) if k.isdigit() else k for k in dotted.split(".")]
    for k in keys[:-1]:
        data = data[k] if isinstance(data, list) else data.setdefault(k, {})
    data[keys[-1]] = value


def _unset(data, dotted):
    keys = [int(k) if k.isdigit() else k for k in dotted.split(".")]
    for k in keys[:-1]:
        data = data[k]
    del data[keys[-1]]


def _content(spec) -> str:
    """A file's text: as given, or a base mapping (of the corpus or the repo) edited."""
    if isinstance(spec, str):
        return spec
    if "base_file" in spec:
        data = yaml.safe_load((REPO / spec["base_file"]).read_text(encoding="utf-8"))
    else:
        data = copy.deepcopy(CORPUS["bases"][spec["base"]])
    for dotted, value in (spec.get("set") or {}).items():
        _set(data, dotted, value)
    for dotted in spec.get("unset") or []:
        _unset(data, dotted)
    return yaml.safe_dump(data, sort_keys=False)


def _snapshot(root: Path) -> dict:
    """Every file (with its bytes) and directory below ``root``, hidden ones included."""
    return {p.relative_to(root).as_posix(): (p.read_bytes() if p.is_file() else None)
            for p in sorted(root.rglob("*"))}


def _run(case, capsys):
    try:
        if "workflow" in case:
            code = plugcal_config.main([str(REPO / "config" / "config.yaml"), *case["workflow"]])
        else:
            code = main([str(a) for a in case["argv"]])
    except SystemExit as exc:          # argparse exits itself
        code = exc.code
    # any other exception escapes: the test fails with the traceback plugcal printed
    return code, capsys.readouterr().err


def test_corpus_is_large_and_covers_every_command():
    ids = [c["id"] for c in CASES]
    assert len(ids) == len(set(ids)), "case ids must be unique"
    assert len(CASES) >= 60
    commands = {c["argv"][0] if c["argv"][0] not in ("dem", "analyze") else " ".join(c["argv"][:2])
                for c in CASES if "argv" in c}
    assert commands >= {"block", "puncture", "dem run", "dem verify", "analyze screening",
                        "analyze rsm", "replay-paper"}
    assert sum("workflow" in c for c in CASES) >= 10


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_bad_input(case, tmp_path, monkeypatch, capsys):
    for d in case.get("dirs") or []:
        (tmp_path / d).mkdir(parents=True)
    for name, spec in (case.get("files") or {}).items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(_content(spec), encoding="utf-8")
    before = _snapshot(tmp_path)
    monkeypatch.chdir(tmp_path)

    code, err = _run(case, capsys)

    lines = [line for line in err.splitlines() if line.strip()]
    assert code not in (0, None), f"exit status {code}, stderr: {err}"
    assert code == 2
    assert "Traceback" not in err
    assert lines and lines[-1].startswith("plugcal: error: "), err
    assert sum(line.startswith("plugcal: error:") for line in lines) == 1, err
    assert case["expect"] in lines[-1]
    assert _snapshot(tmp_path) == before, "files were added, changed or removed"
