"""The vectorised two-pass bond kernel against a plain-Python, one-bond-at-a-time reference.

The physics of the bond model is checked by the verification suite (analytic stiffnesses,
break thresholds, objectivity, cantilever); these tests check the implementation: the
branch-free update (breakage as a select), the structure-of-arrays layout, the serial
scatter and the thread count.
"""

import math

import numba
import numpy as np
import pytest

from plugcal.dem import BondModel, Simulation
from plugcal.dem.bond import (BOND_LOAD_ROWS, CUT2, P_AREA, P_CONTACT_VELOCITY, P_KB, P_KN,
                              P_KT, P_KTW, P_MODE, P_MOMENTS, P_POLAR, P_RB, P_SIGC, P_TAUC,
                              P_ZETA, bond_arrays, bond_forces, bond_parameters, compact_bonds)
from plugcal.dem.model import Options
from plugcal.errors import PlugcalError


def reference_bond(p, state, xi, xj, vi, vj, wi, wj, ri, rj, mi_inv, mj_inv, ii_inv, ij_inv, dt,
                   cut2=math.inf):
    """One bond, one step, written out as the module docstring states it.

    Returns ``(intact, new_state, force_on_j, torque_on_j, torque_on_i)``.
    """
    if ri == 0.0 or rj == 0.0:
        return False, np.zeros(8), np.zeros(3), np.zeros(3), np.zeros(3)
    r = xj - xi
    d = np.linalg.norm(r)
    if d * d > cut2:                                  # the contact spheres have separated
        return False, np.zeros(8), np.zeros(3), np.zeros(3), np.zeros(3)
    n = r / d
    li = d * ri / (ri + rj)
    lj = d - li
    if p[P_CONTACT_VELOCITY] > 0.5:
        vrel = (vj - lj * np.cross(wj, n)) - (vi + li * np.cross(wi, n))
    else:                                             # legacy API sample: the centres
        vrel = vj - vi
    vn = vrel @ n
    vt = vrel - vn * n
    wrel = wj - wi
    wn = wrel @ n
    wt = wrel - wn * n
    ft = state[1:4] - (state[1:4] @ n) * n - p[P_KT] * vt * dt
    mt = state[5:8] - (state[5:8] @ n) * n - p[P_KB] * wt * dt
    h = r - 0.5 * dt * (vj - vi)                     # time-centred axis for the normal rate
    fn = state[0] - p[P_KN] * ((vj - vi) @ h / np.linalg.norm(h)) * dt
    mn = state[4] - p[P_KTW] * wn * dt
    bending = 2.0 * np.linalg.norm(mt) * p[P_RB] / p[P_POLAR]
    tau = np.linalg.norm(ft) / p[P_AREA] + abs(mn) * p[P_RB] / p[P_POLAR]
    if p[P_MODE] > 1.5:                               # legacy: |-|Fn|/A + bending| >= sigma_c
        normal_breaks = abs(-abs(fn) / p[P_AREA] + bending) >= p[P_SIGC]
    else:
        sig_n = abs(fn) / p[P_AREA] if p[P_MODE] > 0.5 else -fn / p[P_AREA]
        normal_breaks = sig_n + bending >= p[P_SIGC]
    if normal_breaks or tau >= p[P_TAUC]:
        return False, np.zeros(8), np.zeros(3), np.zeros(3), np.zeros(3)
    new_state = np.concatenate([[fn], ft, [mn], mt])
    zeta = p[P_ZETA]
    if zeta > 0.0 and mi_inv + mj_inv > 0.0:
        ms, js = 1.0 / (mi_inv + mj_inv), 1.0 / (ii_inv + ij_inv)
        fn = fn - 2 * zeta * math.sqrt(ms * p[P_KN]) * vn
        ft = ft - 2 * zeta * math.sqrt(ms * p[P_KT]) * vt
        mn = mn - 2 * zeta * math.sqrt(js * p[P_KTW]) * wn
        mt = mt - 2 * zeta * math.sqrt(js * p[P_KB]) * wt
    f = fn * n + ft
    m = mn * n + mt if p[P_MOMENTS] > 0.5 else np.zeros(3)   # legacy: moments not applied
    nf = np.cross(n, ft)
    return True, new_state, f, m - lj * nf, -m - li * nf


def _random_network(rng, n=40, nb=300):
    pos = rng.uniform(0, 6e-3, (n, 3))
    bi = np.sort(rng.integers(0, n, nb))
    bj = (bi + rng.integers(1, n, nb)) % n
    rad = rng.uniform(0.8e-3, 1.2e-3, n)
    rad[3] = 0.0                                     # a particle removed from the domain
    invm = rng.uniform(1e4, 2e4, n)
    invI = rng.uniform(1e10, 2e10, n)
    invm[7] = invI[7] = 0.0                          # a fixed particle
    invm[8] = invI[8] = 0.0
    bi[0], bj[0] = 7, 8                              # a bond between two fixed particles
    return pos, bi, bj, rad, invm, invI


