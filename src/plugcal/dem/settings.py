"""JIT policy for every DEM kernel, in one place.

* ``FASTMATH`` – LLVM flags that let it contract ``a*b+c`` and use approximate
  reciprocals, which measured 1.1–1.2× faster on the contact law. ``nnan``/``ninf`` are
  deliberately *not* set: the engine detects NaN positions and must be able to see them,
  and ``reassoc`` is left out so no reduction is reordered behind our back.
  Results stay bit-for-bit deterministic for the same build, inputs and thread count.
* ``JIT`` – the keyword arguments every kernel is compiled with.
* ``CACHE`` – compiled kernels are cached on disk. Numba only checks the timestamp of
  the file that holds the *top-level* function, so a change in an inlined helper in
  another module would be missed. We therefore key the cache directory by a hash of all
  engine sources (``cache_dir()``, under ``$PLUGCAL_NUMBA_CACHE`` or
  ``~/.cache/plugcal/numba``); the workflow warms it once first (rule ``compile_kernels``,
  :func:`plugcal.specimen.warmup.warm_up`) so that parallel jobs never write the same
  cache file concurrently. Inside that directory the kernels of plugcal's own modules are
  filed by their path inside the package, not by the absolute path numba uses
  (:func:`_file_kernels_by_package_path`): every copy of the tree (a worktree, a clone, the
  tests' copies of the workflow) then finds the kernels another copy compiled.
* Vector width – on a CPU with AVX-512, LLVM's default tuning ("prefer-256-bit") keeps
  the vectorised loops at four doubles per instruction; the bond update pass is bound by
  its instruction count, not by memory, and runs 1.4–1.5× faster with eight
  (``docs/benchmarks.md``). :func:`_configure_vector_width` therefore lifts that
  preference through numba's ``CPU_FEATURES`` setting before the first kernel is compiled,
  unless the user set ``NUMBA_CPU_FEATURES`` or ``PLUGCAL_VECTOR_WIDTH=256``. The
  width changes which bonds fall in a loop's scalar remainder; the remainder is compiled
  with the same contractions, and the results at 256 and 512 bits have been identical
  to the last bit in every test and paper-scale run (``docs/validation.md``).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

FASTMATH = {"contract", "arcp", "afn", "nsz"}
CACHE = True
#: keyword arguments of every kernel's ``@njit``: ``error_model="numpy"`` removes the
#: zero-divisor branch numba inserts before every division in "python" mode (a division
#: by zero then gives inf/NaN, which the engine's NaN check reports)
JIT = {"fastmath": FASTMATH, "error_model": "numpy"}

_SOURCES = ("settings.py", "contact/__init__.py", "contact/normal_hertz.py",
            "contact/tangential_history.py", "contact/rolling_cdt.py", "bond.py", "walls.py",
            "neighbours.py", "engine.py")


def source_hash() -> str:
    """Short SHA-256 of the engine's kernel sources (used for the cache and provenance)."""
    here = Path(__file__).parent
    digest = hashlib.sha256()
    for name in _SOURCES:
        digest.update((here / name).read_bytes())
    return digest.hexdigest()[:12]


def _codegen_variant() -> str:
    """How this process's kernels are generated: ``""`` (the default: the widest vectors
    the CPU has), ``"-256"`` (``PLUGCAL_VECTOR_WIDTH=256``) or ``"-cpu<hash>"`` (the
    user's own ``NUMBA_CPU_FEATURES``, which takes precedence).

    Raises
    ------
    PlugcalError
        If ``PLUGCAL_VECTOR_WIDTH`` is set to anything but 256 or 512.
    """
    width = os.environ.get("PLUGCAL_VECTOR_WIDTH", "")
    if width not in ("", "256", "512"):
        from ..errors import PlugcalError

        raise PlugcalError(f"PLUGCAL_VECTOR_WIDTH={width!r}: use 256 or 512 (bits)")
    user = os.environ.get("NUMBA_CPU_FEATURES")
    if user:
        return "-cpu" + hashlib.sha256(user.encode()).hexdigest()[:8]
    return "-256" if width == "256" else ""


def cache_dir() -> Path:
    """Directory for the numba cache of this exact engine source and code generation.

    A non-default code-generation variant (:func:`_codegen_variant`) gets a directory of
    its own: numba keeps such variants apart inside one cache, but two processes of
    different variants compiling into it at the same time overwrite each other's files
    (a crash seen when a benchmark ran both widths side by side), and the warm-up before
    parallel jobs only covers its own variant.
    """
    base = os.environ.get("PLUGCAL_NUMBA_CACHE")
    base = Path(base) if base else Path.home() / ".cache" / "plugcal" / "numba"
    return base / (source_hash() + _codegen_variant())


def _configure_numba_cache() -> None:
    path = cache_dir()
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    try:
        import numba.core.config as cfg

        cfg.CACHE_DIR = str(path)
    except Exception:  # pragma: no cover - numba internals moved
        pass


def _configure_vector_width() -> None:
    """Let LLVM use 512-bit vectors where the CPU has AVX-512 (see the module notes)."""
    if _codegen_variant():
        return           # 256 bits asked for, or the user's own CPU features
    import llvmlite.binding as ll

    try:
        features = ll.get_host_cpu_features()
    except RuntimeError:  # pragma: no cover - LLVM cannot read this CPU's features
        return
    if not features.get("avx512f"):
        return
    # numba's setting, not the environment variable: a subprocess (a benchmark's
    # PLUGCAL_VECTOR_WIDTH=256 run) must not inherit this process's choice. numba builds
    # its code generator once, at the first @njit, after this module has run.
    import numba.core.config as cfg

    cfg.CPU_FEATURES = features.flatten() + ",-prefer-256-bit"


def _file_kernels_by_package_path() -> None:
    """File cached kernels of plugcal's modules by package-relative path (module notes).

    numba's locator for a user cache directory names each source file's entry by the SHA-1
    of its absolute directory, so two copies of the same sources compile everything twice.
    The directory is already keyed by the content of the engine sources (:func:`cache_dir`)
    and numba checks each file's own stamp (its content hash from numba 0.61, its mtime and
    size before) before it loads an entry, so the absolute path adds only cold compiles. The
    locator below differs from numba's only in that name; it is put first in numba's list of
    locators (the extension point its caching module reads) and declines files outside this
    package. Should numba's internals move, the default locator stays in charge.
    """
    try:
        from numba.core import caching

        base = getattr(caching, "UserProvidedCacheLocator", None) or caching._UserProvidedCacheLocator
        impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl
        locators = impl._locator_classes
    except (ImportError, AttributeError):  # pragma: no cover - numba internals moved
        return
    package = Path(__file__).resolve().parents[1]

    class PackagePathLocator(base):
        @classmethod
        def get_suitable_cache_subpath(cls, py_file):
            inside = Path(py_file).resolve().parent.relative_to(package)
            return "_".join(("plugcal",) + inside.parts)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not Path(py_file).resolve().is_relative_to(package):
                return None
            return super().from_function(py_func, py_file)

    if not any(c.__name__ == PackagePathLocator.__name__ for c in locators):
        locators.insert(0, PackagePathLocator)


_configure_numba_cache()
_file_kernels_by_package_path()
_configure_vector_width()
