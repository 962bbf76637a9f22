"""Regression tests for the two bond-kernel fixes made during verification (bond.py)."""

import math

import numpy as np
import pytest

from plugcal.dem import BondModel, Interaction, Material, Output, Particles, Scene, Simulation
from plugcal.dem import verification as V
from plugcal.dem.bond import FN, bond_forces

BLOCK = Material("block", 395.0, 1.25e6, 0.43)


def _spinning_pair(dt):
    r, d0, om = 1e-3, 3e-3, 20.0
    x = np.array([[-d0 / 2, 0, 0], [d0 / 2, 0, 0]])
    w = np.array([0, 0, om])
    return Scene(materials=[BLOCK], interactions=[Interaction("block", "block", 0.2, 0.65, 0.43)],
                 particles=Particles(x=x, r=r, v=np.cross(w, x), w=[w, w], contact_radius=1.6e-3),
                 bonds=BondModel(7.3e6, 6.775e6, 2600, 2600, 1.813e-3), gravity=(0, 0, 0),
                 dt=dt, duration=(math.pi / 2) / om, output=Output(interval=0))


def test_spinning_pair_keeps_length():
    """A freely spinning bonded pair stretches only by the centripetal load m Ω² d/2 / K_n.

    Before the fix the normal increment projected the mid-step velocity on the end-of-step
    axis, a first-order error: after a quarter turn at dt = 1.7e-5 s the pair had *shrunk*
    by 2.6e-4 d0 while the bond was in tension (60× the centripetal stretch).
    """
    d0, om = 3e-3, 20.0
    m = BLOCK.density * 4 / 3 * math.pi * 1e-9
    stretch = m * om**2 * d0 / 2 / (7.3e6 * math.pi * 1.813e-3**2)
    for dt in ("auto", 2e-6):
        sim = Simulation(_spinning_pair(dt))
        sim.run()
        x = sim.positions()
        d = np.linalg.norm(x[1] - x[0])
        assert abs(d - d0) < 3 * stretch, dt
        # the stored normal force is consistent with the stretch (tension = negative)
        fn = sim._bstate[FN, 0]
        assert abs(fn + 7.3e6 * math.pi * 1.813e-3**2 * (d - d0)) < 0.05 * abs(fn) + 1e-9


def test_incremental_normal_force_equals_total_form_under_rotation():
    """Kinematic check: after any rigid rotation plus stretch, F_n = -K_n (d - d0)."""
    params = V._bond_params()
    d0, om, dt, steps = 2e-3, 30.0, 1e-5, 3000
    stretch_rate = 1e-3

    def kin(t):
        d = d0 + stretch_rate * t
        a = om * t
        n = np.array([math.cos(a), math.sin(a), 0.0])
        return np.array([-0.5 * d * n, 0.5 * d * n]), np.array([[0, 0, om], [0, 0, om]])

    hist, intact = V.drive_bond(params, kin, dt, steps)
    assert intact.all()
    d_end = d0 + stretch_rate * steps * dt
    total = -params[0] * (d_end - d0)
    assert abs(hist[-1, FN] - total) <= 1e-6 * abs(total)


def test_damping_between_two_fixed_particles_is_not_a_zero_division():
    """A bond between two fixed particles with damping_ratio > 0 used to raise
    ZeroDivisionError inside the kernel (effective mass 1/(0 + 0))."""
    sc = Scene(materials=[BLOCK], interactions=[Interaction("block", "block", 0.5, 0.3)],
               particles=Particles(x=[[0, 0, 0], [2e-3, 0, 0], [4e-3, 0, 0]], r=1e-3,
                                   contact_radius=1.2e-3, fixed=[True, True, False]),
               bonds=BondModel(7.3e6, 6.775e6, 2600, 2600, 1.813e-3, damping_ratio=0.5),
               dt="auto", duration=2e-3, output=Output(interval=0))
    sim = Simulation(sc)
    sim.run()
    assert sim.bonds_formed == 2
    assert np.isfinite(sim.positions()).all()


def test_bond_loads_are_equal_and_opposite():
    """Newton's third law for one bond under a general motion (forces and moments about
    the origin sum to zero)."""
    from plugcal.dem.bond import bond_arrays

    rng = np.random.default_rng(3)
    params = V._bond_params(zeta=0.3)
    pos = np.array([[0.0, 0.0, 0.0], [2.2e-3, 0.3e-3, -0.1e-3]])
    state, work = bond_arrays(1)
    intact = np.ones(1, np.bool_)
    for _ in range(50):
        vel = rng.normal(0, 1e-3, (2, 3))
        omg = rng.normal(0, 0.5, (2, 3))
        frc = np.zeros((2, 3))
        trq = np.zeros((2, 3))
        pos = pos + 1e-5 * vel
        bond_forces(1, np.array([0]), np.array([1]), state, intact, params, pos, vel, omg,
                    np.array([1e-3, 0.9e-3]), np.ones(2), np.ones(2), frc, trq, 1e-5, work)
        f_scale = np.abs(frc).max()
        assert np.abs(frc.sum(0)).max() <= 1e-14 * f_scale
        ang = trq.sum(0) + np.cross(pos, frc).sum(0)
        m_scale = np.abs(trq).max() + np.abs(np.cross(pos, frc)).max()
        assert np.abs(ang).max() <= 1e-12 * m_scale


