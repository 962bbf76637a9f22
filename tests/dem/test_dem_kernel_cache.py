"""Compiled kernels are shared by every copy of the sources (plugcal.dem.settings): a
second copy of the package at another path loads the first copy's kernels from the cache
instead of compiling them, and a copy whose kernel source differs compiles its own.

The probe kernel is the specimen's random packing: its module is outside the engine sources
that key the cache directory, so the edited copy shares the directory and only numba's
own stamp of the file keeps the stale kernel out."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import plugcal

PACKAGE = Path(plugcal.__file__).resolve().parent

# One cached kernel, called once on three spheres; numba's own counters say whether it came
# from the cache. Run in a fresh process per copy, with that copy first on sys.path.
PROBE = """
import json, numpy as np, plugcal
from plugcal.specimen import packing
packing.random_cloud(np.full(3, 1e-3), np.zeros(3), np.full(3, 1e-2), 1)
stats = packing._rsa.stats
print(json.dumps({"file": plugcal.__file__, "hits": sum(stats.cache_hits.values()),
                  "misses": sum(stats.cache_misses.values())}))
"""


def _probe(src: Path, cache: Path) -> dict:
    env = {**os.environ, "PYTHONPATH": str(src), "PLUGCAL_NUMBA_CACHE": str(cache)}
    done = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def _copy(dest: Path) -> Path:
    shutil.copytree(PACKAGE, dest / "plugcal", ignore=shutil.ignore_patterns("__pycache__"))
    return dest


def test_a_second_copy_loads_the_first_copys_kernels_and_an_edited_copy_compiles_its_own(tmp_path):
    cache = tmp_path / "cache"
    a, b, c = (_copy(tmp_path / name) for name in "abc")
    first = _probe(a, cache)
    assert first["file"].startswith(str(a)) and (first["hits"], first["misses"]) == (0, 1)
    second = _probe(b, cache)
    assert second["file"].startswith(str(b)) and (second["hits"], second["misses"]) == (1, 0)
    packing = c / "plugcal" / "specimen" / "packing.py"
    packing.write_text(packing.read_text() + "\n# edited\n")
    edited = _probe(c, cache)
    assert edited["file"].startswith(str(c)) and (edited["hits"], edited["misses"]) == (0, 1)
