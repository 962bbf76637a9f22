"""Rolling law: constant directional torque (EDEM "standard" rolling friction; LIGGGHTS
``rolling_model_cdt``).

Each contact resists each body's *own* spin with a torque of magnitude μ_r F_n,el R_i.
The law returns the contact's share μ_r F_n,el [N]; the engine sums it times each body's
radius per body and applies it in the kicks, where it may reduce |ω| at most to zero
within a step (the literal torque reverses the spin every step and a pack never comes to
rest; ``engine._kicked``).
"""

from __future__ import annotations

from numba import njit

from ..settings import JIT

#: material-pair table columns this law reads
COLUMNS = (("mu_r", "rolling friction coefficient [-]"),)


def pair_columns(a, b, interaction):
    """This law's table entries for a material pair (``interaction.rolling_friction``)."""
    return {"mu_r": interaction.rolling_friction}


@njit(inline="always", **JIT, cache=False)
def rolling_cdt(mu_r, fn_el):
    """Rolling-resistance torque per unit lever arm of one contact.

    Parameters
    ----------
    mu_r : float
        Rolling friction coefficient [-]; 0 switches rolling resistance off.
    fn_el : float
        Elastic normal force [N].

    Returns
    -------
    float
        μ_r F_n,el [N]; the torque on a body of radius R is this times R [N m], against
        its spin. 0 when ``mu_r`` ≤ 0.
    """
    return mu_r * fn_el if mu_r > 0.0 else 0.0


#: the law under the name the seam calls it by (contact.LAWS)
law = rolling_cdt
