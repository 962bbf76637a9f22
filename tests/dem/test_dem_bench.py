"""The benchmark harness times resting packs only (bench.settle)."""

import numpy as np
import pytest

from plugcal.dem import bench
from plugcal.dem.simulation import Simulation


def _loose_pack():
    # 3 x 3 x 3 spheres of 1 mm, 0.5 mm apart, released 1 mm above the floor of a box
    g = np.stack(np.meshgrid(*[np.arange(3)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = np.array([1.5e-3, 1.5e-3, 2.0e-3]) + 2.5e-3 * g
    return np.column_stack([x, np.full(len(x), 1e-3)])


def test_settle_waits_for_a_pack_at_rest_and_refuses_a_moving_one():
    falling = Simulation(bench.pack_scene(_loose_pack(), 2e-5, box=(8e-3, 8e-3)))
    with pytest.raises(RuntimeError, match="did not come to rest"):
        bench.settle(falling, chunk=500, max_steps=500)     # still in free fall
    sim = Simulation(bench.pack_scene(_loose_pack(), 2e-5, box=(8e-3, 8e-3)))
    steps = bench.settle(sim, chunk=2000, max_steps=100000)
    assert steps > 2000                                     # it had to fall and come to rest
    before = sim.rebuilds
    sim.run(duration=2000 * sim.dt)
    assert sim.rebuilds == before                          # and it stays at rest
    assert sim.records[-1].kinetic_energy < 1e-20                 # [J]; it fell from 1 mm
