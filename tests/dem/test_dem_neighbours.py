"""Neighbour search against the O(N²) reference, and history carry-over (hypothesis)."""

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
