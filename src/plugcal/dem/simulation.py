"""Python driver around the compiled kernels: set-up, output cadence, bonds, failures.

:class:`Simulation` converts a :class:`~plugcal.dem.model.Scene` into kernel arrays,
sorts particles spatially once (measured 1.4× on randomly ordered input), and advances
in compiled chunks that end at output times, wall-schedule breakpoints and the bond
formation time. Nothing runs in Python per step.
"""

from __future__ import annotations

import contextlib
import math
import time as _time
from dataclasses import dataclass

import numba
import numpy as np

from .. import interrupts
from ..errors import PlugcalError
from . import settings  # noqa: F401  (configures the numba cache before numba compiles)
from .bond import BOND_PARAM_WIDTH, bond_arrays, bond_parameters
from .contact import pair_table
from .engine import (LEFT_DOMAIN, NAN, OK, PAIR_OVERLAP, PAIR_UNSTABLE, WALL_OVERLAP,
                     WALL_UNSTABLE, advance, compute_forces)
from .model import NORMAL_STRESS_MODES, Cone, FrustumMould, Plane, Scene
from .neighbours import half_pairs, merge_history, wall_candidates
from .properties import bond_network_frequency, bond_time_limit, rayleigh_time
from .walls import CONE, GEOM_WIDTH, PLANE

class SimulationError(PlugcalError):
    """The run became unphysical (NaN, particle lost, overlap too large)."""


class UnstableStepError(SimulationError):
    """A contact under load became too stiff for the time step (``max_contact_stability``).

    ``dt`` [s] is the step, ``time`` [s] when it happened and ``stability`` the largest
    contact ω·dt since the last output (at or above the limit) [-].
    """

    def __init__(self, message, dt, time, stability):
        super().__init__(message)
        self.dt = dt
        self.time = time
        self.stability = stability


@dataclass
class Record:
    """One output sample."""

    time: float
    step: int
    wall_force: np.ndarray       # (W, 3) reaction on each wall at the sample step [N]
    wall_force_mean: np.ndarray  # (W, 3) mean over the interval since the last sample [N]
    wall_torque: np.ndarray      # (W, 3) about each wall's reference point [N m]
    wall_position: np.ndarray    # (W, 3) reference point position [m]
    bonds_intact: int
    bonds_broken: int
    contacts: int
    kinetic_energy: float        # translational + rotational [J]
    lost_particles: int          # removed so far because they left the domain
    contact_stability: float     # largest contact omega*dt since the last sample [-]


