"""EDEM "Hertz-Mindlin with bonding" parallel bond (after Potyondy & Cundall 2004).

Each bond carries a signed normal force ``F_n`` and twisting moment ``M_n`` along the
bond axis, and a shear force ``F_t`` and bending moment ``M_t`` in the tangent plane, all
stored as the load *on particle j* (the reaction acts on *i*). Every step (EDEM text form):

* δF_n = −S_n A v_n δt,   δF_t = −S_t A v_t δt
* δM_n = −S_t J ω_n δt,   δM_t = −S_n (J/2) ω_t δt

with A = πR_B², J = πR_B⁴/2 and the relative velocities of *j* with respect to *i* at the
contact point on the axis. The lever arms are ℓ_i = d R_i/(R_i+R_j), ℓ_j = d R_j/(R_i+R_j)
(not the physical radii), so a rigid rotation of a bonded pair *with a gap* produces no
bond load (objectivity). The tangential history is re-projected onto the current tangent
plane every step.

Breakage (checked after the update, on the undamped loads):

* σ = σ_n + 2|M_t| R_B / J ≥ σ_c  or  τ = |F_t|/A + |M_n| R_B / J ≥ τ_c
* ``normal_stress_mode`` 0 ("signed", default): σ_n = −F_n/A, tension positive, so
  compression relieves the normal criterion (EDEM's sign, LAMMPS BPM, MUSEN);
  mode 1 ("absolute"): σ_n = |F_n|/A (LIGGGHTS-INL);
  mode 2 ("legacy_api", the EDEM 2.5 API bonded-particle sample): σ = −|F_n|/A +
  2|M_t| R_B / J, broken if |σ| ≥ σ_c (the bending term subtracted from the normal
  magnitude, so a large normal load of either sign breaks the bond); the shear test as above.
* a bond may also carry a separation cutoff (row ``CUT2`` of the state, the squared centre
  distance beyond which it breaks; +inf = none): EDEM evaluates contact models only on
  detected contacts, so with ``lifetime: contact`` a bond stops acting, and is counted
  broken, once its particles' contact spheres separate (d > R_ci + R_cj).

Switches of the legacy EDEM API sample (``params``; defaults = the documented model):

* ``P_MOMENTS`` 1: the bond moments M_n, M_t act on the particles; 0: they are computed
  (they enter the breakage test) but not applied, as in the legacy sample;
* ``P_CONTACT_VELOCITY`` 1: the shear rate is the relative velocity at the contact
  point (with the spin terms); 0: the relative velocity of the centres (legacy sample);
* ``P_CUTOFF`` 1: the bonds carry separation cutoffs (row ``CUT2`` is read).

The switches cost nothing on the documented model: :func:`update_bonds` runs it (with or
without cutoffs) by loops compiled with the switches as constants, and every other
combination by a loop that computes each switched term and selects (module notes below).

Optional viscous bond damping (EDEM has none; default 0): a force/moment −2ζ√(m* K) v
added to the *output* only, never to the stored elastic loads.

Implementation: two passes, so that the arithmetic runs four (AVX2) or eight (AVX-512,
see ``settings``) bonds at a time.

1. :func:`update_bonds` is a ``prange`` loop in which every bond reads its particles'
   kinematics and writes only its own slots (its history and its loads, in the scratch
   array ``work``). Numba outlines a ``prange`` body with its array arguments marked
   non-aliasing, which is what lets LLVM vectorise it (gathers, packed square roots);
   the same loop in an ordinary ``@njit`` function stays scalar because LLVM cannot
   bound the indirectly indexed reads against the stores. The body is branch-free
   (breakage is a select) and the arrays are structure-of-arrays
   (``state[k, b]``, ``work[k, b]``): both are needed for the vectoriser. With
   ``numba.set_num_threads(n)`` the pass runs on n threads. The loop body is one inlined
   helper, :func:`_update_bond`, which :func:`update_bonds` runs in one of three loops:
   the documented model with its switches as literals (LLVM folds the switched-off
   terms and the cutoff's load and compare away), the same with the cutoff, or every
   switch read at run time (on the default model that loop took 1.15x the time of the
   first, ``docs/benchmarks.md``).
2. :func:`bond_forces` then adds the loads to the particles in one serial sweep (no
   write races; bonds sorted by *i*, so the reaction on *i* is summed in registers).

Both passes visit only the first ``nbonds`` columns. A broken bond costs as much as an
intact one there (branch-free), so :func:`compact_bonds`, called at every neighbour-list
rebuild, moves the bonds broken since the last rebuild behind the intact ones: after a
block fails, the bond pass shrinks with it instead of sweeping dead bonds to the end of
the stroke.

Every bond is computed by the same arithmetic whatever the thread count and vector
width; the scalar remainder of a loop is compiled with the same contractions, and the
loads at 256 and 512 bits have agreed bit for bit in every test and run so far
(``tests/dem/test_dem_vector_width.py``). Runs are bitwise reproducible for the same
inputs, thread count and vector width.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .settings import CACHE, JIT

# rows of the bond state array state[k, b]: the elastic loads carried between steps, then
# the squared separation cutoff [m^2] (+inf: the bond lives until its stresses break it)
FN, FTX, FTY, FTZ, MN, MTX, MTY, MTZ, CUT2 = range(9)
BOND_LOAD_ROWS = 8
BOND_STATE_WIDTH = 9
# rows of the per-step scratch array work[k, b]: force on j, moment on j, moment on i
# (the force on i is minus the force on j) and 1.0 if the bond broke in this step
W_FX, W_FY, W_FZ, W_MJX, W_MJY, W_MJZ, W_MIX, W_MIY, W_MIZ, W_BROKE = range(10)
BOND_WORK_WIDTH = 10

# layout of the bond parameter vector
(P_KN, P_KT, P_KTW, P_KB, P_AREA, P_POLAR, P_RB, P_SIGC, P_TAUC, P_MODE,
 P_ZETA, P_MOMENTS, P_CONTACT_VELOCITY, P_CUTOFF) = range(14)
BOND_PARAM_WIDTH = 14


def bond_parameters(normal_stiffness, tangential_stiffness, radius, critical_normal_stress,
                    critical_tangential_stress, normal_stress_mode=0, damping_ratio=0.0,
                    apply_moments=True, contact_point_velocity=True, separation_cutoff=False):
    """Flatten bond inputs into the parameter vector the kernel reads.

    Parameters
    ----------
    normal_stiffness, tangential_stiffness : float
        S_n, S_t per unit area [N/m³].
    radius : float
        Bonded-disk radius R_B [m] (absolute, EDEM legacy model).
    critical_normal_stress, critical_tangential_stress : float
        σ_c, τ_c [Pa].
    normal_stress_mode : int
        0 = signed (tension positive), 1 = absolute value, 2 = legacy API sample.
    damping_ratio : float
        Viscous bond damping ratio ζ [-] (0 = EDEM).
    apply_moments : bool
        Whether the bond moments act on the particles (module notes).
    contact_point_velocity : bool
        Shear rate at the contact point (True) or from the centre velocities (False).
    separation_cutoff : bool
        Whether the bonds carry separation cutoffs (row ``CUT2`` of :func:`bond_arrays`).
        With False and the documented model (the other switches at their defaults, no
        damping) the kernel does not read that row, so a finite cutoff there is ignored.

    Returns
    -------
    numpy.ndarray
        Float64 vector indexed by the ``P_*`` constants.
    """
    area = math.pi * radius**2
    polar = 0.5 * math.pi * radius**4
    p = np.zeros(BOND_PARAM_WIDTH)
    p[P_KN] = normal_stiffness * area
    p[P_KT] = tangential_stiffness * area
    p[P_KTW] = tangential_stiffness * polar
    p[P_KB] = normal_stiffness * polar / 2.0
    p[P_AREA] = area
    p[P_POLAR] = polar
    p[P_RB] = radius
    p[P_SIGC] = critical_normal_stress
    p[P_TAUC] = critical_tangential_stress
    p[P_MODE] = normal_stress_mode
    p[P_ZETA] = damping_ratio
    p[P_MOMENTS] = 1.0 if apply_moments else 0.0
    p[P_CONTACT_VELOCITY] = 1.0 if contact_point_velocity else 0.0
    p[P_CUTOFF] = 1.0 if separation_cutoff else 0.0
    return p


def bond_arrays(nbonds, cutoff2=None):
    """``(state, work)`` arrays for ``nbonds`` new bonds (layouts: ``BOND_*_WIDTH``).

    The loads are zero; row ``CUT2`` holds ``cutoff2`` (the squared separation cutoffs
    [m²], scalar or one per bond), by default +inf (no separation cutoff).
    """
    state = np.zeros((BOND_STATE_WIDTH, nbonds))
    state[CUT2] = math.inf if cutoff2 is None else cutoff2
    return state, np.zeros((BOND_WORK_WIDTH, nbonds))


@njit(inline="always", **JIT, cache=False)
def _update_bond(b, bi, bj, state, alive, pos, vel, omg, rad, invm, invI, dt, work, consts,
                 switches):
    """The step of bond ``b`` (the body of :func:`update_bonds`' loops).

    ``consts`` = (kn, kt, ktw, kb, area, polar, rb, sigc, tauc) from the parameter vector;
    ``switches`` = (absolute, legacy, moments, cpv, cutoff, zeta): ``absolute`` 1.0 for
    the absolute normal stress (0.0 signed), flags for the legacy-API breakage test, the
    moments applied, the contact-point shear velocity and the separation cutoff (row
    ``CUT2`` read), and the damping ratio. A loop that passes literal switches gets them
    folded into its code (numba inlines this helper into the loop before LLVM compiles
    it): the terms and selects of the switches that are off are not computed at all.
    """
    kn, kt, ktw, kb, area, polar, rb, sigc, tauc = consts
    absolute, legacy, moments, cpv, cutoff, zeta = switches
    i = bi[b]
    j = bj[b]
    ri = rad[i]
    rj = rad[j]
    dx = pos[j, 0] - pos[i, 0]
    dy = pos[j, 1] - pos[i, 1]
    dz = pos[j, 2] - pos[i, 2]
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    inv_d = 1.0 / d
    nx = dx * inv_d
    ny = dy * inv_d
    nz = dz * inv_d
    li = d * ri / (ri + rj)
    lj = d - li
    oix = omg[i, 0]
    oiy = omg[i, 1]
    oiz = omg[i, 2]
    ojx = omg[j, 0]
    ojy = omg[j, 1]
    ojz = omg[j, 2]
    dvx = vel[j, 0] - vel[i, 0]
    dvy = vel[j, 1] - vel[i, 1]
    dvz = vel[j, 2] - vel[i, 2]
    # contact-point velocity of j relative to i: (vj - lj wj x n) - (vi + li wi x n),
    # or the centres' relative velocity (legacy API sample); a select keeps it exact
    cx = dvx - lj * (ojy * nz - ojz * ny) - li * (oiy * nz - oiz * ny)
    cy = dvy - lj * (ojz * nx - ojx * nz) - li * (oiz * nx - oix * nz)
    cz = dvz - lj * (ojx * ny - ojy * nx) - li * (oix * ny - oiy * nx)
    vrx = cx if cpv else dvx
    vry = cy if cpv else dvy
    vrz = cz if cpv else dvz
    vn = vrx * nx + vry * ny + vrz * nz
    vtx = vrx - vn * nx
    vty = vry - vn * ny
    vtz = vrz - vn * nz
    wrx = ojx - oix
    wry = ojy - oiy
    wrz = ojz - oiz
    wn = wrx * nx + wry * ny + wrz * nz
    wtx = wrx - wn * nx
    wty = wry - wn * ny
    wtz = wrz - wn * nz
    # re-align the stored tangential loads with the new axis (projection onto the
    # tangent plane, as LIGGGHTS-INL/PFM do; the magnitude lost is second order in the
    # axis rotation per step), then increment
    ftx = state[FTX, b]
    fty = state[FTY, b]
    ftz = state[FTZ, b]
    s = ftx * nx + fty * ny + ftz * nz
    ftx -= s * nx
    fty -= s * ny
    ftz -= s * nz
    mtx = state[MTX, b]
    mty = state[MTY, b]
    mtz = state[MTZ, b]
    s = mtx * nx + mty * ny + mtz * nz
    mtx -= s * nx
    mty -= s * ny
    mtz -= s * nz
    # Normal increment on the time-centred axis. Positions are at the step end and
    # velocities at mid-step (velocity Verlet), so projecting v_j - v_i on the
    # end-of-step axis n adds a spurious stretch rate ~ d Omega^2 dt / 2 whenever
    # the bond axis rotates: a freely spinning pair drifted into tension while its
    # length shrank (first-order error, tests/dem/test_dem_bonds.py::
    # test_spinning_pair_keeps_length). With the mid-step axis
    # r_mid = r - dt/2 (v_j - v_i), d(n+1)^2 - d(n)^2 = 2 dt (v_j - v_i).r_mid, so the
    # increment vanishes exactly when the length does not change. The spin terms are
    # perpendicular to the axis and do not enter the normal rate.
    hx = dx - 0.5 * dt * dvx
    hy = dy - 0.5 * dt * dvy
    hz = dz - 0.5 * dt * dvz
    hm = math.sqrt(hx * hx + hy * hy + hz * hz)
    vn_mid = (dvx * hx + dvy * hy + dvz * hz) / hm
    fn = state[FN, b] - kn * vn_mid * dt
    ftx -= kt * vtx * dt
    fty -= kt * vty * dt
    ftz -= kt * vtz * dt
    mn = state[MN, b] - ktw * wn * dt
    mtx -= kb * wtx * dt
    mty -= kb * wty * dt
    mtz -= kb * wtz * dt
    # breakage on the elastic loads, compared squared to avoid two square roots:
    # sigma = sig_n + 2|Mt| R_B/J >= sigma_c  <=>  |Mt| >= (sigma_c - sig_n) J/(2 R_B)
    # tau = |Ft|/A + |Mn| R_B/J >= tau_c      <=>  |Ft| >= (tau_c - |Mn| R_B/J) A
    # (selects, not branches, so that the loop vectorises; a bond of a particle
    # removed from the domain (radius 0) breaks with it. A NaN fails every
    # comparison, so it is kept and reaches the positions, where the engine reports it.)
    # legacy: sigma = -|Fn|/A + 2|Mt|R_B/J, broken if sigma >= sigma_c (the same test
    # with sig_n = -|Fn|/A) or sigma <= -sigma_c <=> |Mt| <= (|Fn|/A - sigma_c) J/(2 R_B)
    sig_n = (absolute * abs(fn) - (1.0 - absolute) * fn) / area
    sig_n = -abs(fn) / area if legacy else sig_n
    m_allow = (sigc - sig_n) * polar / (2.0 * rb)
    m_low = (abs(fn) / area - sigc) * polar / (2.0 * rb)
    f_allow = (tauc - abs(mn) * rb / polar) * area
    mt2 = mtx * mtx + mty * mty + mtz * mtz
    breaks = ((m_allow <= 0.0) | (mt2 >= m_allow * m_allow)
              | (legacy & (m_low >= 0.0) & (mt2 <= m_low * m_low))
              | (f_allow <= 0.0) | (ftx * ftx + fty * fty + ftz * ftz >= f_allow * f_allow)
              | (ri * rj == 0.0) | (cutoff & (d * d > state[CUT2, b])))
    was = 1.0 * alive[b]
    keep = 0.0 if breaks else was
    alive[b] = np.uint8(keep)
    work[W_BROKE, b] = was - keep
    on = keep > 0.0        # below, a broken bond's loads are selected to exact zeros
    state[FN, b] = fn if on else 0.0
    state[FTX, b] = ftx if on else 0.0
    state[FTY, b] = fty if on else 0.0
    state[FTZ, b] = ftz if on else 0.0
    state[MN, b] = mn if on else 0.0
    state[MTX, b] = mtx if on else 0.0
    state[MTY, b] = mty if on else 0.0
    state[MTZ, b] = mtz if on else 0.0
    if zeta > 0.0:
        # a bond between two fixed particles (1/m* = 0) moves nothing: no damping
        sm = invm[i] + invm[j]
        si = invI[i] + invI[j]
        m_star = 1.0 / sm if sm > 0.0 else 0.0
        i_star = 1.0 / si if si > 0.0 else 0.0
        cn = 2.0 * zeta * math.sqrt(m_star * kn)
        ct = 2.0 * zeta * math.sqrt(m_star * kt)
        cw = 2.0 * zeta * math.sqrt(i_star * ktw)
        cb = 2.0 * zeta * math.sqrt(i_star * kb)
        fn -= cn * vn
        ftx -= ct * vtx
        fty -= ct * vty
        ftz -= ct * vtz
        mn -= cw * wn
        mtx -= cb * wtx
        mty -= cb * wty
        mtz -= cb * wtz
    # load on j (the reaction acts on i); moments plus the moment of the shear force
    # about each centre: on j the contact point is at -lj n, on i at +li n; both give
    # -l (n x Ft)
    nfx = ny * ftz - nz * fty
    nfy = nz * ftx - nx * ftz
    nfz = nx * fty - ny * ftx
    mx = mn * nx + mtx if moments else 0.0
    my = mn * ny + mty if moments else 0.0
    mz = mn * nz + mtz if moments else 0.0
    work[W_FX, b] = fn * nx + ftx if on else 0.0
    work[W_FY, b] = fn * ny + fty if on else 0.0
    work[W_FZ, b] = fn * nz + ftz if on else 0.0
    work[W_MJX, b] = mx - lj * nfx if on else 0.0
    work[W_MJY, b] = my - lj * nfy if on else 0.0
    work[W_MJZ, b] = mz - lj * nfz if on else 0.0
    work[W_MIX, b] = -mx - li * nfx if on else 0.0
    work[W_MIY, b] = -my - li * nfy if on else 0.0
    work[W_MIZ, b] = -mz - li * nfz if on else 0.0


@njit(parallel=True, cache=CACHE, **JIT)
def update_bonds(nbonds, bi, bj, state, alive, params, pos, vel, omg, rad, invm, invI, dt,
                 work):
    """Advance every bond's loads by one step; write each bond's particle loads to ``work``.

    Parameters
    ----------
    nbonds : int
        Number of bonds (columns of ``state`` and ``work`` in use).
    bi, bj : int arrays
        Bonded particles (sorted by ``bi``).
    state : (9, nbonds) float array
        Elastic loads on particle *j* [N, N·m]; updated in place, zeroed when a bond breaks;
        and the squared separation cutoff [m²] (row ``CUT2``).
    alive : (nbonds,) uint8 array
        1 for an intact bond; set to 0 when it breaks (the ``intact`` flags as bytes).
    params : float array
        From :func:`bond_parameters`.
    pos, vel, omg : (N, 3) float arrays
        Positions [m] (end of step), velocities [m/s] and spins [rad/s] (mid-step).
    rad : (N,) float array
        Physical radii [m]; 0 marks a particle removed from the domain.
    invm, invI : (N,) float arrays
        Inverse masses [1/kg] and moments of inertia [1/(kg m²)] (bond damping only).
    dt : float
        Time step [s].
    work : (10, nbonds) float array
        Output, rows ``W_*``: zero loads for a bond that is (or just became) broken.
    """
    # Compile-time specialisation: the documented model without damping (``plain``) is run
    # by a loop with its switches as literals, with or without the separation cutoff;
    # every other combination by one loop that reads them (as selects, so that it still
    # vectorises). The choice is one branch per call, inside compiled code; the three
    # loops compute each bond by the same arithmetic, so that the results do not depend
    # on which one runs (tests/dem/test_dem_bond_kernel.py: every combination against
    # the one-bond reference).
    consts = (params[P_KN], params[P_KT], params[P_KTW], params[P_KB], params[P_AREA],
              params[P_POLAR], params[P_RB], params[P_SIGC], params[P_TAUC])
    moments = params[P_MOMENTS] > 0.5
    cpv = params[P_CONTACT_VELOCITY] > 0.5
    zeta = params[P_ZETA]
    plain = params[P_MODE] < 0.5 and moments and cpv and zeta == 0.0
    if plain and params[P_CUTOFF] < 0.5:
        for b in prange(nbonds):
            _update_bond(b, bi, bj, state, alive, pos, vel, omg, rad, invm, invI, dt, work,
                         consts, (0.0, False, True, True, False, 0.0))
    elif plain:
        for b in prange(nbonds):
            _update_bond(b, bi, bj, state, alive, pos, vel, omg, rad, invm, invI, dt, work,
                         consts, (0.0, False, True, True, True, 0.0))
    else:
        # every switch read at run time; the cutoff row too (+inf where a bond has none)
        switches = (1.0 if params[P_MODE] > 0.5 else 0.0, params[P_MODE] > 1.5, moments, cpv,
                    True, zeta)
        for b in prange(nbonds):
            _update_bond(b, bi, bj, state, alive, pos, vel, omg, rad, invm, invI, dt, work,
                         consts, switches)


@njit(inline="always", **JIT, cache=False)
def _add_load(frc, trq, k, fx, fy, fz, tx, ty, tz):
    frc[k, 0] += fx
    frc[k, 1] += fy
    frc[k, 2] += fz
    trq[k, 0] += tx
    trq[k, 1] += ty
    trq[k, 2] += tz


@njit(cache=CACHE, **JIT)
def bond_forces(nbonds, bi, bj, state, intact, params, pos, vel, omg, rad, invm, invI,
                frc, trq, dt, work):
    """Update every intact bond by one step and add its loads to ``frc``/``trq``.

    Arguments as :func:`update_bonds`, with ``intact`` the boolean flags and
    ``frc``/``trq`` (N, 3) the force [N] and torque [N·m] accumulators.

    Returns
    -------
    int
        Number of bonds that broke during this step.
    """
    if nbonds == 0:
        return 0
    update_bonds(nbonds, bi, bj, state, intact.view(np.uint8), params, pos, vel, omg, rad,
                 invm, invI, dt, work)
    # Broken bonds carry zero loads, so the sweep needs no branch on them. The loads on
    # particle i are summed in registers over its consecutive bonds and stored once.
    broken = 0.0
    cur = bi[0]
    fix = fiy = fiz = tix = tiy = tiz = 0.0
    for b in range(nbonds):
        i = bi[b]
        j = bj[b]
        if i != cur:
            _add_load(frc, trq, cur, fix, fiy, fiz, tix, tiy, tiz)
            cur = i
            fix = fiy = fiz = tix = tiy = tiz = 0.0
        broken += work[W_BROKE, b]
        fx = work[W_FX, b]
        fy = work[W_FY, b]
        fz = work[W_FZ, b]
        _add_load(frc, trq, j, fx, fy, fz, work[W_MJX, b], work[W_MJY, b], work[W_MJZ, b])
        fix -= fx
        fiy -= fy
        fiz -= fz
        tix += work[W_MIX, b]
        tiy += work[W_MIY, b]
        tiz += work[W_MIZ, b]
    _add_load(frc, trq, cur, fix, fiy, fiz, tix, tiy, tiz)
    return int(broken)


@njit(cache=CACHE, **JIT)
def compact_bonds(nbonds, bi, bj, state, intact, bond_id):
    """Move the broken bonds among the first ``nbonds`` behind the intact ones.

    The intact bonds keep their order (so the sweep's sort by ``bi`` is kept) and their
    state; the broken ones follow them with zero state, ``intact`` False. ``bond_id``
    (the formation index of each column) is permuted alongside, so that the network can
    be reported in formation order.

    Parameters
    ----------
    nbonds : int
        Number of columns in use (intact, or broken since the last compaction).
    bi, bj, bond_id : int arrays
        Bonded particles and formation index of every column; permuted in place.
    state : (9, n) float array
        Elastic loads and cutoffs; permuted in place (a broken bond's row is zeroed).
    intact : bool array
        Intact flags; permuted in place.

    Returns
    -------
    int
        Number of intact bonds, now the columns ``0 .. result - 1``.
    """
    nbroken = 0
    for b in range(nbonds):
        if not intact[b]:
            nbroken += 1
    if nbroken == 0:
        return nbonds
    gone_i = np.empty(nbroken, bi.dtype)
    gone_j = np.empty(nbroken, bj.dtype)
    gone_id = np.empty(nbroken, bond_id.dtype)
    w = 0
    k = 0
    for b in range(nbonds):
        if intact[b]:
            if w != b:
                bi[w] = bi[b]
                bj[w] = bj[b]
                bond_id[w] = bond_id[b]
                intact[w] = True
                for r in range(BOND_STATE_WIDTH):
                    state[r, w] = state[r, b]
            w += 1
        else:
            gone_i[k] = bi[b]
            gone_j[k] = bj[b]
            gone_id[k] = bond_id[b]
            k += 1
    for k in range(nbroken):
        b = w + k
        bi[b] = gone_i[k]
        bj[b] = gone_j[k]
        bond_id[b] = gone_id[k]
        intact[b] = False
        for r in range(BOND_LOAD_ROWS):
            state[r, b] = 0.0
        state[CUT2, b] = 0.0
    return w
