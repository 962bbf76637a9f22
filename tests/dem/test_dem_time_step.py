"""The time step's limits: the bond network's (the Lanczos estimate on the bond kernel
against analytic two-particle modes, the Gershgorin bound against it, and velocity-Verlet
actually turning unstable just above 2/omega_max and not just below), and the contact
stability monitor (against the Hertz stiffness of a statically loaded contact)."""

import math

import numpy as np
import pytest

from plugcal.dem import (BondModel, Interaction, Material, Options, Output, Particles, Plane, Scene,
                         Simulation)
from plugcal.dem.bond import bond_parameters
from plugcal.dem.properties import bond_network_frequency, bond_time_limit
from plugcal.dem.simulation import UnstableStepError
from plugcal.errors import PlugcalError

R, RHO = 1.0e-3, 395.0
M = RHO * 4.0 / 3.0 * math.pi * R**3
I = 0.4 * M * R**2
SN, ST, RB = 7.3e6, 6.775e6, 1.813e-3


@pytest.mark.parametrize("gap", [0.0, 1.0e-3])
def test_pair_frequency_is_the_highest_analytic_mode(gap):
    # two equal spheres, one bond: the relative modes decouple into normal, twist,
    # bending and the coupled shear-rotation mode (antisymmetric shear with equal
    # rotations: omega^2 = 2 K_t (1/m + l^2/I), lever arm l = d/2)
    d = 2 * R + gap
    pos = np.array([[0.0, 0.0, 0.0], [d, 0.0, 0.0]])
    rad = np.full(2, R)
    kn, kt, ktw, kb = bond_parameters(SN, ST, RB, 1.0, 1.0)[:4]
    modes = [2 * kn / M, 2 * kt * (1 / M + (d / 2) ** 2 / I), 2 * ktw / I, 2 * kb / I]
    w = bond_network_frequency([0], [1], pos, rad, np.full(2, 1 / M), np.full(2, 1 / I), SN, ST, RB)
    assert w**2 == pytest.approx(max(modes), rel=1e-6)
    # the Gershgorin bound (with each bond's own lever arm) never promises more
    bound = bond_time_limit(np.array([0]), np.array([1]), pos, np.full(2, M), np.full(2, I), rad,
                            kn, kt, ktw, kb)
    assert bound <= 2 / w * (1 + 1e-12)


def _cluster(seed=4, n_side=3):
    """A jittered cubic cluster bonded to its lattice neighbours across small gaps."""
    rng = np.random.default_rng(seed)
    g = np.arange(n_side) * 2.3e-3
    x = np.array([[a, b, c] for a in g for b in g for c in g]) + rng.normal(0, 1e-4, (n_side**3, 3))
    v = rng.normal(0, 1e-3, x.shape)
    return x, v


def _simulation(auto_dt_bond_fraction=0.5, auto_dt_rayleigh_fraction=0.2):
    """The cluster with stiff bonds to its contact-radius neighbours, ``dt: auto``."""
    x, v = _cluster()
    mat = Material("m", RHO, 1.25e6, 0.43)
    return Simulation(Scene(
        materials=[mat], interactions=[Interaction("m", "m", 0.2, 0.65, 0.0)],
        particles=Particles(x=x, r=R, v=v, contact_radius=1.4e-3, material="m"),
        bonds=BondModel(10 * SN, 10 * ST, 1e9, 1e9, RB), gravity=(0, 0, 0), dt="auto",
        duration=0.0, domain=((-1, -1, -1), (1, 1, 1)), output=Output(interval=0),
        options=Options(auto_dt_bond_fraction=auto_dt_bond_fraction,
                        auto_dt_rayleigh_fraction=auto_dt_rayleigh_fraction)))


def _run(dt_factor):
    sim = _simulation()
    sim.form_bonds()
    limit = sim.dt_stable
    assert limit < 0.5 * sim.rayleigh_time          # the bond network sets the limit here
    sim.dt = dt_factor * limit          # past the engine's refusal, on purpose
    ke0 = sim.kinetic_energy()
    try:
        sim.run(duration=3000 * sim.dt)
        growth = sim.kinetic_energy() / ke0
    except Exception:                   # NaN or runaway overlap: unstable
        growth = math.inf
    return limit, growth


def test_verlet_is_stable_just_below_the_limit_and_not_above():
    _, below = _run(0.97)
    _, above = _run(1.05)
    assert below < 100.0                # energy-conserving network: bounded
    assert above > 1e6                  # the highest mode grows each step


