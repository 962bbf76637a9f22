"""The objects a DEM scene is made of (plain dataclasses, SI units throughout).

A :class:`Scene` is pure data: materials, material-pair interactions, particles, walls,
an optional bond model and numerical options. :class:`plugcal.dem.simulation.Simulation`
turns it into compiled-kernel arrays. Scene files (:mod:`plugcal.dem.scene`) parse into
these objects, and the specimen/puncture code builds them directly.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import PlugcalError


@dataclass(frozen=True)
class Material:
    """An elastic material.

    Parameters
    ----------
    name : str
    density : float
        [kg/m³]
    youngs : float
        Young's modulus E [Pa].
    poisson : float
        Poisson's ratio ν [-], in (−1, 0.5).
    """

    name: str
    density: float
    youngs: float
    poisson: float

    def __post_init__(self):
        if not self.density > 0:
            raise PlugcalError(f"material {self.name!r}: density must be > 0, got {self.density}")
        if not self.youngs > 0:
            raise PlugcalError(f"material {self.name!r}: youngs must be > 0, got {self.youngs}")
        if not -1.0 < self.poisson < 0.5:
            raise PlugcalError(f"material {self.name!r}: poisson must be in (-1, 0.5), got {self.poisson}")

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + ν)) [Pa]."""
        return self.youngs / (2.0 * (1.0 + self.poisson))


@dataclass(frozen=True)
class Interaction:
    """Contact parameters of a material pair (EDEM's three coefficients).

    ``rolling_friction`` is EDEM's standard rolling-friction coefficient μ_r (what the
    paper's Table 1 calls "dynamic friction").
    """

    a: str
    b: str
    restitution: float
    static_friction: float
    rolling_friction: float = 0.0

    def __post_init__(self):
        if not 0.0 < self.restitution <= 1.0:
            raise PlugcalError(f"interaction {self.a}-{self.b}: restitution must be in (0, 1], got {self.restitution}")
        if self.static_friction < 0 or self.rolling_friction < 0:
            raise PlugcalError(f"interaction {self.a}-{self.b}: friction coefficients must be >= 0")


NORMAL_STRESS_MODES = {"signed": 0, "absolute": 1, "legacy_api": 2}
#: what ends a bond besides its stresses (see :mod:`.bond`)
BOND_LIFETIMES = ("stress", "contact")
#: whether the bond moments act on the particles
BOND_MOMENTS = ("applied", "not_applied")
#: the relative velocity that loads the bond in shear
BOND_SHEAR_VELOCITIES = ("contact_point", "centres")


@dataclass(frozen=True)
class BondModel:
    """EDEM (legacy) "Hertz-Mindlin with bonding" parameters.

    Parameters
    ----------
    normal_stiffness, tangential_stiffness : float
        S_n, S_t per unit area [N/m³].
    critical_normal_stress, critical_tangential_stress : float
        σ_c, τ_c [Pa].
    radius : float
        Bonded-disk radius R_B [m].
    formation_time : float
        Time at which every pair with overlapping *contact* spheres is bonded [s].
    normal_stress : {"signed", "absolute", "legacy_api"}
        Form of the normal term of the breakage test (see :mod:`.bond`).
    damping_ratio : float
        Optional viscous bond damping ratio ζ [-]; EDEM has none (0).
    lifetime : {"stress", "contact"}
        ``stress``: a bond lives until its stresses break it, at any distance;
        ``contact``: it also breaks, for good, once the pair's contact spheres separate
        (centre distance > R_ci + R_cj), as EDEM evaluates contact models (bonds among
        them) only on detected contacts.
    moments : {"applied", "not_applied"}
        Whether the bond moments act on the particles (the legacy EDEM API sample
        computes them for the breakage test only).
    shear_velocity : {"contact_point", "centres"}
        The relative velocity that loads the bond in shear: at the contact point (spin
        terms included) or of the centres (legacy API sample).
    formation_radius : float or None
        Contact radius [m] that decides which pairs are bonded at formation; ``None``: the
        particles' own contact radius. With a value the network is fixed by it, whatever
        contact radius the particles carry during the run.
    """

    normal_stiffness: float
    tangential_stiffness: float
    critical_normal_stress: float
    critical_tangential_stress: float
    radius: float
    formation_time: float = 0.0
    normal_stress: str = "signed"
    damping_ratio: float = 0.0
    lifetime: str = "stress"
    moments: str = "applied"
    shear_velocity: str = "contact_point"
    formation_radius: float | None = None

    def __post_init__(self):
        for key in ("normal_stiffness", "tangential_stiffness", "critical_normal_stress",
                    "critical_tangential_stress", "radius"):
            if not getattr(self, key) > 0:
                raise PlugcalError(f"bonds.{key} must be > 0, got {getattr(self, key)}")
        if self.normal_stress not in NORMAL_STRESS_MODES:
            raise PlugcalError(f"bonds.normal_stress must be one of {sorted(NORMAL_STRESS_MODES)}, got {self.normal_stress!r}")
        if self.damping_ratio < 0:
            raise PlugcalError("bonds.damping_ratio must be >= 0")
        if self.formation_time < 0:
            raise PlugcalError("bonds.formation_time must be >= 0")
        for key, allowed in (("lifetime", BOND_LIFETIMES), ("moments", BOND_MOMENTS),
                             ("shear_velocity", BOND_SHEAR_VELOCITIES)):
            if getattr(self, key) not in allowed:
                raise PlugcalError(f"bonds.{key} must be one of {list(allowed)}, got "
                                   f"{getattr(self, key)!r}")
        if self.formation_radius is not None and not (
                isinstance(self.formation_radius, (int, float))
                and not isinstance(self.formation_radius, bool)
                and math.isfinite(self.formation_radius) and self.formation_radius > 0):
            raise PlugcalError(f"bonds.formation_radius must be a length > 0 [m] or null, got "
                               f"{self.formation_radius!r}")


