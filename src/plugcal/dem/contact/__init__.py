"""The contact model, split as LIGGGHTS splits it: a normal, a tangential and a rolling law.

Each law is an ``inline="always"`` njit function in a module of its own here, with the
material-pair table columns it reads (``COLUMNS``) and how they follow from the two
materials and their interaction (``pair_columns``):

============  ==========================  ===========================================
kind          law (module)                what it computes
============  ==========================  ===========================================
normal        ``normal_hertz``            F_n, its elastic part, S_n and S_t at δ
tangential    ``tangential_history``      F_t with the spring history, Coulomb cap
rolling       ``rolling_cdt``             μ_r F_n,el, the rolling torque per lever arm
============  ==========================  ===========================================

:func:`contact_force` composes them for one contact and is the one place where the
particle–particle and the particle–wall loops of :func:`plugcal.dem.engine.compute_forces`
get their force, torque and rolling resistance (a wall has R → ∞ and m → ∞, so its caller
passes R* = R_i, m* = m_i). It takes and returns scalars only: an inlined helper that took
arrays would keep numba's reference counting of them per contact.

Conventions (all SI): ``n`` is the unit vector from body *i* towards body *j* (or the
wall), so the normal force on *i* is ``-fn * n`` with ``fn > 0`` repulsive; ``vr`` is the
velocity of *i*'s contact point relative to *j*'s (``vr·n > 0``: approach).

Adding a law: a module here with the njit law, its ``COLUMNS`` and ``pair_columns``, put
in :data:`LAWS` under its option name; :func:`contact_force` calls the law of each kind
that :data:`MODEL` names. The laws are bound at compile time (one compiled engine, cached
on disk; a closure or a function argument per law would not be cached by numba), so
choosing a law is one option, ``MODEL``, not a run-time branch in the contact loop.

Bit-identity: the laws hold the expressions of the former single ``hertz_mindlin``
function unchanged and in the same order; with fastmath contraction
(:mod:`plugcal.dem.settings`) any rewrite of an expression changes results in the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..settings import JIT
from . import normal_hertz as _normal_hertz
from . import rolling_cdt as _rolling_cdt
from . import tangential_history as _tangential_history

#: the registered laws of each kind: option name -> module
LAWS = {
    "normal": {"hertz": _normal_hertz},
    "tangential": {"history": _tangential_history},
    "rolling": {"cdt": _rolling_cdt},
}
#: the contact model the engine is compiled with: kind -> option name in :data:`LAWS`
MODEL = {"normal": "hertz", "tangential": "history", "rolling": "cdt"}

_modules = [LAWS[kind][name] for kind, name in MODEL.items()]
# module globals: numba resolves them when it compiles contact_force, and inlines them
normal_law, tangential_law, rolling_law = (mod.law for mod in _modules)

#: one row of the material-pair table: the columns of the model's laws, by name [SI]
PAIR_DTYPE = np.dtype([(name, np.float64) for mod in _modules for name, _ in mod.COLUMNS])


def pair_table(materials, interactions, index):
    """The material-pair table of the compiled contact model.

    Parameters
    ----------
    materials : list of Material
        The scene's materials, in the order of ``index``.
    interactions : list of Interaction
        Pair entries; each fills both ``[a, b]`` and ``[b, a]``.
    index : dict
        Material name -> row.

    Returns
    -------
    tuple
        ``(table, have_pair)``: the (M, M) structured array of :data:`PAIR_DTYPE` and an
        (M, M) bool array of the pairs given.
    """
    m = len(materials)
    table = np.zeros((m, m), PAIR_DTYPE)
    have = np.zeros((m, m), bool)
    for it in interactions:
        a, b = index[it.a], index[it.b]
        for mod in _modules:
            for name, value in mod.pair_columns(materials[a], materials[b], it).items():
                table[name][a, b] = table[name][b, a] = value
        have[a, b] = have[b, a] = True
    return table, have


@njit(inline="always", **JIT, cache=False)
def contact_force(p, delta, nx, ny, nz, vrx, vry, vrz, shx, shy, shz, r_star, m_star, dt,
                  clamp_normal):
    """Force, torque and rolling resistance of one contact on body *i*.

    Parameters
    ----------
    p : record of PAIR_DTYPE
        The material pair's table row.
    delta : float
        Normal overlap [m], > 0.
    nx, ny, nz : float
        Unit normal from *i* towards *j* [-].
    vrx, vry, vrz : float
        Contact-point velocity of *i* relative to *j* [m/s].
    shx, shy, shz : float
        Tangential spring displacement from the previous step [m].
    r_star, m_star : float
        Effective radius [m] and mass [kg].
    dt : float
        Time step [s].
    clamp_normal : bool
        Forbid an attractive total normal force.

    Returns
    -------
    tuple
        ``(fx, fy, fz, tx, ty, tz, roll, shx, shy, shz, kn, kt)``: the force on *i*
        [N] (−``j``'s), n × F_t [N] (the torque on a body whose contact point is at ±R n
        from its centre is R times this, for *i* and *j* alike [N m]), the rolling
        torque per lever arm [N] (0: none), the updated spring [m] and the normal and
        tangential stiffness [N/m] (for the stability monitor).
    """
    vn = vrx * nx + vry * ny + vrz * nz
    fn, fe, kn, kt = normal_law(delta, vn, p.e_star, p.g_star, p.damp, r_star, m_star,
                                clamp_normal)
    ftx, fty, ftz, shx, shy, shz = tangential_law(nx, ny, nz, vrx, vry, vrz, vn, shx, shy, shz,
                                                  kt, p.damp, m_star, p.mu_s, fn, dt)
    roll = rolling_law(p.mu_r, fe)
    fx = -fn * nx + ftx
    fy = -fn * ny + fty
    fz = -fn * nz + ftz
    # torque of the tangential force per lever arm
    tx = ny * ftz - nz * fty
    ty = nz * ftx - nx * ftz
    tz = nx * fty - ny * ftx
    return fx, fy, fz, tx, ty, tz, roll, shx, shy, shz, kn, kt