def _auto_dt(fraction, rayleigh_fraction=0.2):
    sim = _simulation(fraction, rayleigh_fraction)
    return sim.dt, sim.dt_stable, sim.rayleigh_time


def test_auto_time_step_takes_the_configured_fraction_of_the_bond_limit():
    dt_half, limit, t_r = _auto_dt(0.5)
    assert limit < 0.5 * t_r                        # bond-limited, as above
    assert dt_half == pytest.approx(0.5 * limit, rel=1e-12)
    dt, _, _ = _auto_dt(0.63)
    assert dt == pytest.approx(0.63 * limit, rel=1e-12)
    dt, _, _ = _auto_dt(0.99)                       # capped by 0.2 x Rayleigh time
    assert dt == pytest.approx(min(0.99 * limit, 0.2 * t_r), rel=1e-12)
    assert 0.99 * limit > 0.05 * t_r                # so that the cap below binds
    dt, _, _ = _auto_dt(0.99, 0.05)                 # the Rayleigh fraction is the config's
    assert dt == pytest.approx(0.05 * t_r, rel=1e-12)


@pytest.mark.parametrize("fraction", [0.0, 1.0, -0.5, 2.0])
@pytest.mark.parametrize("key", ["auto_dt_bond_fraction", "auto_dt_rayleigh_fraction"])
def test_auto_time_step_fraction_outside_zero_one_is_refused(key, fraction):
    with pytest.raises(PlugcalError, match=f"{key} must be in"):
        Options(**{key: fraction})


# --- the contact stability monitor: a sphere pressed onto a plane by a large gravity

G_PRESS = 2000.0 * 9.81             # [m/s^2]: a static load of 0.032 N on a 1 mm sphere


def _pressed_sphere(dt, limit):
    mat = Material("m", RHO, 1.25e6, 0.43)
    return Simulation(Scene(
        materials=[mat], interactions=[Interaction("m", "m", 0.2, 0.65, 0.0)],
        particles=Particles(x=np.array([[0.0, 0.0, R]]), r=R, material="m"),
        walls=[Plane(material="m", name="floor")], gravity=(0, 0, -G_PRESS), dt=dt,
        duration=0.05, domain=((-0.01, -0.01, -0.01), (0.01, 0.01, 0.01)),
        output=Output(interval=0.01), options=Options(max_contact_stability=limit)))


def _analytic_stability(dt):
    """ω·dt of the sphere at rest on the plane: Hertz stiffnesses at the static overlap."""
    nu, e = 0.43, 1.25e6
    e_star = e / (2 * (1 - nu**2))                      # two equal materials
    g_star = e / (2 * (1 + nu)) / (2 * (2 - nu))
    delta = (M * G_PRESS / (4 / 3 * e_star * math.sqrt(R))) ** (2 / 3)
    kn, kt = 2 * e_star * math.sqrt(R * delta), 8 * g_star * math.sqrt(R * delta)
    return dt * math.sqrt(max(kn / M, kt * (1 / M + R**2 / I)))


def test_contact_stability_number_is_the_two_body_frequency_at_the_static_overlap():
    dt = 1e-5
    sim = _pressed_sphere(dt, limit=1.0)
    sim.run()
    expected = _analytic_stability(dt)
    assert 0.1 < expected < 1.0
    # the last interval: the sphere has come to rest (damped), the overlap is static
    assert sim.records[-1].contact_stability == pytest.approx(expected, rel=2e-3)
    assert sim.summary()["max_contact_stability"] >= sim.records[-1].contact_stability


def test_contact_above_the_stability_limit_stops_the_run_with_one_line():
    dt = 1e-5
    limit = 0.8 * _analytic_stability(dt)
    with pytest.raises(UnstableStepError) as err:
        _pressed_sphere(dt, limit).run()
    message = str(err.value)
    assert "unstable time step" in message and "wall 'floor'" in message
    assert "max_contact_stability" in message and "\n" not in message
    assert err.value.dt == dt and err.value.stability > limit
    _pressed_sphere(dt, 0.0).run()                      # 0 switches the check off


def test_contact_stability_limit_must_not_be_negative():
    with pytest.raises(PlugcalError, match="max_contact_stability must be >= 0"):
        Options(max_contact_stability=-1.0)
