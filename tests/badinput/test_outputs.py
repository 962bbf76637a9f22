"""``--out`` never deletes what plugcal did not write (issue 20, item 1).

The writers of :mod:`plugcal.io` record their files in a manifest; a directory is replaced
only when it is a previous output of the same command, and with ``--force`` only the files
plugcal wrote there are replaced.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from plugcal.cli import main
from plugcal.errors import PlugcalError
from plugcal.io import (MANIFEST, atomic_directory, check_output_dir, read_manifest,
                        remove_stale_temporaries)

DATA = "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,5\n"
SCREENING = ["analyze", "screening", "--factors", "A,B", "--response", "y"]


def _write(directory, files):
    with atomic_directory(directory, "test") as tmp:
        for name, text in files.items():
            (tmp / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / name).write_text(text)


def test_input_inside_out_refused_then_kept_with_force(tmp_path, capsys):
    # the defect: 'analyze screening d/data.csv --out d' deleted d/data.csv
    d = tmp_path / "d"
    d.mkdir()
    (d / "data.csv").write_text(DATA)
    argv = SCREENING[:2] + [str(d / "data.csv")] + SCREENING[2:] + ["--out", str(d)]
    assert main(argv) == 2
    assert "is not a plugcal output" in capsys.readouterr().err
    assert sorted(os.listdir(d)) == ["data.csv"]
    assert main(argv + ["--force"]) == 0
    assert (d / "data.csv").read_text() == DATA
    manifest = read_manifest(d)
    assert manifest["command"] == "analyze screening"
    assert "data.csv" not in manifest["files"] and "analysis.json" in manifest["files"]
    # a previous output of the same command is replaced without --force; data.csv stays
    assert main(argv) == 0
    assert (d / "data.csv").read_text() == DATA


def test_working_directory_as_out_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "data.csv").write_text(DATA)
    (tmp_path / "notes.txt").write_text("mine")
    assert main(SCREENING[:2] + ["data.csv"] + SCREENING[2:] + ["--out", "."]) == 2
    assert capsys.readouterr().err.startswith("plugcal: error: --out .:")
    assert sorted(os.listdir(tmp_path)) == ["data.csv", "notes.txt"]


def test_same_command_replaces_its_own_files_only(tmp_path):
    out = tmp_path / "results"
    _write(out, {"a.csv": "1", "sub/b.csv": "2"})
    (out / "keep.txt").write_text("user")
    _write(out, {"a.csv": "new"})
    assert (out / "keep.txt").read_text() == "user"
    assert (out / "a.csv").read_text() == "new"
    assert not (out / "sub" / "b.csv").exists()          # plugcal's, no longer written
    assert read_manifest(out)["files"] == ["a.csv"]
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_whole_directory_swapped_when_all_files_are_plugcals(tmp_path):
    out = tmp_path / "run"
    _write(out, {"a.csv": "1", "b.csv": "2"})
    _write(out, {"c.csv": "3"})
    assert sorted(os.listdir(out)) == [MANIFEST, "c.csv"]


def test_foreign_directory_refused_and_force_keeps_foreign_files(tmp_path):
    out = tmp_path / "results"
    out.mkdir()
    (out / "keep.txt").write_text("user")
    with pytest.raises(PlugcalError, match="not a plugcal output"):
        _write(out, {"a.csv": "1"})
    with atomic_directory(out, "test", force=True) as tmp:
        (tmp / "a.csv").write_text("1")
    assert (out / "keep.txt").read_text() == "user"
    assert read_manifest(out)["files"] == ["a.csv"]


def test_force_never_overwrites_a_foreign_file_of_the_same_name(tmp_path):
    out = tmp_path / "results"
    out.mkdir()
    (out / "a.csv").write_text("user")
    with pytest.raises(PlugcalError, match="a.csv is not a file plugcal wrote"):
        with atomic_directory(out, "test", force=True) as tmp:
            (tmp / "a.csv").write_text("plugcal")
    assert (out / "a.csv").read_text() == "user"
    assert sorted(os.listdir(tmp_path)) == ["results"]        # no temporary left


def test_other_commands_output_refused_without_force(tmp_path):
    out = tmp_path / "out"
    _write(out, {"a.csv": "1"})
    with pytest.raises(PlugcalError, match="holds the output of 'plugcal test'"):
        check_output_dir(out, "dem run")
    check_output_dir(out, "dem run", force=True)
    check_output_dir(out, "test")


def test_existing_file_and_empty_directory(tmp_path):
    (tmp_path / "f").write_text("user")
    with pytest.raises(PlugcalError, match="exists and is not a directory"):
        check_output_dir(tmp_path / "f", "test", force=True)
    (tmp_path / "empty").mkdir()
    _write(tmp_path / "empty", {"a.csv": "1"})
    assert (tmp_path / "empty" / "a.csv").read_text() == "1"


def test_failed_run_leaves_no_temporary_and_keeps_previous_output(tmp_path):
    out = tmp_path / "out"
    _write(out, {"a.csv": "old"})
    with pytest.raises(RuntimeError):
        with atomic_directory(out, "test") as tmp:
            (tmp / "a.csv").write_text("half")
            raise RuntimeError("crash")
    assert (out / "a.csv").read_text() == "old"
    assert sorted(os.listdir(tmp_path)) == ["out"]


def test_stale_temporaries_of_dead_processes_are_removed(tmp_path):
    # a killed job's pid is dead; the temporary of a live process (ours) is kept
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    stale = tmp_path / f".001.p{dead}.abcd1234.tmp"
    stale.mkdir()
    (stale / "result.json").write_text("{}")
    live = tmp_path / f".001.p{os.getpid()}.efgh1234.tmp"
    live.mkdir()
    other = tmp_path / f".002.p{dead}.ijkl1234.tmp"
    other.mkdir()
    longer = tmp_path / f".001.yaml.p{dead}.mnop1234.tmp"      # another output's
    longer.write_text("")
    legacy = tmp_path / ".001.qrst1234.tmp"                    # before pids were recorded
    legacy.mkdir()
    _write(tmp_path / "001", {"result.json": json.dumps({"ok": 1})})
    assert not stale.exists() and not legacy.exists()
    assert live.exists() and other.exists() and longer.exists()
    assert remove_stale_temporaries(tmp_path / "002") == [other]


def test_link_to_a_directory_is_written_through_not_replaced(tmp_path):
    target = tmp_path / "target"
    _write(target, {"a.csv": "1"})
    link = tmp_path / "link"
    link.symlink_to(target)
    _write(link, {"b.csv": "2"})
    assert link.is_symlink()
    assert sorted(os.listdir(target)) == [MANIFEST, "b.csv"]
