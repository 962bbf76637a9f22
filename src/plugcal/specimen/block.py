"""The plug-seedling substrate block: a square frustum filled by pouring and settling.

The paper gives no block dimensions ("consistent with the physical tests"); the default
35 mm top / 17 mm bottom / 42 mm high cell of a 105-cell tray is an *assumption*, chosen
because 3882 spheres of 1 mm radius fill it at a plausible poured packing fraction
(0.55); it is stated in the config and the report.

Procedure (physical, random): a loose non-overlapping random cloud (random sequential
addition, seeded) fills the mould and the column above its opening; it falls under
gravity and settles until the kinetic energy per particle drops below a threshold; the
particles whose centres lie above the rim are struck off (as a tray cell is scraped); the
rest settles again. What is obtained (count, packing fraction, coordination, bond counts
for several contact radii) is reported beside the paper's 3882 particles / 11151 bonds.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..errors import PlugcalError
from ..io import atomic_savez
from .. import __version__
from ..paper_data import block_model_counts

# the paper's block model (its text, config/paper/table1_material.yaml): the default particle
# count, and the bond count every specimen's statistics are set beside
PAPER_PARTICLES = block_model_counts()["particles"]
PAPER_BONDS = block_model_counts()["bonds"]


@dataclass(frozen=True)
class BlockSpec:
    """Geometry and filling procedure of the block (SI units).

    Parameters
    ----------
    top_side, bottom_side, height : float
        Inner frustum dimensions [m].
    particle_radius : float
        Mean particle radius [m].
    radius_sd : float
        Standard deviation of a normal radius distribution [m] (0 = monodisperse),
        truncated at ±2 sd.
    target_particles : int
        Particles the block should hold; the pour holds ``pour_excess`` × more.
    pour_excess : float
        Factor of extra particles poured (struck off at the rim afterwards).
    dt : float
        Time step of the fill [s].
    settle_ke_per_particle : float
        Settled when the mean kinetic energy per particle is below this [J].
    max_settle_time : float
        Give up (error) if not settled after this simulated time [s].
    fill_friction_factor : float
        Static and rolling friction are multiplied by this factor while the cloud is
        poured and settles (the mechanical compaction of a tray fill); 1 = the Table 1
        values throughout. The strike-off re-settle uses the Table 1 values.
    """

    top_side: float = 0.035
    bottom_side: float = 0.017
    height: float = 0.042
    particle_radius: float = 1.0e-3
    radius_sd: float = 0.0
    target_particles: int = PAPER_PARTICLES
    pour_excess: float = 1.12
    dt: float = 2.0e-5
    settle_ke_per_particle: float = 1.0e-12
    max_settle_time: float = 2.0
    fill_friction_factor: float = 0.3

    @property
    def volume(self) -> float:
        """Frustum volume h/3 (a² + b² + ab) [m³]."""
        a, b, h = self.top_side, self.bottom_side, self.height
        return h / 3.0 * (a * a + b * b + a * b)

    def validate(self):
        for key in ("top_side", "bottom_side", "height", "particle_radius", "dt",
                    "settle_ke_per_particle", "max_settle_time"):
            if not getattr(self, key) > 0:
                raise PlugcalError(f"block.{key} must be > 0, got {getattr(self, key)}")
        if self.top_side < self.bottom_side:
            raise PlugcalError("block.top_side must be >= block.bottom_side (an inverted frustum)")
        if self.bottom_side < 4 * self.particle_radius:
            raise PlugcalError("block.bottom_side must be at least four particle radii")
        if self.target_particles < 10:
            raise PlugcalError("block.target_particles must be >= 10")
        if not 0.0 <= self.fill_friction_factor <= 1.0:
            raise PlugcalError("block.fill_friction_factor must be in [0, 1]")
        if self.radius_sd < 0 or self.radius_sd > 0.3 * self.particle_radius:
            raise PlugcalError("block.radius_sd must be in [0, 0.3 * particle_radius]")


@dataclass
class Block:
    """A settled specimen: positions and radii of the spheres in the mould frame.

    The mould's bottom centre is the origin; z points up; the mould rim is at
    ``spec.height``.
    """

    x: np.ndarray
    r: np.ndarray
    spec: BlockSpec
    seed: int
    stats: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return len(self.r)

    @property
    def top(self) -> float:
        """Highest particle surface [m]."""
        return float((self.x[:, 2] + self.r).max())

    def save(self, path) -> Path:
        """Write the block to an ``.npz`` file atomically."""
        return atomic_savez(path, x=self.x, r=self.r, seed=np.int64(self.seed),
                            spec=json.dumps(asdict(self.spec)), stats=json.dumps(self.stats))

    @classmethod
    def load(cls, path) -> "Block":
        """Read a block written by :meth:`save`; a missing or corrupt file is a PlugcalError."""
        path = Path(path)
        if not path.is_file():
            raise PlugcalError(f"block file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as data:
                x, r = data["x"], data["r"]
                spec = BlockSpec(**json.loads(str(data["spec"])))
                seed = int(data["seed"])
                stats = json.loads(str(data["stats"]))
        except Exception as exc:  # zipfile/KeyError/ValueError: all mean "not a block"
            raise PlugcalError(f"{path}: not a valid block file ({type(exc).__name__})") from None
        if x.ndim != 2 or x.shape[1] != 3 or r.shape != (x.shape[0],) or not np.all(r > 0):
            raise PlugcalError(f"{path}: corrupt block arrays")
        return cls(x=x, r=r, spec=spec, seed=seed, stats=stats)


def block_scene(x, r, spec: BlockSpec, materials, interactions, duration, contact_radius=None,
                bonds=None, extra_walls=(), dt=None, mould=True):
    """The DEM scene of a block in its mould on the steel base plate."""
    from ..dem import FrustumMould, Options, Output, Particles, Plane, Scene

    walls = [Plane(material="steel", name="base", point=(0, 0, 0), normal=(0, 0, 1))]
    if mould:
        walls.append(FrustumMould(material="steel", name="mould", bottom_center=(0, 0, 0),
                                  bottom_side=spec.bottom_side, top_side=spec.top_side,
                                  height=spec.height))
    walls += list(extra_walls)
    half = 0.75 * spec.top_side
    zmax = max(float(x[:, 2].max()), spec.height) + 0.5 * spec.height
    domain = ((-half, -half, -4 * spec.particle_radius), (half, half, zmax))
    return Scene(materials=materials, interactions=interactions,
                 particles=Particles(x=x, r=r, material="substrate", contact_radius=contact_radius),
                 walls=walls, bonds=bonds, dt=spec.dt if dt is None else dt, duration=duration,
                 domain=domain, options=Options(), output=Output(interval=0.01))


def _settle(sim, spec, t_max, log):
    """Run until the mean kinetic energy per particle falls below the threshold."""
    def settled(s):
        return s.kinetic_energy() / s.n < spec.settle_ke_per_particle and s.time > 0.05

    sim.run(duration=t_max, callback=settled)
    ke = sim.kinetic_energy() / sim.n
    if ke >= spec.settle_ke_per_particle:
        raise PlugcalError(f"block did not settle within {t_max:g} s (kinetic energy per particle "
                           f"{ke:.3g} J > {spec.settle_ke_per_particle:.3g} J)")
    log(f"settled at t = {sim.time:.3f} s, KE/particle = {ke:.2e} J")


def pair_count_within(x, r_cut):
    """Number of pairs with centre distance < 2 r_cut (equal contact radii)."""
    from ..dem.neighbours import half_pairs

    lo = x.min(axis=0) - 1e-3
    hi = x.max(axis=0) + 1e-3
    pi, _ = half_pairs(np.ascontiguousarray(x), np.full(len(x), r_cut), 0.0, lo, hi)
    return len(pi)


def block_statistics(x, r, spec: BlockSpec, contact_radii=(1.2e-3, 1.4e-3, 1.6e-3, 1.8e-3, 2.0e-3)):
    """Particle count, packing fraction, coordination and bond counts of a block."""
    from ..dem.neighbours import half_pairs

    lo = x.min(axis=0) - 1e-3
    hi = x.max(axis=0) + 1e-3
    pi, pj = half_pairs(np.ascontiguousarray(x), r, 0.0, lo, hi)
    solid = float((4.0 / 3.0 * math.pi * r**3).sum())
    bonds = {f"{rc * 1e3:.1f}": pair_count_within(x, rc) for rc in contact_radii}
    return {
        "particles": int(len(r)),
        "paper_particles": PAPER_PARTICLES,
        "packing_fraction": solid / spec.volume,
        "mean_coordination": 2.0 * len(pi) / len(r),
        "top_m": float((x[:, 2] + r).max()),
        "bonds_by_contact_radius_mm": bonds,
        "paper_bonds": PAPER_BONDS,
        "paper_bonds_per_particle": 2.0 * PAPER_BONDS / PAPER_PARTICLES,
    }


def generate_block(spec: BlockSpec, seed: int, materials, interactions, log=print) -> Block:
    """Pour, settle and strike off a block (deterministic for a seed).

    Parameters
    ----------
    spec : BlockSpec
    seed : int
    materials, interactions : sequences of :class:`plugcal.dem.Material` /
        :class:`plugcal.dem.Interaction` with materials named ``substrate`` and ``steel``.
    log : callable
        Progress messages.
    """
    from ..dem import Simulation
    from .packing import random_cloud

    spec.validate()
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    n_pour = int(math.ceil(spec.target_particles * spec.pour_excess))
    radii = np.full(n_pour, spec.particle_radius)
    if spec.radius_sd > 0:
        radii = np.clip(rng.normal(spec.particle_radius, spec.radius_sd, n_pour),
                        spec.particle_radius - 2 * spec.radius_sd,
                        spec.particle_radius + 2 * spec.radius_sd)
    # the loose cloud (solid fraction ~0.3) needs about twice the frustum volume
    solid = float((4.0 / 3.0 * math.pi * radii**3).sum())
    column = max(0.0, solid / 0.30 - spec.volume) / spec.top_side**2
    half = spec.top_side / 2
    lo = np.array([-half, -half, 0.0])
    hi = np.array([half, half, spec.height + column + 4 * spec.particle_radius])
    x = random_cloud(radii, lo, hi, seed, frustum=((0, 0, 0), spec.bottom_side, spec.top_side, spec.height))
    if len(x) < len(radii):
        raise PlugcalError(f"could not place {len(radii)} particles in the pour region "
                           f"(placed {len(x)}); lower block.pour_excess")
    log(f"poured {len(x)} particles (cloud height {hi[2] * 1e3:.1f} mm), seed {seed}")
    from dataclasses import replace

    fill_inter = [replace(it, static_friction=it.static_friction * spec.fill_friction_factor,
                          rolling_friction=it.rolling_friction * spec.fill_friction_factor)
                  for it in interactions]
    sim = Simulation(block_scene(x, radii, spec, materials, fill_inter, duration=spec.max_settle_time))
    _settle(sim, spec, spec.max_settle_time, log)
    pos = sim.positions()
    keep = pos[:, 2] <= spec.height
    log(f"struck off {int((~keep).sum())} particles above the rim")
    x2, r2 = pos[keep], radii[keep]
    sim2 = Simulation(block_scene(x2, r2, spec, materials, interactions, duration=0.5))
    _settle(sim2, spec, 0.5, log)
    x2 = sim2.positions()
    stats = block_statistics(x2, r2, spec)
    stats.update({"seed": int(seed), "poured": int(len(radii)),
                  "fill_time_s": sim.time + sim2.time, "wall_seconds": time.perf_counter() - t0,
                  "plugcal_version": __version__})
    log(f"block: {stats['particles']} particles, packing fraction {stats['packing_fraction']:.3f}, "
        f"coordination {stats['mean_coordination']:.2f}, {stats['wall_seconds']:.1f} s")
    return Block(x=x2, r=r2, spec=spec, seed=int(seed), stats=stats)
