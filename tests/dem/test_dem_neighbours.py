"""Neighbour search against the O(N²) reference, and history carry-over (hypothesis)."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from plugcal.dem.neighbours import brute_force_pairs, half_pairs, merge_history


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 120), seed=st.integers(0, 2**32 - 1),
       box=st.tuples(*[st.floats(1e-4, 5e-2)] * 3), rmax=st.floats(1e-5, 3e-3),
       skin=st.floats(0.0, 1e-3), outside=st.booleans())
def test_half_pairs_equal_brute_force(n, seed, box, rmax, skin, outside):
    rng = np.random.default_rng(seed)
    box = np.array(box)
    pos = rng.uniform(0, 1, (n, 3)) * box
    rad = rng.uniform(0.05, 1.0, n) * rmax
    lo, hi = np.zeros(3), box.copy()
    if outside:      # some centres outside the box: clamped to the border cells
        lo, hi = 0.25 * box, 0.75 * box
    pi, pj = half_pairs(pos, rad, skin, lo, hi)
    bi, bj = brute_force_pairs(pos, rad, skin)
    order = np.lexsort((bj, bi))
    np.testing.assert_array_equal(pi, bi[order])
    np.testing.assert_array_equal(pj, bj[order])
    assert np.all(pi < pj)


def test_removed_particles_have_no_neighbours():
    """Zero radius marks a particle removed from the domain: it is in no pair, even one
    whose cut its partner's radius and the skin alone would reach."""
    rng = np.random.default_rng(3)
    n = 400
    pos = rng.uniform(0, 12e-3, (n, 3))
    rad = rng.uniform(0.8e-3, 1.2e-3, n)
    removed = rng.random(n) < 0.15
    rad[removed] = 0.0
    pos[np.flatnonzero(removed)[:5]] = 0.0        # some parked together in a corner
    pi, pj = half_pairs(pos, rad, 0.5e-3, np.zeros(3), np.full(3, 12e-3))
    bi, bj = brute_force_pairs(pos, rad, 0.5e-3)
    keep = ~removed[bi] & ~removed[bj]
    assert len(pi) > 1000 and (~keep).sum() > 50
    np.testing.assert_array_equal(pi, bi[keep])
    np.testing.assert_array_equal(pj, bj[keep])


def _sorted_pairs(draw_set):
    pairs = sorted({(min(a, b), max(a, b)) for a, b in draw_set if a != b})
    a = np.array([p[0] for p in pairs], np.int64)
    b = np.array([p[1] for p in pairs], np.int64)
    return a, b


pair_sets = st.sets(st.tuples(st.integers(0, 30), st.integers(0, 30)), max_size=80)


@settings(max_examples=100, deadline=None)
@given(old=pair_sets, new=pair_sets, width=st.integers(1, 4))
def test_merge_history_carries_rows_of_surviving_pairs(old, new, width):
    oa, ob = _sorted_pairs(old)
    na, nb = _sorted_pairs(new)
    oh = np.arange(len(oa) * width, dtype=float).reshape(len(oa), width) + 1.0
    h = merge_history(oa, ob, oh, na, nb)
    assert h.shape == (len(na), width)
    lookup = {(a, b): oh[k] for k, (a, b) in enumerate(zip(oa, ob))}
    for q, key in enumerate(zip(na, nb)):
        np.testing.assert_array_equal(h[q], lookup.get(key, np.zeros(width)))


def test_history_survives_neighbour_rebuilds():
    """A sliding oblique impact gives the same result with a tiny skin (many rebuilds,
    springs carried over) as with a large one (no rebuild during contact)."""
    from plugcal.dem import Interaction, Material, Output, Particles, Plane, Scene, Simulation

    alox = Material("alumina", 4000, 3.8e11, 0.23)
    out = []
    for skin in (1e-7, 1e-3):
        r = 2.5e-3
        sc = Scene(materials=[alox], interactions=[Interaction("alumina", "alumina", 0.98, 0.092)],
                   particles=Particles(x=[[0, 0, r], [0.02, 0, r]], r=r,
                                       v=[[0.3, 0, -0.3], [-0.2, 0, -0.1]]),
                   walls=[Plane(material="alumina")], gravity=(0, 0, 0), dt=2e-8,
                   duration=4e-5, output=Output(interval=0))
        sc.options.skin = skin
        sim = Simulation(sc)
        sim.run()
        out.append((sim.velocities(), sim.angular_velocities(), sim.rebuilds))
    (v1, w1, n1), (v2, w2, n2) = out
    assert n1 > 10 and n2 == 0
    np.testing.assert_allclose(v1, v2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w1, w2, rtol=0, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), half=st.floats(15, 75), shank=st.booleans(),
       skin=st.floats(0.0, 1e-3), tilt=st.floats(0.0, 0.5))
