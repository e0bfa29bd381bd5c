"""ClusterSurface (CompuCell3D ``plugins/ClusterSurface``) and ClusterSurfaceTracker: the surface of
whole clusters (compartmental cells) and the energy E = Σ_clusters λ (s·S − |S_T|)².

Tracker (``track``, CompuCell3D's ``field3DChange``), after every write of ``new`` onto p (was
``old``): over the tracker's neighbours q of p (``<MaxNeighborOrder>``, default 1; off-lattice
ones skipped), newDiff = Σ (−1 if q is in new's cluster else +1) and oldDiff = Σ (+1 if q is in
old's cluster else −1).  Then for new's cluster (if new is not Medium), then old's: every member
(alive cells of that cluster id, by id, including one that just lost its last pixel) first gets
the clusterSurface of the lowest-id member, then adds the diff.  So a cell that joins a cluster
(``reassignClusterId``, a new compartment) keeps its stale value until the next write touching
that cluster, which replaces it by the first member's: CompuCell3D's behaviour (reassigning
cluster ids does not recompute surfaces; ``clusterSurfaceTrackerPlugin.updateClusterSurface(id)``
recomputes one cluster from its pixels).  The members are found by a pass over the cell table
(O(cells) per accepted copy: ClusterSurface is for models with few cells).

Energy (``changeEnergy``): 0 when new == old or both are cells of one cluster; else, with the same
diffs on the pre-copy lattice, for new then old (not Medium)
λ·(d² + 2d(s·S − |S_T|)) with d = s·diff, S the cell's clusterSurface, λ and S_T the cell's
lambdaClusterSurface / targetClusterSurface (float32, by cell id: no children in the XML) or the
XML's (double, with <TargetClusterSurface>); s = <ScaleClusterSurface> (default 1).

State: per cell id, ``cs`` (clusterSurface, double), ``tcs``/``lcs`` (target/lambda, float32), in
the term; CompuCell3D's CellG members ``cell.clusterSurface`` ... read them
(steppables/cells.py; 0 without the plugin).  Square lattice only (the hexagonal lattice's
surface factor is not implemented here).  No generic-kernel slot (specialised kernel only).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import ALIVE, CLUSTER
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "ClusterSurface"
TRACKER = "ClusterSurfaceTracker"
P_CFG, P_GL, P_CS, P_TCS, P_LCS, P_OFF, P_FLAT, P_MARGIN = range(8)
C_GLOBAL = 0
G_TARGET, G_LAMBDA, G_SCALE = 0, 1, 2


@hot
def _diffs(idx, x, y, z, new, old, S, P):
    """(newDiff, oldDiff) of the write new → (x, y, z) over the tracker's neighbours."""
    field, dims, per, ci = S[FIELD], S[DIMS], S[PERIODIC], S[CI]
    off, flat = P[P_OFF], P[P_FLAT]
    inner = interior(x, y, z, P[P_MARGIN], dims)
    cn = ci[new, CLUSTER] if new != 0 else np.int64(-1)
    co = ci[old, CLUSTER] if old != 0 else np.int64(-1)
    nd = 0.0
    od = 0.0
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        c = field[q]
        if new != 0 and c != 0 and ci[c, CLUSTER] == cn:
            nd -= 1.0
        else:
            nd += 1.0
        if old != 0 and c != 0 and ci[c, CLUSTER] == co:
            od += 1.0
        else:
            od -= 1.0
    return nd, od


@hot
def _apply(ci, cs, cl, d):
    """Every member of cluster ``cl`` gets the first member's clusterSurface, plus d."""
    first = True
    v = 0.0
    for c in range(1, cs.shape[0]):
        if ci[c, ALIVE] != 0 and ci[c, CLUSTER] == cl:
            if first:
                v = cs[c]
                first = False
            cs[c] = v
            cs[c] += d


@hot
def after(idx, x, y, z, new, old, S, P):
    if new == old:
        return
    ci = S[CI]
    nd, od = _diffs(idx, x, y, z, new, old, S, P)
    cs = P[P_CS]
    if new != 0:
        _apply(ci, cs, ci[new, CLUSTER], nd)
    if old != 0:
        _apply(ci, cs, ci[old, CLUSTER], od)


@hot
def _side(lam, target, surface, diff):
    return lam * (diff * diff + 2.0 * diff * (surface - abs(target)))


@hot
def delta(idx, x, y, z, new, old, S, P):
    if new == old:
        return 0.0
    ci = S[CI]
    if new != 0 and old != 0 and ci[new, CLUSTER] == ci[old, CLUSTER]:
        return 0.0
    nd, od = _diffs(idx, x, y, z, new, old, S, P)
    gl, cs, tcs, lcs = P[P_GL], P[P_CS], P[P_TCS], P[P_LCS]
    glob = P[P_CFG][C_GLOBAL] != 0
    s = gl[G_SCALE]
    e = 0.0
    for c, d in ((new, nd), (old, od)):
        if c == 0:
            continue
        if glob:
            lam, tgt = gl[G_LAMBDA], gl[G_TARGET]
        else:
            lam, tgt = np.float64(lcs[c]), np.float64(tcs[c])
        e += _side(lam, tgt, cs[c] * s, d * s)
    return e


