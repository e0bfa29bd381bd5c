"""Neighbour offsets in CompuCell3D's index order, and flat-index helpers.

CompuCell3D keeps one global table of neighbour offsets (its ``BoundaryStrategy``), built
like this (cc3d-semantics §1.2):

1. A generator (``NeighborFinder``) produces integer offsets by increasing squared distance
   ``d2 = 1, 2, 3, ...``.  For each ``d2`` it visits the sorted triples ``a >= b >= c >= 0``
   with ``a^2 + b^2 + c^2 = d2`` in increasing ``a``, then ``b``, then ``c``; each triple is
   expanded to its distinct permutations (in the order of the index permutations
   012, 021, 102, 120, 201, 210, keeping first occurrences), and each permutation to its sign
   variants with x outermost, z innermost, ``+`` before ``-`` (zero components once).
2. Each offset is applied to the centre ``dim // 2`` of a test lattice (the real dimensions
   for a 2D lattice, i.e. when any dimension is 1; otherwise every dimension raised to at
   least 3).  A target outside the test lattice is wrapped on a periodic axis and the offset
   *recomputed from the wrapped point*; on a NoFlux axis the offset is dropped.  So offsets
   along an axis of size 1 are always dropped.  Duplicate offsets keep their first occurrence.
3. A stable sort by the (float32) generator distance; shell ``n`` (neighbour order ``n``) is
   the ``n``-th distinct distance.

For normal lattice sizes step 2 only removes the offsets along flat axes.  It matters for
small dimensions (e.g. a 3D lattice with ``nz = 4`` keeps ``(0,0,-2)`` but not ``(0,0,+2)`` with
NoFlux z): pass the boundary conditions in ``periodic`` to get CompuCell3D's table there.

The flat lattice layout is fixed by the engine: ``idx = x + nx * (y + ny * z)`` (x fastest),
always int64.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit

from cpm.kernels.jit import OPTIONS, hot
from cpm.site_offsets import flat_at, offset_at

__all__ = [
    "offsets", "shell_distances", "shell_sizes", "order_for_distance",
    "max_neighbor_index", "max_index_for_distance", "ring8_2d", "face_offsets",
    "face_offsets_cc3d", "check_lattice", "cc3d_max_distance",
    "neighbor_index", "unravel", "flat_index", "generator_offsets",
]

_PERMS = ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0))


# --------------------------------------------------------------------------------------------
# the generator
# --------------------------------------------------------------------------------------------
def _signs(v):
    return (v, -v) if v != 0 else (0,)


def _expand(triple):
    seen = []
    for p in _PERMS:
        perm = (triple[p[0]], triple[p[1]], triple[p[2]])
        if perm not in seen:
            seen.append(perm)
    out = []
    for px, py, pz in seen:
        for sx in _signs(px):
            for sy in _signs(py):
                for sz in _signs(pz):
                    out.append((sx, sy, sz))
    return out


@functools.lru_cache(maxsize=None)
def _generator_upto(max_d2):
    """All (d2, offset) of the generator with d2 <= max_d2, in generation order."""
    out = []
    for d2 in range(1, max_d2 + 1):
        a = 0
        while a * a <= d2:
            b = 0
            while b <= a and a * a + b * b <= d2:
                c = 0
                while c <= b and a * a + b * b + c * c <= d2:
                    if a * a + b * b + c * c == d2:
                        out.extend((d2, o) for o in _expand((a, b, c)))
                    c += 1
                b += 1
            a += 1
    return tuple(out)


def generator_offsets(max_d2: int) -> np.ndarray:
    """The raw generator sequence (all 3D offsets with squared distance <= max_d2), (n, 3)."""
    return np.array([o for _, o in _generator_upto(int(max_d2))], dtype=np.int64).reshape(-1, 3)


# --------------------------------------------------------------------------------------------
# CompuCell3D's table for a lattice
# --------------------------------------------------------------------------------------------
def _norm_dims(dims):
    d = tuple(int(v) for v in dims)
    if len(d) != 3 or min(d) < 1:
        raise ValueError(f"dims must be three positive sizes (nx, ny, nz), got {dims!r}")
    return d


def _norm_periodic(periodic, dims):
    if periodic is None:
        return (False, False, False)
    p = tuple(bool(v) for v in periodic)
    if len(p) != 3:
        raise ValueError(f"periodic must have three flags, got {periodic!r}")
    for axis, (flag, n) in enumerate(zip(p, dims)):
        if flag and n == 1:
            raise ValueError(f"axis {'xyz'[axis]} has size 1 and cannot be periodic "
                             "(CompuCell3D rejects a Boundary element for a flat axis)")
    return p


def _test_field(dims):
    if 1 in dims:
        return dims
    return tuple(max(3, n) for n in dims)


def _wrap_cc3d(c, n):
    # PeriodicBoundary::applyCondition
    if c < 0:
        return n - (abs(c) % n)
    if c >= n:
        return c % n
    return c


@functools.lru_cache(maxsize=None)
def _table(dims, periodic, max_distance):
    """CompuCell3D's sorted table for the given generation radius: (offsets, d2) tuples."""
    tf = _test_field(dims)
    ct = tuple(n // 2 for n in tf)
    limit = max_distance + 0.1
    max_d2 = int(math.floor(limit * limit)) + 1
    kept = []
    seen = set()
    for d2, off in _generator_upto(max_d2):
        if not math.sqrt(d2) < limit:
            continue
        q = []
        ok = True
        for axis in range(3):
            c = ct[axis] + off[axis]
            if not 0 <= c < tf[axis]:
                if periodic[axis]:
                    c = _wrap_cc3d(c, tf[axis])
                else:
                    ok = False
                    break
            q.append(c)
        if not ok:
            continue
        real = (q[0] - ct[0], q[1] - ct[1], q[2] - ct[2])
        if real in seen:
            continue
        seen.add(real)
        kept.append((np.float32(math.sqrt(d2)), d2, real))
    # stable sort by float32 distance (std::multimap keeps insertion order for equal keys)
    kept.sort(key=lambda t: t[0])
    return tuple((d2, real) for _, d2, real in kept)


def _shell_ends(table):
    """Index one past the end of each shell, and the shell's d2 (float32 grouping, +0.005)."""
    ends = []
    d2s = []
    cur = None
    for i, (d2, _) in enumerate(table):
        dist = float(np.float32(math.sqrt(d2)))
        if cur is None or dist > cur + 0.005:
            if cur is not None:
                ends.append(i)
            cur = dist
            d2s.append(d2)
    if table:
        ends.append(len(table))
    return ends, d2s


@functools.lru_cache(maxsize=None)
def _table_for_order(order, dims, periodic):
    tf = _test_field(dims)
    reach = math.sqrt(sum((n - 1) ** 2 for n in tf))  # no offset can be longer than this
    radius = 4.0
    while True:
        table = _table(dims, periodic, radius)
        ends, d2s = _shell_ends(table)
        if len(ends) > order or radius > reach + 1.0:
            break
        radius += 2.0
    if len(ends) < order:
        raise ValueError(f"a lattice of dims {dims} has only {len(ends)} neighbour shells; "
                         f"neighbour order {order} does not exist")
    return table, ends, d2s


def _check_order(order):
    order = int(order)
    if order < 1:
        raise ValueError(f"neighbour order must be >= 1, got {order}")
    return order


def offsets(order: int, dims, periodic=None) -> np.ndarray:
    """Offsets of neighbour shells 1..order in CompuCell3D's index order, int64 (n, 3).

    ``dims = (nx, ny, nz)``; offsets along axes of size 1 are dropped.  ``periodic`` (three
    flags, default all NoFlux) matters only when a dimension is smaller than about twice the
    largest offset (see the module docstring).
    """
    order = _check_order(order)
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    table, ends, _ = _table_for_order(order, dims, periodic)
    return np.array([off for _, off in table[:ends[order - 1]]], dtype=np.int64).reshape(-1, 3)


def max_neighbor_index(order: int, dims, periodic=None) -> int:
    """``len(offsets(order, dims)) - 1`` (CompuCell3D's ``maxNeighborIndex``)."""
    order = _check_order(order)
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    _, ends, _ = _table_for_order(order, dims, periodic)
    return ends[order - 1] - 1


def shell_sizes(dims, max_order: int, periodic=None) -> np.ndarray:
    """Number of offsets in each shell 1..max_order (int64)."""
    max_order = _check_order(max_order)
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    _, ends, _ = _table_for_order(max_order, dims, periodic)
    e = np.array(ends[:max_order], dtype=np.int64)
    return np.diff(np.concatenate(([0], e)))


def shell_distances(dims, max_order: int, periodic=None) -> np.ndarray:
    """Euclidean distance of shells 1..max_order (float64, ``sqrt`` of the integer d2)."""
    max_order = _check_order(max_order)
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    _, _, d2s = _table_for_order(max_order, dims, periodic)
    return np.sqrt(np.array(d2s[:max_order], dtype=np.float64))


def order_for_distance(d: float, dims, periodic=None) -> int:
    """Largest neighbour order whose shell distance is <= d (0 if d < 1).

    For ``FlipNeighborMaxDistance`` and Contact's ``Depth``.  CompuCell3D compares its float32
    distances with the float32 value of ``d`` (``getMaxNeighborIndexFromDepth``), and so do
    we: ``d = 1.4142135`` includes the sqrt(2) shell.  CompuCell3D's result for d < 1 is an
    unsigned wrap-around (garbage); the caller should reject that.
    """
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    df = np.float32(d)
    order = 0
    while True:
        nxt = order + 1
        try:
            dist = shell_distances(dims, nxt, periodic)[-1]
        except ValueError:  # ran out of shells
            return order
        if np.float32(dist) <= df:
            order = nxt
        else:
            return order


def max_index_for_distance(d: float, dims, periodic=None) -> int:
    """CompuCell3D ``getMaxNeighborIndexFromDepth(d)``; -1 when d < 1."""
    order = order_for_distance(d, dims, periodic)
    return -1 if order == 0 else max_neighbor_index(order, dims, periodic)


def cc3d_max_distance(max_order: int, dims, periodic=None) -> float:
    """The generation radius CompuCell3D ends up with when asked for ``max_order``.

    Emulates ``prepareNeighborListsBasedOnNeighborOrder``: the table starts at radius 4 and
    grows by 2 while (number of shells - 4) < the requested order; every (re)build raises
    "NeighborOrder too large for this lattice" unless some test-lattice dimension is
    >= 3 * radius.  Raises ValueError where CompuCell3D would throw.  CompuCell3D grows the
    table on the first request that exceeds its current shell count, so passing the largest
    order any plugin asks for is conservative: if this passes, CompuCell3D does too.
    """
    max_order = _check_order(max_order)
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    tf = _test_field(dims)

    def build(radius):
        if all(3 * radius > n for n in tf):
            raise ValueError(
                f"NeighborOrder too large for this lattice {dims}: CompuCell3D needs at least "
                f"one dimension >= 3*maxDistance = {3 * radius:g} (neighbour order {max_order})")
        return _shell_ends(_table(dims, periodic, radius))[0]

    radius = 4.0
    ends = build(radius)
    while len(ends) >= 4 and len(ends) - 4 < max_order:  # unsigned arithmetic in CompuCell3D
        radius += 2.0
        ends = build(radius)
    return radius


def check_lattice(max_order: int, dims, periodic=None) -> None:
    """Raise ValueError if CompuCell3D would refuse this lattice for ``max_order``."""
    cc3d_max_distance(max_order, dims, periodic)


# --------------------------------------------------------------------------------------------
# special lists used by plugins
# --------------------------------------------------------------------------------------------
_RING_2D = ((0, -1), (-1, -1), (-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1))


def ring8_2d(dims) -> np.ndarray:
    """The Connectivity plugin's 8-pixel ring n0..n7 (cc3d-semantics §4.7), int64 (8, 3).

    The ring runs over the two non-flat axes (a, b) as (0,-1) (-1,-1) (-1,0) (-1,+1) (0,+1)
    (+1,+1) (+1,0) (+1,-1) in (a, b); (a, b) = (x, y) for z flat, (x, z) for y flat and (y, z)
    for x flat.  If several axes are flat CompuCell3D's last test wins (z, then y, then x).
    """
    dims = _norm_dims(dims)
    if dims[2] == 1:
        axes = (0, 1)
    elif dims[1] == 1:
        axes = (0, 2)
    elif dims[0] == 1:
        axes = (1, 2)
    else:
        raise ValueError(f"the 8-pixel ring needs a 2D lattice (one size 1), got dims {dims}")
    out = np.zeros((8, 3), dtype=np.int64)
    for i, (da, db) in enumerate(_RING_2D):
        out[i, axes[0]] = da
        out[i, axes[1]] = db
    return out


_FACE = ((-1, 0, 0), (0, -1, 0), (0, 0, -1), (0, 0, 1), (0, 1, 0), (1, 0, 0))


def face_offsets(dims) -> np.ndarray:
    """The face-adjacent offsets in CompuCell3D's ``AdjacentNeighbor`` order, int64 (k, 3).

    Order: (-1,0,0) (0,-1,0) (0,0,-1) (0,0,+1) (0,+1,0) (+1,0,0) (loops x, y, z over -1..1),
    without the offsets along axes of size 1 (always invalid there).  Use with
    :func:`neighbor_index` (which wraps periodic axes).
    """
    dims = _norm_dims(dims)
    rows = [o for o in _FACE if all(o[a] == 0 or dims[a] > 1 for a in range(3))]
    return np.array(rows, dtype=np.int64).reshape(-1, 3)


def face_offsets_cc3d(dims, periodic=None) -> np.ndarray:
    """CompuCell3D's boundary-pixel face list as ExternalPotential walks it, int64 (k, 3).

    :func:`face_offsets` followed, for each periodic axis in x, y, z order, by the offsets
    ``+(N-1)`` and ``-(N-1)`` along it.  CompuCell3D applies these *without* wrapping (an
    out-of-lattice position is skipped) and maps a displacement of +-(N-1) back to -+1.  The
    result is the same set of neighbours as wrapping the +-1 offsets, but the wrapped ones
    come last; use this list where the summation order must match CompuCell3D exactly.
    (For N = 2 CompuCell3D does not map the displacement back and counts the neighbour twice.)
    """
    dims = _norm_dims(dims)
    periodic = _norm_periodic(periodic, dims)
    rows = [tuple(r) for r in face_offsets(dims)]
    for axis in range(3):
        if periodic[axis]:
            for sign in (1, -1):
                o = [0, 0, 0]
                o[axis] = sign * (dims[axis] - 1)
                rows.append(tuple(o))
    return np.array(rows, dtype=np.int64).reshape(-1, 3)


# --------------------------------------------------------------------------------------------
# flat indices (x fastest), int64 throughout
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def flat_index(x, y, z, nx, ny):
    """``x + nx * (y + ny * z)`` in int64."""
    return np.int64(x) + np.int64(nx) * (np.int64(y) + np.int64(ny) * np.int64(z))


@hot
def neighbor_index(x, y, z, dx, dy, dz, nx, ny, nz, px, py, pz):
    """Flat index of (x+dx, y+dy, z+dz), wrapped on axes whose flag p* is true; -1 when the
    position falls outside a NoFlux axis.  All arithmetic in int64."""
    nx = np.int64(nx)
    ny = np.int64(ny)
    nz = np.int64(nz)
    qx = np.int64(x) + np.int64(dx)
    qy = np.int64(y) + np.int64(dy)
    qz = np.int64(z) + np.int64(dz)
    if qx < 0 or qx >= nx:
        if px:
            qx %= nx
        else:
            return np.int64(-1)
    if qy < 0 or qy >= ny:
        if py:
            qy %= ny
        else:
            return np.int64(-1)
    if qz < 0 or qz >= nz:
        if pz:
            qz %= nz
        else:
            return np.int64(-1)
    return qx + nx * (qy + ny * qz)


@njit(cache=True)
def unravel(idx, nx, ny):
    """(x, y, z) of flat index ``idx`` (int64)."""
    idx = np.int64(idx)
    nx = np.int64(nx)
    ny = np.int64(ny)
    x = idx % nx
    r = idx // nx
    y = r % ny
    z = r // ny
    return x, y, z


# -------------------------------------------------------------------------------------------
# Fast path for neighbour loops: flat offsets, valid for sites at least ``margin`` away from
# every lattice edge along each axis (there no wrap and no NoFlux test is needed).
def flat_table(off: np.ndarray, dims) -> tuple[np.ndarray, np.ndarray]:
    """(flat offsets int64[k], margin int64[3]) for an offset table on a lattice of ``dims``
    (a hexagonal table (k, 6, 3): flat (k, 6), cpm.hex_lattice.flat_table)."""
    nx, ny, _ = (int(d) for d in dims)
    if np.ndim(off) == 3:
        from cpm.hex_lattice import flat_table as hex_flat_table
        return hex_flat_table(np.asarray(off, dtype=np.int64), dims)
    off = np.asarray(off, dtype=np.int64).reshape(-1, 3)
    flat = (off[:, 0] + nx * (off[:, 1] + ny * off[:, 2])).astype(np.int64)
    margin = np.abs(off).max(axis=0).astype(np.int64) if len(off) else np.zeros(3, dtype=np.int64)
    return np.ascontiguousarray(flat), np.ascontiguousarray(margin)


@hot
def interior(x, y, z, margin, dims):
    """True when every neighbour of (x, y, z) in a table with this margin is x + offset, unwrapped."""
    return (margin[0] <= x < dims[0] - margin[0] and margin[1] <= y < dims[1] - margin[1]
            and margin[2] <= z < dims[2] - margin[2])


@njit(inline="always", **OPTIONS)
def neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per):
    """Flat index of the k-th neighbour (table ``off``, flat offsets ``flat``) of site idx =
    (x, y, z): idx + flat[k] where ``inner`` (``interior`` for this table's margin), else
    ``neighbor_index`` (-1 outside a NoFlux lattice)."""
    if inner:
        return idx + flat_at(flat, k, y, z)
    dx, dy, dz = offset_at(off, k, y, z)     # square (k, 3) or hexagonal (k, 6, 3): cpm.site_offsets
    return neighbor_index(x, y, z, dx, dy, dz, dims[0], dims[1], dims[2], per[0], per[1], per[2])
