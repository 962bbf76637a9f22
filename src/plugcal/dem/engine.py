"""The compiled time loop: velocity-Verlet over contacts, bonds and walls.

:func:`advance` runs ``n_steps`` steps entirely in compiled code and returns to Python
only at an output interval (or on a failure). One step is

1. half kick (v, ω) with the forces of the previous step, then drift (x);
2. walls move by their current velocity;
3. rebuild the neighbour and wall-candidate lists if anything moved more than the skin
   allows (history carried over);
4. forces (:func:`compute_forces`): gravity, the contact model (:mod:`plugcal.dem.contact`:
   Hertz–Mindlin, the normal, tangential and rolling laws composed by one helper that the
   pair and the wall loops share) for every overlapping pair (bonded or not: EDEM adds
   the base model to the bond), the bonds, the walls;
5. second half kick (done in the next step's sweep over the particles, together with
   its first half kick; after the last step of a call, on its own).

Rolling friction (EDEM "standard": a constant torque −μ_r F_n R_i ω̂_i per contact,
acting against each body's *own* spin) is accumulated as a scalar magnitude per body and
applied in the kicks so that it can reduce |ω| at most to zero within a step: the literal
model reverses the spin every step and a pack never comes to rest.

Stability monitor. The Rayleigh time bounds the step for a contact at small overlap, but
Hertz stiffness grows with the overlap (S ∝ √δ): under a cone pressing soft particles by
up to two thirds of a radius a contact's own frequency rises well above what the Rayleigh
time assumes, and a step chosen from it at the start of a run can become locally unstable
late in the run (``docs/puncture.md``, "Why the earlier rule failed"). Every force evaluation
therefore takes, for each touching pair and particle–wall contact, the larger of its two
two-body frequencies, ω² = S_n (1/m_i + 1/m_j) (normal) and
ω² = S_t (1/m_i + 1/m_j + R_i²/I_i + R_j²/I_j) (tangential with the spins, 2.5× the normal
one for solid spheres), and the step compares ω·dt with ``max_stability`` (a lone undamped
contact is stable below 2; with several contacts per particle and damping the measured
onset was 1.0–1.1). The largest ω·dt of a call is kept in ``stab[0]``.

Failure codes returned in ``info[0]``: 0 ok, 1 NaN, 2 particle left the domain,
3 particle–particle overlap above the limit, 4 particle–wall overlap above the limit,
5 / 6 a particle–particle / particle–wall contact above the stability limit.
``info[1]`` is the step (within the call), ``info[2]``/``info[3]`` the particle(s) or wall;
``info[4]`` counts particles removed for leaving the domain when ``remove_lost`` is set
(EDEM's behaviour; otherwise leaving the domain is a failure).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .bond import bond_forces, compact_bonds
from .contact import contact_force
from .neighbours import half_pairs, merge_history, wall_candidates
from .settings import CACHE, JIT
from .walls import wall_contact_of

OK, NAN, LEFT_DOMAIN, PAIR_OVERLAP, WALL_OVERLAP, PAIR_UNSTABLE, WALL_UNSTABLE = range(7)

@njit(cache=CACHE, **JIT)
def compute_forces(pos, vel, omg, frc, trq, rollm, rad, invm, mat, gravity, mtab,
                   pi, pj, psh, nbonds, bi, bj, bstate, bintact, bwork, bparams, invI,
                   wkind, wgeom, wmat, wvel, wdisp, wactive, wowner, wref,
                   cp, ck, csh, wforce, wtorque, dt, clamp_normal, max_overlap, max_stability,
                   info):
    """Evaluate all forces and torques at the current state.

    Gravity, then the contact model (:func:`plugcal.dem.contact.contact_force`) for every
    touching pair (:func:`pair_forces`: bonded or not, EDEM adds the base model to the
    bond), the bonds (:func:`plugcal.dem.bond.bond_forces`) and the walls
    (:func:`wall_forces`), in this order (the order of the sums is part of the results).
    ``mtab`` is the material-pair table (:func:`plugcal.dem.contact.pair_table`).

    Returns
    -------
    tuple
        ``(contacts, broken, w2)``: number of overlapping particle pairs, of bonds that
        broke in this evaluation, and the largest two-body contact frequency squared
        [rad²/s²] (see the module notes; a contact above ``max_stability``/dt sets
        ``info``; ``max_stability`` ≤ 0 switches the check off).
    """
    lim2 = (max_stability / dt) ** 2 if max_stability > 0.0 else math.inf
    n = pos.shape[0]
    for i in range(n):
        rollm[i] = 0.0
        trq[i, 0] = 0.0
        trq[i, 1] = 0.0
        trq[i, 2] = 0.0
        if invm[i] > 0.0:
            m = 1.0 / invm[i]
            frc[i, 0] = m * gravity[0]
            frc[i, 1] = m * gravity[1]
            frc[i, 2] = m * gravity[2]
        else:
            frc[i, 0] = 0.0
            frc[i, 1] = 0.0
            frc[i, 2] = 0.0
    contacts, w2max = pair_forces(pos, vel, omg, frc, trq, rollm, rad, invm, invI, mat, mtab,
                                  pi, pj, psh, dt, clamp_normal, max_overlap, lim2, info)
    broken = 0
    if nbonds > 0:
        broken = bond_forces(nbonds, bi, bj, bstate, bintact, bparams, pos, vel, omg, rad,
                             invm, invI, frc, trq, dt, bwork)
    # the pairs' largest ω² goes on into the walls' running maximum, as in one sweep
    w2max = wall_forces(pos, vel, omg, frc, trq, rollm, rad, invm, invI, mat, mtab, wkind,
                        wgeom, wmat, wvel, wdisp, wactive, wowner, wref, cp, ck, csh, wforce,
                        wtorque, dt, clamp_normal, max_overlap, lim2, w2max, info)
    return contacts, broken, w2max


@njit(cache=CACHE, **JIT)
def pair_forces(pos, vel, omg, frc, trq, rollm, rad, invm, invI, mat, mtab, pi, pj, psh, dt,
                clamp_normal, max_overlap, lim2, info):
    """Add the contact forces of the particle pairs of the half list ``pi``, ``pj``.

    ``psh`` holds each pair's tangential spring [m] (zeroed for a pair apart). ``lim2``
    is the stability monitor's limit on ω² [rad²/s²] (``inf``: off). Rows of ``frc``
    [N], ``trq`` [N m] and ``rollm`` (rolling-torque magnitude [N m]) are added to.

    Returns
    -------
    tuple
        ``(contacts, w2max)``: overlapping pairs and their largest ω² [rad²/s²].
    """
    w2max = 0.0
    contacts = 0
    for p in range(pi.shape[0]):
        i = pi[p]
        j = pj[p]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        dz = pos[j, 2] - pos[i, 2]
        rsum = rad[i] + rad[j]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 >= rsum * rsum:
            psh[p, 0] = 0.0
            psh[p, 1] = 0.0
            psh[p, 2] = 0.0
            continue
        inv_sum = invm[i] + invm[j]
        if inv_sum == 0.0 or rad[i] == 0.0 or rad[j] == 0.0:
            continue
        d = math.sqrt(d2)
        delta = rsum - d
        if delta > max_overlap * min(rad[i], rad[j]) and info[0] == OK:
            info[0] = PAIR_OVERLAP
            info[2] = i
            info[3] = j
        contacts += 1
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
        fx, fy, fz, tx, ty, tz, roll, shx, shy, shz, kn, kt = contact_force(
            mtab[mat[i], mat[j]], delta, nx, ny, nz, vrx, vry, vrz, psh[p, 0], psh[p, 1],
            psh[p, 2], ri * rj / rsum, 1.0 / inv_sum, dt, clamp_normal)
        w2 = max(kn * inv_sum, kt * (inv_sum + ri * ri * invI[i] + rj * rj * invI[j]))
        w2max = max(w2max, w2)
        if w2 > lim2 and info[0] == OK:
            info[0] = PAIR_UNSTABLE
            info[2] = i
            info[3] = j
        psh[p, 0] = shx
        psh[p, 1] = shy
        psh[p, 2] = shz
        frc[i, 0] += fx
        frc[i, 1] += fy
        frc[i, 2] += fz
        frc[j, 0] -= fx
        frc[j, 1] -= fy
        frc[j, 2] -= fz
        # contact point at +ri n from i, -rj n from j: the same sense of n x F_t for both
        trq[i, 0] += ri * tx
        trq[i, 1] += ri * ty
        trq[i, 2] += ri * tz
        trq[j, 0] += rj * tx
        trq[j, 1] += rj * ty
        trq[j, 2] += rj * tz
        if roll != 0.0:
            rollm[i] += roll * ri
            rollm[j] += roll * rj
    return contacts, w2max


@njit(cache=CACHE, **JIT)
def wall_forces(pos, vel, omg, frc, trq, rollm, rad, invm, invI, mat, mtab, wkind, wgeom, wmat,
                wvel, wdisp, wactive, wowner, wref, cp, ck, csh, wforce, wtorque, dt,
                clamp_normal, max_overlap, lim2, w2max, info):
    """Add the contact forces of the particle–wall candidates ``cp``, ``ck``.

    A wall is rigid and infinitely heavy: R* = R_i, m* = m_i. ``csh`` holds each
    candidate's tangential spring [m]. ``wforce`` [N] and ``wtorque`` [N m] (about each
    wall's reference point) are set to the particles' reaction on each wall; the rest as
    :func:`pair_forces`; ``w2max`` is the running maximum of ω² so far [rad²/s²].

    Returns
    -------
    float
        ``w2max`` raised to the largest ω² of the wall contacts [rad²/s²].
    """
    for w in range(wforce.shape[0]):
        for a in range(3):
            wforce[w, a] = 0.0
            wtorque[w, a] = 0.0
    for c in range(cp.shape[0]):
        i = cp[c]
        k = ck[c]
        if not wactive[k] or invm[i] == 0.0:
            csh[c, 0] = 0.0
            csh[c, 1] = 0.0
            csh[c, 2] = 0.0
            continue
        ri = rad[i]
        delta, nx, ny, nz, qx, qy, qz = wall_contact_of(
            wkind[k], wgeom[k, 0], wgeom[k, 1], wgeom[k, 2], wgeom[k, 3], wgeom[k, 4],
            wgeom[k, 5], wgeom[k, 6], wgeom[k, 7], wgeom[k, 8], wdisp[k, 0], wdisp[k, 1],
            wdisp[k, 2], pos[i, 0], pos[i, 1], pos[i, 2], ri)
        if delta <= 0.0:
            csh[c, 0] = 0.0
            csh[c, 1] = 0.0
            csh[c, 2] = 0.0
            continue
        if delta > max_overlap * ri and info[0] == OK:
            info[0] = WALL_OVERLAP
            info[2] = i
            info[3] = k
        vrx = vel[i, 0] - wvel[k, 0] + ri * (omg[i, 1] * nz - omg[i, 2] * ny)
        vry = vel[i, 1] - wvel[k, 1] + ri * (omg[i, 2] * nx - omg[i, 0] * nz)
        vrz = vel[i, 2] - wvel[k, 2] + ri * (omg[i, 0] * ny - omg[i, 1] * nx)
        fx, fy, fz, tx, ty, tz, roll, shx, shy, shz, kn, kt = contact_force(
            mtab[mat[i], wmat[k]], delta, nx, ny, nz, vrx, vry, vrz, csh[c, 0], csh[c, 1],
            csh[c, 2], ri, 1.0 / invm[i], dt, clamp_normal)
        w2 = max(kn * invm[i], kt * (invm[i] + ri * ri * invI[i]))
        w2max = max(w2max, w2)
        if w2 > lim2 and info[0] == OK:
            info[0] = WALL_UNSTABLE
            info[2] = i
            info[3] = k
        csh[c, 0] = shx
        csh[c, 1] = shy
        csh[c, 2] = shz
        frc[i, 0] += fx
        frc[i, 1] += fy
        frc[i, 2] += fz
        trq[i, 0] += ri * tx
        trq[i, 1] += ri * ty
        trq[i, 2] += ri * tz
        if roll != 0.0:
            rollm[i] += roll * ri
        # reaction on the wall, and its moment about the wall's reference point
        w = wowner[k]
        wforce[w, 0] -= fx
        wforce[w, 1] -= fy
        wforce[w, 2] -= fz
        lx = qx - (wref[w, 0] + wdisp[k, 0])
        ly = qy - (wref[w, 1] + wdisp[k, 1])
        lz = qz - (wref[w, 2] + wdisp[k, 2])
        wtorque[w, 0] -= ly * fz - lz * fy
        wtorque[w, 1] -= lz * fx - lx * fz
        wtorque[w, 2] -= lx * fy - ly * fx
    return w2max


@njit(inline="always", **JIT, cache=False)
def _kicked(h, im, ii, rm, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz):
    """One particle's half kick by time ``h`` [s], with the rolling-torque clamp.

    Takes and returns scalars only: an inlined helper that takes arrays keeps numba's
    reference counting of them, two atomic NRT calls per array per particle per kick
    (12 % of a bonded step's ``perf`` samples, ``benchmarks/perf_map.py``).

    Returns
    -------
    tuple
        ``(vx, vy, vz, wx, wy, wz)`` after the kick [m/s, rad/s].
    """
    vx += h * fx * im
    vy += h * fy * im
    vz += h * fz * im
    wx += h * tx * ii
    wy += h * ty * ii
    wz += h * tz * ii
    if rm > 0.0:
        w = math.sqrt(wx ** 2 + wy ** 2 + wz ** 2)
        if w > 0.0:
            dw = h * rm * ii
            f = 0.0 if dw >= w else (w - dw) / w
            wx *= f
            wy *= f
            wz *= f
    return vx, vy, vz, wx, wy, wz


@njit(inline="always", **JIT, cache=False)
def _kick(i, h, vel, omg, frc, trq, rollm, invm, invI):
    """Half kick of particle i by time h (see :func:`_kicked`)."""
    (vel[i, 0], vel[i, 1], vel[i, 2], omg[i, 0], omg[i, 1], omg[i, 2]) = _kicked(
        h, invm[i], invI[i], rollm[i], vel[i, 0], vel[i, 1], vel[i, 2],
        omg[i, 0], omg[i, 1], omg[i, 2], frc[i, 0], frc[i, 1], frc[i, 2],
        trq[i, 0], trq[i, 1], trq[i, 2])


@njit(cache=CACHE, **JIT)
def advance(n_steps, dt, gravity, pos, vel, omg, frc, trq, rollm, rad, invm, invI, mat,
            mtab, pi, pj, psh, xref, skin, lo, hi,
            nbonds, bi, bj, bstate, bintact, bond_id, bwork, bparams,
            wkind, wgeom, wmat, wvel, wdisp, wactive, wowner, wref, wdisp_ref,
            cp, ck, csh, wforce, wtorque, wforce_sum, clamp_normal, max_overlap, max_stability,
            remove_lost, stab, info):
    """Advance the system by up to ``n_steps`` velocity-Verlet steps.

    ``frc``/``trq``/``rollm`` must hold the forces of the current state on entry (call
    :func:`compute_forces` once before the first call). ``wforce_sum`` accumulates the
    wall reaction forces of every step (for interval means). Lists that a rebuild
    replaces are returned. At each rebuild the bonds broken since the previous one are
    moved behind the first ``nbonds`` columns (:func:`~plugcal.dem.bond.compact_bonds`);
    the number of columns still in use is returned. ``stab[0]`` is raised to the largest
    contact ω·dt of the steps taken (:func:`compute_forces`).

    Returns
    -------
    tuple
        ``(steps_done, contacts, broken, rebuilds, nbonds, pi, pj, psh, cp, ck, csh)``.
    """
    n = pos.shape[0]
    h = 0.5 * dt
    contacts = 0
    broken = 0
    rebuilds = 0
    steps = 0
    for step in range(n_steps):
        # --- the previous step's second half kick and this step's first, drift, NaN /
        # domain checks, the two largest displacements. The two kicks are the same
        # arithmetic as in separate sweeps over the particles (each particle's own), one
        # sweep fewer per step; the last step's second kick follows the loop.
        d1sq = 0.0
        d2sq = 0.0
        for i in range(n):
            if invm[i] == 0.0:
                continue
            if step > 0:
                _kick(i, h, vel, omg, frc, trq, rollm, invm, invI)
            _kick(i, h, vel, omg, frc, trq, rollm, invm, invI)
            pos[i, 0] += dt * vel[i, 0]
            pos[i, 1] += dt * vel[i, 1]
            pos[i, 2] += dt * vel[i, 2]
            x = pos[i, 0]
            y = pos[i, 1]
            z = pos[i, 2]
            if not (x == x and y == y and z == z):
                if info[0] == OK:
                    info[0] = NAN
                    info[1] = step
                    info[2] = i
                continue
            if x < lo[0] or x > hi[0] or y < lo[1] or y > hi[1] or z < lo[2] or z > hi[2]:
                if remove_lost:
                    # EDEM deletes particles that leave the domain: park it in the corner,
                    # frozen, with zero radius (no contacts; its bonds break)
                    pos[i, 0] = lo[0]
                    pos[i, 1] = lo[1]
                    pos[i, 2] = lo[2]
                    xref[i, 0] = lo[0]
                    xref[i, 1] = lo[1]
                    xref[i, 2] = lo[2]
                    for a in range(3):
                        vel[i, a] = 0.0
                        omg[i, a] = 0.0
                    invm[i] = 0.0
                    invI[i] = 0.0
                    rad[i] = 0.0
                    info[4] += 1
                    continue
                if info[0] == OK:
                    info[0] = LEFT_DOMAIN
                    info[1] = step
                    info[2] = i
            ddx = x - xref[i, 0]
            ddy = y - xref[i, 1]
            ddz = z - xref[i, 2]
            d2 = ddx * ddx + ddy * ddy + ddz * ddz
            if d2 > d2sq:
                if d2 > d1sq:
                    d2sq = d1sq
                    d1sq = d2
                else:
                    d2sq = d2
        if info[0] != OK:
            # stopped between a drift and its forces: the state of the failed step, as
            # the step left it (no second kick to add)
            return steps, contacts, broken, rebuilds, nbonds, pi, pj, psh, cp, ck, csh
        # --- walls move
        wmax2 = 0.0
        for k in range(wkind.shape[0]):
            for a in range(3):
                wdisp[k, a] += dt * wvel[k, a]
            ddx = wdisp[k, 0] - wdisp_ref[k, 0]
            ddy = wdisp[k, 1] - wdisp_ref[k, 1]
            ddz = wdisp[k, 2] - wdisp_ref[k, 2]
            wmax2 = max(wmax2, ddx * ddx + ddy * ddy + ddz * ddz)
        # --- rebuild lists when a gap of one skin could have closed unseen: a pair left
        # out of the list was at least a skin apart, so it can touch only once the two
        # bodies together have moved a skin; the two particles (or the particle and the
        # wall) that moved most bound every pair's sum
        if math.sqrt(d1sq) + max(math.sqrt(d2sq), math.sqrt(wmax2)) > skin:
            npi, npj = half_pairs(pos, rad, skin, lo, hi)
            psh = merge_history(pi, pj, psh, npi, npj)
            pi = npi
            pj = npj
            ncp, nck = wall_candidates(pos, rad, skin, wkind, wgeom, wdisp, wactive)
            csh = merge_history(cp, ck, csh, ncp, nck)
            cp = ncp
            ck = nck
            for i in range(n):
                xref[i, 0] = pos[i, 0]
                xref[i, 1] = pos[i, 1]
                xref[i, 2] = pos[i, 2]
            for k in range(wkind.shape[0]):
                for a in range(3):
                    wdisp_ref[k, a] = wdisp[k, a]
            nbonds = compact_bonds(nbonds, bi, bj, bstate, bintact, bond_id)
            rebuilds += 1
        # --- forces at the new positions (their second half kick: next sweep, or below)
        contacts, nb, w2 = compute_forces(pos, vel, omg, frc, trq, rollm, rad, invm, mat,
                                          gravity, mtab, pi, pj, psh, nbonds, bi, bj, bstate,
                                          bintact, bwork, bparams, invI, wkind, wgeom, wmat,
                                          wvel, wdisp, wactive, wowner, wref, cp, ck, csh,
                                          wforce, wtorque, dt, clamp_normal, max_overlap,
                                          max_stability, info)
        broken += nb
        stab[0] = max(stab[0], math.sqrt(w2) * dt)
        for w in range(wforce.shape[0]):
            for a in range(3):
                wforce_sum[w, a] += wforce[w, a]
        steps += 1
        if info[0] != OK:
            info[1] = step
            break
    if steps > 0:
        for i in range(n):
            if invm[i] == 0.0:
                continue
            _kick(i, h, vel, omg, frc, trq, rollm, invm, invI)
    return steps, contacts, broken, rebuilds, nbonds, pi, pj, psh, cp, ck, csh
