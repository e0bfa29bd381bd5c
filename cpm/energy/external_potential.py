"""ExternalPotential: a directional bias λ·Δ (cc3d-semantics §4.4).

λ comes from ``<Lambda x y z/>`` (global), ``<ExternalPotentialParameters CellType x y z/>``
(by type: only listed types feel it) or, with neither, the cells' ``lambdaVecX/Y/Z`` (``cp``
float32 columns LAMBDA_VEC_X..Z).  λ is float32 in every mode, as in CompuCell3D.

PixelBased (default): over the face-adjacent positions q of tgt in CompuCell3D's
AdjacentNeighbor list (the 6 faces, then ±(N−1) along each periodic axis, x, y, z), skipping
positions outside the lattice (no wrapping: the ±(N−1) entries are how a periodic neighbour
is reached), with Δ = q − tgt and a |Δ| > 1 component converted back with C's remainder
(−(Δ+1) % (N−1) for Δ > 0, −(Δ−1) % (N−1) for Δ < 0, i.e. ∓1):

    ΔE = Σ_q [new ≠ Medium, σq ≠ new] (Δ·λ_new)  −  Σ_q [old ≠ Medium, σq ≠ old] (Δ·λ_old)

each Δ·λ evaluated in float32 (short × float) and accumulated in double.  This ΔE is a
local proxy, not the difference of any total energy (building the same shape in two
orders gives different sums), so the term has no ``total``.

CenterOfMassBased: ΔE = λ_old·(COM_old,after − COM_old,before) + λ_new·(COM_new,after −
COM_new,before), with CompuCell3D's ``precalculateCentroid`` (the pixel shifted next to the
centroid, unconditionally) and the unconditional minimum-image difference
(``distanceVectorCoordinatesInvariant`` without a boundary strategy).  Quirk kept: for an old
cell of volume 1 the "after" centroid is (xCM, zCM, zCM)/V.  Reads the CenterOfMass
tracker.  Its total is Σ_c λ_c·COM_c (exact on NoFlux lattices).
"""
from __future__ import annotations

import numpy as np

from numba import njit

from cpm.kernels.jit import OPTIONS, hot

from cpm.cells import LAMBDA_VEC_X, TYPE, VOLUME, XCM
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F4, I8, U1
from cpm.kernels.state import CF, CI, CP, DIMS, FIELD
from cpm.neighbors import neighbor_index

NAME = "ExternalPotential"
GLOBAL, BY_TYPE, BY_CELL = 0, 1, 2


def adjacent_offsets(dims, periodic) -> np.ndarray:
    """CompuCell3D's AdjacentNeighbor face list for boundary pixels (all pixels when a
    dimension is 1): (−1,0,0) (0,−1,0) (0,0,−1) (0,0,1) (0,1,0) (1,0,0) in its loop order, then
    (±(N−1), 0, 0) per periodic axis in x, y, z order."""
    offs = []
    for x in (-1, 0, 1):
        for y in (-1, 0, 1):
            for z in (-1, 0, 1):
                if (x, y, z) != (0, 0, 0) and x * x + y * y + z * z <= 1:
                    offs.append((x, y, z))
    for axis in range(3):
        if periodic[axis]:
            n = int(dims[axis]) - 1
            for sgn in (1, -1):
                o = [0, 0, 0]
                o[axis] = sgn * n
                offs.append(tuple(o))
    return np.array(offs, dtype=np.int64)


@hot
def _crem(a, b):
    """C's a % b (truncated toward zero)."""
    r = abs(a) % b
    return -r if a < 0 else r


@hot
def _fix(d, n):
    if d > 1 or d < -1:
        if d > 0:
            return _crem(-(d + 1), n - 1)
        return _crem(-(d - 1), n - 1)
    return d


@hot
def _lambda_of(c, ci, cp, P):
    """(λx, λy, λz, feels) as float32."""
    mode = P[3][0]
    if mode == GLOBAL:
        g = P[0]
        return g[0], g[1], g[2], True
    if mode == BY_TYPE:
        t = ci[c, TYPE]
        T = P[1]
        return T[t, 0], T[t, 1], T[t, 2], P[2][t] != 0
    return cp[c, LAMBDA_VEC_X], cp[c, LAMBDA_VEC_X + 1], cp[c, LAMBDA_VEC_X + 2], True