def _vec(value, key) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise PlugcalError(f"{key} must be three finite numbers, got {value!r}")
    return arr


def _unit(value, key) -> np.ndarray:
    arr = _vec(value, key)
    norm = np.linalg.norm(arr)
    if norm == 0:
        raise PlugcalError(f"{key} must not be the zero vector")
    return arr / norm


@dataclass
class Wall:
    """Common wall data: a rigid body translating with a piecewise-constant velocity.

    ``velocity`` rows are ``(t_start, vx, vy, vz)`` [s, m/s]: from ``t_start`` on the wall
    moves with that velocity (until the next row); before the first row it is at rest.
    ``active`` is the time window ``(t_on, t_off)`` during which the wall exists.
    """

    material: str
    name: str = ""
    velocity: Sequence[Sequence[float]] = ()
    active: tuple[float, float] = (0.0, float("inf"))

    def velocity_at(self, t: float) -> np.ndarray:
        """Prescribed velocity at time ``t`` [m/s]."""
        v = np.zeros(3)
        for row in self.velocity:
            if t >= row[0] - 1e-15:
                v = np.asarray(row[1:4], dtype=float)
        return v

    def breakpoints(self) -> list[float]:
        """Times at which the prescribed velocity or activity changes [s]."""
        return [float(r[0]) for r in self.velocity] + [float(t) for t in self.active if np.isfinite(t)]

    def reference_point(self) -> np.ndarray:  # pragma: no cover - overridden
        raise NotImplementedError


@dataclass
class Plane(Wall):
    """Infinite plane through ``point`` with unit ``normal`` pointing into the particles' side."""

    point: Sequence[float] = (0.0, 0.0, 0.0)
    normal: Sequence[float] = (0.0, 0.0, 1.0)

    def __post_init__(self):
        self.point = _vec(self.point, f"wall {self.name!r} point")
        self.normal = _unit(self.normal, f"wall {self.name!r} normal")

    def reference_point(self):
        return self.point


