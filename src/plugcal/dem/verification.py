"""Verification suite of the DEM engine against analytic results (``docs/validation.md``).

Every case is a function returning a list of :class:`Row`
``(case, quantity, expected, got, relative_error, passed)``; :func:`run_cases` runs a
selection and ``plugcal dem verify --out DIR`` writes them to ``DIR/verification.csv``.
The expected numbers are the analytic solutions cited with each case in
``docs/validation.md``, restated here so the suite is self-contained.

Measurements use only the public API (:class:`~plugcal.dem.Simulation` records and
tracked particles), except the bonded-pair single-mode cases, which drive the bond law
(:func:`plugcal.dem.bond.bond_forces`) with prescribed kinematics, i.e. an exactly
displacement-controlled test that no particle set-up can produce (pure shear needs the
axis fixed, pure bending needs the contact point fixed).

Cases
-----
``hertz_impact``      Chung & Ooi 2011 tests 1–2 and the paper's particles: δ_max, F_max, t_c
``restitution``       realised e vs input e, several speeds, pair and wall, with/without clamp
``oblique_impact``    gross-sliding rigid-body limits (contact-point e_t, ωR/v_n)
``rolling_friction``  deceleration 5/7 μ_r g of a sphere rolling on a plane
``bond_pair``         K_n, K_t, K_bend, K_twist and single-mode break points (§1.4)
``bond_normal_stress`` signed vs absolute normal stress under compression
``objectivity``       rigid rotation / translation of a bonded pair with a gap
``cantilever``        discrete Euler–Bernoulli chain: δ_tip, θ_tip, root break load
``bond_energy``       undamped bonded oscillator: period and energy
``momentum``          bonded clusters colliding: total momentum
``neighbours``        cell-list half pairs vs brute force; history carry-over
``determinism``       the same scene twice gives bit-identical output
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass
from typing import Callable

import numpy as np

from . import settings  # noqa: F401  (numba cache configuration)
from .model import (BondModel, Cone, Interaction, Material, Options, Output, Particles, Plane,
                    Scene)
from .scene import run_sampled

# ---------------------------------------------------------------------------- rows


@dataclass(frozen=True)
class Row:
    """One verified quantity."""

    case: str
    quantity: str
    expected: float
    got: float
    relative_error: float
    passed: bool


COLUMNS = ("case", "quantity", "expected", "got", "relative_error", "passed")


def _row(case, quantity, expected, got, tol, scale=None):
    """Row with relative error |got − expected| / |scale or expected|."""
    denom = abs(scale if scale is not None else expected)
    err = abs(got - expected) / denom if denom > 0 else abs(got - expected)
    return Row(case, quantity, float(expected), float(got), float(err), bool(err <= tol))


# ---------------------------------------------------------------------- materials
#: the paper's substrate particle and steel (its Table 1), fixed here: the suite's references are computed for them
BLOCK = Material("block", 395.0, 1.25e6, 0.43)
STEEL = Material("steel", 7850.0, 7.0e10, 0.35)
#: a wall material so stiff that E* equals the particle's own E/(1 − ν²)
RIGID = Material("rigid", 1.0e4, 1.0e30, 0.3)
#: the paper's calibrated bond set (its optimum X2, X3, X6; σ_c = τ_c = 2600 Pa, the mid-level):
#: S_n, S_t [N/m³], σ_c, τ_c [Pa], R_B [m]
SN, ST, SIGC, TAUC, RB = 7.3e6, 6.775e6, 2600.0, 2600.0, 1.813e-3


def _mass(mat, r):
    return mat.density * 4.0 / 3.0 * math.pi * r**3


def _sim(scene):
    from .simulation import Simulation

    return Simulation(scene)


def _tracked(sim):
    """Tracked samples as an array (T, K, 11): t, id, x, y, z, vx, vy, vz, wx, wy, wz."""
    return np.array(sim.tracked)


# ------------------------------------------------------------ 5.1 Hertz impacts

def _hertz_tc(m_star, r_star, e_star, v):
    return 2.868 * (m_star**2 / (r_star * e_star**2 * v)) ** 0.2


def _impact(mat, r, v, e=1.0, wall_mat=None, clamp=False, steps=1000, mu=0.0,
            angle_deg=0.0):
    """One normal (or oblique, for a wall) impact with a per-step record.

    Pair: two equal spheres of ``mat`` touching at t = 0, approaching at ``v`` (±v/2).
    Wall: one sphere touching the plane z = 0 at t = 0, approaching at ``v`` under
    ``angle_deg`` from the normal. Returns dict with time series.
    """
    from .properties import effective_youngs

    m = _mass(mat, r)
    if wall_mat is None:
        estar = effective_youngs(mat.youngs, mat.poisson, mat.youngs, mat.poisson)
        m_star, r_star = m / 2, r / 2
        mats = [mat]
        inter = [Interaction(mat.name, mat.name, e, mu)]
        parts = Particles(x=[[0, 0, 0], [2 * r, 0, 0]], r=r,
                          v=[[v / 2, 0, 0], [-v / 2, 0, 0]], material=mat.name)
        walls = []
        track = [0, 1]
    else:
        estar = effective_youngs(mat.youngs, mat.poisson, wall_mat.youngs, wall_mat.poisson)
        m_star, r_star = m, r
        mats = [mat] if wall_mat.name == mat.name else [mat, wall_mat]
        inter = [Interaction(mat.name, wall_mat.name, e, mu)]
        if wall_mat.name != mat.name:
            inter.append(Interaction(mat.name, mat.name, e, mu))
        th = math.radians(angle_deg)
        v0 = [v * math.sin(th), 0, -v * math.cos(th)]
        parts = Particles(x=[[0, 0, r]], r=r, v=[v0], material=mat.name)
        walls = [Plane(material=wall_mat.name, name="plane", point=(0, 0, 0), normal=(0, 0, 1))]
        track = [0]
    vn = v * math.cos(math.radians(angle_deg))
    tc = _hertz_tc(m_star, r_star, estar, vn)
    dt = tc / steps
    scene = Scene(materials=mats, interactions=inter, particles=parts, walls=walls,
                  gravity=(0, 0, 0), dt=dt, duration=4 * tc,
                  options=Options(clamp_normal_force=clamp),
                  output=Output(interval=dt, track=track))
    sim = _sim(scene)

    def separated(s):
        if s.time < 0.2 * tc:
            return False
        if wall_mat is None:
            x = s.positions()
            return np.linalg.norm(x[1] - x[0]) > 2 * r * (1 + 1e-6)
        return s.positions()[0, 2] > r * (1 + 1e-6)

    sim.run(callback=separated)
    tr = _tracked(sim)
    t = np.r_[0.0, tr[:, 0, 0]]
    if wall_mat is None:
        d = np.linalg.norm(tr[:, 1, 2:5] - tr[:, 0, 2:5], axis=1)
        delta = np.r_[0.0, 2 * r - d]
        vrel = tr[:, 1, 5:8] - tr[:, 0, 5:8]
        # normal force on particle 1 from central differences of its velocity
        v1 = np.r_[[[-v / 2, 0, 0]], tr[:, 1, 5:8]][:, 0]
        f = np.zeros_like(t)
        f[1:-1] = m * (v1[2:] - v1[:-2]) / (2 * dt)
        out = {"e": vrel[-1, 0] / v, "spin": None}
    else:
        delta = np.r_[0.0, r - tr[:, 0, 4]]
        f = np.r_[0.0, [abs(rec.wall_force[0, 2]) for rec in sim.records]]
        vf = tr[-1, 0, 5:8]
        wf = tr[-1, 0, 8:11]
        out = {"e": vf[2] / vn, "v_final": vf, "w_final": wf}
    # contact duration: first return of the overlap to zero (linear interpolation)
    k = int(np.argmax((delta[1:] <= 0) & (t[1:] > 0.1 * tc))) + 1
    tc_got = t[k - 1] + (t[k] - t[k - 1]) * delta[k - 1] / (delta[k - 1] - delta[k])
    out.update(delta_max=float(delta.max()), f_max=float(f.max()), tc=float(tc_got),
               tc_estimate=tc, sim=sim)
    return out


#: §5.1 table: (label, material, radius, speed, wall material or None, δ_max, F_max, t_c)
HERTZ_CASES = (
    ("test1_glass", Material("glass", 2800, 4.8e10, 0.20), 0.010, 20.0, None,
     274.11e-6, 10.697e3, 40.34e-6),
    ("test1_limestone", Material("limestone", 2500, 2.0e10, 0.25), 0.010, 20.0, None,
     368.30e-6, 7.108e3, 54.20e-6),
    ("test2_al_alloy", Material("al_alloy", 2699, 7.0e10, 0.30), 0.10, 0.2, RIGID,
     49.717e-6, 11.370e3, 731.7e-6),
    ("test2_mg_alloy", Material("mg_alloy", 1800, 4.0e10, 0.35), 0.10, 0.2, RIGID,
     52.123e-6, 7.233e3, 767.1e-6),
    ("paper_pair", BLOCK, 1.0e-3, 0.03, None, 4.4044e-6, 0.21131e-3, 432.12e-6),
    ("paper_on_steel", BLOCK, 1.0e-3, 0.03, STEEL, 3.8343e-6, 0.48546e-3, 376.18e-6),
)


def case_hertz_impact(tol=0.01):
    """Elastic normal impacts (Chung & Ooi 2011 tests 1–2; the paper's particle)."""
    rows = []
    for label, mat, r, v, wall, dmax, fmax, tc in HERTZ_CASES:
        res = _impact(mat, r, v, e=1.0, wall_mat=wall)
        rows += [_row("hertz_impact", f"{label} delta_max [m]", dmax, res["delta_max"], tol),
                 _row("hertz_impact", f"{label} F_max [N]", fmax, res["f_max"], tol),
                 _row("hertz_impact", f"{label} t_c [s]", tc, res["tc"], tol),
                 _row("hertz_impact", f"{label} e (undamped)", 1.0, res["e"], tol)]
    return rows


# --------------------------------------------------------------- 5.2 restitution
#: §2.5 table: realised e with the F_n >= 0 clamp
CLAMP_MAP = {0.1: 0.2527, 0.2: 0.3249, 0.21: 0.3320, 0.3: 0.3971, 0.5: 0.5503, 0.7: 0.7182,
             0.9: 0.9020}


#: §2.5 damped impacts with the paper's materials: v -> (δ_max, F_max, t_c without clamp)
DAMPED_PAIR = {0.03: (2.809e-6, 0.1537e-3, 559.97e-6), 0.3: (17.724e-6, 2.4359e-3, 353.32e-6),
               1.0: (46.438e-6, 10.3304e-3, 277.71e-6)}
DAMPED_WALL = {0.03: (2.467e-6, 0.3517e-3, 482.55e-6), 0.3: (15.565e-6, 5.5748e-3, 304.47e-6),
               1.0: (40.780e-6, 23.6419e-3, 239.31e-6)}
#: §2.5: contact duration (overlap > 0) with the F_n >= 0 clamp
CLAMP_TC = {("block-block", 0.03): 525.04e-6, ("block-block", 1.0): 260.38e-6,
            ("block-steel", 0.03): 454.61e-6, ("block-steel", 1.0): 225.46e-6}


def case_restitution(tol=0.01):
    """Realised restitution vs input, speed independence, pair and wall, clamp switch.

    The paper-material impacts also check δ_max, F_max and t_c of the damped contact
    against the §2.5 table (this checks the size of the damping, not only e).
    """
    rows = []
    for v in (0.03, 0.3, 1.0):
        for label, e, wall, table in (("block-block", 0.20, None, DAMPED_PAIR),
                                      ("block-steel", 0.21, STEEL, DAMPED_WALL)):
            res = _impact(BLOCK, 1e-3, v, e=e, wall_mat=wall, steps=500)
            rows.append(_row("restitution", f"{label} e={e:.2f} v={v} no clamp", e, res["e"], tol))
            dmax, fmax, tc = table[v]
            rows += [_row("restitution", f"{label} e={e:.2f} v={v} delta_max [m]", dmax,
                          res["delta_max"], tol),
                     _row("restitution", f"{label} e={e:.2f} v={v} F_max [N]", fmax,
                          res["f_max"], tol),
                     _row("restitution", f"{label} e={e:.2f} v={v} t_c [s]", tc, res["tc"], tol)]
    for v in (0.03, 1.0):
        for label, e, wall in (("block-block", 0.20, None), ("block-steel", 0.21, STEEL)):
            res = _impact(BLOCK, 1e-3, v, e=e, wall_mat=wall, clamp=True, steps=500)
            rows.append(_row("restitution", f"{label} e={e:.2f} v={v} clamp", CLAMP_MAP[e],
                             res["e"], tol))
            # t_c is still the time the overlap takes to close: with the clamp the force
            # is already zero for the last ~30 % of it (the spheres separate freely)
            rows.append(_row("restitution", f"{label} e={e:.2f} v={v} clamp t_c [s]",
                             CLAMP_TC[(label, v)], res["tc"], tol))
    # Chung & Ooi test 3: aluminium oxide sphere R = 2.5 mm at 3.9 m/s onto a wall
    alox = Material("alumina", 4000, 3.8e11, 0.23)
    for e in (0.1, 0.5, 0.9):
        res = _impact(alox, 2.5e-3, 3.9, e=e, wall_mat=alox, steps=500)
        rows.append(_row("restitution", f"alumina-wall e={e} v=3.9 no clamp", e, res["e"], tol))
        res = _impact(alox, 2.5e-3, 3.9, e=e, wall_mat=alox, clamp=True, steps=500)
        rows.append(_row("restitution", f"alumina-wall e={e} v=3.9 clamp", CLAMP_MAP[e],
                         res["e"], tol))
    return rows


# ------------------------------------------------------------- 5.3 oblique impact

def case_oblique_impact(tol=0.01):
    """Gross-sliding oblique impacts vs rigid-body limits (Chung & Ooi test 4 set-up)."""
    alox = Material("alumina", 4000, 3.8e11, 0.23)
    mu, en, r, v = 0.092, 0.98, 2.5e-3, 3.9
    k = 3.5 * mu * (1 + en)          # 0.6376
    rows = []
    for theta in (45.0, 60.0, 75.0):
        res = _impact(alox, r, v, e=en, wall_mat=alox, mu=mu, angle_deg=theta, steps=1000)
        vt0 = v * math.sin(math.radians(theta))
        vn0 = v * math.cos(math.radians(theta))
        vf, wf = res["v_final"], res["w_final"]
        # contact point at -r e_z: v_c = v + w x (-r e_z), x-component vx - r wy
        et = (vf[0] - r * wf[1]) / vt0
        rows.append(_row("oblique_impact", f"theta={theta:g} deg contact-point e_t",
                         1 - k / math.tan(math.radians(theta)), et, tol))
        rows.append(_row("oblique_impact", f"theta={theta:g} deg omega R / v_n",
                         2.5 * mu * (1 + en), abs(wf[1]) * r / vn0, tol))
        rows.append(_row("oblique_impact", f"theta={theta:g} deg e_n", en, res["e"], tol))
    return rows


# ---------------------------------------------------------- rolling friction

def case_rolling_friction(tol=0.01):
    """A block particle rolling on a steel plane decelerates at 5/7 μ_r g (EDEM torque)."""
    from .properties import effective_youngs

    r, mur, mus, g, v0 = 1e-3, 0.13, 0.44, 9.81, 0.05
    m = _mass(BLOCK, r)
    estar = effective_youngs(BLOCK.youngs, BLOCK.poisson, STEEL.youngs, STEEL.poisson)
    delta0 = (3 * m * g / (4 * estar * math.sqrt(r))) ** (2 / 3)   # static overlap
    scene = Scene(materials=[BLOCK, STEEL],
                  interactions=[Interaction("block", "steel", 0.21, mus, mur),
                                Interaction("block", "block", 0.2, 0.65, 0.43)],
                  particles=Particles(x=[[0, 0, r - delta0]], r=r, v=[[v0, 0, 0]],
                                      w=[[0, v0 / r, 0]], material="block"),
                  walls=[Plane(material="steel", name="floor")],
                  gravity=(0, 0, -g), dt="auto", duration=0.09,
                  output=Output(interval=2e-4, track=[0]))
    sim = run_sampled(_sim(scene))
    tr = _tracked(sim)
    t, vx = tr[:, 0, 0], tr[:, 0, 5]
    sel = (vx > 0.15 * v0) & (vx < 0.9 * v0)
    slope = np.polyfit(t[sel], vx[sel], 1)[0]
    a_exp = 5.0 / 7.0 * mur * g
    t_stop_exp = v0 / a_exp
    # stop: first sample with vx <= 0, linearly interpolated (vx is linear in t)
    k = int(np.argmax(vx <= 0.0))
    t_stop = t[k - 1] + (t[k] - t[k - 1]) * vx[k - 1] / (vx[k - 1] - vx[k]) if k > 0 else np.inf
    return [_row("rolling_friction", "deceleration [m/s2]", a_exp, -slope, tol),
             _row("rolling_friction", "stopping time [s]", t_stop_exp, t_stop, tol),
             _row("rolling_friction", "final |v| [m/s] (at rest)", 0.0,
                  float(np.abs(tr[-1, 0, 5:8]).max()), 1e-6, scale=v0),
             _row("rolling_friction", "final |omega| R [m/s] (at rest)", 0.0,
                  float(np.abs(tr[-1, 0, 8:11]).max()) * r, 1e-6, scale=v0)]


# ------------------------------------------------- bonded pair, kinematic driver

def _bond_params(sn=SN, st=ST, sigc=SIGC, tauc=TAUC, rb=RB, mode=0, zeta=0.0):
    from .bond import bond_parameters

    return bond_parameters(sn, st, rb, sigc, tauc, mode, zeta)


def drive_bond(params, kinematics, dt, n_steps, r=1e-3):
    """Step one bond with prescribed kinematics (displacement control).

    ``kinematics(t)`` returns ``(pos (2,3), omg (2,3))`` at time ``t``. As in the
    velocity-Verlet engine, step k evaluates the bond at the end-of-step positions
    ``pos((k+1) dt)`` with the mid-step (chord) velocities
    ``(pos((k+1) dt) − pos(k dt)) / dt`` and spins ``omg((k+½) dt)``. Returns
    ``(state history (K, 8), intact history (K,))`` with K ≤ n_steps (stops after the
    bond breaks).
    """
    from .bond import bond_arrays, bond_forces

    bi = np.array([0], np.int64)
    bj = np.array([1], np.int64)
    state, work = bond_arrays(1)
    intact = np.ones(1, np.bool_)
    rad = np.array([r, r])
    invm = np.ones(2)
    invI = np.ones(2)
    frc = np.zeros((2, 3))
    trq = np.zeros((2, 3))
    states, flags = [], []
    prev, _ = kinematics(0.0)
    for k in range(n_steps):
        pos, _ = kinematics((k + 1) * dt)
        _, omg = kinematics((k + 0.5) * dt)
        vel = (pos - prev) / dt
        prev = pos
        frc[:] = 0.0
        trq[:] = 0.0
        bond_forces(1, bi, bj, state, intact, params, np.ascontiguousarray(pos, float),
                    np.ascontiguousarray(vel, float), np.ascontiguousarray(omg, float), rad,
                    invm, invI, frc, trq, dt, work)
        states.append(state[:, 0].copy())
        flags.append(bool(intact[0]))
        if not intact[0]:
            break
    return np.array(states), np.array(flags)


def _mode_test(mode, rate, n_steps=4000, d0=2e-3, params=None):
    """Pure tension/compression/shear/bending/twist at a constant rate; bond along x."""
    params = _bond_params() if params is None else params
    z3 = np.zeros(3)

    def kin(t):
        xi, xj = np.zeros(3), np.array([d0, 0.0, 0.0])
        wi, wj = z3, z3.copy()
        if mode == "tension":
            xj = xj + [rate * t, 0, 0]
        elif mode == "compression":
            xj = xj - [rate * t, 0, 0]
        elif mode == "shear":
            xj = xj + [0, rate * t, 0]
        elif mode == "bending":       # equal and opposite spins: contact point at rest
            wi = np.array([0, -rate / 2, 0])
            wj = np.array([0, rate / 2, 0])
        elif mode == "twist":
            wj = np.array([rate, 0, 0])
        return np.array([xi, xj]), np.array([wi, wj])

    return drive_bond(params, kin, 1.0, n_steps)


def case_bond_pair(tol=0.01):
    """Bond stiffnesses K = S A etc. (§1.3) and single-mode break points (§1.4)."""
    from .bond import FN, FTX, FTZ, MN, MTX, MTZ

    area, polar = math.pi * RB**2, 0.5 * math.pi * RB**4
    rows = []
    steps = 4000
    # (mode, expected stiffness, break displacement/rotation, break load, load getter, d0)
    get_f = lambda s: abs(s[FN])                                   # noqa: E731
    get_ft = lambda s: float(np.linalg.norm(s[FTX:FTZ + 1]))       # noqa: E731
    get_mn = lambda s: abs(s[MN])                                  # noqa: E731
    get_mt = lambda s: float(np.linalg.norm(s[MTX:MTZ + 1]))       # noqa: E731
    modes = (
        ("tension", "K_n [N/m]", SN * area, SIGC / SN, SIGC * area, get_f, 2e-3,
         "delta_n at break [m]", "F at break [N]"),
        # pure shear needs a fixed axis: a long bond (20 mm) keeps the axis rotation
        # at break below 0.02 rad (error < 2e-4)
        ("shear", "K_t [N/m]", ST * area, TAUC / ST, TAUC * area, get_ft, 20e-3,
         "delta_t at break [m]", "F at break [N]"),
        ("bending", "K_bend [N m/rad]", SN * polar / 2, SIGC / (SN * RB),
         SIGC * polar / (2 * RB), get_mt, 2e-3, "theta at break [rad]", "M at break [N m]"),
        ("twist", "K_twist [N m/rad]", ST * polar, TAUC / (ST * RB), TAUC * polar / RB,
         get_mn, 2e-3, "phi at break [rad]", "M at break [N m]"),
    )
    for mode, kname, k_exp, u_break, load_break, get, d0, uname, lname in modes:
        rate = 1.25 * u_break / steps          # per unit "time" (dt = 1)
        hist, intact = _mode_test(mode, rate, n_steps=steps, d0=d0)
        k_probe = int(0.1 * steps)
        k_got = get(hist[k_probe - 1]) / (rate * k_probe)
        rows.append(_row("bond_pair", f"{mode} {kname}", k_exp, k_got, tol))
        if intact.all():
            rows.append(_row("bond_pair", f"{mode} {uname}", u_break, math.inf, tol))
            continue
        kb = int(np.argmin(intact))            # breaking step index
        rows.append(_row("bond_pair", f"{mode} {uname}", u_break, rate * (kb + 1), tol))
        rows.append(_row("bond_pair", f"{mode} {lname}", load_break, get(hist[kb - 1]), tol))
    return rows


def case_bond_normal_stress(tol=0.01):
    """Compression: 'signed' never breaks in the normal mode, 'absolute' at σ_c/S_n."""
    steps = 4000
    u_break = SIGC / SN
    rate = 2.0 * u_break / steps
    _, intact_s = _mode_test("compression", rate, steps, params=_bond_params(mode=0))
    _, intact_a = _mode_test("compression", rate, steps, params=_bond_params(mode=1))
    kb = int(np.argmin(intact_a)) if not intact_a.all() else None
    rows = [_row("bond_normal_stress", "signed: intact after 2 sigma_c/S_n compression (1 = yes)",
                 1.0, float(intact_s.all()), 0.0)]
    rows.append(_row("bond_normal_stress", "absolute: compression at break [m]", u_break,
                     rate * (kb + 1) if kb is not None else math.inf, tol))
    return rows


# ------------------------------------------------------------------ objectivity

def case_objectivity(tol=1e-5):
    """A rigidly moving bonded pair with a gap carries no bond load."""
    from .bond import FN, FTX, FTZ, MN, MTX, MTZ

    params = _bond_params()
    r, d0 = 1e-3, 3e-3                       # 1 mm gap
    gap = d0 - 2 * r
    c = np.array([0.3e-3, -0.2e-3, 0.1e-3])
    axis = np.array([0.3, 1.0, 0.5])
    axis /= np.linalg.norm(axis)
    n0 = np.cross(axis, [0.0, 0.0, 1.0])
    n0 /= np.linalg.norm(n0)
    omega = 50.0                             # rad/s; quarter turn
    phi_end = math.pi / 2
    steps = 2000
    dt = phi_end / omega / steps
    vtrans = np.array([0.2, -0.1, 0.05])

    def rot(phi):
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        return np.eye(3) + math.sin(phi) * k + (1 - math.cos(phi)) * k @ k

    # a general rigid motion: rotation about an axis oblique to the bond + translation
    def kin(t):
        q = rot(omega * t)
        xs = np.array([c + q @ (-0.5 * d0 * n0), c + q @ (0.5 * d0 * n0)]) + vtrans * t
        w = omega * axis
        return xs, np.array([w, w])

    hist, intact = drive_bond(params, kin, dt, steps, r=r)
    f_max = max(np.abs(hist[:, FN]).max(), np.linalg.norm(hist[:, FTX:FTZ + 1], axis=1).max())
    m_max = max(np.abs(hist[:, MN]).max(), np.linalg.norm(hist[:, MTX:MTZ + 1], axis=1).max())
    # scale: the shear force a non-objective formulation (lever arms = physical radii)
    # would build up, K_t * gap * rotation angle
    f_scale = params[1] * gap * phi_end
    m_scale = params[3] * phi_end
    rows = [_row("objectivity", "kinematic rigid rotation: max |F| / (K_t gap phi)", 0.0,
                 f_max / f_scale, tol, scale=1.0),
            _row("objectivity", "kinematic rigid rotation: max |M| / (K_bend phi)", 0.0,
                 m_max / m_scale, tol, scale=1.0),
            _row("objectivity", "kinematic rigid rotation: bond intact (1 = yes)", 1.0,
                 float(intact.all()), 0.0)]
    # dynamic: a freely spinning bonded pair (the bond supplies the centripetal force);
    # a spurious shear load would change the particles' spins
    om = 20.0
    x = np.array([[-d0 / 2, 0, 0], [d0 / 2, 0, 0]])
    w = np.array([0, 0, om])
    v = np.cross(w, x)
    scene = Scene(materials=[BLOCK], interactions=[Interaction("block", "block", 0.2, 0.65, 0.43)],
                  particles=Particles(x=x, r=r, v=v, w=[w, w], contact_radius=1.6e-3,
                                      material="block"),
                  bonds=BondModel(SN, ST, SIGC, TAUC, RB), gravity=(0, 0, 0), dt="auto",
                  duration=(math.pi / 2) / om, output=Output(interval=1e-3, track=[0, 1]))
    sim = _sim(scene)
    run_sampled(sim)
    tr = _tracked(sim)
    spin_err = float(np.abs(tr[:, :, 8:11] - w).max() / om)
    d = np.linalg.norm(tr[:, 1, 2:5] - tr[:, 0, 2:5], axis=1)
    m = _mass(BLOCK, r)
    stretch_exp = m * om**2 * (d0 / 2) / (SN * math.pi * RB**2)   # centripetal, quasi-static
    # the centripetal stretch slows the orbit slightly, which the bond shear couples into
    # the spins: allow 10x the static centripetal strain (the pre-fix drift was 100x)
    rows.append(_row("objectivity", "free spinning pair: max |w - W| / W", 0.0, spin_err,
                     10 * stretch_exp / d0, scale=1.0))
    rows.append(_row("objectivity", "free spinning pair: max |d - d0| / d0", 0.0,
                     float(np.abs(d - d0).max() / d0), 3 * stretch_exp / d0, scale=1.0))
    return rows


# ------------------------------------------------------------------- cantilever

def _chain_scene(n, sn, st, push_speed, t_push, duration, interval, zeta, tip_mat):
    """Straight chain of n bonds along x, root fixed, tip pushed by a frictionless cone."""
    lb, r = 2e-3, 0.99e-3            # centres 2 mm apart, spheres not touching (no Hertz)
    x = np.zeros((n + 1, 3))
    x[:, 0] = lb * np.arange(n + 1)
    mats = ["block"] * n + [tip_mat.name]
    fixed = np.zeros(n + 1, bool)
    fixed[0] = True
    gap0 = 2e-6
    cone = Cone(material="steel", name="pusher", apex=(n * lb, r + gap0, 0.0),
                axis=(0, 1, 0), half_angle=45.0, height=0.5e-3,
                velocity=[[0.0, 0, -push_speed, 0], [t_push, 0, 0, 0]])
    materials = [BLOCK, STEEL] + ([tip_mat] if tip_mat.name != "block" else [])
    names = [m.name for m in materials]
    inter = []
    for a in range(len(names)):
        for b in range(a, len(names)):
            inter.append(Interaction(names[a], names[b], 0.2, 0.0, 0.0))
    return Scene(materials=materials, interactions=inter,
                 particles=Particles(x=x, r=r, contact_radius=1.2e-3, material=mats,
                                     fixed=fixed),
                 walls=[cone], bonds=BondModel(sn, st, SIGC, TAUC, RB, damping_ratio=zeta),
                 gravity=(0, 0, 0), dt="auto", duration=duration,
                 output=Output(interval=interval, track=[n]))


def cantilever_theory(n, f, sn=SN, st=ST, lb=2e-3, rb=RB):
    """Discrete chain tip deflection and rotation (Euler–Bernoulli beam of bond springs; docs/validation.md)."""
    polar = 0.5 * math.pi * rb**4
    kb, ks = sn * polar / 2, st * math.pi * rb**2
    delta = f * lb**2 * n**3 / (3 * kb) * (1 - 1 / (4 * n**2)) + n * f / ks
    theta = f * lb * n**2 / (2 * kb)
    return delta, theta


def case_cantilever(tol=0.02, sizes=(5, 10)):
    """Bonded chain vs the discrete Euler–Bernoulli result and the root bending break."""
    rows = []
    table = {5: (0.2735e-3, 0.0404), 10: (2.161e-3, 0.1614)}    # at F = 1e-4 N, set P
    for n in sizes:
        # push the tip by about the F = 1e-5 N deflection, hold, let it settle. Bond
        # damping (ζ = 1) only removes the ringing of the chain against the pusher; at
        # rest the viscous terms vanish, so the static state does not depend on it.
        d_target, _ = cantilever_theory(n, 1e-5)
        k_tip = 1e-5 / d_target
        m_eff = _mass(BLOCK, 0.99e-3) * (1 + 0.24 * n)     # tip + 0.24 x chain mass
        period = 2 * math.pi * math.sqrt(m_eff / k_tip)
        t_push = 2 * period
        speed = (d_target + 2e-6) / t_push
        sc = _chain_scene(n, SN, ST, speed, t_push, t_push + 5 * period, None, 1.0, BLOCK)
        sim = _sim(sc)
        sc.output.interval = sim.dt      # per-step samples: rotation = ∫ω dt
        sim.run()
        tr = _tracked(sim)
        t = np.r_[0.0, tr[:, 0, 0]]
        wz = np.r_[0.0, tr[:, 0, 10]]
        theta = float(np.sum(0.5 * (wz[1:] + wz[:-1]) * np.diff(t)))
        last = slice(int(0.8 * len(sim.records)), None)   # mean over the last 20 %
        f = float(np.mean([rec.wall_force[0, 1] for rec in sim.records[last]]))
        dy = -float(np.mean(tr[last, 0, 3]))
        d_ref, th_ref = table[n]
        rows.append(_row("cantilever", f"n={n} delta_tip at F=1e-4 N (linear) [m]", d_ref,
                         dy * 1e-4 / f, tol))
        rows.append(_row("cantilever", f"n={n} theta_tip at F=1e-4 N (linear) [rad]", th_ref,
                         abs(theta) * 1e-4 / f, tol))
    # root break in bending: F = sigma_c pi R_B^3 / (4 L_b (n - 1/2)), independent of S_n;
    # 100x stiffer bonds keep the deflection small (3.7 µm instead of 0.37 mm), and a hard
    # tip material keeps the pusher's Hertz overlap small at 1.35 mN
    n = 5
    f_break = SIGC * math.pi * RB**3 / (4 * 2e-3 * (n - 0.5))
    hard = Material("hard_tip", 395.0, 1.0e9, 0.3)
    d_break, _ = cantilever_theory(n, f_break, 100 * SN, 100 * ST)
    k_tip = f_break / d_break
    period = 2 * math.pi * math.sqrt(_mass(hard, 0.99e-3) / k_tip)
    t_push = 15 * period
    speed = 1.1 * d_break / t_push
    sc = _chain_scene(n, 100 * SN, 100 * ST, speed, 10.0, 1.15 * t_push, None, 0.3, hard)
    sim = _sim(sc)
    sc.output.interval = 4 * sim.dt
    sim.run(callback=lambda s: s.records and s.records[-1].bonds_broken > 0)
    fmax = max(float(rec.wall_force[0, 1]) for rec in sim.records)
    bi, bj, intact = sim.bonds()
    root_broken = bool(not intact[(bi == 0) | (bj == 0)].all()) and int((~intact).sum()) == 1
    rows.append(_row("cantilever", "n=5 root break load [N]", 1.3521e-3, fmax, tol))
    rows.append(_row("cantilever", "n=5 only the root bond broke (1 = yes)", 1.0,
                     float(root_broken), 0.0))
    return rows


# ------------------------------------------------------------ bonded oscillator

def case_bond_energy(tol=0.01):
    """Undamped bonded pair: period 2π√(m*/K_n) and conserved energy."""
    r, d0, amp = 1e-3, 2.5e-3, 5e-5
    m = _mass(BLOCK, r)
    kn = SN * math.pi * RB**2
    w = math.sqrt(kn / (m / 2))
    period = 2 * math.pi / w
    v = amp * w / 2                                     # each particle, opposite
    dt = period / 200
    scene = Scene(materials=[BLOCK], interactions=[Interaction("block", "block", 0.2, 0.65, 0.43)],
                  particles=Particles(x=[[0, 0, 0], [d0, 0, 0]], r=r,
                                      v=[[-v, 0, 0], [v, 0, 0]], contact_radius=1.6e-3,
                                      material="block"),
                  bonds=BondModel(SN, ST, SIGC, TAUC, RB), gravity=(0, 0, 0), dt=dt,
                  duration=20 * period, output=Output(interval=dt, track=[0, 1]))
    sim = _sim(scene)
    sim.run()
    tr = _tracked(sim)
    t = np.r_[0.0, tr[:, 0, 0]]
    d = np.r_[d0, tr[:, 1, 2] - tr[:, 0, 2]] - d0
    vv = np.r_[[[-v, v]], tr[:, :, 5]]
    ke = 0.5 * m * (vv**2).sum(axis=1)
    energy = ke + 0.5 * kn * d**2
    # period from upward zero crossings of the stretch (after the start)
    s = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    tz = t[s] + (t[s + 1] - t[s]) * (-d[s]) / (d[s + 1] - d[s])
    period_got = float(np.mean(np.diff(tz)))
    e0 = energy[0]
    return [_row("bond_energy", "period 2 pi sqrt(m*/K_n) [s]", 0.658e-3, period_got, tol),
            _row("bond_energy", "period vs exact 2 pi sqrt(m*/K_n) [s]", period, period_got, tol),
            _row("bond_energy", "max |E - E0| / E0 over 20 periods", 0.0,
                 float(np.abs(energy - e0).max() / e0), tol, scale=1.0)]


# --------------------------------------------------------------------- momentum

def _cluster(center, spacing=1.9e-3, jitter=None):
    offs = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, 0, 1]], float)
    x = center + spacing * offs
    if jitter is not None:
        x = x + jitter
    return x