@hot
def delta_pixel(idx, x, y, z, new, old, S, P):
    field, dims, ci, cp, off = S[FIELD], S[DIMS], S[CI], S[CP], P[4]
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    lnx = np.float32(0.0)
    lny = np.float32(0.0)
    lnz = np.float32(0.0)
    lox = np.float32(0.0)
    loy = np.float32(0.0)
    loz = np.float32(0.0)
    use_new = False
    use_old = False
    if new != 0:
        lnx, lny, lnz, use_new = _lambda_of(new, ci, cp, P)
    if old != 0:
        lox, loy, loz, use_old = _lambda_of(old, ci, cp, P)
    # a zero λ vector contributes exactly 0: skip the neighbour loop (declared-but-zero
    # potentials, as in the protocell model, then cost almost nothing)
    use_new = use_new and (lnx != 0 or lny != 0 or lnz != 0)
    use_old = use_old and (lox != 0 or loy != 0 or loz != 0)
    if not (use_new or use_old):
        return 0.0
    e_new = 0.0
    e_old = 0.0
    for k in range(off.shape[0]):
        qx = x + off[k, 0]
        qy = y + off[k, 1]
        qz = z + off[k, 2]
        if qx < 0 or qx >= nx or qy < 0 or qy >= ny or qz < 0 or qz >= nz:
            continue
        s = field[qx + nx * (qy + ny * qz)]
        dx = _fix(off[k, 0], nx)
        dy = _fix(off[k, 1], ny)
        dz = _fix(off[k, 2], nz)
        fx = np.float32(dx)
        fy = np.float32(dy)
        fz = np.float32(dz)
        if use_old and s != old:
            e_old += np.float64(fx * lox + fy * loy + fz * loz)
        if use_new and s != new:
            e_new += np.float64(fx * lnx + fy * lny + fz * lnz)
    return e_new - e_old