class Simulation:
    """A running DEM simulation of a :class:`Scene`.

    Parameters
    ----------
    scene : Scene
        The problem. It is not modified.

    Notes
    -----
    Particle ids in every public array and output are the row numbers of
    ``scene.particles``; the internal order is a spatial sort.
    """

    def __init__(self, scene: Scene):
        available = numba.config.NUMBA_NUM_THREADS
        if scene.options.threads > available:
            raise PlugcalError(f"options.threads = {scene.options.threads} exceeds the "
                               f"{available} threads numba may use (NUMBA_NUM_THREADS)")
        self.scene = scene
        self.time = 0.0
        self._velocity_override: dict[int, np.ndarray] = {}
        self._active_override: dict[int, bool] = {}
        self._setup_materials()
        self._setup_particles()
        self._setup_walls()
        self._setup_domain()
        self._setup_dt()
        self.time = 0.0
        self.step = 0
        self.records: list[Record] = []
        self.tracked: list[np.ndarray] = []
        self.bonds_formed = 0
        self.bonds_broken = 0
        self.rebuilds = 0
        self.contacts = 0
        self.wall_seconds = 0.0
        self._bonds_pending = scene.bonds is not None
        # bond columns: the first _nb are in use (intact, or broken since the last
        # neighbour rebuild, which moves broken bonds behind them); _bid is each
        # column's formation index
        self._nb = 0
        self._bi = np.zeros(0, np.int64)
        self._bj = np.zeros(0, np.int64)
        self._bid = np.zeros(0, np.int64)
        self._bstate, self._bwork = bond_arrays(0)
        self._bintact = np.zeros(0, np.bool_)
        self._bparams = np.zeros(BOND_PARAM_WIDTH)
        self._info = np.zeros(5, np.int64)
        self._stab = np.zeros(1)       # largest contact omega*dt since the last record
        self._stab_recorded = 0.0      # ... over the records already taken
        self._next_output = None
        self._rebuild_lists()
        self._compute_forces()

    # ------------------------------------------------------------------ set-up
    def _setup_materials(self):
        sc = self.scene
        self.material_names = [m.name for m in sc.materials]
        if len(set(self.material_names)) != len(self.material_names):
            raise PlugcalError("materials: duplicate material name")
        self._mat_index = {n: k for k, n in enumerate(self.material_names)}
        for it in sc.interactions:
            for name in (it.a, it.b):
                if name not in self._mat_index:
                    raise PlugcalError(f"interactions: unknown material {name!r}")
        # by named columns, each filled by the law that reads it (dem/contact/)
        self._mtab, self._have_pair = pair_table(sc.materials, sc.interactions, self._mat_index)

    def _material_ids(self, names, where):
        ids = np.empty(len(names), np.int64)
        for k, name in enumerate(names):
            if name not in self._mat_index:
                raise PlugcalError(f"{where}: unknown material {name!r}")
            ids[k] = self._mat_index[name]
        return ids

    def _setup_particles(self):
        sc = self.scene
        p = sc.particles
        n = len(p)
        names = p.material if p.material is not None else np.array([sc.default_material or self.material_names[0]] * n, dtype=object)
        mat = self._material_ids(names, "particles")
        for a in np.unique(mat):
            for b in np.unique(mat):
                if not self._have_pair[a, b]:
                    raise PlugcalError(f"interactions: no entry for the pair "
                                       f"[{self.material_names[a]}, {self.material_names[b]}]")
        dens = np.array([sc.materials[k].density for k in mat])
        mass = dens * 4.0 / 3.0 * math.pi * p.r**3
        inertia = 0.4 * mass * p.r**2
        # one-off spatial sort (cell order) for cache locality
        cell = 2.0 * float(p.r.max())
        key = np.floor((p.x - p.x.min(axis=0)) / cell).astype(np.int64)
        order = np.lexsort((key[:, 0], key[:, 1], key[:, 2]))
        self._order = order                      # internal -> id
        self._rank = np.empty(n, np.int64)       # id -> internal
        self._rank[order] = np.arange(n)
        self.n = n
        self._pos = np.ascontiguousarray(p.x[order])
        self._vel = np.ascontiguousarray(p.v[order])
        self._omg = np.ascontiguousarray(p.w[order])
        self._rad = np.ascontiguousarray(p.r[order])
        self._crad = np.ascontiguousarray(p.contact_radius[order])
        self._mat = np.ascontiguousarray(mat[order])
        fixed = p.fixed[order]
        self._mass = np.where(fixed, np.inf, mass[order])
        self._inertia = np.where(fixed, np.inf, inertia[order])
        self._invm = np.where(fixed, 0.0, 1.0 / mass[order])
        self._invI = np.where(fixed, 0.0, 1.0 / inertia[order])
        self._vel[fixed] = 0.0
        self._omg[fixed] = 0.0
        self._frc = np.zeros((n, 3))
        self._trq = np.zeros((n, 3))
        self._rollm = np.zeros(n)
        self._xref = self._pos.copy()
        self._gravity = np.asarray(sc.gravity, dtype=float).reshape(3)
        self.skin = sc.options.skin if sc.options.skin is not None else 0.2 * float(p.r.mean())
        if not self.skin > 0:
            raise PlugcalError("options.skin must be > 0")

    def _setup_walls(self):
        sc = self.scene
        kinds, geoms, mats, owners = [], [], [], []
        refs = []
        self.wall_names = []
        for w_id, wall in enumerate(sc.walls):
            name = wall.name or f"wall{w_id}"
            if name in self.wall_names:
                raise PlugcalError(f"walls: duplicate wall name {name!r}")
            self.wall_names.append(name)
            mid = self._material_ids([wall.material], f"wall {name!r}")[0]
            for a in np.unique(self._mat):
                if not self._have_pair[a, mid]:
                    raise PlugcalError(f"interactions: no entry for the pair "
                                       f"[{self.material_names[a]}, {wall.material}]")
            refs.append(np.asarray(wall.reference_point(), float))
            if isinstance(wall, Plane):
                prims = [(PLANE, np.r_[wall.point, wall.normal, 0, 0, 0])]
            elif isinstance(wall, Cone):
                prims = [(CONE, np.r_[wall.apex, wall.axis, wall.height, wall.base_radius,
                                      wall.shank_height])]
            elif isinstance(wall, FrustumMould):
                prims = [(PLANE, np.r_[pt, nrm, 0, 0, 0]) for pt, nrm in wall.planes()]
            else:
                raise PlugcalError(f"walls: unsupported wall type {type(wall).__name__}")
            for kind, geom in prims:
                kinds.append(kind)
                geoms.append(geom)
                mats.append(mid)
                owners.append(w_id)
        k = len(kinds)
        self._wkind = np.array(kinds, np.int64).reshape(k)
        self._wgeom = np.array(geoms, float).reshape(k, GEOM_WIDTH)
        self._wmat = np.array(mats, np.int64).reshape(k)
        self._wowner = np.array(owners, np.int64).reshape(k)
        self._wref = np.array(refs, float).reshape(len(sc.walls), 3)
        self._wvel = np.zeros((k, 3))
        self._wdisp = np.zeros((k, 3))
        self._wdisp_ref = np.zeros((k, 3))
        self._wactive = np.ones(k, np.bool_)
        self._wforce = np.zeros((len(sc.walls), 3))
        self._wtorque = np.zeros((len(sc.walls), 3))
        self._wforce_sum = np.zeros((len(sc.walls), 3))
        self._apply_wall_schedule()

    def _setup_domain(self):
        sc = self.scene
        if sc.domain is not None:
            lo, hi = (np.asarray(v, float).reshape(3) for v in sc.domain)
            if not np.all(hi > lo):
                raise PlugcalError("domain: every upper bound must exceed the lower bound")
        else:
            pts = [self._pos]
            for wall in sc.walls:
                pts.append(np.asarray(wall.reference_point(), float)[None, :])
                if isinstance(wall, FrustumMould):
                    top = wall.bottom_center + [0, 0, wall.height]
                    pts.append(np.array([top + [wall.top_side / 2, wall.top_side / 2, 0],
                                         top - [wall.top_side / 2, wall.top_side / 2, 0]]))
            allp = np.vstack(pts)
            lo, hi = allp.min(axis=0), allp.max(axis=0)
            pad = np.maximum(0.5 * (hi - lo), 10.0 * float(self._rad.max()))
            lo, hi = lo - pad, hi + pad
        outside = np.any((self._pos < lo) | (self._pos > hi), axis=1)
        if outside.any():
            raise PlugcalError(f"domain: particle {int(self._order[np.argmax(outside)])} starts outside the domain")
        self._lo, self._hi = lo, hi

    def _setup_dt(self):
        sc = self.scene
        t_r = min(rayleigh_time(r, sc.materials[m].density, sc.materials[m].youngs,
                                sc.materials[m].poisson)
                  for r, m in {(float(r), int(m)) for r, m in zip(self._rad, self._mat)})
        self.rayleigh_time = t_r
        self.dt_stable = t_r
        bond_limit = math.inf
        if sc.bonds is not None:
            # the bond network only exists later; estimate it now on the worst case
            # (bonds to every contact-radius neighbour) so a bad dt fails before running
            bi, bj = half_pairs(self._pos, self._formation_radii(), 0.0, self._lo, self._hi)
            bond_limit = self._bond_limit(bi, bj)
            self.dt_stable = min(t_r, bond_limit)
        self.dt_auto = min(sc.options.auto_dt_rayleigh_fraction * t_r,
                           sc.options.auto_dt_bond_fraction * bond_limit)
        if sc.dt == "auto":
            self.dt = self.dt_auto
        else:
            try:
                self.dt = float(sc.dt)
            except (TypeError, ValueError):
                raise PlugcalError(f"dt must be a number or 'auto', got {sc.dt!r}") from None
            if not self.dt > 0:
                raise PlugcalError(f"dt must be > 0, got {sc.dt}")
            if self.dt > self.dt_stable:
                raise PlugcalError(
                    f"unstable time step: dt = {self.dt:.3g} s exceeds the stability estimate "
                    f"{self.dt_stable:.3g} s (Rayleigh time {t_r:.3g} s, bond network included); "
                    f"use a smaller dt or dt: auto (= {self.dt_auto:.3g} s)")

    def _bond_limit(self, bi, bj):
        b = self.scene.bonds
        p = bond_parameters(b.normal_stiffness, b.tangential_stiffness, b.radius,
                            b.critical_normal_stress, b.critical_tangential_stress)
        # the network's own highest frequency (Lanczos on the bond kernel), 1.3-1.6x
        # the dt of a Gershgorin bound on the paper's blocks; the bound if ARPACK fails
        omega = bond_network_frequency(bi, bj, self._pos, self._rad, self._invm, self._invI,
                                       b.normal_stiffness, b.tangential_stiffness, b.radius)
        return bond_time_limit(bi, bj, self._pos, self._mass, self._inertia, self._rad,
                               p[0], p[1], p[2], p[3], damping_ratio=b.damping_ratio, omega=omega)

    # ------------------------------------------------------------- internals
    def _apply_wall_schedule(self):
        """Set wall velocities and activity for the coming step.

        The schedule is evaluated at the middle of the next step, so a breakpoint that falls
        inside a step applies from the step nearest to it. Returns True if any wall's
        activity changed (the wall-candidate list must then be rebuilt).
        """
        t = self.time + 0.5 * self.dt if hasattr(self, "dt") else self.time
        changed = False
        for k, owner in enumerate(self._wowner):
            wall = self.scene.walls[owner]
            v = self._velocity_override.get(owner)
            self._wvel[k] = wall.velocity_at(t) if v is None else v
            act = self._active_override.get(owner)
            t_on, t_off = wall.active
            new = (t_on <= t < t_off) if act is None else act
            changed |= bool(new) != bool(self._wactive[k])
            self._wactive[k] = new
        return changed

    def _rebuild_lists(self):
        """Rebuild the pair and wall-candidate lists now, carrying the spring history over."""
        pi, pj = half_pairs(self._pos, self._rad, self.skin, self._lo, self._hi)
        cp, ck = wall_candidates(self._pos, self._rad, self.skin, self._wkind, self._wgeom,
                                 self._wdisp, self._wactive)
        if hasattr(self, "_pi"):
            self._psh = merge_history(self._pi, self._pj, self._psh, pi, pj)
            self._csh = merge_history(self._cp, self._ck, self._csh, cp, ck)
        else:
            self._psh = np.zeros((len(pi), 3))
            self._csh = np.zeros((len(cp), 3))
        self._pi, self._pj, self._cp, self._ck = pi, pj, cp, ck
        self._xref[:] = self._pos
        self._wdisp_ref[:] = self._wdisp

    def _force_pass(self, nbonds=0, pairs=None, dt=None):
        """One :func:`~plugcal.dem.engine.compute_forces` call on this simulation's arrays:
        its first ``nbonds`` bonds, its pair list or ``pairs`` = (pi, pj, shear), its time
        step or ``dt`` [s]. Returns what the kernel returns; ``info`` is left to the caller.
        """
        pi, pj, psh = (self._pi, self._pj, self._psh) if pairs is None else pairs
        opt = self.scene.options
        return compute_forces(
            self._pos, self._vel, self._omg, self._frc, self._trq, self._rollm, self._rad,
            self._invm, self._mat, self._gravity, self._mtab, pi, pj, psh,
            nbonds, self._bi, self._bj, self._bstate, self._bintact, self._bwork, self._bparams,
            self._invI, self._wkind, self._wgeom, self._wmat, self._wvel, self._wdisp, self._wactive,
            self._wowner, self._wref, self._cp, self._ck, self._csh, self._wforce,
            self._wtorque, self.dt if dt is None else dt, opt.clamp_normal_force,
            opt.max_overlap_fraction, opt.max_contact_stability, self._info)

    def _compute_forces(self):
        # the forces of the initial state (before any bond has formed)
        self.contacts, _, w2 = self._force_pass()
        self._stab[0] = max(self._stab[0], math.sqrt(w2) * self.dt)
        self._check_info()

    def _check_info(self, steps_done=0):
        code = int(self._info[0])
        if code == OK:
            return
        step = self.step + steps_done
        t = step * self.dt
        i = int(self._order[self._info[2]])
        if code == NAN:
            what = f"particle {i} has a NaN position"
        elif code == LEFT_DOMAIN:
            what = f"particle {i} left the domain {self._lo.tolist()}..{self._hi.tolist()}"
        elif code == PAIR_OVERLAP:
            what = (f"particles {i} and {int(self._order[self._info[3]])} overlap by more than "
                    f"{self.scene.options.max_overlap_fraction:g} of the radius")
        elif code == WALL_OVERLAP:
            what = (f"particle {i} overlaps wall {self.wall_names[self._wowner[self._info[3]]]!r} "
                    f"by more than {self.scene.options.max_overlap_fraction:g} of its radius")
        else:
            other = (f"particle {int(self._order[self._info[3]])}" if code == PAIR_UNSTABLE else
                     f"wall {self.wall_names[self._wowner[self._info[3]]]!r}")
            lim = self.scene.options.max_contact_stability
            raise UnstableStepError(
                f"unstable time step at step {step} (t = {t:.6g} s): the contact of particle "
                f"{i} with {other} is stiffer under load than dt = {self.dt:.3g} s can "
                f"integrate (omega*dt > {lim:g}, options.max_contact_stability); reduce dt",
                self.dt, t, float(self._stab[0]))
        raise SimulationError(f"simulation failed at step {step} (t = {t:.6g} s): {what}; "
                              f"reduce dt (now {self.dt:.3g} s) or check the set-up")

    # ---------------------------------------------------------------- bonds
    def _formation_radii(self):
        """Per-particle radii [m] whose overlap decides bond formation (internal order)."""
        fr = self.scene.bonds.formation_radius
        return self._crad if fr is None else np.maximum(self._rad, fr)

    def form_bonds(self):
        """Bond every pair whose contact spheres overlap now (stress-free, once).

        The spheres are those of ``bonds.formation_radius`` where it is set. With
        ``bonds.lifetime: contact`` each bond also gets its separation cutoff, the sum of
        its particles' contact radii (a bond formed beyond it breaks at the first step).
        """
        b = self.scene.bonds
        if b is None:
            raise PlugcalError("the scene has no bonds block")
        bi, bj = half_pairs(self._pos, self._formation_radii(), 0.0, self._lo, self._hi)
        with self._threads():
            limit = self._bond_limit(bi, bj)
        if self.dt > limit:
            raise PlugcalError(f"unstable time step: dt = {self.dt:.3g} s exceeds the bond-network "
                               f"stability limit {limit:.3g} s")
        self._nb = len(bi)
        self._bi, self._bj = bi, bj
        self._bid = np.arange(self._nb)
        cut2 = (self._crad[bi] + self._crad[bj]) ** 2 if b.lifetime == "contact" else None
        self._bstate, self._bwork = bond_arrays(self._nb, cut2)
        self._bintact = np.ones(self._nb, np.bool_)
        self._bparams = bond_parameters(b.normal_stiffness, b.tangential_stiffness, b.radius,
                                        b.critical_normal_stress, b.critical_tangential_stress,
                                        NORMAL_STRESS_MODES[b.normal_stress], b.damping_ratio,
                                        apply_moments=b.moments == "applied",
                                        contact_point_velocity=b.shear_velocity == "contact_point",
                                        separation_cutoff=cut2 is not None)
        self.bonds_formed = self._nb
        self._bonds_pending = False
        return self._nb

    def bonds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Bonded pairs as particle ids ``(i, j, intact)``, in formation order."""
        col = np.empty_like(self._bid)
        col[self._bid] = np.arange(len(self._bid))
        return self._order[self._bi[col]], self._order[self._bj[col]], self._bintact[col]

    # ------------------------------------------------------------------ walls
    def wall_index(self, name: str) -> int:
        """Index of a wall by name."""
        try:
            return self.wall_names.index(name)
        except ValueError:
            raise PlugcalError(f"no wall named {name!r}") from None

    def set_wall_velocity(self, name: str, velocity) -> None:
        """Override the prescribed velocity of a wall from now on [m/s]."""
        self._velocity_override[self.wall_index(name)] = np.asarray(velocity, float).reshape(3)
        self._apply_wall_schedule()

    def set_wall_active(self, name: str, active: bool) -> None:
        """Switch a wall on or off from now on (e.g. remove a mould)."""
        self._active_override[self.wall_index(name)] = bool(active)
        if self._apply_wall_schedule():
            # the wall-candidate list depends on activity; the forces of the current step
            # are kept (a removed wall's last reaction acts for the next half kick only)
            self._rebuild_lists()

    def wall_position(self, name: str) -> np.ndarray:
        """Current position of a wall's reference point [m]."""
        w = self.wall_index(name)
        k = int(np.argmax(self._wowner == w))
        return self._wref[w] + self._wdisp[k]

    def wall_force(self, name: str) -> np.ndarray:
        """Reaction force of the particles on a wall at the last step [N]."""
        return self._wforce[self.wall_index(name)].copy()

    # ------------------------------------------------------------- state views
    def positions(self):
        """(N, 3) positions [m] in id order."""
        return self._pos[self._rank]

    def velocities(self):
        """(N, 3) velocities [m/s] in id order."""
        return self._vel[self._rank]

    def angular_velocities(self):
        """(N, 3) angular velocities [rad/s] in id order."""
        return self._omg[self._rank]

    def radii(self):
        """(N,) physical radii [m] in id order."""
        return self._rad[self._rank]

    def kinetic_energy(self) -> float:
        """Translational + rotational kinetic energy of the free particles [J]."""
        free = self._invm > 0
        m = self._mass[free]
        ii = self._inertia[free]
        return float(0.5 * (m * (self._vel[free] ** 2).sum(1)).sum()
                     + 0.5 * (ii * (self._omg[free] ** 2).sum(1)).sum())

    def contact_pairs(self):
        """Currently overlapping particle pairs as ids ``(i, j)`` (physical radii)."""
        d = np.linalg.norm(self._pos[self._pj] - self._pos[self._pi], axis=1)
        touch = d < self._rad[self._pi] + self._rad[self._pj]
        return self._order[self._pi[touch]], self._order[self._pj[touch]]

    # ------------------------------------------------------------------- run
    def _steps_to(self, t) -> int:
        """The step index nearest to time ``t``."""
        return int(math.floor(t / self.dt + 0.5))

    def _next_stop(self, end_step) -> int:
        """Step at which the next chunk ends: an output time, a wall-schedule breakpoint,
        the bond formation time or the end, whichever comes first."""
        stops = [end_step]
        if self._next_output is not None:
            stops.append(self._next_output)
        for wall in self.scene.walls:
            stops += [k for k in map(self._steps_to, wall.breakpoints()) if k > self.step]
        if self._bonds_pending:
            k = self._steps_to(self.scene.bonds.formation_time)
            if k > self.step:
                stops.append(k)
        return min(stops)

    def run(self, duration: float | None = None, callback=None, until: float | None = None):
        """Advance the simulation.

        Parameters
        ----------
        duration : float, optional
            Time to advance [s]; default the scene's ``duration``.
        callback : callable, optional
            ``callback(sim)`` after every chunk; return True to stop early.
        until : float, optional
            Absolute end time [s] (instead of ``duration``).

        Notes
        -----
        Times are kept as step counts: an output is taken at the step nearest to each
        multiple of ``output.interval`` and at the end of the run.
        """
        # a signal during a compiled chunk is raised between chunks (plugcal.interrupts)
        with self._threads(), interrupts.deferred():
            return self._run(duration, callback, until)

    @contextlib.contextmanager
    def _threads(self):
        # numba's thread count is per calling thread; set ours for the kernels, then restore
        previous = numba.get_num_threads()
        numba.set_num_threads(self.scene.options.threads)
        try:
            yield
        finally:
            numba.set_num_threads(previous)

    def _run(self, duration, callback, until):
        t_end = until if until is not None else self.time + (self.scene.duration if duration is None else duration)
        end_step = self._steps_to(t_end)
        interval = self.scene.output.interval
        if interval and interval > 0:
            self._output_k = math.floor(self.step * self.dt / interval + 1e-9)
            self._advance_output_time(interval)
        else:
            self._next_output = None
        while self.step < end_step:
            if self._bonds_pending and self.step >= self._steps_to(self.scene.bonds.formation_time):
                self.form_bonds()
            if self._apply_wall_schedule():
                self._rebuild_lists()
            n = max(1, self._next_stop(end_step) - self.step)
            self._wforce_sum[:] = 0.0
            t0 = _time.perf_counter()
            (done, self.contacts, broken, rebuilds, self._nb, self._pi, self._pj, self._psh, self._cp,
             self._ck, self._csh) = advance(
                n, self.dt, self._gravity, self._pos, self._vel, self._omg, self._frc,
                self._trq, self._rollm, self._rad, self._invm, self._invI, self._mat,
                self._mtab, self._pi, self._pj, self._psh, self._xref, self.skin, self._lo,
                self._hi, self._nb, self._bi, self._bj, self._bstate, self._bintact,
                self._bid, self._bwork, self._bparams, self._wkind, self._wgeom, self._wmat, self._wvel,
                self._wdisp, self._wactive, self._wowner, self._wref, self._wdisp_ref, self._cp, self._ck,
                self._csh, self._wforce, self._wtorque, self._wforce_sum,
                self.scene.options.clamp_normal_force, self.scene.options.max_overlap_fraction,
                self.scene.options.max_contact_stability,
                self.scene.options.lost_particles == "remove", self._stab, self._info)
            self.wall_seconds += _time.perf_counter() - t0
            self.bonds_broken += int(broken)
            self.rebuilds += int(rebuilds)
            self._check_info(done)
            interrupts.check()
            self.step += done
            self.time = self.step * self.dt
            mean = self._wforce_sum / max(done, 1)
            if self._next_output is not None and (self.step >= self._next_output or self.step >= end_step):
                self._record(mean)
                self._advance_output_time(interval)
            if callback is not None and callback(self):
                break
        return self

    def _advance_output_time(self, interval):
        """Next output: the first multiple k·interval whose nearest step lies ahead."""
        while self._steps_to(self._output_k * interval) <= self.step:
            self._output_k += 1
        self._next_output = self._steps_to(self._output_k * interval)

    def _record(self, mean_force):
        k_of_wall = [int(np.argmax(self._wowner == w)) for w in range(len(self.wall_names))]
        pos = np.array([self._wref[w] + self._wdisp[k] for w, k in enumerate(k_of_wall)]).reshape(-1, 3)
        self.records.append(Record(
            time=self.time, step=self.step, wall_force=self._wforce.copy(),
            wall_force_mean=mean_force.copy(), wall_torque=self._wtorque.copy(),
            wall_position=pos, bonds_intact=int(self._bintact.sum()),
            bonds_broken=self.bonds_broken, contacts=int(self.contacts),
            kinetic_energy=self.kinetic_energy(), lost_particles=self.lost_particles,
            contact_stability=float(self._stab[0])))
        self._stab_recorded = self.max_contact_stability
        self._stab[0] = 0.0
        track = self.scene.output.track
        if len(track):
            idx = self._rank[np.asarray(track, np.int64)]
            self.tracked.append(np.column_stack([
                np.full(len(idx), self.time), np.asarray(track), self._pos[idx], self._vel[idx],
                self._omg[idx]]))

    # ------------------------------------------------------------ summaries
    @property
    def max_contact_stability(self) -> float:
        """Largest contact ω·dt so far (the stability monitor's quantity) [-]."""
        return max(self._stab_recorded, float(self._stab[0]))

    @property
    def lost_particles(self) -> int:
        """Particles removed because they left the domain (``lost_particles: remove``)."""
        return int(self._info[4])

    def summary(self) -> dict:
        """Run statistics for ``summary.json``."""
        ps = self.n * self.step / self.wall_seconds if self.wall_seconds > 0 else None
        return {"particles": self.n, "steps": self.step, "dt_s": self.dt, "time_s": self.time,
                "rayleigh_time_s": self.rayleigh_time, "dt_stable_s": self.dt_stable,
                "wall_seconds": self.wall_seconds, "particle_steps_per_second": ps,
                "bonds_formed": self.bonds_formed, "bonds_broken": self.bonds_broken,
                "contacts": int(self.contacts), "neighbour_rebuilds": self.rebuilds,
                "lost_particles": self.lost_particles,
                "max_contact_stability": self.max_contact_stability,
                "skin_m": self.skin}