def momentum_scene(duration=4e-3):
    """Two bonded 6-particle clusters colliding head-on with spin (no gravity, no walls)."""
    rng = np.random.default_rng(7)
    xa = _cluster(np.array([0.0, 0.0, 0.0]), jitter=rng.uniform(-5e-5, 5e-5, (6, 3)))
    xb = _cluster(np.array([6.5e-3, 0.7e-3, 0.4e-3]), jitter=rng.uniform(-5e-5, 5e-5, (6, 3)))
    x = np.vstack([xa, xb])
    v = np.vstack([np.tile([1.0, 0.05, 0.0], (6, 1)), np.tile([-0.8, 0.0, -0.1], (6, 1))])
    w = rng.uniform(-50, 50, (12, 3))
    r = rng.uniform(0.9e-3, 1.0e-3, 12)
    mats = ["block"] * 6 + ["steelish"] * 6
    steelish = Material("steelish", 1200.0, 5.0e6, 0.3)
    return Scene(materials=[BLOCK, steelish],
                 interactions=[Interaction("block", "block", 0.2, 0.65, 0.43),
                               Interaction("block", "steelish", 0.3, 0.5, 0.1),
                               Interaction("steelish", "steelish", 0.5, 0.4, 0.05)],
                 particles=Particles(x=x, r=r, v=v, w=w, contact_radius=1.25 * r, material=mats),
                 bonds=BondModel(SN, ST, SIGC, TAUC, RB), gravity=(0, 0, 0), dt="auto",
                 duration=duration, output=Output(interval=2e-4, track=list(range(12))))