class _ClusterSurfaceState(Term):
    """The term keeping the per-cell cluster surfaces (ClusterSurface, or the tracker alone)."""
    hooks = frozenset({"resize"})
    energy = True

    def __init__(self, sim, neighbor_order: int, params):
        if getattr(sim, "hexagonal", False):
            raise NotImplementedError("ClusterSurface / ClusterSurfaceTracker on the hexagonal lattice is not "
                                      "implemented yet (its surface factor)")
        self.sim = sim
        self.params = params
        cap = max(int(sim.cells.capacity), 1)
        self.cs = np.zeros(cap, dtype=np.float64)
        self.tcs = np.zeros(cap, dtype=np.float32)
        self.lcs = np.zeros(cap, dtype=np.float32)
        self.cfg = np.array([1 if params.global_ else 0], dtype=np.int64)
        self.gl = np.array([params.target, params.lambda_, params.scale], dtype=np.float64)
        dims = sim.lattice.dims
        self.off = neighbor_offsets(int(neighbor_order), dims, sim.lattice.periodic_arr).astype(np.int64)
        self.flat, self.margin = flat_table(self.off, dims)
        self._tk = None
        self._pack()

    def _pack(self):
        self.P = (self.cfg, self.gl, self.cs, self.tcs, self.lcs, self.off, self.flat, self.margin)
        return self.P

    def kernel(self, sim) -> TermKernel:
        self._tk = TermKernel(NAME if self.energy else TRACKER, __name__, "delta", self.P, after="after",
                              total=self.total if self.energy else None, owner=self, in_sum=self.energy)
        return self._tk

    def resize(self, sim):
        n = int(sim.cells.capacity)
        if n > self.cs.shape[0]:
            for name in ("cs", "tcs", "lcs"):
                a = getattr(self, name)
                b = np.zeros(n, dtype=a.dtype)
                b[:len(a)] = a
                setattr(self, name, b)
        return self._pack()

    # ---------------------------------------------------------------- Python side
    def members(self, cluster_id: int) -> np.ndarray:
        ci = self.sim.cells.ci
        ids = self.sim.cells.alive_ids()
        return ids[ci[ids, CLUSTER] == int(cluster_id)]

    def lattice_surface(self, cluster_id: int) -> float:
        """The cluster's surface from the lattice: pixel–neighbour pairs (the tracker's neighbours)
        with the pixel in the cluster and the neighbour not (Medium included, off-lattice not)."""
        sim = self.sim
        field = sim.lattice.field
        mem = np.zeros(sim.cells.capacity, dtype=bool)
        mem[self.members(cluster_id)] = True
        inside = mem[field] & (field != 0)
        nx, ny, nz = sim.lattice.dims
        f3 = inside.reshape(nz, ny, nx)
        total = 0
        per = sim.lattice.periodic_arr
        for dx, dy, dz in self.off:
            b = f3
            valid = np.ones_like(f3)
            for ax, d, p, n in ((2, dx, per[0], nx), (1, dy, per[1], ny), (0, dz, per[2], nz)):
                if not d:
                    continue
                b = np.roll(b, -int(d), axis=ax)
                if not p:
                    sl = [slice(None)] * 3
                    sl[ax] = slice(n - d, n) if d > 0 else slice(0, -d)
                    valid[tuple(sl)] = False
            total += int(np.count_nonzero(f3 & valid & ~b))
        return float(total)

    def update_cluster_surface(self, cluster_id: int) -> None:
        """CompuCell3D's ``updateClusterSurface``: every member gets the cluster's lattice surface."""
        self.cs[self.members(cluster_id)] = self.lattice_surface(cluster_id)

    def set_target_and_lambda(self, cell_id: int, target: float, lam: float) -> None:
        """``setTargetAndLambdaClusterSurface``: every member of the cell's cluster (float32)."""
        m = self.members(int(self.sim.cells.ci[cell_id, CLUSTER]))
        self.tcs[m] = target
        self.lcs[m] = lam

    def total(self, sim) -> float:
        """Σ over the clusters of every cell ever created of λ(s·S − |S_T|)², S from the lattice (0 once
        all its cells are gone: ΔE charges a vanishing cluster λ|S_T|², as Volume charges a vanished
        cell), λ and S_T those of the cluster's first cell (tests give every member the same)."""
        ci = sim.cells.ci
        ids = sim.cells.created_ids()
        e = 0.0
        s = float(self.gl[G_SCALE])
        for cl in np.unique(ci[ids, CLUSTER]):
            first = int(ids[ci[ids, CLUSTER] == cl][0])
            if self.cfg[C_GLOBAL]:
                lam, tgt = float(self.gl[G_LAMBDA]), float(self.gl[G_TARGET])
            else:
                lam, tgt = float(self.lcs[first]), float(self.tcs[first])
            e += lam * (s * self.lattice_surface(int(cl)) - abs(tgt)) ** 2
        return e


class ClusterSurfaceTerm(_ClusterSurfaceState):
    name = NAME
    hooks = frozenset({"resize"})


class ClusterSurfaceTrackerTerm(_ClusterSurfaceState):
    """The cluster surfaces without the energy (ClusterSurfaceTracker declared alone)."""
    name = TRACKER
    hooks = frozenset({"resize"})
    energy = False


def _tracker_order(sim) -> int:
    p = sim.model.plugin(TRACKER)
    return 1 if p is None or p.params is None else int(p.params.neighbor_order)


def make_term(p, sim):
    from cpm.model.plugins.cluster_surface import ClusterSurfaceParams
    if p.name == NAME:
        return ClusterSurfaceTerm(sim, _tracker_order(sim), p.params)
    if sim.model.plugin(NAME) is not None:
        return None                      # the ClusterSurface term keeps the surfaces
    return ClusterSurfaceTrackerTerm(sim, _tracker_order(sim), ClusterSurfaceParams())


GENERIC_SLOTS = ()      # specialised kernel only (no generic-kernel slot: docs/engine-internals.md)
