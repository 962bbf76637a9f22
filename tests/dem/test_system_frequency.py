"""The stiffness operator of benchmarks/system_frequency.py against independent values."""

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from system_frequency import system_omega  # noqa: E402

from plugcal.dem import (BondModel, Interaction, Material, Output, Particles, Scene,  # noqa: E402
                         Simulation)
from plugcal.dem.properties import bond_network_frequency  # noqa: E402

SUBSTRATE = Material("substrate", 395, 1.25e6, 0.43)
PAIR = Interaction("substrate", "substrate", 0.2, 0.65, 0.05)


def _scene(x, r, bonds=None, contact_radius=None):
    return Scene(materials=[SUBSTRATE], interactions=[PAIR],
                 particles=Particles(x=x, r=r, contact_radius=contact_radius), bonds=bonds,
                 gravity=(0, 0, 0), dt=1e-6, duration=0.0,
                 domain=((-8e-3,) * 3, (8e-3,) * 3), output=Output(interval=0))


def test_pressed_pair_is_its_two_body_tangential_mode():
    """Two free spheres overlapping by 0.05 R: the highest mode is the contact's
    tangential one with both spins, ω² = S_t (2/m + 2R²/I), S_t = 8 G* √(R* δ)."""
    r, delta = 1e-3, 0.05e-3
    sim = Simulation(_scene([[0, 0, 0], [2 * r - delta, 0, 0]], r))
    w_sys, w_two_body = system_omega(sim)
    nu, e = SUBSTRATE.poisson, SUBSTRATE.youngs
    g_star = 1.0 / (2 * 2 * (2 - nu) * (1 + nu) / e)          # 1/G* = 2 (2 - ν_i)/G_i
    m = SUBSTRATE.density * 4 / 3 * math.pi * r**3
    s_t = 8 * g_star * math.sqrt(r / 2 * delta)
    want = math.sqrt(s_t * (2 / m + 2 * r**2 / (0.4 * m * r**2)))
    assert abs(w_two_body / want - 1) < 1e-9
    assert abs(w_sys / want - 1) < 3e-3          # less by the normal force's softening


def test_bond_network_alone_matches_the_engines_lanczos():
    """With the contacts' moduli set to zero only the bonds are left: the operator's
    highest frequency is the engine's own estimate for the bond network."""
    rng = np.random.default_rng(5)
    k = np.arange(27)
    x = np.column_stack([k % 3, k // 3 % 3, k // 9]) * 2.2e-3 + rng.uniform(-2e-4, 2e-4, (27, 3))
    bonds = BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.5e-3)
    sim = Simulation(_scene(x, 1e-3, bonds=bonds, contact_radius=1.5e-3))
    sim.form_bonds()
    assert sim._nb > 40
    sim._mtab = sim._mtab.copy()
    sim._mtab["e_star"] = 0.0      # the material-pair table's named columns
    sim._mtab["g_star"] = 0.0
    w_sys, _ = system_omega(sim)
    nb = sim._nb
    want = bond_network_frequency(sim._bi[:nb], sim._bj[:nb], sim._pos, sim._rad, sim._invm,
                                  sim._invI, bonds.normal_stiffness, bonds.tangential_stiffness,
                                  bonds.radius)
    assert abs(w_sys / want - 1) < 1e-3
