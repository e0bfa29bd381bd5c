"""CompuCell3D's hexagonal lattice (``<LatticeType>Hexagonal</LatticeType>``), 2D and 3D.

Sites keep their integer coordinates (x, y, z) and the flat index ``x + nx*(y + ny*z)``; what
changes is where a site *is* and so which sites are its neighbours.  CompuCell3D's
``BoundaryStrategy::HexCoord`` places site (x, y, z) at (unit nearest-neighbour distance):

    layer z % 3 == 0:  (x + 0.5 if y even else x,     sqrt(3)/2 * y,            z*sqrt(6)/3)
    layer z % 3 == 1:  (x + 0.5 if y odd  else x,     sqrt(3)/2 * (y + 2/6),    z*sqrt(6)/3)
    layer z % 3 == 2:  (x + 0.5 if y odd  else x,     sqrt(3)/2 * (y - 2/6),    z*sqrt(6)/3)

(a triangular lattice in each layer, layers stacked ABC: a face-centred cubic packing in 3D).
So the integer offset to a neighbour depends on the site's *parity class*
``p = (z % 3) * 2 + y % 2`` (six classes; in 2D, z = 0, only 0 and 1 occur): CompuCell3D keeps
one offset table per class (``hexOffsetArray[p]``) and picks it with that formula.

The tables here follow ``BoundaryStrategy::prepareNeighborListsHex`` / ``getOffsetsAndDistances``
(CompuCell3D 4.8), as facts, re-derived:

1. A test field of the lattice's dimensions, raised to 15 along a non-flat z and to 10 along a
   non-flat x; for a non-flat y shorter than 10 CompuCell3D raises *z* to 10 (its source sets
   ``tmpFieldDim.z`` in the y branch), reproduced.  Its centre ``dim // 2`` is moved to the
   class's parity (y: +y%2 for even, +(y%2 - 1) for odd; z in 3D: to z%3 = 0, 1, 2 as in
   CompuCell3D's formulas); in 2D only classes 0 and 1 are built and copied to (2, 4), (3, 5).
2. The integer-offset generator (``cpm.neighbors.generator_offsets``, CompuCell3D's
   ``NeighborFinder``) is walked up to Cartesian length ``2 * maxDistance``; an offset whose target
   leaves the test field is wrapped on a periodic axis (offset recomputed from the wrapped
   point) and dropped on a NoFlux one.  An offset is kept when it is new and its hexagonal
   length (double precision, CompuCell3D's expression order) is ``< maxDistance + 0.1``.
3. A stable sort by the float32 hexagonal length.  Neighbour order n is the n-th distinct length
   of class 0's table (lengths more than 0.005 apart), whose sizes every class shares
   (2D: 6, 6, 6, 12, ... at 1, sqrt 3, 2, sqrt 7; 3D: 12, 6, 24, 12, ... at 1, sqrt 2, sqrt 3, 2).
   ``maxDistance`` starts at 4 and grows by 2 while (shells - 4) < the order asked for.

Lattice multiplicative factors (``generateLatticeMultiplicativeFactors``): volume 1; surface
sqrt(2 / (3 sqrt 3)) in 2D and 8/12 sqrt 2 (9 / (16 sqrt 3))^(2/3) in 3D; length
surface * sqrt 3 in 2D and 2 sqrt(2/3) (9 / (16 sqrt 3))^(1/3) in 3D.  SurfaceTracker and
Surface add ``surfaceMF`` per neighbour pair instead of 1 (the engine keeps the integer pair
count and multiplies where CompuCell3D's double is read).

Engine layout of a hex table (``offsets``): int64 ``(k, 6, 3)``, row k of class p is
``off[k, p]``; its flat table int64 ``(k, 6)`` and the reverse-offset table int64 ``(k, 6)``.
A square table is ``(k, 3)`` / ``(k,)``: kernels read both through ``cpm.site_offsets``, whose
overloads pick the layout from the array's number of dimensions at compile time, so square
kernels compile to the code they had.
"""
from __future__ import annotations

import functools
import math

import numpy as np

HEXAGONAL = "Hexagonal"
N_CLASSES = 6
_S3_2 = math.sqrt(3.0) / 2.0
_S6_3 = math.sqrt(6.0) / 3.0


def parity_class(y, z):
    """CompuCell3D's table index ``(z % 3) * 2 + y % 2`` (y, z >= 0; numpy arrays work too)."""
    return (z % 3) * 2 + (y % 2)


