"""Effective contact properties and time-step estimates (EDEM / LIGGGHTS definitions)."""

from __future__ import annotations

import math

import numpy as np


def effective_youngs(e1, nu1, e2, nu2):
    """E* with 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ [Pa]."""
    return 1.0 / ((1.0 - nu1**2) / e1 + (1.0 - nu2**2) / e2)


def effective_shear(e1, nu1, e2, nu2):
    """G* with 1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂ [Pa] (LIGGGHTS createGeff)."""
    return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2)


def beta_from_restitution(e):
    """β = ln e / √(ln² e + π²) (β ≤ 0; 0 for e = 1)."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return le / math.sqrt(le * le + math.pi**2)


def damping_factor(e):
    """The kernel's ``damp`` = −2 √(5/6) β, so that c = damp · √(S m*)."""
    return -2.0 * math.sqrt(5.0 / 6.0) * beta_from_restitution(e)


def rayleigh_time(radius, density, youngs, poisson):
    """Rayleigh time step T_R = π R √(ρ/G) / (0.1631 ν + 0.8766) [s]."""
    g = youngs / (2.0 * (1.0 + poisson))
    return math.pi * radius * math.sqrt(density / g) / (0.1631 * poisson + 0.8766)


def bond_time_limit(bi, bj, pos, mass, inertia, rad, kn, kt, ktw, kb, damping_ratio=0.0,
                    omega=None):
    """Explicit-integration limit of the bond network [s].

    Velocity-Verlet is stable for dt < 2/ω_max. ω_max is ``omega`` when given (the
    Lanczos estimate of :func:`bond_network_frequency`), else a Gershgorin bound: per
    particle, the translational √(Σ 2K/m) and the rotational √(Σ 2(K_rot + K_t ℓ²)/I)
    with each bond's own lever arm ℓ (the arm, not the particle radius: bonds formed
    across a gap have ℓ > R, and an ℓ = R bound then under-estimates ω). Viscous bond
    damping ζ lowers the limit to (2/ω)(√(1 + ζe²) − ζe) with ζe = ζ √z_max for z_max
    bonds on one particle.

    Parameters
    ----------
    bi, bj : int arrays
        Bonded pairs.
    pos : (N, 3) float array
        Positions [m].
    mass, inertia : (N,) float arrays
        [kg], [kg m²]; ``inf`` for fixed particles.
    rad : (N,) float array
        Physical radii [m].
    kn, kt, ktw, kb : float
        Bond stiffnesses S_n A, S_t A [N/m], S_t J, S_n J/2 [N m/rad].
    damping_ratio : float
    omega : float, optional
        ω_max [rad/s] if already known.
    """
    if len(bi) == 0:
        return math.inf
    n = len(rad)
    z = np.bincount(np.concatenate([bi, bj]), minlength=n).astype(float)
    if omega is None:
        d = np.linalg.norm(pos[bj] - pos[bi], axis=1)
        li = d * rad[bi] / (rad[bi] + rad[bj])
        arm2 = np.bincount(bi, li * li, n) + np.bincount(bj, (d - li) ** 2, n)
        # a row's absolute sum is at most twice its diagonal for a spring network
        k_trans = 2.0 * z * max(kn, kt)
        k_rot = 2.0 * (z * max(ktw, kb) + kt * arm2)
        free = np.isfinite(mass)
        omegas = np.sqrt(np.concatenate([k_trans[free] / mass[free], k_rot[free] / inertia[free]]))
        omega = float(omegas.max()) if omegas.size else 0.0
    if omega <= 0:
        return math.inf
    ze = damping_ratio * math.sqrt(float(z.max()))
    return 2.0 / omega * (math.sqrt(1.0 + ze * ze) - ze)


def bond_network_frequency(bi, bj, pos, rad, invm, invI, kn, kt, radius, rtol=1e-3):
    """Highest angular eigenfrequency of the linearised bond network [rad/s].

    The stiffness operator is the bond kernel itself (:func:`plugcal.dem.bond.bond_forces`
    with zero stored loads, unbreakable bonds and dt = 1 returns −K u for a "velocity"
    u), so the estimate sees exactly the lever arms, shear–rotation coupling, twisting
    and bending the time loop integrates. Lanczos (ARPACK ``eigsh``) finds the largest
    eigenvalue of the mass-scaled, symmetric M^-1/2 K M^-1/2 in a few dozen kernel calls.

    Parameters
    ----------
    bi, bj : int arrays
        Bonded pairs.
    pos : (N, 3) float array
        Positions [m].
    rad : (N,) float array
        Physical radii [m] (the lever arms split the bond length in their ratio).
    invm, invI : (N,) float arrays
        Inverse mass [1/kg] and moment of inertia [1/(kg m²)]; 0 for fixed particles.
    kn, kt : float
        S_n, S_t per unit area [N/m³].
    radius : float
        Bond radius R_B [m].
    rtol : float
        Relative tolerance of the eigenvalue.

    Returns
    -------
    float
        ω_max [rad/s]; velocity-Verlet is stable for dt < 2/ω_max on the linearised
        network. ``None`` if ARPACK does not converge (callers fall back to the bound of
        :func:`bond_time_limit`).
    """
    from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigsh

    from .bond import BOND_LOAD_ROWS, bond_arrays, bond_forces, bond_parameters

    n = len(rad)
    nb = len(bi)
    if nb == 0:
        return 0.0
    params = bond_parameters(kn, kt, radius, math.inf, math.inf)
    bi = np.ascontiguousarray(bi, np.int64)
    bj = np.ascontiguousarray(bj, np.int64)
    order = np.lexsort((bj, bi))           # the kernel accumulates over runs of equal i
    bi, bj = bi[order], bj[order]
    pos = np.ascontiguousarray(pos, float)
    rad = np.ascontiguousarray(rad, float)
    scale = np.sqrt(np.concatenate([np.repeat(invm, 3), np.repeat(invI, 3)]))   # M^-1/2
    state, work = bond_arrays(nb)
    intact = np.ones(nb, dtype=np.bool_)
    frc = np.zeros((n, 3))
    trq = np.zeros((n, 3))
    zero = np.zeros(n)
    # a displacement small against the bond length keeps the kernel's mid-step axis
    # correction (quadratic in u) far below the linear response
    eps = 1e-6 * float(np.min(rad))

    def matvec(x):
        u = scale * np.ravel(x)
        umax = float(np.abs(u).max())
        if umax == 0.0:
            return np.zeros_like(u)
        s = eps / umax
        vel = np.ascontiguousarray((s * u[:3 * n]).reshape(n, 3))
        omg = np.ascontiguousarray((s * u[3 * n:]).reshape(n, 3))
        state[:BOND_LOAD_ROWS] = 0.0     # the loads; the cutoffs (row CUT2) stay +inf
        intact[:] = True
        frc[:] = 0.0
        trq[:] = 0.0
        bond_forces(nb, bi, bj, state, intact, params, pos, vel, omg, rad, zero, zero, frc, trq, 1.0,
                    work)
        return -scale * np.concatenate([frc.ravel(), trq.ravel()]) / s

    op = LinearOperator((6 * n, 6 * n), matvec=matvec, dtype=float)
    try:
        lam = eigsh(op, k=1, which="LA", tol=rtol, v0=np.ones(6 * n),
                    return_eigenvectors=False, maxiter=max(300, n))[0]
    except ArpackNoConvergence:
        return None
    return math.sqrt(max(float(lam), 0.0))
