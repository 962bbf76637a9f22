"""How far below the whole system's highest frequency does the monitor's two-body ω sit?

    .venv/bin/python benchmarks/system_frequency.py --results results --stage screening --run 5 \\
        --dt 2e-5 --at 0.1,0.3,0.38 [--config config/config.yaml]

The stability monitor (``docs/puncture.md``) compares each contact's *two-body* frequency,
ω² = max(S_n (1/m_i + 1/m_j), S_t (1/m_i + 1/m_j + R_i²/I_i + R_j²/I_j)), with 1/dt,
and its limit, ω·dt = 1.0, was set from where runs failed (1.03–1.08), not from theory:
velocity Verlet is stable while the *whole* linearised system's highest frequency
satisfies ω·dt < 2. This script measures that frequency at states of a real run.

It runs the design point (its row in ``results/<stage>/design.csv``, on that stage's
specimen) at the fixed step ``--dt`` with the monitor off, and at the first force record
at or after each ``--at`` time [s] takes the state and builds the stiffness operator of
the whole system from the engine's own force pass: with the stored tangential springs
and bond loads set to zero, damping and Coulomb caps off, bonds unbreakable and dt = 1,
a displacement ε·u of every body (and the same ε·u as its velocity, which is what the
incremental tangential springs and bonds see over one "step" of 1 s) gives the force
change −ε·K·u (central difference). The largest eigenvalue of M^(-1/2) K M^(-1/2)
(``scipy.sparse.linalg.eigsh``, six degrees of freedom per particle) is ω_max². Printed
per state: the largest two-body ω·dt (the monitor's number), the system's ω_max·dt with
contacts, bonds and walls, with the contacts and walls alone (bonds left out), and the
ratio of the system's value to the two-body one. The run stops after the last state.

Checks (2026-12-16): with the contacts switched off (zero moduli) the operator's ω_max is
the engine's own Lanczos estimate of the bond network (``properties.bond_network_frequency``)
to 1·10⁻⁵; for two spheres pressed together by 0.2 R it is the two-body ω within 0.4 %
(the normal force's geometric softening of the tangential mode).
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
from pathlib import Path

import numpy as np
from scipy.sparse.linalg import LinearOperator, eigsh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from paper_block import design_point, puncture  # noqa: E402

from plugcal.dem.bond import BOND_LOAD_ROWS, P_SIGC, P_TAUC, P_ZETA  # noqa: E402
from plugcal.io import read_yaml  # noqa: E402


class _Done(Exception):
    """Raised from the record hook once every state has been analysed."""


def _linear_copy(s):
    """A shallow copy of the simulation ``s`` whose force pass is linear in the motion:
    zero springs and bond loads, no damping, no Coulomb or rolling limits, unbreakable
    bonds; every array the pass writes is the copy's own."""
    c = copy.copy(s)
    c._mtab = s._mtab.copy()
    c._mtab["damp"] = 0.0          # the material-pair table's named columns
    c._mtab["mu_s"] = 1e300
    c._mtab["mu_r"] = 0.0
    c._bparams = s._bparams.copy()
    c._bparams[P_SIGC] = c._bparams[P_TAUC] = math.inf
    c._bparams[P_ZETA] = 0.0
    c._bintact = s._bintact.copy()
    for name in ("_frc", "_trq", "_rollm", "_bwork", "_wforce", "_wtorque", "_info", "_wvel"):
        setattr(c, name, np.zeros_like(getattr(s, name)))
    c._pos0 = s._pos.copy()
    return c


def _loads(c, u_lin, u_rot, eps, nbonds):
    """Forces and torques [N, N·m] after moving every body by ``eps`` × (u_lin, u_rot)."""
    c._pos = c._pos0 + eps * u_lin
    c._vel = eps * u_lin
    c._omg = eps * u_rot
    c._psh = np.zeros((len(c._pi), 3))
    c._csh = np.zeros((len(c._cp), 3))
    c._bstate = c._bstate.copy()
    c._bstate[:BOND_LOAD_ROWS] = 0.0       # zero loads; the separation cutoffs stay
    c._info[:] = 0
    _, _, w2 = c._force_pass(nbonds, dt=1.0)
    return c._frc.copy(), c._trq.copy(), w2


def system_omega(s, with_bonds=True, eps=1e-11):
    """Highest angular frequency [rad/s] of the linearised system at the state of ``s``,
    and the largest two-body contact frequency [rad/s] there."""
    c = _linear_copy(s)
    n = len(c._invm)
    sm = np.sqrt(c._invm)[:, None]
    si = np.sqrt(c._invI)[:, None]
    nbonds = c._nb if with_bonds else 0
    _, _, w2 = _loads(c, np.zeros((n, 3)), np.zeros((n, 3)), 0.0, nbonds)

    def matvec(x):
        x = np.asarray(x).reshape(2, n, 3)
        u_lin, u_rot = sm * x[0], si * x[1]
        fp, tp, _ = _loads(c, u_lin, u_rot, eps, nbonds)
        fm, tm, _ = _loads(c, u_lin, u_rot, -eps, nbonds)
        ku_f = -(fp - fm) / (2 * eps)
        ku_t = -(tp - tm) / (2 * eps)
        return np.concatenate([(sm * ku_f).ravel(), (si * ku_t).ravel()])

    op = LinearOperator((6 * n, 6 * n), matvec=matvec, dtype=float)
    # three Ritz values and a tight tolerance: with one and 1e-4, ARPACK returned values
    # up to 5x too large here (the operator is indefinite: compressed contacts soften the
    # transverse directions); eps = 1e-11 keeps x.Ky and y.Kx within 1e-4 of each other
    lam = eigsh(op, k=3, which="LA", tol=1e-6, return_eigenvectors=False).max()
    return math.sqrt(max(lam, 0.0)), math.sqrt(w2)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results")
    ap.add_argument("--stage", required=True, choices=["screening", "ascent", "bbd", "verify"])
    ap.add_argument("--run", type=int, required=True)
    ap.add_argument("--dt", type=float, required=True, help="fixed time step [s]")
    ap.add_argument("--at", required=True, help="comma-separated simulated times [s]")
    ap.add_argument("--config", default=str(ROOT / "config/config.yaml"))
    args = ap.parse_args(argv)
    cfg = read_yaml(args.config)
    cfg["puncture"].update(dt=args.dt, max_contact_stability=0.0)
    point, seed, block = design_point(args.results, args.stage, args.run, cfg)
    todo = sorted(float(t) for t in args.at.split(",") if t)
    rows = []

    def hook(s):
        if not todo or s.records[-1].time < todo[0] - 1e-12:
            return
        todo.pop(0)
        w_all, w2b = system_omega(s)
        w_contacts, _ = system_omega(s, with_bonds=False)
        rows.append((s.records[-1].time, s.records[-1].wall_force_mean[s.wall_index("cone")][2],
                     w2b * args.dt, w_all * args.dt, w_contacts * args.dt))
        if not todo:
            raise _Done

    try:
        puncture(cfg, block, point, on_record=hook)
    except _Done:
        pass
    print(f"{args.stage} run {args.run} on specimen {seed}, dt = {args.dt:g} s (monitor off)")
    print("| t [s] | cone force [N] | two-body ω·dt (monitor) | system ω_max·dt | contacts and walls only | system / two-body |")
    print("|---|---|---|---|---|---|")
    for t, f, wb, wa, wc in rows:
        print(f"| {t:.3f} | {f:.3g} | {wb:.3f} | {wa:.3f} | {wc:.3f} | {wa / wb:.2f} |")


if __name__ == "__main__":
    main()
