"""Atomic file output and small readers shared by every stage.

Every writer here writes to a temporary sibling first and renames it into place, so a
crashed or interrupted job never leaves a half-written result that looks complete
(Snakemake and users would otherwise trust it).
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import math
import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from .errors import PlugcalError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _tmp_sibling(path: Path, suffix: str = "") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    # the pid in the name tells a later run whether this temporary is still being written
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.p{os.getpid()}.", suffix=suffix + ".tmp",
                                dir=path.parent)
    os.close(fd)
    # mkstemp creates 0600; give the result the permissions a plain open() would
    os.chmod(name, 0o666 & ~_umask())
    return Path(name)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary sibling + rename)."""
    path = Path(path)
    tmp = _tmp_sibling(path)
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars/arrays and non-finite floats into plain JSON values.

    NaN and infinities become ``None`` (JSON has no NaN).
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return value if math.isfinite(value) else None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def atomic_write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Write ``obj`` as indented JSON atomically (numpy values converted)."""
    return atomic_write_text(path, json.dumps(to_jsonable(obj), indent=2, sort_keys=False) + "\n")


def atomic_write_csv(path: str | os.PathLike, frame) -> Path:
    """Write a pandas DataFrame as CSV atomically (no index column)."""
    return atomic_write_text(path, frame.to_csv(index=False, lineterminator="\n"))


def atomic_savez(path: str | os.PathLike, **arrays) -> Path:
    """``numpy.savez_compressed`` to ``path`` atomically."""
    path = Path(path)
    tmp = _tmp_sibling(path, suffix=".npz")
    try:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


#: the file plugcal writes into every output directory: which command wrote it and which
#: files are its own (only those may ever be replaced or removed)
MANIFEST = ".plugcal-manifest.json"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:      # alive, but someone else's
        return True
    return True


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporary siblings ``.<name>.p<pid>.*.tmp`` of ``path`` left by a killed run.

    Only those whose process is gone (on this host) are removed, so a concurrent run of the
    same command keeps its own; names without a pid come from plugcal versions before the
    pid was recorded and are stale by now.
    """
    path = Path(path)
    removed = []
    if not path.parent.is_dir():
        return removed
    # mkstemp/mkdtemp names: prefix, 8 random characters, suffix; a sibling output whose
    # name starts with this one's (001 and 001.yaml) must not match
    pattern = re.compile(rf"^\.{re.escape(path.name)}\.(?:p(\d+)\.)?[a-z0-9_]{{8}}(?:\.[a-z0-9]+)?\.tmp$")
    for sibling in path.parent.iterdir():
        m = pattern.match(sibling.name)
        if not m or sibling.is_symlink():
            continue
        if m.group(1) is not None and _pid_alive(int(m.group(1))):
            continue
        if sibling.is_dir():
            shutil.rmtree(sibling, ignore_errors=True)
        else:
            sibling.unlink(missing_ok=True)
        removed.append(sibling)
    return removed


def _entries(root: Path) -> tuple[set[str], set[str]]:
    """(files, directories) below ``root`` as relative POSIX paths; links are not followed."""
    files, dirs = set(), set()
    for top, dirnames, filenames in os.walk(root, followlinks=False):
        rel = Path(top).relative_to(root)
        for d in list(dirnames):
            full = Path(top, d)
            (files if full.is_symlink() else dirs).add((rel / d).as_posix())
        files.update((rel / f).as_posix() for f in filenames)
    return files, dirs