@dataclass
class Cone(Wall):
    """Finite cone indenter (apex, axis into the cone, half-angle, height) with optional shank.

    Parameters
    ----------
    apex : (3,) float
        Tip position [m].
    axis : (3,) float
        Unit vector from the apex into the cone (up, for an indenter pointing down).
    half_angle : float
        Half of the included angle [degrees], in (0, 90).
    height : float
        Apex-to-base distance [m]; base radius = height · tan(half_angle).
    shank_height : float
        Length of the cylindrical shank above the base [m] (0 = flat base disk).
    """

    apex: Sequence[float] = (0.0, 0.0, 0.0)
    axis: Sequence[float] = (0.0, 0.0, 1.0)
    half_angle: float = 30.0
    height: float = 0.01
    shank_height: float = 0.0

    def __post_init__(self):
        self.apex = _vec(self.apex, f"wall {self.name!r} apex")
        self.axis = _unit(self.axis, f"wall {self.name!r} axis")
        if not 0.0 < self.half_angle < 90.0:
            raise PlugcalError(f"wall {self.name!r}: half_angle must be in (0, 90) degrees, got {self.half_angle}")
        if not self.height > 0:
            raise PlugcalError(f"wall {self.name!r}: height must be > 0")
        if self.shank_height < 0:
            raise PlugcalError(f"wall {self.name!r}: shank_height must be >= 0")

    @property
    def base_radius(self) -> float:
        """Radius of the cone base [m]."""
        return self.height * np.tan(np.radians(self.half_angle))

    def reference_point(self):
        return self.apex