def case_momentum(tol=1e-12):
    """Total linear momentum of colliding bonded clusters is conserved to round-off."""
    sc = momentum_scene()
    mass = np.array([_mass(BLOCK if m == "block" else sc.materials[1], r)
                     for m, r in zip(sc.particles.material, sc.particles.r)])
    p0 = (mass[:, None] * sc.particles.v).sum(axis=0)
    sim = _sim(sc)
    run_sampled(sim)
    tr = _tracked(sim)
    p = np.einsum("k,tka->ta", mass, tr[:, :, 5:8])
    scale = float((mass * np.linalg.norm(sc.particles.v, axis=1)).sum())
    dev = float(np.abs(p - p0).max() / scale)
    contacts = max(rec.contacts for rec in sim.records)
    return [_row("momentum", "max |P - P0| / sum m|v|", 0.0, dev, tol, scale=1.0),
            _row("momentum", "clusters collided (max contacts > 0: 1 = yes)", 1.0,
                 float(contacts > 0), 0.0),
            _row("momentum", "bonds formed > 0 (1 = yes)", 1.0, float(sim.bonds_formed > 0), 0.0)]


# ------------------------------------------------------------------ neighbours

def case_neighbours(tol=0.0, trials=30, seed=1):
    """Cell-list half pairs equal the O(N²) reference; history rows follow their pairs."""
    from .neighbours import brute_force_pairs, half_pairs, merge_history

    rng = np.random.default_rng(seed)
    mismatches = 0
    for _ in range(trials):
        n = int(rng.integers(2, 300))
        box = rng.uniform(1e-3, 2e-2, 3)
        pos = rng.uniform(0, 1, (n, 3)) * box
        rad = rng.uniform(1e-4, 1e-3, n)
        skin = float(rng.uniform(0, 5e-4))
        lo = -rng.uniform(0, 2e-3, 3)
        hi = box + rng.uniform(0, 2e-3, 3)
        pi, pj = half_pairs(pos, rad, skin, lo, hi)
        bi, bj = brute_force_pairs(pos, rad, skin)
        order = np.lexsort((bj, bi))
        if not (np.array_equal(pi, bi[order]) and np.array_equal(pj, bj[order])):
            mismatches += 1
    # history carry-over
    old_a = np.array([0, 0, 1, 3, 5], np.int64)
    old_b = np.array([1, 4, 2, 4, 6], np.int64)
    old_h = np.arange(15, dtype=float).reshape(5, 3) + 1
    new_a = np.array([0, 1, 2, 3, 5], np.int64)
    new_b = np.array([4, 2, 3, 4, 7], np.int64)
    h = merge_history(old_a, old_b, old_h, new_a, new_b)
    expect = np.vstack([old_h[1], old_h[2], np.zeros(3), old_h[3], np.zeros(3)])
    return [_row("neighbours", f"half_pairs vs brute force: mismatching trials of {trials}", 0.0,
                 float(mismatches), 0.0, scale=1.0),
            _row("neighbours", "merge_history wrong rows", 0.0,
                 float((~np.all(h == expect, axis=1)).sum()), 0.0, scale=1.0)]


