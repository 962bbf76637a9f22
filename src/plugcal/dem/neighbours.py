"""Neighbour search: cell list + Verlet half list with a skin, and history carry-over.

* :func:`half_pairs` lists every pair ``i < j`` whose spheres are closer than
  ``r_i + r_j + skin``, sorted by ``(i, j)``. A *half* list (each pair once, both bodies
  updated) measured 1.75× faster than a full list for the contact sweep.
* :func:`merge_history` carries per-pair history (tangential springs) from the old list
  to the new one by a linear two-pointer merge over the sorted keys, so a rebuild never
  resets a spring that is still in contact.
* :func:`wall_candidates` lists the (particle, wall primitive) pairs within the skin, so
  the wall sweep skips particles far from every wall.
* :func:`brute_force_pairs` is the O(N²) reference used by the tests.

The engine rebuilds when the largest particle displacement since the last build, plus the
larger of itself and the largest wall displacement, exceeds the skin: two particles then
cannot have closed a gap of more than one skin unseen.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .settings import CACHE, JIT
from .walls import CONE, cone_beyond, wall_contact_of

_MAX_CELLS = 1 << 22


@njit(cache=CACHE, **JIT)
def cell_grid(lo, hi, cell_size):
    """Number of cells per axis and the effective cell size for a box."""
    ncell = np.empty(3, dtype=np.int64)
    cs = cell_size
    while True:
        total = 1
        for a in range(3):
            ncell[a] = max(1, int(math.floor((hi[a] - lo[a]) / cs)))
            total *= ncell[a]
        if total <= _MAX_CELLS:
            break
        cs *= 1.26
    size = np.empty(3)
    for a in range(3):
        size[a] = (hi[a] - lo[a]) / ncell[a]
    return ncell, size


@njit(cache=CACHE, **JIT)
def _bin_particles(pos, lo, size, ncell):
    """Cell of every particle and the particles sorted by cell (counting sort).

    Returns ``(cell_of, start, items)``: the particles of cell ``c`` are
    ``items[start[c]:start[c + 1]]``, in index order; cells are numbered x fastest.
    """
    n = pos.shape[0]
    cell_of = np.empty(n, dtype=np.int64)
    nc = ncell[0] * ncell[1] * ncell[2]
    counts = np.zeros(nc + 1, dtype=np.int64)
    for i in range(n):
        cx = min(max(int(math.floor((pos[i, 0] - lo[0]) / size[0])), 0), ncell[0] - 1)
        cy = min(max(int(math.floor((pos[i, 1] - lo[1]) / size[1])), 0), ncell[1] - 1)
        cz = min(max(int(math.floor((pos[i, 2] - lo[2]) / size[2])), 0), ncell[2] - 1)
        cell = (cz * ncell[1] + cy) * ncell[0] + cx
        cell_of[i] = cell
        counts[cell + 1] += 1
    for c in range(nc):
        counts[c + 1] += counts[c]
    start = counts.copy()
    items = np.empty(n, dtype=np.int64)
    fill = counts[:-1].copy()
    for i in range(n):
        c = cell_of[i]
        items[fill[c]] = i
        fill[c] += 1
    return cell_of, start, items


@njit(cache=CACHE, **JIT)
def half_pairs(pos, rad, skin, lo, hi):
    """All pairs ``i < j`` with centre distance < ``rad_i + rad_j + skin``, sorted.

    Parameters
    ----------
    pos : (N, 3) float64 array
        Centres [m]; all inside the box ``[lo, hi]`` (outside ones are clamped to the
        border cells, which keeps the result exact but slow).
    rad : (N,) float64 array
        Interaction radii [m] (physical radii for contacts, contact radii for bonds); a
        zero radius marks a particle removed from the domain, which has no neighbours.
    skin : float
        Extra search distance [m].
    lo, hi : (3,) float64 arrays
        Box corners [m].

    Returns
    -------
    pi, pj : int64 arrays
        Pair indices, lexicographically sorted, ``pi < pj``; length = number of pairs.

    Notes
    -----
    The candidates' coordinates and radii are first copied in cell order, so that the
    three cells of a stencil row are one contiguous stretch of memory, and a candidate is
    appended without a branch (its index is always written, the count advances by the
    test's outcome). Measured 2.6× faster than gathering each candidate's position by
    its particle index with a branch per test (``docs/benchmarks.md``); same result.
    """
    n = pos.shape[0]
    rmax = 0.0
    for i in range(n):
        rmax = max(rmax, rad[i])
    ncell, size = cell_grid(lo, hi, 2.0 * rmax + skin)
    cell_of, start, items = _bin_particles(pos, lo, size, ncell)
    ncx, ncy, ncz = ncell[0], ncell[1], ncell[2]
    # candidates in cell order; a removed particle gets a radius that no cut can reach
    xs = np.empty(n)
    ys = np.empty(n)
    zs = np.empty(n)
    rs = np.empty(n)
    for k in range(n):
        j = items[k]
        xs[k] = pos[j, 0]
        ys[k] = pos[j, 1]
        zs[k] = pos[j, 2]
        rs[k] = rad[j] if rad[j] != 0.0 else -math.inf
    cap = max(16, 8 * n)
    pi = np.empty(cap, dtype=np.int64)
    pj = np.empty(cap, dtype=np.int64)
    count = 0
    buf = np.empty(n + 1, dtype=np.int64)       # one slot per candidate: never overflows
    for i in range(n):
        ri = rad[i]
        if ri == 0.0:
            continue          # a removed particle (parked, zero radius): no neighbours
        c = cell_of[i]
        cx = c % ncx
        cy = (c // ncx) % ncy
        cz = c // (ncx * ncy)
        x0 = max(cx - 1, 0)
        x1 = min(cx + 1, ncx - 1)
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        nb = 0
        for z in range(max(cz - 1, 0), min(cz + 2, ncz)):
            for y in range(max(cy - 1, 0), min(cy + 2, ncy)):
                row = (z * ncy + y) * ncx
                for k in range(start[row + x0], start[row + x1 + 1]):
                    j = items[k]
                    cut = ri + rs[k] + skin
                    ddx = xs[k] - xi
                    ddy = ys[k] - yi
                    ddz = zs[k] - zi
                    buf[nb] = j
                    nb += (j > i) & (cut > 0.0) & (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut)
        # insertion sort: neighbour counts are small
        for a in range(1, nb):
            v = buf[a]
            b = a - 1
            while b >= 0 and buf[b] > v:
                buf[b + 1] = buf[b]
                b -= 1
            buf[b + 1] = v
        if count + nb > cap:
            cap = max(2 * cap, count + nb)
            npi = np.empty(cap, dtype=np.int64)
            npj = np.empty(cap, dtype=np.int64)
            npi[:count] = pi[:count]
            npj[:count] = pj[:count]
            pi = npi
            pj = npj
        for a in range(nb):
            pi[count] = i
            pj[count] = buf[a]
            count += 1
    return pi[:count].copy(), pj[:count].copy()


@njit(cache=CACHE, **JIT)
def merge_history(old_a, old_b, old_h, new_a, new_b):
    """Carry history rows from a sorted old pair list to a sorted new one.

    Rows of pairs that are in both lists are copied; new pairs start at zero.
    """
    width = old_h.shape[1]
    new_h = np.zeros((new_a.shape[0], width))
    p = 0
    nold = old_a.shape[0]
    for q in range(new_a.shape[0]):
        a = new_a[q]
        b = new_b[q]
        while p < nold and (old_a[p] < a or (old_a[p] == a and old_b[p] < b)):
            p += 1
        if p < nold and old_a[p] == a and old_b[p] == b:
            for k in range(width):
                new_h[q, k] = old_h[p, k]
    return new_h


@njit(cache=CACHE, **JIT)
def wall_candidates(pos, rad, skin, wkind, wgeom, wdisp, wactive):
    """(particle, primitive) pairs whose gap is below ``skin``, sorted by particle."""
    n = pos.shape[0]
    nw = wkind.shape[0]
    cap = max(16, n)
    cp = np.empty(cap, dtype=np.int64)
    ck = np.empty(cap, dtype=np.int64)
    count = 0
    for i in range(n):
        if rad[i] == 0.0:
            continue
        for k in range(nw):
            if not wactive[k]:
                continue
            # a sphere more than skin + a micrometre (round-off margin) beyond the cone's
            # bounding cylinder cannot be a candidate: the same list, without the exact
            # distance for the many particles far from the cone
            if wkind[k] == CONE and cone_beyond(
                    wgeom[k, 0] + wdisp[k, 0], wgeom[k, 1] + wdisp[k, 1], wgeom[k, 2] + wdisp[k, 2],
                    wgeom[k, 3], wgeom[k, 4], wgeom[k, 5], wgeom[k, 6] + wgeom[k, 8], wgeom[k, 7],
                    pos[i, 0], pos[i, 1], pos[i, 2], rad[i] + skin + 1e-6):
                continue
            delta, _, _, _, _, _, _ = wall_contact_of(
                wkind[k], wgeom[k, 0], wgeom[k, 1], wgeom[k, 2], wgeom[k, 3], wgeom[k, 4],
                wgeom[k, 5], wgeom[k, 6], wgeom[k, 7], wgeom[k, 8], wdisp[k, 0], wdisp[k, 1],
                wdisp[k, 2], pos[i, 0], pos[i, 1], pos[i, 2], rad[i])
            if delta > -skin:
                if count == cap:
                    cap *= 2
                    ncp = np.empty(cap, dtype=np.int64)
                    nck = np.empty(cap, dtype=np.int64)
                    ncp[:count] = cp[:count]
                    nck[:count] = ck[:count]
                    cp = ncp
                    ck = nck
                cp[count] = i
                ck[count] = k
                count += 1
    return cp[:count].copy(), ck[:count].copy()


def brute_force_pairs(pos, rad, skin):
    """O(N²) reference for :func:`half_pairs` (tests only)."""
    pos = np.asarray(pos, dtype=float)
    rad = np.asarray(rad, dtype=float)
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=-1)
    cut = rad[:, None] + rad[None, :] + skin
    i, j = np.nonzero(np.triu(d < cut, k=1))
    return i.astype(np.int64), j.astype(np.int64)