@dataclass
class FrustumMould(Wall):
    """Open-top square-frustum mould (a plug-tray cell): four inclined sides and a bottom.

    The axis is +z. ``bottom_side`` and ``top_side`` are the inner side lengths [m] at the
    bottom and at ``height`` [m] above ``bottom_center``.
    """

    bottom_center: Sequence[float] = (0.0, 0.0, 0.0)
    bottom_side: float = 0.017
    top_side: float = 0.035
    height: float = 0.042

    def __post_init__(self):
        self.bottom_center = _vec(self.bottom_center, f"wall {self.name!r} bottom_center")
        for key in ("bottom_side", "top_side", "height"):
            if not getattr(self, key) > 0:
                raise PlugcalError(f"wall {self.name!r}: {key} must be > 0")

    def planes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(point, inward unit normal) of the bottom and the four side planes."""
        c = self.bottom_center
        b2, a2, h = self.bottom_side / 2, self.top_side / 2, self.height
        slope = (a2 - b2)
        length = np.hypot(h, slope)
        out = [(c.copy(), np.array([0.0, 0.0, 1.0]))]
        for ax, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):
            point = c.copy()
            point[ax] += sign * b2
            normal = np.zeros(3)
            normal[ax] = -sign * h / length
            normal[2] = slope / length
            out.append((point, normal))
        return out

    def reference_point(self):
        return self.bottom_center


@dataclass
class Particles:
    """Spheres, struct-of-arrays, in the caller's order (ids are row numbers).

    ``x, v, w`` are (N, 3) [m, m/s, rad/s]; ``r`` and ``contact_radius`` (N,) [m];
    ``material`` (N,) names; ``fixed`` (N,) bool (fixed particles never move).
    """

    x: np.ndarray
    r: np.ndarray
    v: np.ndarray | None = None
    w: np.ndarray | None = None
    contact_radius: np.ndarray | None = None
    material: np.ndarray | None = None
    fixed: np.ndarray | None = None

    def __post_init__(self):
        self.x = np.ascontiguousarray(self.x, dtype=float).reshape(-1, 3)
        n = self.x.shape[0]
        self.r = np.broadcast_to(np.asarray(self.r, dtype=float), (n,)).copy()
        self.v = np.zeros((n, 3)) if self.v is None else np.asarray(self.v, dtype=float).reshape(n, 3).copy()
        self.w = np.zeros((n, 3)) if self.w is None else np.asarray(self.w, dtype=float).reshape(n, 3).copy()
        cr = self.r if self.contact_radius is None else self.contact_radius
        self.contact_radius = np.broadcast_to(np.asarray(cr, dtype=float), (n,)).copy()
        self.fixed = np.zeros(n, bool) if self.fixed is None else np.broadcast_to(np.asarray(self.fixed, bool), (n,)).copy()
        if self.material is not None:
            self.material = np.broadcast_to(np.asarray(self.material, dtype=object), (n,)).copy()
        if n == 0:
            raise PlugcalError("particles: the scene has no particles")
        for key in ("x", "v", "w"):
            if not np.all(np.isfinite(getattr(self, key))):
                raise PlugcalError(f"particles: column {key} has a non-finite value")
        if not np.all(self.r > 0):
            bad = int(np.argmin(self.r))
            raise PlugcalError(f"particles: radius must be > 0 (row {bad}: r = {self.r[bad]})")
        if not np.all(self.contact_radius >= self.r):
            bad = int(np.argmin(self.contact_radius - self.r))
            raise PlugcalError(f"particles: contact_radius must be >= radius (row {bad})")

    def __len__(self) -> int:
        return self.x.shape[0]


@dataclass
class Options:
    """Numerical options and the model-interpretation switches (EDEM-parity defaults).

    Parameters
    ----------
    clamp_normal_force : bool
        Forbid an attractive total normal force at the end of a damped contact (LIGGGHTS
        ``limitForce``). EDEM documents none; off keeps the input restitution exact.
    max_overlap_fraction : float
        Stop with an error when an overlap exceeds this fraction of the smaller radius.
    skin : float or None
        Verlet skin [m]; default 0.2 × the mean radius.
    lost_particles : {"error", "remove"}
        What happens to a particle that leaves the domain: stop with an error, or delete
        it as EDEM does (counted in the summary).
    threads : int
        Threads of the bond update pass (numba ``prange``); contacts, walls and the
        integration stay serial. One by default: the workflow runs one job per core.
        Results agree between thread counts to round-off, not bit for bit.
    auto_dt_bond_fraction, auto_dt_rayleigh_fraction : float
        ``dt: auto`` = min(``auto_dt_rayleigh_fraction`` × the Rayleigh time,
        ``auto_dt_bond_fraction`` × the bond network's stability limit 2/ω_max); each in
        (0, 1). 0.15 and 0.5: the Rayleigh time does not see a contact stiffened by its
        load, and at 0.2 of it the contacts under the cone went unstable late in the
        stroke at some design points (peak force up to 52 % low; ``max_contact_stability``
        below now stops such a run); 0.5 of the bond limit agreed with 0.35 and 0.25
        wherever the contacts stayed stable (docs/puncture.md "Time step across the design").
    max_contact_stability : float
        Stop with an error when a contact's two-body frequency ω (normal, or tangential
        with the spins; Hertz stiffness at the current overlap) exceeds this limit / dt:
        the step has become too large for a contact under load, which the Rayleigh time
        does not see. 1.0 (the measured onset of the instability was 1.0–1.1); 0 switches
        the check off.
    """

    clamp_normal_force: bool = False
    max_overlap_fraction: float = 0.5
    skin: float | None = None
    lost_particles: str = "error"
    threads: int = 1
    auto_dt_bond_fraction: float = 0.5
    auto_dt_rayleigh_fraction: float = 0.15
    max_contact_stability: float = 1.0

    def __post_init__(self):
        if self.lost_particles not in ("error", "remove"):
            raise PlugcalError(f"options.lost_particles must be 'error' or 'remove', got {self.lost_particles!r}")
        if not self.max_overlap_fraction > 0:
            raise PlugcalError("options.max_overlap_fraction must be > 0")
        if not self.max_contact_stability >= 0:
            raise PlugcalError(f"options.max_contact_stability must be >= 0 (0 = off), got "
                               f"{self.max_contact_stability!r}")
        if isinstance(self.threads, bool) or not isinstance(self.threads, int) or self.threads < 1:
            raise PlugcalError(f"options.threads must be an integer >= 1, got {self.threads!r}")
        for key in ("auto_dt_bond_fraction", "auto_dt_rayleigh_fraction"):
            if not 0.0 < getattr(self, key) < 1.0:
                raise PlugcalError(f"options.{key} must be in (0, 1), got {getattr(self, key)!r}")


@dataclass
class Output:
    """What to record: every ``interval`` seconds, wall forces, bond counts, tracked ids."""

    interval: float = 1e-3
    track: Sequence[int] = ()
    vtk: bool = False
    vtk_interval: float | None = None


@dataclass
class Scene:
    """A complete DEM problem (see ``docs/scene-format.md`` for the file form)."""

    materials: Sequence[Material]
    interactions: Sequence[Interaction]
    particles: Particles
    walls: Sequence[Wall] = ()
    bonds: BondModel | None = None
    gravity: Sequence[float] = (0.0, 0.0, -9.81)
    dt: float | str = "auto"
    duration: float = 0.0
    domain: tuple[Sequence[float], Sequence[float]] | None = None
    options: Options = field(default_factory=Options)
    output: Output = field(default_factory=Output)
    default_material: str | None = None
