"""Wall geometry: signed distance from a sphere centre to each wall primitive.

Walls are rigid, translate with a prescribed velocity and never rotate. User-level walls
(see :mod:`plugcal.dem.model`) are flattened into *primitives*:

* ``PLANE`` – infinite plane; ``geom[0:3]`` a point, ``geom[3:6]`` the unit normal
  pointing into the particles' side;
* ``CONE`` – finite cone with an optional cylindrical shank: ``geom[0:3]`` apex,
  ``geom[3:6]`` unit axis from the apex into the cone, ``geom[6]`` height, ``geom[7]``
  base radius, ``geom[8]`` shank height (0 = flat base disk).

The cone is a surface of revolution, so the nearest point is found exactly in the
(axial, radial) half-plane through the sphere centre, against the generator segments
(lateral line, shank line or base disk). A centre inside the solid gives an overlap larger
than the radius, which the engine's overlap check reports.
"""

from __future__ import annotations

import math

from numba import njit

from .settings import JIT

PLANE = 0
CONE = 1
GEOM_WIDTH = 9


@njit(inline="always", **JIT, cache=False)
def _closest_on_segment(ps, pr, as_, ar, bs, br):
    """Closest point to (ps, pr) on the segment a–b in the half-plane; returns (s, r, d²)."""
    es = bs - as_
    er = br - ar
    l2 = es * es + er * er
    t = ((ps - as_) * es + (pr - ar) * er) / l2 if l2 > 0.0 else 0.0
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    qs = as_ + t * es
    qr = ar + t * er
    return qs, qr, (ps - qs) ** 2 + (pr - qr) ** 2


@njit(inline="always", **JIT, cache=False)
def cone_beyond(ax, ay, az, ux, uy, uz, length, rb, x, y, z, reach):
    """True if the point (x, y, z) is farther than ``reach`` [m] from a cone's bounding
    cylinder: axis from the apex (ax, ay, az) along the unit vector u, ``length`` [m] from
    the apex to the base (or the shank's top), radius ``rb`` [m].

    The cone lies inside that cylinder, so such a point is farther than ``reach`` from the
    cone itself: a test without a square root that lets the candidate search skip the exact
    distance of :func:`wall_contact` for the particles far from the cone. (Scalars only:
    an inlined helper that takes an array row pays numba's reference counting per call.)
    """
    rx = x - ax
    ry = y - ay
    rz = z - az
    s = rx * ux + ry * uy + rz * uz
    if s < -reach or s > length + reach:
        return True
    return rx * rx + ry * ry + rz * rz - s * s > (rb + reach) ** 2


@njit(inline="always", **JIT, cache=False)
def wall_contact(kind, geom, offx, offy, offz, x, y, z, r):
    """Overlap and contact geometry of a sphere with one wall primitive.

    The kernels call :func:`wall_contact_of` with the geometry row's nine numbers (an
    array row passed to an inlined helper costs two reference-count calls per contact);
    this form takes the row.

    Parameters
    ----------
    kind : int
        ``PLANE`` or ``CONE``.
    geom : numpy.ndarray
        The primitive's geometry row (reference position, wall at rest).
    offx, offy, offz : float
        Current wall displacement from the reference position [m].
    x, y, z : float
        Sphere centre [m].
    r : float
        Sphere (physical) radius [m].

    Returns
    -------
    tuple
        ``(delta, nx, ny, nz, qx, qy, qz)``: overlap [m] (≤ 0 means no contact), unit
        normal from the sphere centre towards the wall, and the nearest wall point [m].
    """
    return wall_contact_of(kind, geom[0], geom[1], geom[2], geom[3], geom[4], geom[5], geom[6],
                           geom[7], geom[8], offx, offy, offz, x, y, z, r)


@njit(inline="always", **JIT, cache=False)
def wall_contact_of(kind, g0, g1, g2, g3, g4, g5, g6, g7, g8, offx, offy, offz, x, y, z, r):
    """:func:`wall_contact` with the geometry row as the scalars ``g0 … g8``."""
    if kind == PLANE:
        px = g0 + offx
        py = g1 + offy
        pz = g2 + offz
        s = (x - px) * g3 + (y - py) * g4 + (z - pz) * g5
        return (r - s, -g3, -g4, -g5,
                x - s * g3, y - s * g4, z - s * g5)
    # cone (+ shank)
    ax = g0 + offx
    ay = g1 + offy
    az = g2 + offz
    ux = g3
    uy = g4
    uz = g5
    h = g6
    rb = g7
    hs = g8
    rx = x - ax
    ry = y - ay
    rz = z - az
    s = rx * ux + ry * uy + rz * uz
    ex = rx - s * ux
    ey = ry - s * uy
    ez = rz - s * uz
    rho = math.sqrt(ex * ex + ey * ey + ez * ez)
    # rho² is computed first: below ~1.5e-154 m it is subnormal and rho loses up to half
    # its digits, so e = (radial)/rho was not a unit vector (|n| - 1 = 1.6e-6 for a centre
    # 6.5e-160 m off the axis, found by tests/dem/test_dem_walls.py); treat such centres
    # as on the axis
    if rho > 1e-150:
        ex /= rho
        ey /= rho
        ez /= rho
    else:
        # on the axis: any radial direction is nearest; pick one perpendicular to u
        if abs(ux) < 0.9:
            ex, ey, ez = 0.0, uz, -uy
        else:
            ex, ey, ez = -uz, 0.0, ux
        nrm = math.sqrt(ex * ex + ey * ey + ez * ez)
        ex /= nrm
        ey /= nrm
        ez /= nrm
    qs, qr, d2 = _closest_on_segment(s, rho, 0.0, 0.0, h, rb)
    if hs > 0.0:
        qs2, qr2, d22 = _closest_on_segment(s, rho, h, rb, h + hs, rb)
        inside = (s >= 0.0 and s <= h and rho <= s * rb / h) or (s > h and s <= h + hs and rho <= rb)
    else:
        qs2, qr2, d22 = _closest_on_segment(s, rho, h, rb, h, 0.0)
        inside = s >= 0.0 and s <= h and rho <= s * rb / h
    if d22 < d2:
        qs = qs2
        qr = qr2
        d2 = d22
    qx = ax + qs * ux + qr * ex
    qy = ay + qs * uy + qr * ey
    qz = az + qs * uz + qr * ez
    d = math.sqrt(d2)
    if d <= 0.0:
        return r, -ex, -ey, -ez, qx, qy, qz
    nx = (qx - x) / d
    ny = (qy - y) / d
    nz = (qz - z) / d
    if inside:
        return r + d, -nx, -ny, -nz, qx, qy, qz
    return r - d, nx, ny, nz, qx, qy, qz
