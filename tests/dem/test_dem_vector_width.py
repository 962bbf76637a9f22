"""The kernels' vector width (``plugcal.dem.settings``): 512-bit vectors where the CPU has
AVX-512 unless the user chose otherwise, and the same bond loads, bit for bit, at 256 bits.
"""

import os
import subprocess
import sys
from pathlib import Path

import llvmlite.binding as ll
import numpy as np
import pytest

HAS_AVX512 = bool(ll.get_host_cpu_features().get("avx512f"))
HERE = Path(__file__).resolve().parent


def _env(**extra):
    """This process's environment without the vector-width choices, plus ``extra``."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CPU_FEATURES", "PLUGCAL_VECTOR_WIDTH")}
    env.update(extra)
    return env


PROBE = ("import plugcal.dem.settings; from numba.core.registry import cpu_target; "
         "print(cpu_target.target_context.codegen().magic_tuple()[2])")


@pytest.mark.parametrize("extra,lifted", [({}, HAS_AVX512),
                                          ({"PLUGCAL_VECTOR_WIDTH": "256"}, False),
                                          ({"NUMBA_CPU_FEATURES": "+avx2"}, False)])
def test_the_256_bit_preference_is_lifted_only_on_avx512_and_by_default(extra, lifted):
    out = subprocess.run([sys.executable, "-c", PROBE], env=_env(**extra), check=True,
                         capture_output=True, text=True).stdout.strip()
    assert ("-prefer-256-bit" in out) == lifted
    if "NUMBA_CPU_FEATURES" in extra:
        assert out == "+avx2"                       # the user's own setting is kept
    else:
        assert ("+avx512f" in out) == HAS_AVX512      # the host's features otherwise


def bond_loads(out):
    """Thirty steps of a random 2000-bond network (part of it breaks): final state,
    intact flags and the particle loads, saved to ``out`` (.npz)."""
    from plugcal.dem.bond import bond_arrays, bond_forces, bond_parameters

    rng = np.random.default_rng(5)
    n, nb = 300, 2003                               # an odd count: every loop has a remainder
    pos = rng.uniform(0, 12e-3, (n, 3))
    bi = np.sort(rng.integers(0, n, nb))
    bj = (bi + rng.integers(1, n, nb)) % n
    rad = rng.uniform(0.8e-3, 1.2e-3, n)
    invm = rng.uniform(1e4, 2e4, n)
    invI = rng.uniform(1e10, 2e10, n)
    p = bond_parameters(7.3e6, 6.775e6, 1.813e-3, 60.0, 60.0)
    state, work = bond_arrays(nb)
    intact = np.ones(nb, np.bool_)
    for _ in range(30):
        vel = rng.normal(0, 2e-2, (n, 3))
        omg = rng.normal(0, 20.0, (n, 3))
        frc = np.zeros((n, 3))
        trq = np.zeros((n, 3))
        bond_forces(nb, bi, bj, state, intact, p, pos, vel, omg, rad, invm, invI, frc, trq,
                    1e-5, work)
        pos = pos + 1e-5 * vel
    np.savez(out, state=state, intact=intact, frc=frc, trq=trq)


@pytest.mark.skipif(not HAS_AVX512, reason="no AVX-512: both widths are the same code")
def test_bond_loads_are_bitwise_equal_at_256_and_512_bits(tmp_path):
    """The vector width changes which bonds fall in a loop's scalar remainder; the
    remainder is compiled with the same contractions, so nothing changes in the results
    (the paper-scale puncture runs of docs/benchmarks.md agree to the last digit too)."""
    import plugcal.dem.settings  # noqa: F401  (before numba builds its code generator)
    from numba.core.registry import cpu_target

    if "-prefer-256-bit" not in cpu_target.target_context.codegen().magic_tuple()[2]:
        pytest.skip("this process was not compiled for 512-bit vectors (user setting)")
    bond_loads(tmp_path / "wide.npz")
    code = f"import sys; sys.path.insert(0, {str(HERE)!r}); " \
           f"from test_dem_vector_width import bond_loads; bond_loads({str(tmp_path / 'narrow.npz')!r})"
    subprocess.run([sys.executable, "-c", code], env=_env(PLUGCAL_VECTOR_WIDTH="256"),
                   check=True)
    wide, narrow = np.load(tmp_path / "wide.npz"), np.load(tmp_path / "narrow.npz")
    assert 100 < (~wide["intact"]).sum() < 1900      # the network broke in part
    for key in ("state", "intact", "frc", "trq"):
        np.testing.assert_array_equal(wide[key], narrow[key], err_msg=key)


def test_a_bad_width_is_a_one_line_error():
    proc = subprocess.run([sys.executable, "-m", "plugcal", "dem", "verify", "--help"],
                          env=_env(PLUGCAL_VECTOR_WIDTH="265"), capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "plugcal: error: PLUGCAL_VECTOR_WIDTH='265': use 256 or 512 (bits)"]


def test_each_code_generation_variant_has_its_own_cache(monkeypatch, tmp_path):
    """Two variants compiling into one numba cache at once corrupt it: the directories differ."""
    from plugcal.dem.settings import cache_dir, source_hash

    monkeypatch.setenv("PLUGCAL_NUMBA_CACHE", str(tmp_path))
    monkeypatch.delenv("NUMBA_CPU_FEATURES", raising=False)
    monkeypatch.delenv("PLUGCAL_VECTOR_WIDTH", raising=False)
    default = cache_dir()
    monkeypatch.setenv("PLUGCAL_VECTOR_WIDTH", "256")
    narrow = cache_dir()
    monkeypatch.setenv("NUMBA_CPU_FEATURES", "+avx2")
    user = cache_dir()
    assert default == tmp_path / source_hash()
    assert len({default, narrow, user}) == 3
    assert {p.parent for p in (default, narrow, user)} == {tmp_path}