# ----------------------------------------------------------------- determinism

def case_determinism(tol=0.0):
    """The same scene twice: bit-identical tracked state and wall forces."""
    def once():
        sc = momentum_scene(duration=2e-3)
        sc.walls = [Plane(material="block", name="floor", point=(0, 0, -1.5e-3))]
        sc.gravity = (0, 0, -9.81)
        sim = _sim(sc)
        run_sampled(sim)
        return _tracked(sim), np.array([rec.wall_force for rec in sim.records])

    a, fa = once()
    b, fb = once()
    same = np.array_equal(a, b) and np.array_equal(fa, fb)
    return [_row("determinism", "identical repeat (1 = bit-identical)", 1.0, float(same), 0.0)]


# ---------------------------------------------------------------------- driver
CASES: dict[str, Callable[[], list[Row]]] = {
    "hertz_impact": case_hertz_impact,
    "restitution": case_restitution,
    "oblique_impact": case_oblique_impact,
    "rolling_friction": case_rolling_friction,
    "bond_pair": case_bond_pair,
    "bond_normal_stress": case_bond_normal_stress,
    "objectivity": case_objectivity,
    "cantilever": case_cantilever,
    "bond_energy": case_bond_energy,
    "momentum": case_momentum,
    "neighbours": case_neighbours,
    "determinism": case_determinism,
}


def run_cases(names=None) -> list[Row]:
    """Run the named cases (default all) and return their rows."""
    from ..errors import PlugcalError

    names = list(CASES) if not names else list(names)
    unknown = [n for n in names if n not in CASES]
    if unknown:
        raise PlugcalError(f"unknown verification case(s) {unknown}; choose from {sorted(CASES)}")
    rows = []
    for name in names:
        rows += CASES[name]()
    return rows


def rows_frame(rows):
    """Rows as a pandas DataFrame with :data:`COLUMNS`."""
    import pandas as pd

    return pd.DataFrame([astuple(r) for r in rows], columns=list(COLUMNS))