def test_wall_candidates_equal_brute_force(seed, half, shank, skin, tilt):
    """The candidate search skips particles beyond the cone's bounding cylinder without
    the exact distance; the list is the one every exact distance gives."""
    from plugcal.dem.neighbours import wall_candidates
    from plugcal.dem.walls import CONE, GEOM_WIDTH, PLANE, wall_contact

    rng = np.random.default_rng(seed)
    n = 300
    pos = rng.uniform(-8e-3, 8e-3, (n, 3))
    rad = rng.uniform(0.3e-3, 1.2e-3, n)
    rad[rng.random(n) < 0.05] = 0.0                     # removed particles: never candidates
    axis = np.array([tilt, 0.3 * tilt, 1.0])
    h = 5e-3
    geom = np.zeros((3, GEOM_WIDTH))
    geom[0, 0:3], geom[0, 3:6] = (0, 0, -4e-3), (0, 0, 1)          # floor plane
    geom[1, 0:3], geom[1, 3:6] = (0, 0, -1e-3), axis / np.linalg.norm(axis)
    geom[1, 6], geom[1, 7], geom[1, 8] = h, h * math.tan(math.radians(half)), 3e-3 * shank
    geom[2] = geom[1]                                   # an inactive copy
    kind = np.array([PLANE, CONE, CONE])
    active = np.array([True, True, False])
    disp = rng.uniform(-1e-3, 1e-3, (3, 3))
    cp, ck = wall_candidates(pos, rad, skin, kind, geom, disp, active)
    want = [(i, k) for i in range(n) if rad[i] > 0 for k in range(3)
            if active[k] and wall_contact(kind[k], geom[k], *disp[k], *pos[i], rad[i])[0] > -skin]
    assert list(zip(cp.tolist(), ck.tolist())) == want


def _gas(skin, interval):
    """Sixty spheres with random velocities (a few fast) in a walled box under gravity,
    0.02 s at dt = 1e-5 s, records every ``interval`` [s]."""
    from plugcal.dem import Interaction, Material, Output, Particles, Plane, Scene, Simulation

    rng = np.random.default_rng(11)
    n = 60
    r = rng.uniform(0.8e-3, 1.2e-3, n)
    k = np.arange(n)
    x = np.column_stack([k % 5, k // 5 % 4, k // 20]) * 3e-3 + 2e-3 + rng.uniform(-2e-4, 2e-4, (n, 3))
    v = rng.normal(0, 0.05, (n, 3))
    v[:3] *= 40.0                                        # three fast ones (~2 m/s)
    mat = Material("substrate", 395, 1.25e6, 0.43)
    walls = [Plane(material="substrate", point=(0, 0, 0), normal=(0, 0, 1)),
             Plane(material="substrate", point=(0, 0, 0), normal=(1, 0, 0)),
             Plane(material="substrate", point=(16e-3, 0, 0), normal=(-1, 0, 0)),
             Plane(material="substrate", point=(0, 0, 0), normal=(0, 1, 0)),
             Plane(material="substrate", point=(0, 13e-3, 0), normal=(0, -1, 0))]
    sc = Scene(materials=[mat], interactions=[Interaction("substrate", "substrate", 0.2, 0.65, 0.05)],
               particles=Particles(x=x, r=r, v=v), walls=walls, dt=1e-5, duration=0.02,
               output=Output(interval=interval))
    sc.options.skin = skin
    sim = Simulation(sc)
    sim.run()
    return sim


def test_neighbour_rebuilds_do_not_change_a_trajectory():
    """A list rebuilt whenever the two particles that moved most (or a particle and a
    wall) could together have closed a skin misses no contact: a fast-moving gas follows
    the same trajectory, bit for bit, with a skin of a twentieth of a radius (rebuilt
    every few steps) as with one that never needs a rebuild; the forces are summed over
    the touching pairs in list order either way."""
    small, large = _gas(5e-5, 0.0), _gas(0.5, 0.0)
    assert small.rebuilds > 100 and large.rebuilds == 0
    assert small.contacts > 0
    np.testing.assert_array_equal(small.positions(), large.positions())
    np.testing.assert_array_equal(small.velocities(), large.velocities())
    np.testing.assert_array_equal(small.angular_velocities(), large.angular_velocities())


def test_advance_in_chunks_equals_one_call():
    """The second half kick of a step is done in the next step's particle sweep, and after
    the last step of a call on its own: one step per compiled call and 2000 steps in one
    call give the same state bit for bit."""
    one, chunked = _gas(2e-4, 0.0), _gas(2e-4, 1e-5)
    assert len(chunked.records) > 1000 and one.step == chunked.step == 2000
    np.testing.assert_array_equal(one.positions(), chunked.positions())
    np.testing.assert_array_equal(one.velocities(), chunked.velocities())
    np.testing.assert_array_equal(one.angular_velocities(), chunked.angular_velocities())