# --- EDEM semantics switches (docs/edem-parity.md) -----------------------------------------
def _receding_pair(lifetime, strength=1e9):
    """Two bonded particles (R 1 mm, contact radius 1.6 mm) formed 2.5 mm apart and
    moving apart at 2 x 20 mm/s on a bond too soft to hold them (S_n = S_t = 1 N/m^3)."""
    x = np.array([[-1.25e-3, 0, 0], [1.25e-3, 0, 0]])
    v = np.array([[-0.02, 0, 0], [0.02, 0, 0]])
    scene = Scene(materials=[BLOCK], interactions=[Interaction("block", "block", 0.2, 0.65, 0.43)],
                  particles=Particles(x=x, r=1e-3, v=v, contact_radius=1.6e-3),
                  bonds=BondModel(1.0, 1.0, strength, strength, 1.0e-3, lifetime=lifetime),
                  gravity=(0, 0, 0), dt=1e-5, duration=0.03, output=Output(interval=0))
    return Simulation(scene)


def test_contact_lifetime_breaks_a_bond_when_the_contact_spheres_separate():
    """``lifetime: contact`` (EDEM runs a contact model, bonds included, only while the
    contact spheres overlap): the bond breaks, for good and counted, once the centre
    distance passes R_ci + R_cj = 3.2 mm (after 0.7 mm / 40 mm/s = 17.5 ms); with
    ``lifetime: stress`` the same unbreakable bond is still intact at 3.7 mm."""
    from plugcal.dem.bond import CUT2

    sim = _receding_pair("contact")
    sim.form_bonds()
    assert sim._bstate[CUT2, 0] == pytest.approx(3.2e-3**2, rel=1e-14)
    sim.run(duration=0.0170)
    assert sim.bonds_broken == 0
    sim.run(duration=0.0010)
    assert sim.bonds_broken == 1
    sim.run()
    assert sim.bonds_broken == 1 and not sim.bonds()[2].any()
    d = np.linalg.norm(np.diff(sim.positions(), axis=0))
    assert d > 3.6e-3
    stress = _receding_pair("stress")
    stress.form_bonds()
    assert math.isinf(stress._bstate[CUT2, 0])
    stress.run()
    assert stress.bonds_broken == 0 and stress.bonds()[2].all()


def test_formation_radius_fixes_the_network_whatever_the_contact_radius():
    """``formation_radius`` bonds exactly the pairs closer than twice it (a brute-force
    count over all pairs), for any contact radius; without it the contact radius decides."""
    from plugcal.dem.bench import pack_scene

    rng = np.random.default_rng(5)
    g = np.stack(np.meshgrid(*[np.arange(5)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = 1e-3 + 2.05e-3 * g + rng.normal(0, 5e-5, g.shape)
    d = np.linalg.norm(x[:, None] - x[None], axis=-1)[np.triu_indices(len(x), 1)]
    counts = {}
    for crad, fr in ((1.6e-3, None), (2.0e-3, None), (1.6e-3, 1.05e-3), (2.0e-3, 1.05e-3)):
        xr = np.column_stack([x, np.full(len(x), 1e-3)])
        scene = pack_scene(xr, 1e-5, bonds=BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.813e-3,
                                                     formation_radius=fr),
                           cone=False, box=(12e-3, 12e-3))
        scene.particles.contact_radius[:] = crad
        sim = Simulation(scene)
        counts[crad, fr] = sim.form_bonds()
        assert counts[crad, fr] == int((d < 2 * (crad if fr is None else fr)).sum())
    assert counts[1.6e-3, 1.05e-3] == counts[2.0e-3, 1.05e-3] < counts[1.6e-3, None] < counts[2.0e-3, None]


def test_unknown_bond_switch_names_the_allowed_values():
    from plugcal.errors import PlugcalError

    for key in ("lifetime", "moments", "shear_velocity"):
        with pytest.raises(PlugcalError, match=rf"bonds\.{key} must be one of \["):
            BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.8e-3, **{key: "sometimes"})
    with pytest.raises(PlugcalError, match="formation_radius"):
        BondModel(7.3e6, 6.775e6, 2600.0, 2600.0, 1.8e-3, formation_radius=True)
