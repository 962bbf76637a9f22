"""Normal law: Hertz with viscous damping (EDEM "Hertz-Mindlin (no slip)"; LIGGGHTS
``normal_model_hertz``).

* F_n = 4/3 E* √R* δ^{3/2},  S_n = 2 E* √(R* δ),  S_t = 8 G* √(R* δ)
* damping c_n = −2 √(5/6) β √(S_n m*),  β = ln e / √(ln² e + π²); the table column
  ``damp`` = −2 √(5/6) β is precomputed per material pair.

As in LIGGGHTS the normal model also provides the tangential stiffness S_t (Mindlin's, at
the same contact radius √(R* δ)): the tangential law takes it as an input.
"""

from __future__ import annotations

import math

from numba import njit

from ..properties import damping_factor, effective_shear, effective_youngs
from ..settings import JIT

#: material-pair table columns this law reads: (name, meaning [unit])
COLUMNS = (("e_star", "effective Young's modulus E* [Pa]"),
           ("g_star", "effective shear modulus G* [Pa]"),
           ("damp", "-2 sqrt(5/6) beta of the pair's coefficient of restitution [-]"))


def pair_columns(a, b, interaction):
    """This law's table entries for the material pair ``a``, ``b``.

    Parameters
    ----------
    a, b : Material
        The two materials (``youngs`` [Pa], ``poisson`` [-]).
    interaction : Interaction
        Their pair entry (``restitution`` [-]).

    Returns
    -------
    dict
        ``COLUMNS`` name -> value.
    """
    return {"e_star": effective_youngs(a.youngs, a.poisson, b.youngs, b.poisson),
            "g_star": effective_shear(a.youngs, a.poisson, b.youngs, b.poisson),
            "damp": damping_factor(interaction.restitution)}


@njit(inline="always", **JIT, cache=False)
def normal_hertz(delta, vn, e_star, g_star, damp, r_star, m_star, clamp_normal):
    """Hertz normal force of one contact.

    Parameters
    ----------
    delta : float
        Normal overlap of the physical spheres [m], > 0.
    vn : float
        Normal approach velocity of *i*'s contact point relative to *j*'s [m/s] (> 0:
        approach).
    e_star, g_star : float
        Effective Young's and shear moduli [Pa].
    damp : float
        ``-2 sqrt(5/6) beta`` [-].
    r_star, m_star : float
        Effective radius [m] and mass [kg].
    clamp_normal : bool
        If true the total normal force is not allowed to become attractive.

    Returns
    -------
    tuple
        ``(fn, fn_el, kn, kt)``: total normal force magnitude (repulsive positive, acts on
        *i* along ``-n``) [N], its elastic part [N], and the normal and tangential
        stiffness S_n, S_t at this overlap [N/m].
    """
    # the expressions and their order are those of the former single hertz_mindlin
    # function: fastmath contraction makes any rewrite change the last bit
    sqrt_rd = math.sqrt(r_star * delta)
    kn = 2.0 * e_star * sqrt_rd
    kt = 8.0 * g_star * sqrt_rd
    fn_el = (2.0 / 3.0) * kn * delta           # = 4/3 E* sqrt(R*) delta^1.5
    fn = fn_el + damp * math.sqrt(kn * m_star) * vn
    if clamp_normal and fn < 0.0:
        fn = 0.0
    return fn, fn_el, kn, kt


#: the law under the name the seam calls it by (contact.LAWS)
law = normal_hertz