def hex_coord(x, y, z):
    """``BoundaryStrategy::HexCoord``: the position of site (x, y, z), float64 (scalars)."""
    zm = z % 3
    if zm == 1:
        return (x + 0.5 if y % 2 else float(x), math.sqrt(3.0) / 2.0 * (y + 2.0 / 6.0), z * math.sqrt(6.0) / 3.0)
    if zm == 2:
        return (x + 0.5 if y % 2 else float(x), math.sqrt(3.0) / 2.0 * (y - 2.0 / 6.0), z * math.sqrt(6.0) / 3.0)
    return (float(x) if y % 2 else x + 0.5, math.sqrt(3.0) / 2.0 * y, z * math.sqrt(6.0) / 3.0)


def hex_coords(x, y, z):
    """Vectorised ``hex_coord`` over integer arrays (same double arithmetic per element)."""
    x = np.asarray(x, dtype=np.int64)
    y = np.asarray(y, dtype=np.int64)
    z = np.asarray(z, dtype=np.int64)
    zm = z % 3
    odd = (y % 2) == 1
    shift = np.where(zm == 0, ~odd, odd)
    hx = np.where(shift, x + 0.5, x.astype(np.float64))
    hy = np.where(zm == 1, math.sqrt(3.0) / 2.0 * (y + 2.0 / 6.0),
                  np.where(zm == 2, math.sqrt(3.0) / 2.0 * (y - 2.0 / 6.0), math.sqrt(3.0) / 2.0 * y))
    hz = z * math.sqrt(6.0) / 3.0
    return hx, hy, hz


def multiplicative_factors(dims) -> dict:
    """CompuCell3D's lattice multiplicative factors (volumeMF, surfaceMF, lengthMF) for hex."""
    if 1 in tuple(int(d) for d in dims):
        s = math.sqrt(2.0 / (3.0 * math.sqrt(3.0)))
        return {"volume": 1.0, "surface": s, "length": s * math.sqrt(3.0)}
    c = pow(9.0 / (16.0 * math.sqrt(3.0)), 1.0 / 3.0)
    return {"volume": 1.0, "surface": 8.0 / 12.0 * math.sqrt(2.0) * c * c,
            "length": 2.0 * math.sqrt(2.0 / 3.0) * c}


# --------------------------------------------------------------------------------------------
# the tables
# --------------------------------------------------------------------------------------------
def _test_field(dims):
    nx, ny, nz = dims
    tx, ty, tz = nx, ny, nz
    if nz != 1 and tz < 15:
        tz = 15
    if ny != 1 and ty < 10:
        tz = 10            # sic: CompuCell3D's y branch raises the z size
    if nx != 1 and tx < 10:
        tx = 10
    return tx, ty, tz