@pytest.mark.parametrize("mode,zeta,moments,cpv,cut", [
    (0, 0.0, True, True, False), (1, 0.0, True, True, False), (0, 0.4, True, True, False),
    # the legacy EDEM API sample's switches, one at a time and together
    (2, 0.0, True, True, False), (0, 0.0, False, True, False), (0, 0.0, True, False, False),
    (0, 0.0, True, True, True), (2, 0.0, False, False, True)])
def test_kernel_matches_the_one_bond_reference(mode, zeta, moments, cpv, cut):
    """Over 30 steps of random motion (loads build up, a part of the bonds breaks) the
    kernel's intact flags, stored loads and particle loads equal the reference's, for
    every breakage form, moment feedback, shear velocity and separation cutoff."""
    rng = np.random.default_rng(11 + mode + int(10 * zeta))
    pos, bi, bj, rad, invm, invI = _random_network(rng)
    n, nb = len(rad), len(bi)
    # strengths low enough for the random motion below to break a part of the bonds
    p = bond_parameters(7.3e6, 6.775e6, 1.813e-3, 60.0, 60.0, mode, zeta,
                        apply_moments=moments, contact_point_velocity=cpv, separation_cutoff=cut)
    d0 = np.linalg.norm(pos[bj] - pos[bi], axis=1)
    # a cutoff just above the formation distance of every other bond: the motion below
    # separates a part of those
    cut2 = np.where(np.arange(nb) % 2 == 0, (d0 * (1 + 2e-7)) ** 2, math.inf) if cut else None
    state, work = bond_arrays(nb, cut2)
    cut2 = np.full(nb, math.inf) if cut2 is None else cut2
    intact = np.ones(nb, np.bool_)
    a, c = bi[5], bj[5]                              # bonds broken before stay broken, without
    intact[((bi == a) & (bj == c)) | ((bi == c) & (bj == a))] = False   # load, even when
    pos[c] = pos[a]                                  # their particles coincide (d = 0)
    ref_state = np.zeros((nb, 8))
    ref_intact = intact.copy()
    ref_intact_at_start = intact.copy()
    dt = 1e-5
    broken_total = ref_broken = 0
    for _ in range(30):
        vel = rng.normal(0, 2e-2, (n, 3))
        omg = rng.normal(0, 20.0, (n, 3))
        frc = np.zeros((n, 3))
        trq = np.zeros((n, 3))
        broken_total += bond_forces(nb, bi, bj, state, intact, p, pos, vel, omg, rad, invm, invI,
                                    frc, trq, dt, work)
        rf = np.zeros((n, 3))
        rt = np.zeros((n, 3))
        for b in range(nb):
            if not ref_intact[b]:
                continue
            i, j = bi[b], bj[b]
            ok, ref_state[b], f, tj, ti = reference_bond(
                p, ref_state[b], pos[i], pos[j], vel[i], vel[j], omg[i], omg[j], rad[i], rad[j],
                invm[i], invm[j], invI[i], invI[j], dt, cut2[b])
            if not ok:
                ref_intact[b] = False
                ref_broken += 1
                continue
            rf[j] += f
            rf[i] -= f
            rt[j] += tj
            rt[i] += ti
        assert (intact == ref_intact).all()
        scale = np.abs(ref_state).max(axis=0)
        np.testing.assert_allclose(state[:8].T, ref_state, rtol=0, atol=1e-12 * scale.max())
        np.testing.assert_allclose(frc, rf, rtol=0, atol=1e-12 * np.abs(rf).max())
        np.testing.assert_allclose(trq, rt, rtol=0, atol=1e-12 * np.abs(rt).max())
        pos = pos + dt * vel
    assert broken_total == ref_broken
    by_removal = int((((bi == 3) | (bj == 3)) & ref_intact_at_start).sum())
    assert by_removal + 20 < ref_broken < 0.9 * nb   # the test exercised stress breakage
    assert np.isfinite(frc).all() and np.isfinite(trq).all()


