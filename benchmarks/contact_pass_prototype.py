"""Experiment: the bond kernel's two-pass recipe applied to the Hertz–Mindlin pair loop.

    .venv/bin/python benchmarks/contact_pass_prototype.py [--seed 20230617]

A branch-free ``prange`` pass over the whole half pair list (structure-of-arrays spring
history, Coulomb cap and clamp as selects, loads into a per-pair scratch array) and a
serial scatter, against the production pair loop in ``engine.compute_forces`` on the
paper-scale block bonded at X1 = 1.6 mm. Checks agreement (contacts, forces, torques,
rolling-resistance magnitudes, spring history), then times both alternately (median of
300 calls; the production time is the contact + wall evaluation minus the walls alone).

Result on the development machine (2026-12-15, a workflow sharing the machine): the
pass is vectorised (gathers, packed square roots) and agrees to 3e-16, but the pair part
only goes from ≈ 273 to ≈ 250–263 µs per step (13 166 list entries, 8 627 in contact):
the scalar loop skips the 35–45 % of entries that are not in contact almost for free,
while the vector pass computes every entry (≈ 13 ns each) and the scatter adds ≈ 6 ns.
Not adopted. The next thing to try is compacting the touching entries first.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import bonded_block, median_us  # noqa: E402

from plugcal.dem.engine import T_DAMP, T_ESTAR, T_GSTAR, T_MUR, T_MUS, compute_forces  # noqa: E402
from plugcal.dem.settings import JIT  # noqa: E402

@njit(parallel=True, **JIT)
def update_pairs(pi, pj, sh, pos, vel, omg, rad, invm, mat, mtab, dt, clamp, max_overlap, work):
    np_ = pi.shape[0]
    clampf = 1.0 if clamp else 0.0
    for p in prange(np_):
        i = pi[p]; j = pj[p]
        ri = rad[i]; rj = rad[j]
        dx = pos[j, 0] - pos[i, 0]; dy = pos[j, 1] - pos[i, 1]; dz = pos[j, 2] - pos[i, 2]
        rsum = ri + rj
        d2 = dx * dx + dy * dy + dz * dz
        inv_sum = invm[i] + invm[j]
        touch = (d2 < rsum * rsum) & (inv_sum != 0.0) & (ri * rj != 0.0)
        d = math.sqrt(d2)
        delta = rsum - d
        inv_d = 1.0 / d
        nx = dx * inv_d; ny = dy * inv_d; nz = dz * inv_d
        sx = ri * omg[i, 0] + rj * omg[j, 0]
        sy = ri * omg[i, 1] + rj * omg[j, 1]
        sz = ri * omg[i, 2] + rj * omg[j, 2]
        vrx = vel[i, 0] - vel[j, 0] + sy * nz - sz * ny
        vry = vel[i, 1] - vel[j, 1] + sz * nx - sx * nz
        vrz = vel[i, 2] - vel[j, 2] + sx * ny - sy * nx
        mi = mat[i]; mj = mat[j]
        e_star = mtab[mi, mj, T_ESTAR]; g_star = mtab[mi, mj, T_GSTAR]; damp = mtab[mi, mj, T_DAMP]
        mu_s = mtab[mi, mj, T_MUS]; mur = mtab[mi, mj, T_MUR]
        r_star = ri * rj / rsum
        m_star = 1.0 / inv_sum
        # Hertz-Mindlin, branch-free
        sqrt_rd = math.sqrt(r_star * abs(delta))
        kn = 2.0 * e_star * sqrt_rd
        kt = 8.0 * g_star * sqrt_rd
        fn_el = (2.0 / 3.0) * kn * delta
        vn = vrx * nx + vry * ny + vrz * nz
        fn = fn_el + damp * math.sqrt(kn * m_star) * vn
        fn = 0.0 if (clampf > 0.0) & (fn < 0.0) else fn
        vtx = vrx - vn * nx; vty = vry - vn * ny; vtz = vrz - vn * nz
        shx = sh[0, p]; shy = sh[1, p]; shz = sh[2, p]
        sn = shx * nx + shy * ny + shz * nz
        shx = shx - sn * nx + vtx * dt
        shy = shy - sn * ny + vty * dt
        shz = shz - sn * nz + vtz * dt
        fsx = -kt * shx; fsy = -kt * shy; fsz = -kt * shz
        fs2 = fsx * fsx + fsy * fsy + fsz * fsz
        fmax = mu_s * abs(fn)
        slide = fs2 > fmax * fmax
        scale = fmax / math.sqrt(fs2) if slide else 1.0
        ct = 0.0 if slide else damp * math.sqrt(kt * m_star)
        ftx = fsx * scale - ct * vtx; fty = fsy * scale - ct * vty; ftz = fsz * scale - ct * vtz
        shx *= scale; shy *= scale; shz *= scale
        sh[0, p] = shx if touch else 0.0
        sh[1, p] = shy if touch else 0.0
        sh[2, p] = shz if touch else 0.0
        tx = ny * ftz - nz * fty; ty = nz * ftx - nx * ftz; tz = nx * fty - ny * ftx
        work[0, p] = -fn * nx + ftx if touch else 0.0
        work[1, p] = -fn * ny + fty if touch else 0.0
        work[2, p] = -fn * nz + ftz if touch else 0.0
        work[3, p] = tx if touch else 0.0
        work[4, p] = ty if touch else 0.0
        work[5, p] = tz if touch else 0.0
        work[6, p] = mur * fn_el if touch else 0.0
        work[7, p] = 1.0 if touch else 0.0
        work[8, p] = 1.0 if touch & (delta > max_overlap * min(ri, rj)) else 0.0

@njit(**JIT)
def pair_forces(pi, pj, sh, pos, vel, omg, rad, invm, mat, mtab, dt, clamp, max_overlap, work, frc, trq, rollm, info):
    update_pairs(pi, pj, sh, pos, vel, omg, rad, invm, mat, mtab, dt, clamp, max_overlap, work)
    contacts = 0.0
    for p in range(pi.shape[0]):
        i = pi[p]; j = pj[p]
        contacts += work[7, p]
        if work[8, p] > 0.0 and info[0] == 0:
            info[0] = 3; info[2] = i; info[3] = j
        fx = work[0, p]; fy = work[1, p]; fz = work[2, p]
        frc[i, 0] += fx; frc[i, 1] += fy; frc[i, 2] += fz
        frc[j, 0] -= fx; frc[j, 1] -= fy; frc[j, 2] -= fz
        ri = rad[i]; rj = rad[j]
        tx = work[3, p]; ty = work[4, p]; tz = work[5, p]
        trq[i, 0] += ri * tx; trq[i, 1] += ri * ty; trq[i, 2] += ri * tz
        trq[j, 0] += rj * tx; trq[j, 1] += rj * ty; trq[j, 2] += rj * tz
        rollm[i] += work[6, p] * ri
        rollm[j] += work[6, p] * rj
    return int(contacts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=20230617)
    args = ap.parse_args(argv)
    numba.set_num_threads(1)
    s = bonded_block(args.seed)
    s.set_wall_active("mould", False)
    s.run(duration=1e-3)
    empty = np.zeros(0, np.int64)
    csh0 = s._csh.copy()

    def production(pi, pj, psh):
        s._csh[:] = csh0   # the wall springs advance on every call: start each from the same state
        return compute_forces(
            s._pos, s._vel, s._omg, s._frc, s._trq, s._rollm, s._rad, s._invm, s._mat, s._gravity, s._mtab,
            pi, pj, psh, 0, s._bi, s._bj, s._bstate, s._bintact, s._bwork, s._bparams, s._invI,
            s._wkind, s._wgeom, s._wmat, s._wvel, s._wdisp, s._wactive, s._wowner, s._wref, s._cp, s._ck,
            s._csh, s._wforce, s._wtorque, s.dt, False, 5.0, s._info)

    psh0 = s._psh.copy()
    psh_a = psh0.copy()
    contacts_a, _ = production(s._pi, s._pj, psh_a)
    f_a, t_a, r_a = s._frc.copy(), s._trq.copy(), s._rollm.copy()
    psh_e = np.zeros((0, 3))
    production(empty, empty, psh_e)                      # gravity and walls alone
    sh = np.ascontiguousarray(psh0.T)
    work = np.zeros((9, len(s._pi)))
    frc, trq, rollm, info = s._frc.copy(), s._trq.copy(), s._rollm.copy(), np.zeros(5, np.int64)
    pair_args = (s._pi, s._pj, sh, s._pos, s._vel, s._omg, s._rad, s._invm, s._mat, s._mtab, s.dt, False, 5.0)
    contacts_b = pair_forces(*pair_args, work, frc, trq, rollm, info)

    def rel(a, b):
        return float(np.abs(a - b).max() / np.abs(a).max())

    print(f"{s.n} particles, {len(s._pi)} pair-list entries; contacts {contacts_a} vs {contacts_b}; max rel. "
          f"difference forces {rel(f_a, frc):.1e}, torques {rel(t_a, trq):.1e}, rolling {rel(r_a, rollm):.1e}, "
          f"history {rel(psh_a, sh.T):.1e}")

    for _ in range(3):
        a = median_us(lambda: production(s._pi, s._pj, psh0.copy()), 300)
        walls = median_us(lambda: production(empty, empty, psh_e), 300)
        copy = median_us(lambda: psh0.copy(), 300)
        b = median_us(lambda: pair_forces(*pair_args, work, frc, trq, rollm, info), 300)
        print(f"pairs: production {a - walls - copy:.0f} us, two-pass {b:.0f} us "
              f"(pass alone {median_us(lambda: update_pairs(*pair_args, work), 300):.0f} us)")
    fresh = numba.njit(parallel=True, **JIT)(update_pairs.py_func)
    fresh(*pair_args, work)
    asm = list(fresh.inspect_asm().values())[0]
    print("pair pass assembly: " + ", ".join(f"{op} {len(re.findall(op, asm))}"
                                             for op in ("vgatherqpd", "vsqrtpd", "vdivpd")))


if __name__ == "__main__":
    main()