def read_manifest(path: str | os.PathLike) -> dict | None:
    """The manifest of an output directory, or None when it has none (or an unreadable one)."""
    try:
        doc = json.loads((Path(path) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or not isinstance(doc.get("files"), list):
        return None
    return doc


def check_output_dir(path: str | os.PathLike, command: str, force: bool = False) -> None:
    """Refuse an ``--out`` directory that plugcal may not replace, before any work starts.

    Accepted: a missing path, an empty directory, a previous output of the same
    ``command`` (its manifest says so) and, with ``force``, any directory (only plugcal's
    own files in it will be replaced). Refused: an existing file, and any other non-empty
    directory.

    Raises
    ------
    PlugcalError
        With a one-line message naming the path.
    """
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return
    if not path.is_dir():
        raise PlugcalError(f"--out {path}: exists and is not a directory (plugcal does not replace it)")
    if force or not any(path.iterdir()):
        return
    manifest = read_manifest(path)
    if manifest is None:
        raise PlugcalError(f"--out {path}: directory exists and is not a plugcal output; choose a new "
                           f"directory (or --force to write plugcal's files into it, keeping the others)")
    if manifest.get("command") != command:
        raise PlugcalError(f"--out {path}: directory holds the output of 'plugcal {manifest.get('command')}', "
                           f"not of 'plugcal {command}' (--force to replace plugcal's files in it)")


def check_output_file(path: str | os.PathLike, force: bool = False, is_own=None, option: str = "--out") -> None:
    """Refuse an output file path that names a directory, or a file plugcal did not write.

    ``is_own(path) -> bool`` recognises a file plugcal wrote (which may be replaced);
    without it, or with ``force``, any existing file may be replaced.
    """
    path = Path(path)
    if path.is_dir():
        raise PlugcalError(f"{option} {path}: is a directory, expected a file name")
    if path.exists() and not force and is_own is not None and not is_own(path):
        raise PlugcalError(f"{option} {path}: exists and was not written by plugcal (--force to replace it)")


def _commit_directory(tmp: Path, path: Path, command: str, force: bool) -> None:
    """Move the finished ``tmp`` to ``path``, replacing only files plugcal wrote there."""
    new_files, _ = _entries(tmp)
    manifest = {"plugcal": _version(), "command": command, "files": sorted(new_files)}
    (tmp / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
    if not path.exists() and not path.is_symlink():
        os.replace(tmp, path)
        return
    check_output_dir(path, command, force)     # the directory may have changed meanwhile
    if not any(path.iterdir()):
        os.replace(tmp, path)                  # rename(2) replaces an empty directory
        return
    old = read_manifest(path)
    own = {str(f) for f in (old or {}).get("files", [])} | {MANIFEST}
    files, dirs = _entries(path)
    own_dirs = {p.as_posix() for f in own for p in Path(f).parents if p.as_posix() != "."}
    foreign = (files - own) | (dirs - own_dirs)
    clash = sorted(foreign & (new_files | {MANIFEST}))
    if clash:
        raise PlugcalError(f"--out {path}: {clash[0]} is not a file plugcal wrote; it will not be replaced")
    if not foreign:
        # the whole directory is plugcal's: swap it for the new one with two renames
        trash = Path(tempfile.mkdtemp(prefix=f".{path.name}.p{os.getpid()}.", suffix=".tmp", dir=path.parent))
        os.replace(path, trash)
        os.replace(tmp, path)
        shutil.rmtree(trash, ignore_errors=True)
        return
    # foreign files stay: first record every file plugcal may leave, then swap file by file
    union = dict(manifest, files=sorted((own - {MANIFEST}) & files | new_files))
    atomic_write_json(path / MANIFEST, union)
    for rel in sorted((own - {MANIFEST}) & files - new_files):
        (path / rel).unlink()
    for rel in sorted(new_files):
        (path / rel).parent.mkdir(parents=True, exist_ok=True)
        os.replace(tmp / rel, path / rel)
    os.replace(tmp / MANIFEST, path / MANIFEST)


def _version() -> str:
    from . import __version__

    return __version__


#: (command, force) of the output directories written now, set by the command line and
#: the workflow jobs (:func:`output_policy`) so that library code need not pass them on
_POLICY: contextvars.ContextVar = contextvars.ContextVar("plugcal_output_policy", default=("output", False))


@contextlib.contextmanager
def output_policy(command: str, force: bool = False) -> Iterator[None]:
    """Within the block, :func:`atomic_directory` records ``command`` in its manifest and
    replaces a directory only as ``force`` allows (see :func:`check_output_dir`)."""
    token = _POLICY.set((command, bool(force)))
    try:
        yield
    finally:
        _POLICY.reset(token)


def current_policy() -> tuple[str, bool]:
    """The (command, force) of :func:`output_policy` in effect."""
    return _POLICY.get()


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike, command: str | None = None,
                     force: bool | None = None) -> Iterator[Path]:
    """Build an output directory in a temporary sibling and move it into place on success.

    Parameters
    ----------
    path : path
        The output directory.
    command : str, optional
        The command writing it (recorded in its manifest :data:`MANIFEST`); a previous
        output of the same command is replaced, anything else is refused (see
        :func:`check_output_dir`). Default: that of :func:`output_policy`.
    force : bool, optional
        Write into any existing directory, replacing only the files plugcal wrote there.
        Default: that of :func:`output_policy`.

    Notes
    -----
    On any exception (and on an interrupt) the temporary directory is removed and ``path``
    is left as it was, so a failed run never leaves a half-written output directory.
    Temporaries of earlier runs that were killed are removed first.
    """
    command = current_policy()[0] if command is None else command
    force = current_policy()[1] if force is None else force
    check_output_dir(path, command, force)    # before any work: names the path as given
    # a link to a directory: write into its target, never replace the user's link
    path = Path(os.path.realpath(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(path)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.p{os.getpid()}.", suffix=".tmp", dir=path.parent))
    os.chmod(tmp, 0o777 & ~_umask())
    try:
        yield tmp
        _commit_directory(tmp, path, command, force)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def refuse_duplicate_columns(path: str | os.PathLike) -> None:
    """Refuse a CSV file whose header names a column twice.

    pandas renames a repeated column ``y`` to ``y.1`` and a reader would silently use the
    first; which one was meant cannot be known.
    """
    import csv

    with open(path, newline="", encoding="utf-8", errors="replace") as fh:
        for row in csv.reader(fh, skipinitialspace=True):
            if row and not row[0].lstrip().startswith("#"):      # comment lines come first
                names = [c.strip() for c in row]
                dup = [n for k, n in enumerate(names) if n in names[:k]]
                if dup:
                    raise PlugcalError(f"{path}: column {dup[0]!r} appears more than once in the header")
                return


def read_json(path: str | os.PathLike) -> Any:
    """Read a JSON file, turning a missing or corrupt file into a :class:`PlugcalError`."""
    path = Path(path)
    if not path.is_file():
        raise PlugcalError(f"file not found: {path}")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise PlugcalError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None


def read_yaml(path: str | os.PathLike) -> Any:
    """Read a YAML file, turning a missing or malformed file into a :class:`PlugcalError`."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise PlugcalError(f"file not found: {path}")
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise PlugcalError(f"{path}: malformed YAML{where}") from None