def test_compaction_moves_broken_bonds_out_without_changing_the_loads():
    """Bonds broken by random motion are moved behind the intact ones; the next step's
    particle loads and bond states equal those of the uncompacted arrays (to round-off:
    a bond may move between the vector body and the scalar remainder)."""
    rng = np.random.default_rng(3)
    pos, bi, bj, rad, invm, invI = _random_network(rng)
    n, nb = len(rad), len(bi)
    p = bond_parameters(7.3e6, 6.775e6, 1.813e-3, 60.0, 60.0)
    state, work = bond_arrays(nb)
    intact = np.ones(nb, np.bool_)
    dt = 1e-5

    def step(nbonds, bi, bj, state, intact):
        frc = np.zeros((n, 3))
        trq = np.zeros((n, 3))
        bond_forces(nbonds, bi, bj, state, intact, p, pos, vel, omg, rad, invm, invI, frc, trq,
                    dt, work)
        return frc, trq

    for _ in range(15):
        vel = rng.normal(0, 2e-2, (n, 3))
        omg = rng.normal(0, 20.0, (n, 3))
        step(nb, bi, bj, state, intact)
        pos = pos + dt * vel
    assert 20 < (~intact).sum() < 0.9 * nb
    ci, cj, cs, cf = bi.copy(), bj.copy(), state.copy(), intact.copy()
    bid = np.arange(nb)
    kept = compact_bonds(nb, ci, cj, cs, cf, bid)
    assert kept == intact.sum()
    assert cf[:kept].all() and not cf[kept:].any()
    np.testing.assert_array_equal(bid[:kept], np.flatnonzero(intact))   # order kept (so
    np.testing.assert_array_equal(ci[:kept], bi[intact])                # the sort by i)
    assert sorted(bid) == list(range(nb))
    np.testing.assert_array_equal(ci[np.argsort(bid)], bi)
    np.testing.assert_array_equal(cj[np.argsort(bid)], bj)
    np.testing.assert_array_equal(cs[:, :kept], state[:, intact])
    assert (cs[:, kept:] == 0.0).all()
    assert compact_bonds(kept, ci, cj, cs, cf, bid) == kept      # nothing more to move
    vel = rng.normal(0, 2e-2, (n, 3))
    omg = rng.normal(0, 20.0, (n, 3))
    f_all, t_all = step(nb, bi, bj, state, intact)
    f_kept, t_kept = step(kept, ci, cj, cs, cf)
    np.testing.assert_allclose(f_kept, f_all, rtol=0, atol=1e-13 * np.abs(f_all).max())
    np.testing.assert_allclose(t_kept, t_all, rtol=0, atol=1e-13 * np.abs(t_all).max())
    np.testing.assert_array_equal(cf[:kept], intact[bid[:kept]])
    # the loads to round-off; the cutoff row (+inf, no cutoffs here) exactly: it would make
    # a tolerance scaled by the whole state infinite
    loads = slice(0, BOND_LOAD_ROWS)
    np.testing.assert_allclose(cs[loads, :kept], state[loads, bid[:kept]], rtol=0,
                               atol=1e-13 * np.abs(state[loads]).max())
    np.testing.assert_array_equal(cs[CUT2, :kept], state[CUT2, bid[:kept]])


def test_simulation_sweeps_only_intact_bonds_and_reports_all():
    """In a bonded indentation the broken bonds leave the swept columns at the rebuilds,
    while ``bonds()`` still lists every formed bond in formation order."""
    sim = _bonded_pack(1)
    sim.form_bonds()
    formed_i, formed_j, _ = sim.bonds()
    sim.run()
    i, j, intact = sim.bonds()
    np.testing.assert_array_equal(i, formed_i)
    np.testing.assert_array_equal(j, formed_j)
    assert sim.bonds_broken > 50
    assert intact.sum() == sim.bonds_formed - sim.bonds_broken
    assert intact.sum() <= sim._nb < sim.bonds_formed            # the sweep has shrunk
    assert not sim._bintact[sim._nb:].any()


def _bonded_pack(threads):
    from plugcal.dem.bench import pack_scene

    rng = np.random.default_rng(5)
    g = np.stack(np.meshgrid(*[np.arange(6)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = 1e-3 + 2.05e-3 * g + rng.normal(0, 5e-5, g.shape)
    xr = np.column_stack([x, np.full(len(x), 1e-3)])
    scene = pack_scene(xr, 1e-5, bonds=BondModel(7.3e6, 6.775e6, 300.0, 300.0, 1.813e-3),
                       cone=True, box=(13e-3, 13e-3), threads=threads)
    scene.duration = 0.04
    return Simulation(scene)


def test_thread_count_changes_results_only_at_round_off():
    """The same bonded indentation on one and two threads: identical bond breakage and
    cone force to round-off (a bond in a chunk's scalar remainder may differ in the last
    bit); the same thread count twice: bit-identical."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core")
    runs = [_bonded_pack(t).run() for t in (1, 2, 1)]
    f = [np.array([r.wall_force[s.wall_index("cone")] for r in s.records]) for s in runs]
    assert runs[0].bonds_broken > 0
    assert runs[0].bonds_broken == runs[1].bonds_broken
    np.testing.assert_array_equal(runs[0].positions(), runs[2].positions())
    np.testing.assert_allclose(runs[1].positions(), runs[0].positions(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(f[1], f[0], rtol=1e-6, atol=1e-9)


def test_threads_option_is_validated():
    with pytest.raises(PlugcalError, match="options.threads must be an integer >= 1"):
        Options(threads=0)
    with pytest.raises(PlugcalError, match="NUMBA_NUM_THREADS"):
        _bonded_pack(numba.config.NUMBA_NUM_THREADS + 1)