def _centre(cls, dims, tf):
    cx, cy, cz = tf[0] // 2, tf[1] // 2, tf[2] // 2
    cy += cy % 2 if cls % 2 == 0 else cy % 2 - 1
    if dims[2] > 1:
        cz += (3 - cz % 3, 1 - cz % 3, 2 - cz % 3)[cls // 2]
    return cx, cy, cz


def _wrap(c, n):
    # PeriodicBoundary::applyCondition
    if c < 0:
        return n - (abs(c) % n)
    return c % n


def _class_table(cls, dims, periodic, max_distance):
    """One class's sorted (offset, float32 length) list, CompuCell3D's getOffsetsAndDistances."""
    from cpm.neighbors import _generator_upto
    tf = _test_field(dims)
    ct = _centre(cls, dims, tf)
    hc = hex_coord(*ct)
    reach = 2.0 * max_distance
    kept, seen = [], set()
    for d2, off in _generator_upto(int(math.floor(reach * reach))):
        if math.sqrt(d2) > reach:
            break
        q = []
        for axis in range(3):
            c = ct[axis] + off[axis]
            if not 0 <= c < tf[axis]:
                if not periodic[axis]:
                    break
                c = _wrap(c, tf[axis])
            q.append(c)
        if len(q) < 3:
            continue
        real = (q[0] - ct[0], q[1] - ct[1], q[2] - ct[2])
        hq = hex_coord(*q)
        d = math.sqrt((hc[0] - hq[0]) * (hc[0] - hq[0]) + (hc[1] - hq[1]) * (hc[1] - hq[1])
                      + (hc[2] - hq[2]) * (hc[2] - hq[2]))
        if real in seen or not d < max_distance + 0.1:
            continue
        seen.add(real)
        kept.append((np.float32(d), real))
    kept.sort(key=lambda t: t[0])                   # stable: std::multimap keeps insertion order
    return tuple((off, float(d)) for d, off in kept)


def _shell_ends(table):
    ends, cur = [], None
    for i, (_, d) in enumerate(table):
        if cur is None:
            cur = d
        elif d > cur + 0.005:
            ends.append(i)
            cur = d
    if table:
        ends.append(len(table))
    return ends


def _norm(dims, periodic):
    dims = tuple(int(d) for d in dims)
    if len(dims) != 3 or min(dims) < 1:
        raise ValueError(f"dims must be three positive sizes (nx, ny, nz), got {dims!r}")
    periodic = (False, False, False) if periodic is None else tuple(bool(p) for p in periodic)
    return dims, periodic


@functools.lru_cache(maxsize=None)
def _tables(order, dims, periodic):
    """(six class tables, class 0's shell ends) at the radius CompuCell3D grows to for ``order``."""
    radius = 4.0
    while True:
        t0 = _class_table(0, dims, periodic, radius)
        ends = _shell_ends(t0)
        if len(ends) - 4 >= order or radius > 4.0 * max(dims) + 8.0:
            break
        radius += 2.0
    if len(ends) < order:
        raise ValueError(f"a hexagonal lattice of dims {dims} has only {len(ends)} neighbour shells; "
                         f"neighbour order {order} does not exist")
    built = [t0, _class_table(1, dims, periodic, radius)]
    if dims[2] == 1:
        tables = [built[0], built[1], built[0], built[1], built[0], built[1]]
    else:
        tables = built + [_class_table(c, dims, periodic, radius) for c in range(2, N_CLASSES)]
    return tuple(tables), tuple(ends)


def max_neighbor_index(order: int, dims, periodic=None) -> int:
    """CompuCell3D's ``getMaxNeighborIndexFromNeighborOrder`` on the hexagonal lattice."""
    order = int(order)
    if order < 1:
        raise ValueError(f"neighbour order must be >= 1, got {order}")
    dims, periodic = _norm(dims, periodic)
    _, ends = _tables(order, dims, periodic)
    return ends[order - 1] - 1


def offsets(order: int, dims, periodic=None) -> np.ndarray:
    """Offsets of neighbour orders 1..order per parity class: int64 ``(k, 6, 3)``, row k of class
    p = ``off[k, p]`` = CompuCell3D's ``hexOffsetArray[p][k]``."""
    n = max_neighbor_index(order, dims, periodic) + 1
    dims, periodic = _norm(dims, periodic)
    tables, _ = _tables(int(order), dims, periodic)
    for p, t in enumerate(tables):
        if len(t) < n:
            raise ValueError(f"hexagonal lattice {dims}: parity class {p} has only {len(t)} offsets within "
                             f"neighbour order {order} (the test field is too small)")
    out = np.empty((n, N_CLASSES, 3), dtype=np.int64)
    for p, t in enumerate(tables):
        for k in range(n):
            out[k, p] = t[k][0]
    return out


def distances(order: int, dims, periodic=None) -> np.ndarray:
    """float32 hexagonal lengths of the rows of ``offsets``, ``(k, 6)`` (CompuCell3D's
    ``hexDistanceArray``)."""
    n = max_neighbor_index(order, dims, periodic) + 1
    dims, periodic = _norm(dims, periodic)
    tables, _ = _tables(int(order), dims, periodic)
    return np.array([[tables[p][k][1] for p in range(N_CLASSES)] for k in range(n)], dtype=np.float32)


def shell_distances(dims, max_order: int, periodic=None) -> np.ndarray:
    """Length of neighbour orders 1..max_order (float64 of CompuCell3D's float32 lengths)."""
    dims, periodic = _norm(dims, periodic)
    tables, ends = _tables(int(max_order), dims, periodic)
    starts = [0] + list(ends[:-1])
    return np.array([tables[0][starts[i]][1] for i in range(int(max_order))], dtype=np.float64)


def order_for_distance(d: float, dims, periodic=None) -> int:
    """Largest neighbour order whose (float32) length is <= d: FlipNeighborMaxDistance, Depth."""
    df = np.float32(d)
    order = 0
    while True:
        try:
            dist = shell_distances(dims, order + 1, periodic)[-1]
        except ValueError:
            return order
        if np.float32(dist) <= df:
            order += 1
        else:
            return order


# --------------------------------------------------------------------------------------------
# engine tables
# --------------------------------------------------------------------------------------------
def flat_table(off: np.ndarray, dims) -> tuple[np.ndarray, np.ndarray]:
    """(flat offsets int64 ``(k, 6)``, margin int64[3]) of a hex table: valid for sites at least
    ``margin`` from every edge (the largest |offset| of any class per axis)."""
    nx, ny, _ = (int(d) for d in dims)
    flat = (off[:, :, 0] + nx * (off[:, :, 1] + ny * off[:, :, 2])).astype(np.int64)
    margin = np.abs(off).reshape(-1, 3).max(axis=0).astype(np.int64) if len(off) else np.zeros(3, np.int64)
    return np.ascontiguousarray(flat), np.ascontiguousarray(margin)


def reverse_offsets(off: np.ndarray) -> np.ndarray:
    """rev[k, p]: the row of the neighbour's own table that points back, int64 ``(k, 6)``.

    The neighbour of a class-p site at ``off[k, p]`` = (dx, dy, dz) has class
    parity_class(y + dy, z + dz) (no wrap: ``check_periodic`` keeps wraps parity-preserving)."""
    k = len(off)
    rev = np.empty((k, N_CLASSES), dtype=np.int64)
    # a representative site of class p: y = p % 2, z = p // 2 (plus 6 to keep y, z positive)
    for p in range(N_CLASSES):
        y0, z0 = 6 + p % 2, 6 + p // 2
        for j in range(k):
            dx, dy, dz = off[j, p]
            q = parity_class(y0 + dy, z0 + dz)
            m = np.nonzero((off[:, q] == -off[j, p]).all(axis=1))[0]
            if len(m) == 0:
                raise ValueError(f"hexagonal table not symmetric: class {p} row {j} {tuple(off[j, p])} "
                                 f"has no reverse in class {q}")
            rev[j, p] = m[0]
    return rev


def check_lattice(dims, periodic) -> None:
    """Refuse what the engine does not reproduce yet on hex: a periodic y with odd ny or a periodic
    z with nz not a multiple of 3 (there a wrap changes a site's parity class, neighbour relations
    stop being symmetric and CompuCell3D's table lookup is not a lattice any more)."""
    dims, periodic = _norm(dims, periodic)
    if periodic[1] and dims[1] % 2:
        raise NotImplementedError("a periodic y axis with odd ny on the hexagonal lattice is not implemented yet "
                                  f"(ny = {dims[1]}: wrapping changes the row parity); use an even ny")
    if periodic[2] and dims[2] % 3:
        raise NotImplementedError("a periodic z axis with nz not a multiple of 3 on the hexagonal lattice is not "
                                  f"implemented yet (nz = {dims[2]}: wrapping changes the layer class)")


def neighbor_pairs(field: np.ndarray, dims, periodic, off: np.ndarray):
    """``cpm.energy.base.neighbor_pairs`` for a hex table ``(k, 6, 3)``: for every site p and row k
    with a valid neighbour q: (σ(p), σ(q), k).  Ordered pairs (each unordered pair twice)."""
    nx, ny, nz = (int(d) for d in dims)
    idx = np.arange(field.size, dtype=np.int64)
    x, y, z = idx % nx, (idx // nx) % ny, idx // (nx * ny)
    cls = parity_class(y, z)
    A, B, K = [], [], []
    for k in range(len(off)):
        d = off[k][cls]                                 # (N, 3): each site's own class row
        coords = []
        ok = np.ones(field.size, dtype=bool)
        for axis, (c, n) in enumerate(((x + d[:, 0], nx), (y + d[:, 1], ny), (z + d[:, 2], nz))):
            if periodic[axis]:
                c = c % n
            else:
                ok &= (c >= 0) & (c < n)
            coords.append(c)
        q = coords[0] + nx * (coords[1] + ny * coords[2])
        A.append(field[ok])
        B.append(field[q[ok]])
        K.append(np.full(int(ok.sum()), k))
    return np.concatenate(A), np.concatenate(B), np.concatenate(K)