@hot
def _precalc(p, cm, V, inc, n):
    """One axis of CompuCell3D's precalculateCentroid: the numerator after adding (inc = 1) or
    removing (inc = −1) coordinate p."""
    s = cm / V - ((n - 1) // 2)
    c = cm - s * V
    sp = p - s
    if sp < 0.0:
        sp += n
    elif sp > n - 1:
        sp -= n
    c += sp if inc > 0 else -sp
    return c + s * (V + inc)


@hot
def _inv_diff(a, b, n):
    """distanceVectorCoordinatesInvariant(a, b) along one axis, without a boundary strategy."""
    sh = np.float64(np.int16(b - (n // 2)))
    b0 = b - sh
    a1 = a - sh
    if a1 < 0:
        a1 += n
    elif a1 > n - 1:
        a1 -= n
    return a1 - b0


@hot
def _com_shift(c, inc, x, y, z, S):
    """(ΔCOMx, ΔCOMy, ΔCOMz) of cell c gaining (inc = 1) or losing (inc = −1) (x, y, z)."""
    ci, cf, dims = S[CI], S[CF], S[DIMS]
    V = np.float64(ci[c, VOLUME])
    cx = cf[c, XCM]
    cy = cf[c, XCM + 1]
    cz = cf[c, XCM + 2]
    bx = cx / V
    by = cy / V
    bz = cz / V
    if inc < 0 and ci[c, VOLUME] <= 1:
        ax = cx / V
        ay = cz / V          # CompuCell3D's quirk: zCM in the y slot
        az = cz / V
    else:
        ax = _precalc(np.float64(x), cx, V, inc, dims[0]) / np.float64(np.float32(V + inc))
        ay = _precalc(np.float64(y), cy, V, inc, dims[1]) / np.float64(np.float32(V + inc))
        az = _precalc(np.float64(z), cz, V, inc, dims[2]) / np.float64(np.float32(V + inc))
    return _inv_diff(ax, bx, dims[0]), _inv_diff(ay, by, dims[1]), _inv_diff(az, bz, dims[2])


@hot
def delta_com(idx, x, y, z, new, old, S, P):
    ci, cp = S[CI], S[CP]
    e = 0.0
    if old != 0:
        lx, ly, lz, use = _lambda_of(old, ci, cp, P)
        dx, dy, dz = _com_shift(old, -1, x, y, z, S)
        if not use:
            lx = np.float32(0.0)
            ly = np.float32(0.0)
            lz = np.float32(0.0)
        e += dx * np.float64(lx) + dy * np.float64(ly) + dz * np.float64(lz)
    if new != 0:
        lx, ly, lz, use = _lambda_of(new, ci, cp, P)
        dx, dy, dz = _com_shift(new, 1, x, y, z, S)
        if not use:
            lx = np.float32(0.0)
            ly = np.float32(0.0)
            lz = np.float32(0.0)
        e += dx * np.float64(lx) + dy * np.float64(ly) + dz * np.float64(lz)
    return e


@njit(**OPTIONS)
def _any_lambda_vec(cp):
    """Any cell row with a non-zero (or NaN) lambdaVec: one pass, no temporaries (this runs
    before every sweep; numpy's slice-compare-any cost 12 µs per MCS on the protocell)."""
    for c in range(cp.shape[0]):
        for j in range(LAMBDA_VEC_X, LAMBDA_VEC_X + 3):
            if cp[c, j] != 0:
                return True
    return False


class ExternalPotentialTerm(Term):
    name = NAME
    hooks = frozenset({"before_sweep"})

    def __init__(self, params, n_types: int, dims, periodic, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column
        mode = {"global": GLOBAL, "by_type": BY_TYPE, "by_cell": BY_CELL}[params.mode]
        self.mode = mode
        self.com_based = params.algorithm == "CenterOfMassBased"
        self.glob = np.array(params.lambda_, dtype=np.float32)
        self.by_type = np.zeros((n_types, 3), dtype=np.float32)
        self.feels = np.zeros(n_types, dtype=np.uint8)
        for t, v in params.by_type.items():
            self.by_type[t] = v
            self.feels[t] = 1
        self.offsets = adjacent_offsets(dims, periodic)

    def kernel(self, sim) -> TermKernel:
        # P[5]: 1 while any cell can feel a non-zero λ (kernel gate; refreshed every sweep)
        self.active = np.ones(1, dtype=np.int64)
        self.P = (self.glob, self.by_type, self.feels, np.array([self.mode], dtype=np.int64), self.offsets,
                  self.active)
        if self.com_based:
            return TermKernel(self.column, __name__, "delta_com", self.P, trackers=frozenset({"com"}),
                              total=self.total_com, owner=self, gate=5)
        return TermKernel(self.column, __name__, "delta_pixel", self.P, total=None, owner=self, gate=5)

    def any_nonzero(self, sim) -> bool:
        """Whether some cell feels a non-zero λ now (NaN counts as non-zero)."""
        if self.mode == GLOBAL:
            return bool(np.any(self.glob != 0))
        if self.mode == BY_TYPE:
            return bool(np.any((self.by_type != 0).any(axis=1) & (self.feels != 0)))
        return _any_lambda_vec(sim.cells.cp)

    def before_sweep(self, sim):
        """λ changes only between sweeps (steppables, Python): a zero potential is skipped."""
        self.active[0] = 1 if self.any_nonzero(sim) else 0

    def cell_lambda(self, sim, c) -> np.ndarray:
        ci, cp = sim.cells.ci, sim.cells.cp
        if self.mode == GLOBAL:
            return self.glob.astype(np.float64)
        if self.mode == BY_TYPE:
            t = ci[c, TYPE]
            return self.by_type[t].astype(np.float64) if self.feels[t] else np.zeros(3)
        return cp[c, LAMBDA_VEC_X:LAMBDA_VEC_X + 3].astype(np.float64)

    def total_com(self, sim) -> float:
        """Σ_c λ_c·COM_c with the COM recomputed from the lattice (tests; NoFlux lattices)."""
        field = sim.lattice.field
        e = 0.0
        for c in sim.cells.alive_ids():
            idx = np.nonzero(field == c)[0]
            if len(idx) == 0:
                continue
            x, y, z = sim.lattice.coords(idx)
            com = np.array([x.mean(), y.mean(), z.mean()])
            e += float(self.cell_lambda(sim, int(c)) @ com)
        return e


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
_P = ((F4, 1), (F4, 2), (U1, 1), (I8, 1), (I8, 2), (I8, 1))
GENERIC_SLOTS = (Slot(__name__, "delta_pixel", _P, gate=5), Slot(__name__, "delta_com", _P, gate=5))


def make_term(p, sim) -> ExternalPotentialTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ExternalPotentialTerm(p.params, sim.n_types, sim.lattice.dims, sim.lattice.periodic_arr)
