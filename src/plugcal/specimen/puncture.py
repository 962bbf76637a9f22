"""The virtual cone puncture test of a bonded block (the texture-analyser test, Fig. 2).

Sequence (paper: TMS-Pro, 30 mm/s, 60 % of the block height, trigger 0.34 N, return
45 mm/s, one sample every 0.1 s):

1. bonds form at t = 0 between every pair whose *contact* spheres overlap (radius X1),
   with the run's bond parameters X2–X6; the mould's side walls are then removed, so the
   block stands on the steel base plate;
2. the cone starts ``start_gap`` above the block and moves down at ``speed``;
3. displacement is counted from the moment the cone force first reaches the trigger;
4. the stroke stops at ``depth_fraction`` × block height of displacement; optionally the
   cone returns at ``return_speed``. The full stroke is always run: the force can rise
   again after the block has failed (the cone reaches the rest of the block), so no
   post-failure shortcut is taken.

The simulation domain is wide (``DOMAIN_HALF_WIDTH`` × the block's top side each way): a
bonded particle that leaves the domain is removed with its bonds, so a domain as tight as
the mould cut the bonds of a block that bulged or tilted and set off a breakage cascade.

Force protocol (what "maximum puncture force" means here, so DEM noise does not
inflate it): the reaction on the cone is averaged over every output interval (1 ms =
0.03 mm of stroke: ``force_n``), then smoothed by a centred moving average over
``smoothing_stroke`` of stroke (default 0.5 mm); the maximum of that smoothed curve over
the forward stroke is ``max_force_n``. Also reported: the unsmoothed maximum of the
interval means and the maximum of the 10 Hz samples that the physical test records.
``result.json`` also holds the curve's ``features`` (:mod:`plugcal.specimen.features`:
peak, its displacement, the work to it, the initial stiffness over
``stiffness_window_start``–``_end`` of stroke, the residual force over
``residual_window_start``–``_end`` after the peak), read from the same series as
``max_force_n`` (``peak_series``), so ``features["peak_force_n"]`` is ``max_force_n``.

Time step: with ``dt: auto`` the step is chosen before the run (Rayleigh time, bond
network), but a contact squeezed by the cone stiffens with its overlap; when the engine's
stability monitor stops a run (``options.max_contact_stability``), the test is run again
from the start with ``RESTART_DT_FACTOR`` × the step, and ``result.json`` lists each
restart (``dt_restarts``). A fixed ``dt`` is never changed: the error is reported.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np
import pandas as pd

from ..errors import PlugcalError
from .. import __version__
from .block import Block, block_scene
from .features import check_window, curve_features, windows_of

#: the six bonding factors of the paper (Table 2), SI units
FACTOR_KEYS = ("contact_radius", "normal_stiffness", "tangential_stiffness",
               "critical_normal_stress", "critical_tangential_stress", "bond_radius")

#: physically admissible ranges (a guard against unit slips, not the design ranges)
FACTOR_LIMITS = {
    "contact_radius": (1e-5, 1e-1),
    "normal_stiffness": (1e2, 1e12),
    "tangential_stiffness": (1e2, 1e12),
    "critical_normal_stress": (1e-3, 1e9),
    "critical_tangential_stress": (1e-3, 1e9),
    "bond_radius": (1e-6, 1e-1),
}


#: half-width of the puncture domain in x and y, in units of the block's top side
DOMAIN_HALF_WIDTH = 2.0

#: with ``dt: auto``, the step of a rerun after the stability monitor stopped a run, as a
#: fraction of the step that failed; and how many reruns before giving up
RESTART_DT_FACTOR = 0.8
MAX_RESTARTS = 4


@dataclass(frozen=True)
class BondParams:
    """One design point: the six bonding parameters (SI: m, N/m³, Pa, m)."""

    contact_radius: float
    normal_stiffness: float
    tangential_stiffness: float
    critical_normal_stress: float
    critical_tangential_stress: float
    bond_radius: float

    @classmethod
    def from_mapping(cls, data, where="params") -> "BondParams":
        if not isinstance(data, dict):
            raise PlugcalError(f"{where}: expected a mapping of the six bond parameters")
        unknown = set(data) - set(FACTOR_KEYS)
        if unknown:
            raise PlugcalError(f"{where}: unknown key {sorted(unknown)[0]!r}")
        values = {}
        for key in FACTOR_KEYS:
            if key not in data:
                raise PlugcalError(f"{where}: missing key {key!r}")
            try:
                # YAML's true is not 1 Pa: a boolean is refused, not converted
                if isinstance(data[key], bool):
                    raise TypeError
                value = float(data[key])
            except (TypeError, ValueError):
                raise PlugcalError(f"{where}.{key}: not a number: {data[key]!r}") from None
            lo, hi = FACTOR_LIMITS[key]
            if not lo <= value <= hi:
                raise PlugcalError(f"{where}.{key} = {value:g} is outside the physical range "
                                   f"[{lo:g}, {hi:g}] (SI units: m, N/m^3, Pa)")
            values[key] = value
        return cls(**values)


@dataclass(frozen=True)
class ConeSpec:
    """Cone indenter geometry (an assumption: the paper gives none).

    Parameters
    ----------
    included_angle : float
        Full cone angle [degrees].
    base_diameter : float
        [m].
    shank_height : float
        Cylindrical shank of the base diameter above the cone [m].
    offset : tuple
        Horizontal (x, y) offset of the axis from the block axis [m].
    """

    included_angle: float = 60.0
    base_diameter: float = 0.010
    shank_height: float = 0.030
    offset: tuple = (0.0, 0.0)

    @property
    def height(self) -> float:
        return 0.5 * self.base_diameter / math.tan(math.radians(0.5 * self.included_angle))


#: the semantic switches of the puncture model and their allowed values, the first of each
#: being plugcal's own behaviour (docs/edem-parity.md gives the source of every choice)
SWITCHES = {
    # a bond also ends once its contact spheres separate (EDEM: contact models run only on
    # detected contacts) or only by its stresses
    "bond_lifetime": ("stress", "contact"),
    # the bond moments act on the particles, or only enter the breakage test (legacy API)
    "bond_moments": ("applied", "not_applied"),
    # the shear rate at the contact point, or from the centres' velocities (legacy API)
    "bond_shear_velocity": ("contact_point", "centres"),
    # bonds formed per run at the run's contact radius X1, or one network formed at
    # formation_contact_radius and shared by every run (X1 then only the contact radius)
    "bond_network": ("per_run", "shared"),
    # the block stands free on the base plate, or stays in its tray cell (the mould)
    "support": ("free", "tray"),
    # Table 1's "dynamic friction" is EDEM's rolling friction, or no rolling resistance
    "dynamic_friction": ("rolling", "ignored"),
    # the series the maximum force is read from: 1 ms means smoothed over
    # smoothing_stroke, the 1 ms means themselves, or the 10 Hz samples
    "peak_series": ("smoothed", "interval", "sampled"),
    "normal_stress": ("signed", "absolute", "legacy_api"),
}


@dataclass(frozen=True)
class PunctureSpec:
    """Texture-analyser settings, the numerical protocol and the model switches (SI units).

    The defaults are the schema's (``workflow/schemas/config.schema.yaml``; a test keeps
    them equal). The switches (:data:`SWITCHES`) choose between plugcal's reading of the
    bonded model (the first value of each) and the readings of EDEM's documentation and
    API samples (``docs/edem-parity.md``).
    """

    speed: float = 0.030
    return_speed: float = 0.045
    depth_fraction: float = 0.6
    trigger_force: float = 0.34
    start_gap: float = 1.0e-3
    do_return: bool = False
    return_distance: float = 0.005
    dt: float | str = 1.0e-5
    dt_bond_fraction: float = 0.5
    dt_rayleigh_fraction: float = 0.15
    output_interval: float = 1.0e-3
    sample_interval: float = 0.1
    smoothing_stroke: float = 0.5e-3
    normal_stress: str = "signed"
    bond_damping_ratio: float = 0.0
    clamp_normal_force: bool = False
    max_overlap_fraction: float = 1.5
    max_contact_stability: float = 1.0
    bond_lifetime: str = "stress"
    bond_moments: str = "applied"
    bond_shear_velocity: str = "contact_point"
    bond_network: str = "per_run"
    formation_contact_radius: float = 1.05e-3
    support: str = "free"
    dynamic_friction: str = "rolling"
    peak_series: str = "smoothed"
    stiffness_window_start: float = 0.0
    stiffness_window_end: float = 2.0e-3
    residual_window_start: float = 2.0e-3
    residual_window_end: float = 5.0e-3
    cone: ConeSpec = field(default_factory=ConeSpec)

    def validate(self):
        for key, allowed in SWITCHES.items():
            if getattr(self, key) not in allowed:
                raise PlugcalError(f"puncture.{key} must be one of {list(allowed)}, got "
                                   f"{getattr(self, key)!r}")
        if not self.formation_contact_radius > 0:
            raise PlugcalError(f"puncture.formation_contact_radius must be > 0 [m], got "
                               f"{self.formation_contact_radius!r}")
        if self.dt != "auto" and not (isinstance(self.dt, (int, float)) and self.dt > 0):
            raise PlugcalError(f"puncture.dt must be > 0 or 'auto', got {self.dt!r}")
        for key in ("speed", "return_speed", "trigger_force", "output_interval",
                    "sample_interval", "smoothing_stroke"):
            if not getattr(self, key) > 0:
                raise PlugcalError(f"puncture.{key} must be > 0, got {getattr(self, key)}")
        if not 0.0 < self.depth_fraction < 1.0:
            raise PlugcalError("puncture.depth_fraction must be in (0, 1)")
        for key in ("dt_bond_fraction", "dt_rayleigh_fraction"):
            if not 0.0 < getattr(self, key) < 1.0:
                raise PlugcalError(f"puncture.{key} must be in (0, 1), got {getattr(self, key)!r}")
        if self.start_gap < 0:
            raise PlugcalError("puncture.start_gap must be >= 0")
        for key, (a, b) in windows_of(self).items():
            check_window((a, b), f"puncture.{key.replace('_window_m', '_window_start/_end')}")
        if not self.max_contact_stability >= 0:
            raise PlugcalError(f"puncture.max_contact_stability must be >= 0 (0 = off), got "
                               f"{self.max_contact_stability!r}")
        c = self.cone
        if not 0 < c.included_angle < 180 or not c.base_diameter > 0 or c.shank_height < 0:
            raise PlugcalError("puncture.cone: included_angle in (0, 180), base_diameter > 0, shank_height >= 0")


def _moving_average(y, window):
    if window <= 1 or len(y) < 2:
        return np.asarray(y, float)
    window = min(window, len(y))
    kernel = np.ones(window) / window
    # centred; the ends use the partial windows (no zero padding)
    num = np.convolve(y, kernel, mode="same")
    norm = np.convolve(np.ones(len(y)), kernel, mode="same")
    return num / norm


def _force_protocol(spec):
    """One sentence: which series ``max_force_n`` is the maximum of."""
    mean = f"the cone reaction averaged per {spec.output_interval * 1e3:g} ms"
    if spec.peak_series == "interval":
        return f"max over the forward stroke of {mean}"
    if spec.peak_series == "sampled":
        return (f"max of {mean}, sampled every {spec.sample_interval:g} s from the trigger "
                f"(the texture analyser's rate)")
    return (f"max over the forward stroke of {mean} and smoothed by a centred moving "
            f"average over {spec.smoothing_stroke * 1e3:g} mm of stroke")


def run_puncture(block: Block, params: BondParams, spec: PunctureSpec, materials, interactions,
                 progress=None, snapshot=None, on_record=None):
    """Run one virtual puncture test.

    Parameters
    ----------
    block : Block
        The settled specimen (not modified).
    params : BondParams
        The design point.
    spec : PunctureSpec
    materials, interactions : the Table 1 materials ``substrate``/``steel`` and their pairs.
    progress : callable, optional
        ``progress(fraction_of_stroke, eta_seconds)`` called about every 2 % of the stroke.
    snapshot : callable, optional
        ``snapshot(stage, sim)`` at the paper's Fig. 5 stages ``a``–``d``.
    on_record : callable, optional
        ``on_record(sim)`` after every force record (each ``spec.output_interval`` of
        simulated time), e.g. to time the run along the stroke.

    Returns
    -------
    dict
        ``result`` (JSON-ready record), ``curve`` (dense DataFrame), ``samples``
        (10 Hz DataFrame) and ``simulation`` (the finished :class:`Simulation`).

    Notes
    -----
    With ``spec.dt == "auto"`` a run stopped by the stability monitor is rerun from the
    start with a smaller fixed step (module notes); the hooks then see the stopped run's
    records too.
    """
    from ..dem.simulation import UnstableStepError

    spec.validate()
    t_wall = time.perf_counter()
    restarts = []
    dt = spec.dt
    while True:
        try:
            out = _puncture(block, params, spec, dt, materials, interactions, progress, snapshot,
                            on_record, t_wall)
            break
        except UnstableStepError as err:
            if spec.dt != "auto" or len(restarts) == MAX_RESTARTS:
                raise
            failed = err.dt
            restarts.append({"dt_s": failed, "t_s": err.time, "contact_stability": err.stability})
            dt = RESTART_DT_FACTOR * failed
    out["result"]["dt_restarts"] = restarts
    return out


def _puncture(block, params, spec, dt, materials, interactions, progress, snapshot, on_record,
              t_wall):
    """One attempt of :func:`run_puncture` with the time step ``dt`` (``"auto"`` or [s]);
    ``t_wall`` is when the first attempt started, so the wall time covers every attempt."""
    from ..dem import BondModel, Cone, Simulation

    height = block.top
    stroke = spec.depth_fraction * height
    cone = spec.cone
    apex0 = np.array([cone.offset[0], cone.offset[1], height + spec.start_gap])
    bonds = BondModel(normal_stiffness=params.normal_stiffness,
                      tangential_stiffness=params.tangential_stiffness,
                      critical_normal_stress=params.critical_normal_stress,
                      critical_tangential_stress=params.critical_tangential_stress,
                      radius=params.bond_radius, formation_time=0.0,
                      normal_stress=spec.normal_stress, damping_ratio=spec.bond_damping_ratio,
                      lifetime=spec.bond_lifetime, moments=spec.bond_moments,
                      shear_velocity=spec.bond_shear_velocity,
                      formation_radius=(spec.formation_contact_radius
                                        if spec.bond_network == "shared" else None))
    if spec.dynamic_friction == "ignored":
        interactions = [replace(it, rolling_friction=0.0) for it in interactions]
    cone_wall = Cone(material="steel", name="cone", apex=apex0, axis=(0, 0, 1),
                     half_angle=0.5 * cone.included_angle, height=cone.height,
                     shank_height=cone.shank_height)
    crad = np.maximum(params.contact_radius, block.r)
    scene = block_scene(block.x, block.r, block.spec, materials, interactions, duration=0.0,
                        contact_radius=crad, bonds=bonds, extra_walls=[cone_wall], dt=dt)
    scene.options.clamp_normal_force = spec.clamp_normal_force
    scene.options.max_overlap_fraction = spec.max_overlap_fraction
    scene.options.max_contact_stability = spec.max_contact_stability
    scene.options.auto_dt_bond_fraction = spec.dt_bond_fraction
    scene.options.auto_dt_rayleigh_fraction = spec.dt_rayleigh_fraction
    scene.options.lost_particles = "remove"
    scene.output.interval = spec.output_interval
    zmax = height + spec.start_gap + cone.height + cone.shank_height + spec.return_distance + 0.01
    half = DOMAIN_HALF_WIDTH * block.spec.top_side
    scene.domain = ((-half, -half, scene.domain[0][2]), (half, half, zmax))
    sim = Simulation(scene)
    sim.form_bonds()
    if spec.support == "free":
        sim.set_wall_active("mould", False)
    if snapshot:
        snapshot("a", sim)
    sim.set_wall_velocity("cone", (0, 0, -spec.speed))

    state = {"trigger_z": None, "phase": "down", "next_progress": 0.0, "snap_b": False,
             "records_seen": 0}
    travel_limit = height + spec.start_gap - 0.05 * height   # apex must trigger before this

    def control(s):
        if on_record is not None and len(s.records) > state["records_seen"]:
            state["records_seen"] = len(s.records)
            on_record(s)
        z = float(s.wall_position("cone")[2])
        f = float(s.records[-1].wall_force_mean[s.wall_index("cone")][2]) if s.records else 0.0
        if state["phase"] == "down":
            if state["trigger_z"] is None:
                if f >= spec.trigger_force:
                    state["trigger_z"] = z
                elif height + spec.start_gap - z > travel_limit:
                    raise PlugcalError(f"the cone never reached the trigger force "
                                       f"{spec.trigger_force:g} N: it misses the block (offset "
                                       f"{cone.offset}, block top side {block.spec.top_side:g} m)")
                return False
            disp = state["trigger_z"] - z
            frac = disp / stroke
            if progress and frac >= state["next_progress"]:
                elapsed = time.perf_counter() - t_wall
                progress(frac, elapsed / max(frac, 1e-9) * (1 - frac))
                state["next_progress"] += 0.02
            if snapshot and not state["snap_b"] and frac >= 0.5:
                snapshot("b", s)
                state["snap_b"] = True
            if disp >= stroke:
                if snapshot:
                    snapshot("c", s)
                if not spec.do_return:
                    return True
                state["phase"] = "up"
                state["bottom_z"] = z
                s.set_wall_velocity("cone", (0, 0, spec.return_speed))
            return False
        # return phase
        if z - state["bottom_z"] >= spec.return_distance:
            if snapshot:
                snapshot("d", s)
            return True
        return False

    t_max = (spec.start_gap + height) / spec.speed + (spec.return_distance / spec.return_speed if spec.do_return else 0) + 0.1
    sim.run(duration=t_max, callback=control)
    if state["trigger_z"] is None or (state["phase"] == "down" and state["trigger_z"] - sim.wall_position("cone")[2] < stroke - 1e-9):
        raise PlugcalError("the puncture did not complete its stroke within the time limit")

    k = sim.wall_index("cone")
    rec = sim.records
    t = np.array([r.time for r in rec])
    z = np.array([r.wall_position[k][2] for r in rec])
    f_mean = np.array([r.wall_force_mean[k][2] for r in rec])
    f_inst = np.array([r.wall_force[k][2] for r in rec])
    disp = state["trigger_z"] - z
    curve = pd.DataFrame({"t_s": t, "cone_apex_z_m": z, "displacement_m": disp,
                          "force_n": f_mean, "force_instant_n": f_inst,
                          "bonds_intact": [r.bonds_intact for r in rec],
                          "bonds_broken": [r.bonds_broken for r in rec],
                          "particles_lost": [r.lost_particles for r in rec]})
    window = max(1, int(round(spec.smoothing_stroke / spec.speed / spec.output_interval)))
    smooth = _moving_average(f_mean, window)
    curve["force_smoothed_n"] = smooth
    forward = (disp >= 0) & (np.arange(len(t)) <= int(np.argmax(disp)))
    imax = int(np.flatnonzero(forward)[np.argmax(smooth[forward])])
    # the texture analyser's 10 Hz samples, starting at the trigger
    t_trig = float(t[np.argmax(disp >= 0)])
    t_samp = np.arange(t_trig, t[forward].max() + 1e-12, spec.sample_interval)
    idx = np.clip(np.searchsorted(t, t_samp - 1e-12), 0, len(t) - 1)
    samples = pd.DataFrame({"t_s": t[idx], "displacement_m": disp[idx], "force_n": f_mean[idx]})
    wall = time.perf_counter() - t_wall
    peaks = {"smoothed": float(smooth[imax]), "interval": float(f_mean[forward].max()),
             "sampled": float(samples["force_n"].max())}
    # the curve features of the series the peak is read from, so that peak_force_n is
    # max_force_n itself (specimen.features: the code that reads a measured curve)
    series = {"smoothed": (disp[forward], smooth[forward]), "interval": (disp[forward], f_mean[forward]),
              "sampled": (samples["displacement_m"].to_numpy(), samples["force_n"].to_numpy())}
    features = curve_features(*series[spec.peak_series], **windows_of(spec),
                              where=f"the {spec.peak_series} force series")
    result = {
        "max_force_n": peaks[spec.peak_series],
        "max_force_smoothed_n": peaks["smoothed"],
        "displacement_at_max_m": float(disp[imax]),
        "max_force_unsmoothed_n": peaks["interval"],
        "max_force_sampled_10hz_n": peaks["sampled"],
        "force_protocol": _force_protocol(spec),
        "features": features,
        "block_height_m": height,
        "stroke_m": stroke,
        "trigger_time_s": t_trig,
        "particles": block.n,
        "bonds_formed": sim.bonds_formed,
        "bonds_broken": sim.bonds_broken,
        "lost_particles": sim.lost_particles,
        "lost_particles_at_max": int(rec[imax].lost_particles),
        "bonds_broken_at_max": int(rec[imax].bonds_broken),
        "bonds_per_particle": 2.0 * sim.bonds_formed / block.n,
        "steps": sim.step,
        "dt_s": sim.dt,
        "max_contact_stability": sim.max_contact_stability,
        "wall_seconds": wall,
        "kernel_seconds": sim.wall_seconds,
        "particle_steps_per_second": block.n * sim.step / max(sim.wall_seconds, 1e-12),
        "params": asdict(params),
        "puncture": asdict(spec),
        "block_seed": block.seed,
        "plugcal_version": __version__,
    }
    return {"result": result, "curve": curve, "samples": samples, "simulation": sim}
