"""Engine benchmarks: particle-steps per second on fixed, reproducible problems.

* case (a): a settled pack of ~4000 spheres (the paper's substrate, Table 1 pairs,
  Hertz–Mindlin + rolling friction, dt = 2e-5 s) at rest in a 40 × 40 mm steel box;
* case (b): the same pack bonded (contact radius 1.6 mm, S_n = 7.3e6, S_t = 6.775e6 N/m³,
  σ_c = τ_c = 2600 Pa, R_B = 1.813 mm) while a 60° cone indents it at 30 mm/s (dt = 1e-5 s,
  the bond network's stability limit excludes 2e-5 s);
* scaling: case (a) on the pack tiled in x and y (1k … 32k particles).
"""

from __future__ import annotations

import time

import numpy as np

BOX = 0.040


def _materials():
    from .material_config import materials_from_config

    return materials_from_config({})  # the paper's Table 1


def pack_scene(xr, dt, bonds=None, cone=False, box=(BOX, BOX), threads=1):
    """Scene of a pack (N×4 array x, y, z, r) in an open steel box, optionally bonded/indented."""
    from .model import Cone, Options, Output, Particles, Plane, Scene

    mats, inter = _materials()
    lx, ly = box
    walls = [Plane(material="steel", name="floor", point=(0, 0, 0), normal=(0, 0, 1)),
             Plane(material="steel", name="x0", point=(0, 0, 0), normal=(1, 0, 0)),
             Plane(material="steel", name="x1", point=(lx, 0, 0), normal=(-1, 0, 0)),
             Plane(material="steel", name="y0", point=(0, 0, 0), normal=(0, 1, 0)),
             Plane(material="steel", name="y1", point=(0, ly, 0), normal=(0, -1, 0))]
    top = float((xr[:, 2] + xr[:, 3]).max())
    if cone:
        walls.append(Cone(material="steel", name="cone", apex=(lx / 2, ly / 2, top - 1e-3), axis=(0, 0, 1),
                          half_angle=30.0, height=8.66e-3, shank_height=0.02,
                          velocity=[(0.0, 0.0, 0.0, -0.030)]))
    domain = ((-0.002, -0.002, -0.002), (lx + 0.002, ly + 0.002, top + 0.04))
    return Scene(materials=mats, interactions=inter,
                 particles=Particles(x=xr[:, :3], r=xr[:, 3], material="substrate",
                                     contact_radius=1.6e-3 if bonds else None),
                 walls=walls, bonds=bonds, dt=dt, domain=domain,
                 options=Options(max_overlap_fraction=5.0, lost_particles="remove", threads=threads),
                 output=Output(interval=100 * dt))


def tile(xr, nx, ny):
    """The pack repeated nx × ny times in x and y (box side BOX)."""
    parts = [xr + np.array([i * BOX, j * BOX, 0.0, 0.0]) for i in range(nx) for j in range(ny)]
    return np.vstack(parts)


def _time(sim, steps, warmup=50):
    sim.run(duration=warmup * sim.dt)              # compile, warm caches, let seams relax
    t0 = time.perf_counter()
    sim.run(duration=steps * sim.dt)
    wall = time.perf_counter() - t0
    arrays = [v for v in vars(sim).values() if isinstance(v, np.ndarray)]
    return {"particles": sim.n, "steps": steps, "wall_s": wall,
            "particle_steps_per_s": sim.n * steps / wall,
            # contacts per particle counted at both ends (LIGGGHTS contact/atom convention)
            "contacts_per_particle": 2.0 * sim.contacts / sim.n,
            "bonds": sim.bonds_formed, "bonds_broken": sim.bonds_broken,
            "bytes_per_particle": sum(a.nbytes for a in arrays) / sim.n}


def case_a(xr, steps=20000):
    """Resting pack, Hertz–Mindlin + rolling friction, dt = 2e-5 s."""
    from .simulation import Simulation

    return _time(Simulation(pack_scene(xr, 2e-5)), steps)


def case_b(xr, steps=20000, threads=1):
    """The bonded pack indented by the cone at 30 mm/s, dt = 1e-5 s (``threads``: bond pass)."""
    from .model import BondModel
    from .simulation import Simulation

    bonds = BondModel(normal_stiffness=7.3e6, tangential_stiffness=6.775e6, critical_normal_stress=2600.0,
                      critical_tangential_stress=2600.0, radius=1.813e-3)
    return dict(_time(Simulation(pack_scene(xr, 1e-5, bonds=bonds, cone=True, threads=threads)), steps),
                threads=threads)


def scaling(xr, steps=4000, tiles=((1, 1), (2, 1), (2, 2), (4, 2))):
    """Case (a) cost per particle-step for tiled packs (plus a quarter pack).

    Each pack first settles untimed (:func:`settle`): the seams between tiles and the cut
    edges of the quarter relax until the neighbour lists stop changing, as in the resting
    pack of case (a). (With a fixed 3000 settling steps the quarter pack was still
    flowing, a neighbour rebuild every ~10 steps, and measured the cost of a flow.)
    """
    quarter = xr[(xr[:, 0] < BOX / 2) & (xr[:, 1] < BOX / 2)]
    out = [dict(case_a_box(quarter, steps, (BOX / 2, BOX / 2)), tiles="quarter")]
    for nx, ny in tiles:
        out.append(dict(case_a_box(tile(xr, nx, ny), steps, (nx * BOX, ny * BOX)), tiles=f"{nx}x{ny}"))
    return out


def settle(sim, chunk=2000, max_steps=60000):
    """Run ``sim`` untimed until a whole ``chunk`` of steps needs no neighbour rebuild.

    Returns the number of steps it took; raises if the pack is still moving after
    ``max_steps``.
    """
    done = 0
    while done < max_steps:
        before = sim.rebuilds
        sim.run(duration=chunk * sim.dt)
        done += chunk
        if sim.rebuilds == before:
            return done
    raise RuntimeError(f"the pack of {sim.n} particles did not come to rest in {max_steps} steps")


def case_a_box(xr, steps, box):
    from .simulation import Simulation

    sim = Simulation(pack_scene(xr, 2e-5, box=box))
    settled = settle(sim)
    rebuilds = sim.rebuilds
    out = _time(sim, steps, warmup=0)
    return dict(out, settling_steps=settled, rebuilds_while_timed=sim.rebuilds - rebuilds)
