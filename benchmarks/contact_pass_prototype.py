"""Experiment: the particle-pair loop as a compacted, vectorised sweep (not adopted).

    .venv/bin/python benchmarks/contact_pass_prototype.py [--rounds 9]

The bond kernel's recipe applied to the Hertz–Mindlin pair loop of
``engine.compute_forces``, over the *touching* entries only: a vectorised ``prange``
pass flags every list entry (apart / touching / touching a fixed or removed body), a
serial branch-free compaction collects the touching ones and resets the springs of the
others, a vectorised pass evaluates the contact law (branch-free: both friction branches
computed, one selected) into a structure-of-arrays scratch, and a serial scatter adds the
loads to the bodies in list order. Each pair's arithmetic is the production expression,
so on the paper-scale block bonded at X1 = 1.6 mm (walls off for the comparison, so that
the summation order is the same) forces, torques, rolling-resistance magnitudes and
springs are identical to the last bit. Then the pair part of both is timed alternately
(median of 300 calls per round; production = contact + wall evaluation minus the walls
alone).

Result (2026-12-16, docs/benchmarks.md): no faster, 260 against 255 µs per step (nine
rounds). The flagging (35 µs) and the compaction (33 µs) of all 13 166 entries cost what
the scalar loop spends skipping the non-touching ones; the vector pass over the 8 627
touching pairs takes 102 µs (11.9 ns each) and the serial scatter ≈ 85 µs. The version
of this script at a80a2a5 computed every entry, without the compaction: ≈ 10 % faster on
the pair part at 512 bits, not bit-identical.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, force_evaluation, median_us  # noqa: E402

from plugcal.dem.engine import T_DAMP, T_ESTAR, T_GSTAR, T_MUR, T_MUS  # noqa: E402
from plugcal.dem.settings import JIT  # noqa: E402


@njit(inline="always", **JIT)
def _hertz_mindlin_selects(delta, nx, ny, nz, vrx, vry, vrz, shx, shy, shz, e_star, g_star,
                           damp, r_star, m_star, mu_s, dt, clamp_normal):
    """``contact.hertz_mindlin`` with its two branches as selects (same expressions)."""
    sqrt_rd = math.sqrt(r_star * delta)
    kn = 2.0 * e_star * sqrt_rd
    kt = 8.0 * g_star * sqrt_rd
    fn_el = (2.0 / 3.0) * kn * delta
    vn = vrx * nx + vry * ny + vrz * nz
    fn = fn_el + damp * math.sqrt(kn * m_star) * vn
    fn = 0.0 if clamp_normal and fn < 0.0 else fn
    vtx = vrx - vn * nx
    vty = vry - vn * ny
    vtz = vrz - vn * nz
    sn = shx * nx + shy * ny + shz * nz
    shx = shx - sn * nx + vtx * dt
    shy = shy - sn * ny + vty * dt
    shz = shz - sn * nz + vtz * dt
    fsx = -kt * shx
    fsy = -kt * shy
    fsz = -kt * shz
    fs2 = fsx * fsx + fsy * fsy + fsz * fsz
    fmax = mu_s * abs(fn)
    slide = fs2 > fmax * fmax
    scale = fmax / math.sqrt(fs2)
    ct = damp * math.sqrt(kt * m_star)
    ftx = fsx * scale if slide else fsx - ct * vtx
    fty = fsy * scale if slide else fsy - ct * vty
    ftz = fsz * scale if slide else fsz - ct * vtz
    shx = shx * scale if slide else shx
    shy = shy * scale if slide else shy
    shz = shz * scale if slide else shz
    return fn, fn_el, ftx, fty, ftz, shx, shy, shz


# entry states written by flag_pairs
APART, TOUCHING, INERT = 0, 1, 2
# rows of the per-step scratch array: force on i, n x F_t (the torque per unit arm),
# rolling-resistance magnitude per unit arm, new spring history, overlap-limit flag
W_FX, W_FY, W_FZ, W_TX, W_TY, W_TZ, W_ROLL, W_SHX, W_SHY, W_SHZ, W_OVER = range(11)
PAIR_WORK_WIDTH = 11


@njit(parallel=True, **JIT)
def flag_pairs(pi, pj, pos, rad, invm, state):
    """Write every list entry's state (``APART``, ``TOUCHING`` or ``INERT``) to ``state``.

    Parameters
    ----------
    pi, pj : int arrays
        The half list.
    pos : (N, 3) float array
        Positions [m].
    rad, invm : (N,) float arrays
        Radii [m] (0 = removed) and inverse masses [1/kg] (0 = fixed).
    state : uint8 array, at least ``len(pi)`` long
        Output.
    """
    for p in prange(pi.shape[0]):
        i = pi[p]
        j = pj[p]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        dz = pos[j, 2] - pos[i, 2]
        rsum = rad[i] + rad[j]
        apart = dx * dx + dy * dy + dz * dz >= rsum * rsum
        inert = (invm[i] + invm[j] == 0.0) | (rad[i] == 0.0) | (rad[j] == 0.0)
        state[p] = np.uint8(APART if apart else (INERT if inert else TOUCHING))


@njit(**JIT)
def _compact_touching(n, state, psh, touching):
    """Indices of the ``TOUCHING`` entries among the first ``n`` into ``touching``; the
    history of the ``APART`` ones reset. Returns their number."""
    nt = 0
    for p in range(n):
        s = state[p]
        touching[nt] = p            # kept only if counted (branch-free append)
        nt += 1 if s == TOUCHING else 0
        apart = s == APART
        psh[p, 0] = 0.0 if apart else psh[p, 0]
        psh[p, 1] = 0.0 if apart else psh[p, 1]
        psh[p, 2] = 0.0 if apart else psh[p, 2]
    return nt


@njit(parallel=True, **JIT)
def touching_loads(nt, touching, pi, pj, psh, pos, vel, omg, rad, invm, mat, mtab, dt,
                   clamp_normal, max_overlap, work):
    """Hertz–Mindlin loads of the first ``nt`` entries of ``touching`` into ``work``.

    Parameters
    ----------
    nt : int
        Number of touching entries.
    touching : int array
        Their list indices (from the compaction).
    pi, pj, psh : the half list and its spring history [m] (read only here).
    pos, vel, omg : (N, 3) float arrays
        Positions [m], velocities [m/s], spins [rad/s].
    rad, invm : (N,) float arrays
        Radii [m], inverse masses [1/kg].
    mat : int array
        Material of every particle; ``mtab[mi, mj, T_*]`` the pair's parameters.
    dt : float
        Time step [s].
    clamp_normal : bool
        No attractive total normal force.
    max_overlap : float
        Overlap limit as a fraction of the smaller radius (flagged in ``W_OVER``).
    work : (11, >= nt) float array
        Output, rows ``W_*`` (column k for ``touching[k]``).
    """
    for k in prange(nt):
        p = touching[k]
        i = pi[p]
        j = pj[p]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        dz = pos[j, 2] - pos[i, 2]
        rsum = rad[i] + rad[j]
        d2 = dx * dx + dy * dy + dz * dz
        inv_sum = invm[i] + invm[j]
        d = math.sqrt(d2)
        delta = rsum - d
        nx = dx / d
        ny = dy / d
        nz = dz / d
        ri = rad[i]
        rj = rad[j]
        # contact-point velocity of i relative to j: vi - vj + (ri wi + rj wj) x n
        sx = ri * omg[i, 0] + rj * omg[j, 0]
        sy = ri * omg[i, 1] + rj * omg[j, 1]
        sz = ri * omg[i, 2] + rj * omg[j, 2]
        vrx = vel[i, 0] - vel[j, 0] + sy * nz - sz * ny
        vry = vel[i, 1] - vel[j, 1] + sz * nx - sx * nz
        vrz = vel[i, 2] - vel[j, 2] + sx * ny - sy * nx
        mi = mat[i]
        mj = mat[j]
        fn, fe, ftx, fty, ftz, shx, shy, shz = _hertz_mindlin_selects(
            delta, nx, ny, nz, vrx, vry, vrz, psh[p, 0], psh[p, 1], psh[p, 2],
            mtab[mi, mj, T_ESTAR], mtab[mi, mj, T_GSTAR], mtab[mi, mj, T_DAMP],
            ri * rj / rsum, 1.0 / inv_sum, mtab[mi, mj, T_MUS], dt, clamp_normal)
        work[W_FX, k] = -fn * nx + ftx
        work[W_FY, k] = -fn * ny + fty
        work[W_FZ, k] = -fn * nz + ftz
        # torque of the tangential force: contact point at +ri n from i, -rj n from j
        work[W_TX, k] = ny * ftz - nz * fty
        work[W_TY, k] = nz * ftx - nx * ftz
        work[W_TZ, k] = nx * fty - ny * ftx
        work[W_ROLL, k] = mtab[mi, mj, T_MUR] * fe
        work[W_SHX, k] = shx
        work[W_SHY, k] = shy
        work[W_SHZ, k] = shz
        work[W_OVER, k] = 1.0 if delta > max_overlap * min(ri, rj) else 0.0


@njit(**JIT)
def pair_scratch(capacity):
    """Scratch arrays ``(state, touching, work)`` for lists of up to ``capacity`` entries.

    Kept by the caller across steps: allocated every step, arrays of this size (about
    1 MB at paper scale) were mapped and faulted in anew by the allocator.
    """
    return (np.empty(capacity, np.uint8), np.empty(capacity, np.int64),
            np.empty((PAIR_WORK_WIDTH, capacity)))


@njit(**JIT)
def pair_forces(pi, pj, psh, pos, vel, omg, rad, invm, mat, mtab, dt, clamp_normal,
                max_overlap, frc, trq, rollm, state, touching, work):
    """Add the Hertz–Mindlin loads of every touching pair to ``frc``, ``trq``, ``rollm``.

    Arguments as :func:`touching_loads`, with ``frc``/``trq`` (N, 3) the force [N] and
    torque [N·m] accumulators, ``rollm`` (N,) the rolling-resistance torque magnitudes
    [N·m], and ``state``, ``touching``, ``work`` from :func:`pair_scratch` (capacity at
    least ``len(pi)``). ``psh`` is updated in place.

    Returns
    -------
    tuple
        ``(contacts, i, j)``: the number of pairs in contact and the first pair (in list
        order) whose overlap exceeds ``max_overlap`` × the smaller radius, or (-1, -1).
    """
    flag_pairs(pi, pj, pos, rad, invm, state)
    nt = _compact_touching(pi.shape[0], state, psh, touching)
    touching_loads(nt, touching, pi, pj, psh, pos, vel, omg, rad, invm, mat, mtab, dt,
                   clamp_normal, max_overlap, work)
    over_i = -1
    over_j = -1
    for k in range(nt):
        p = touching[k]
        i = pi[p]
        j = pj[p]
        if work[W_OVER, k] > 0.0 and over_i < 0:
            over_i = i
            over_j = j
        fx = work[W_FX, k]
        fy = work[W_FY, k]
        fz = work[W_FZ, k]
        frc[i, 0] += fx
        frc[i, 1] += fy
        frc[i, 2] += fz
        frc[j, 0] -= fx
        frc[j, 1] -= fy
        frc[j, 2] -= fz
        ri = rad[i]
        rj = rad[j]
        tx = work[W_TX, k]
        ty = work[W_TY, k]
        tz = work[W_TZ, k]
        trq[i, 0] += ri * tx
        trq[i, 1] += ri * ty
        trq[i, 2] += ri * tz
        trq[j, 0] += rj * tx
        trq[j, 1] += rj * ty
        trq[j, 2] += rj * tz
        roll = work[W_ROLL, k]
        rollm[i] += roll * ri
        rollm[j] += roll * rj
        psh[p, 0] = work[W_SHX, k]
        psh[p, 1] = work[W_SHY, k]
        psh[p, 2] = work[W_SHZ, k]
    return nt, over_i, over_j


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=20230617)
    ap.add_argument("--rounds", type=int, default=9)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    s = bonded_block(args.seed)
    s.set_wall_active("mould", False)
    s.run(duration=1e-3)
    empty = np.zeros(0, np.int64)
    psh0, csh0 = s._psh.copy(), s._csh.copy()

    def production(pi, pj, psh):
        s._csh[:] = csh0   # the wall springs advance on every call: start each from one state
        return force_evaluation(s, nbonds=0, pairs=(pi, pj, psh))

    scratch = pair_scratch(len(s._pi))

    def sweep(psh, frc, trq, rollm):
        return pair_forces(s._pi, s._pj, psh, s._pos, s._vel, s._omg, s._rad, s._invm, s._mat, s._mtab,
                           s.dt, False, 5.0, frc, trq, rollm, *scratch)

    # bit-identity, walls off: gravity, then the pairs, in the same order in both
    active = s._wactive.copy()
    s._wactive[:] = False
    psh_a = psh0.copy()
    contacts_a, _ = production(s._pi, s._pj, psh_a)
    expected = (s._frc.copy(), s._trq.copy(), s._rollm.copy(), psh_a)
    production(empty, empty, np.zeros((0, 3)))                  # gravity alone
    frc, trq, rollm, psh_b = s._frc.copy(), s._trq.copy(), s._rollm.copy(), psh0.copy()
    contacts_b, _, _ = sweep(psh_b, frc, trq, rollm)
    same = all(np.array_equal(a, b) for a, b in zip(expected, (frc, trq, rollm, psh_b)))
    s._wactive[:] = active
    print(f"{s.n} particles, {len(s._pi)} pair-list entries, contacts {contacts_a} vs {contacts_b}; "
          f"forces, torques, rolling, springs identical: {same}")

    rows = []
    for _ in range(args.rounds):
        full = median_us(lambda: production(s._pi, s._pj, psh0.copy()), 300)
        walls = median_us(lambda: production(empty, empty, np.zeros((0, 3))), 300)
        copy = median_us(lambda: psh0.copy(), 300)
        rows.append((full - walls - copy, median_us(lambda: sweep(psh0.copy(), frc, trq, rollm), 300) - copy))
    a, b = (statistics.median(r[k] for r in rows) for k in (0, 1))
    print(f"pair part: production loop {a:.0f} us, compacted sweep {b:.0f} us, ratio {a / b:.2f} "
          "(rounds: " + ", ".join(f"{x:.0f}/{y:.0f}" for x, y in rows) + ")")
    state, touching, work = scratch
    t_flag = median_us(lambda: flag_pairs(s._pi, s._pj, s._pos, s._rad, s._invm, state), 300)
    nt = _compact_touching(len(s._pi), state, psh0.copy(), touching)
    t_compact = median_us(lambda: _compact_touching(len(s._pi), state, psh0.copy(), touching), 300) - copy
    t_loads = median_us(lambda: touching_loads(nt, touching, s._pi, s._pj, psh0, s._pos, s._vel, s._omg,
                                               s._rad, s._invm, s._mat, s._mtab, s.dt, False, 5.0, work), 300)
    print(f"sweep steps: flag {t_flag:.0f} us, compaction {t_compact:.0f} us, contact law over "
          f"{nt} touching pairs {t_loads:.0f} us ({t_loads * 1e3 / nt:.1f} ns each), the rest the scatter")


if __name__ == "__main__":
    main()
