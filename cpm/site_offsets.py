"""Reading a neighbour table row for a site: square tables and the hexagonal lattice's per-class ones.

A square table is int64 ``(k, 3)`` (flat ``(k,)``, reverse ``(k,)``): row k is the same for every
site.  A hexagonal table (cpm/hex_lattice.py) is int64 ``(k, 6, 3)`` (flat and reverse ``(k, 6)``):
row k of a site of parity class ``p = (z % 3) * 2 + y % 2`` is ``off[k, p]``.  Kernel code reads
a row through these three functions; each is a numba overload that picks its body from the
array's number of dimensions at compile time (numba types arrays, and the engine's RawArray
views, by ndim), so a square kernel compiles to exactly the indexing it had (``off[k, 0]``...,
``flat[k]``), pays no parity arithmetic, and gives bit-identical results; only a hex kernel gets
the class computation.  The loop length is ``off.shape[0]`` (= k) in both layouts.

Called from Python (tests, plain-numpy helpers) the functions do the same with numpy indexing.
"""
from __future__ import annotations

from math import sqrt

import numpy as np
from numba import njit
from numba.extending import overload

from cpm.kernels.jit import OPTIONS


def offset_at(off, k, y, z):
    """(dx, dy, dz) of row k for a site in row y, layer z."""
    if off.ndim == 2:
        return off[k, 0], off[k, 1], off[k, 2]
    p = (z % 3) * 2 + (y % 2)
    return off[k, p, 0], off[k, p, 1], off[k, p, 2]


def flat_at(flat, k, y, z):
    """Flat offset of row k for a site in row y, layer z (``cpm.neighbors.flat_table``)."""
    if flat.ndim == 1:
        return flat[k]
    return flat[k, (z % 3) * 2 + (y % 2)]


def rev_at(rev, k, y, z):
    """Row, in the neighbour's own table, of the offset back to a site in row y, layer z."""
    if rev.ndim == 1:
        return rev[k]
    return rev[k, (z % 3) * 2 + (y % 2)]


@overload(offset_at, inline="always")
def _offset_at(off, k, y, z):
    if off.ndim == 2:
        def square(off, k, y, z):
            return off[k, 0], off[k, 1], off[k, 2]
        return square

    def hexagonal(off, k, y, z):
        p = (z % 3) * 2 + (y % 2)
        return off[k, p, 0], off[k, p, 1], off[k, p, 2]
    return hexagonal


@overload(flat_at, inline="always")
def _flat_at(flat, k, y, z):
    if flat.ndim == 1:
        def square(flat, k, y, z):
            return flat[k]
        return square

    def hexagonal(flat, k, y, z):
        return flat[k, (z % 3) * 2 + (y % 2)]
    return hexagonal


@overload(rev_at, inline="always")
def _rev_at(rev, k, y, z):
    if rev.ndim == 1:
        def square(rev, k, y, z):
            return rev[k]
        return square

    def hexagonal(rev, k, y, z):
        return rev[k, (z % 3) * 2 + (y % 2)]
    return hexagonal


@njit(inline="always", **OPTIONS)
def hex_position(x, y, z):
    """CompuCell3D's ``HexCoord`` of site (x, y, z) (float64, its expression order; y, z >= 0):
    what the CenterOfMass tracker adds on the hexagonal lattice (cpm/hex_lattice.py)."""
    zm = z % 3
    odd = y % 2 == 1
    if zm == 1:
        return (x + 0.5 if odd else x + 0.0), sqrt(3.0) / 2.0 * (y + 2.0 / 6.0), z * sqrt(6.0) / 3.0
    if zm == 2:
        return (x + 0.5 if odd else x + 0.0), sqrt(3.0) / 2.0 * (y - 2.0 / 6.0), z * sqrt(6.0) / 3.0
    return (x + 0.0 if odd else x + 0.5), sqrt(3.0) / 2.0 * y, z * sqrt(6.0) / 3.0


@njit(inline="always", **OPTIONS)
def hex_precalc(sum_, V, x, y, z, axis, inc, dims):
    """CompuCell3D's precalculateCentroid on the hexagonal lattice, one axis: the centre-of-mass
    sum of a cell (sum ``sum_``, volume V) after gaining (inc = +1) or losing (-1) site (x, y, z).
    Positions are HexCoord's: the sum is shifted by s = sum/V - (int)(last site's coordinate) / 2,
    the site's position moved by -s and wrapped once into [its line's first, last position]
    (span: the line's length), then shifted back."""
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    p = hex_position(x, y, z)[axis]
    half = np.float64(np.int64(hex_position(nx - 1, ny - 1, nz - 1)[axis]) // 2)
    if axis == 0:
        lo = hex_position(0, y, z)[0]
        hi = hex_position(nx - 1, y, z)[0]
        span = hex_position(nx, y, z)[0] - lo
    elif axis == 1:
        lo = hex_position(x, 0, z)[1]
        hi = hex_position(x, ny - 1, z)[1]
        span = hex_position(x, ny, z)[1] - lo
    else:
        lo = hex_position(x, y, 0)[2]
        hi = hex_position(x, y, nz - 1)[2]
        span = hex_position(x, y, nz)[2] - lo
    s = sum_ / V - half
    xs = sum_ - s * V
    sp = p - s
    if sp < lo:
        sp += span
    elif sp > hi:
        sp -= span
    if inc > 0:
        xs += sp
    else:
        xs -= sp
    return xs + s * (V + inc)
