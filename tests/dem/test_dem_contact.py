"""The contact-model seam (dem/contact/): the material-pair table by named columns."""

import numpy as np
import pytest

from plugcal.dem import contact
from plugcal.dem.model import Interaction, Material
from plugcal.dem.properties import damping_factor, effective_shear, effective_youngs


def test_table_columns_are_the_laws_columns_in_model_order():
    names = [name for kind in ("normal", "tangential", "rolling")
             for name, _ in contact.LAWS[kind][contact.MODEL[kind]].COLUMNS]
    assert list(contact.PAIR_DTYPE.names) == names
    assert set(contact.MODEL) == set(contact.LAWS)


def test_pair_table_by_name_and_symmetric():
    a = Material("a", density=395.0, youngs=1.25e6, poisson=0.43)
    b = Material("b", density=7800.0, youngs=2e11, poisson=0.3)
    it = Interaction("a", "b", restitution=0.21, static_friction=0.44, rolling_friction=0.13)
    table, have = contact.pair_table([a, b], [it], {"a": 0, "b": 1})
    assert have.tolist() == [[False, True], [True, False]]
    assert table[0, 1] == table[1, 0]
    row = table[0, 1]
    assert row["e_star"] == effective_youngs(a.youngs, a.poisson, b.youngs, b.poisson)
    assert row["g_star"] == effective_shear(a.youngs, a.poisson, b.youngs, b.poisson)
    assert row["damp"] == damping_factor(0.21)
    assert (row["mu_s"], row["mu_r"]) == (0.44, 0.13)
    assert table[0, 0].tolist() == (0.0,) * len(contact.PAIR_DTYPE)   # no pair given


def test_a_sliding_contact_is_capped_at_coulomb():
    p = np.zeros(1, contact.PAIR_DTYPE)
    p["e_star"], p["g_star"], p["mu_s"], p["mu_r"] = 1e6, 4e5, 0.5, 0.1
    fx, fy, fz, tx, ty, tz, roll, *_ = _force(p[0], vrx=1.0, shx=1e-3)
    # n = +z: normal force -fn on i, tangential along -x at the cap mu_s fn
    fn = -fz
    assert fn > 0 and fx == pytest.approx(-0.5 * fn) and fy == 0.0
    assert (tx, ty, tz) == pytest.approx((0.0, fx, 0.0))      # n x F_t
    assert roll > 0


def _force(p, vrx, shx):
    from numba import njit

    @njit
    def call(p, vrx, shx):
        return contact.contact_force(p, 1e-5, 0.0, 0.0, 1.0, vrx, 0.0, 0.0, shx, 0.0, 0.0,
                                     1e-3, 1e-4, 1e-5, False)

    return call(p, vrx, shx)
