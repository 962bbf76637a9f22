"""Tangential law: Mindlin no-slip spring with history and Coulomb limit (EDEM
"Hertz-Mindlin (no slip)"; LIGGGHTS ``tangential_model_history``).

The spring displacement ξ carried since the contact began is re-projected onto the
current tangent plane every step and advanced by v_t dt. F_t = −S_t ξ − c_t v_t with
c_t = damp √(S_t m*), capped at μ_s |F_n|; when the cap is hit the spring is truncated to
the cap and damping is dropped for that step (LIGGGHTS logic).
"""

from __future__ import annotations

import math

from numba import njit

from ..settings import JIT

#: material-pair table columns this law reads (``damp`` and S_t come from the normal law)
COLUMNS = (("mu_s", "static (sliding) friction coefficient [-]"),)


def pair_columns(a, b, interaction):
    """This law's table entries for a material pair (``interaction.static_friction``)."""
    return {"mu_s": interaction.static_friction}


@njit(inline="always", **JIT, cache=False)
def tangential_history(nx, ny, nz, vrx, vry, vrz, vn, shx, shy, shz, kt, damp, m_star,
                       mu_s, fn, dt):
    """Tangential force of one contact and its updated spring.

    Parameters
    ----------
    nx, ny, nz : float
        Unit normal from *i* towards *j* [-].
    vrx, vry, vrz : float
        Contact-point velocity of *i* relative to *j* [m/s].
    vn : float
        Its normal component [m/s].
    shx, shy, shz : float
        Spring displacement from the previous step [m].
    kt : float
        Tangential stiffness S_t at this overlap [N/m] (from the normal law).
    damp : float
        ``-2 sqrt(5/6) beta`` [-].
    m_star : float
        Effective mass [kg].
    mu_s : float
        Static friction coefficient [-].
    fn : float
        Total normal force magnitude [N] (the Coulomb limit is μ_s |fn|).
    dt : float
        Time step [s].

    Returns
    -------
    tuple
        ``(ftx, fty, ftz, shx, shy, shz)``: tangential force on *i* [N] and the updated
        spring displacement [m].
    """
    # same expressions, same order as the former single function (fastmath contraction)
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
    return ftx, fty, ftz, shx, shy, shz


#: the law under the name the seam calls it by (contact.LAWS)
law = tangential_history
