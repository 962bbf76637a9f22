"""Hertz–Mindlin (no slip) contact law, as EDEM and LIGGGHTS define it.

One pure function, :func:`hertz_mindlin`, used for particle–particle and particle–wall
contacts alike (a wall has R → ∞ and m → ∞, so the caller passes R* = R_i, m* = m_i).

Conventions (all SI):

* ``n`` is the unit vector from body *i* towards body *j* (or the wall), so the normal
  force on *i* is ``-fn * n`` with ``fn > 0`` repulsive;
* ``vr`` is the velocity of *i*'s contact point relative to *j*'s; ``vr·n > 0`` means
  approach;
* ``shear`` is the tangential spring displacement carried since the contact began; it is
  re-projected onto the current tangent plane every step (LIGGGHTS
  ``tangential_model_history``) and returned updated.

Equations (EDEM "Hertz-Mindlin (no slip)"; LIGGGHTS ``normal_model_hertz``):

* F_n = 4/3 E* √R* δ^{3/2},  S_n = 2 E* √(R* δ),  S_t = 8 G* √(R* δ)
* damping c = −2 √(5/6) β √(S m*),  β = ln e / √(ln² e + π²)  (``damp = −2√(5/6) β``
  is precomputed per material pair)
* tangential: F_t = −S_t ξ − c_t v_t, capped at μ_s |F_n|; when the cap is hit the spring
  is truncated to the cap and damping is dropped for that step (LIGGGHTS logic).
"""

from __future__ import annotations

import math

from numba import njit

from .settings import JIT


@njit(inline="always", **JIT, cache=False)
def hertz_mindlin(delta, nx, ny, nz, vrx, vry, vrz, shx, shy, shz,
                  e_star, g_star, damp, r_star, m_star, mu_s, dt, clamp_normal):
    """Hertz–Mindlin force on body *i* for one contact.

    Parameters
    ----------
    delta : float
        Normal overlap of the physical spheres [m], > 0.
    nx, ny, nz : float
        Unit normal from *i* towards *j* [-].
    vrx, vry, vrz : float
        Contact-point velocity of *i* relative to *j* [m/s].
    shx, shy, shz : float
        Tangential spring displacement from the previous step [m].
    e_star, g_star : float
        Effective Young's and shear moduli [Pa].
    damp : float
        ``-2 sqrt(5/6) beta`` for the pair's coefficient of restitution [-].
    r_star, m_star : float
        Effective radius [m] and mass [kg].
    mu_s : float
        Static friction coefficient [-].
    dt : float
        Time step [s].
    clamp_normal : bool
        If true the total normal force is not allowed to become attractive.

    Returns
    -------
    tuple
        ``(fn, fn_elastic, ftx, fty, ftz, shx, shy, shz, kn, kt)``: total normal force
        magnitude (repulsive positive, acts on *i* along ``-n``) [N], its elastic part [N],
        the tangential force on *i* [N], the updated spring displacement [m] and the
        contact's normal and tangential stiffness S_n, S_t at this overlap [N/m] (for the
        engine's stability monitor).
    """
    sqrt_rd = math.sqrt(r_star * delta)
    kn = 2.0 * e_star * sqrt_rd
    kt = 8.0 * g_star * sqrt_rd
    fn_el = (2.0 / 3.0) * kn * delta           # = 4/3 E* sqrt(R*) delta^1.5
    vn = vrx * nx + vry * ny + vrz * nz
    fn = fn_el + damp * math.sqrt(kn * m_star) * vn
    if clamp_normal and fn < 0.0:
        fn = 0.0
    # tangential relative velocity and history re-projected on the tangent plane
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
    if fs2 > fmax * fmax:
        # gross sliding: truncate the spring to the Coulomb limit, no damping
        scale = fmax / math.sqrt(fs2)
        shx *= scale
        shy *= scale
        shz *= scale
        ftx = fsx * scale
        fty = fsy * scale
        ftz = fsz * scale
    else:
        ct = damp * math.sqrt(kt * m_star)
        ftx = fsx - ct * vtx
        fty = fsy - ct * vty
        ftz = fsz - ct * vtz
    return fn, fn_el, ftx, fty, ftz, shx, shy, shz, kn, kt
