"""Plasticity (CompuCell3D ``plugins/Plasticity``, also ``PlasticityEnergy``) and its
PlasticityTracker: Elasticity's springs, E = Σ_links λ (L − L0)², over pair lists that follow
the contacts.

The lists, the initial scan (first write once a sweep has begun, first-order pairs of included
types) and the ΔE loop are Elasticity's (cpm/energy/pair_links.py), except that a local entry has
no length limit (CompuCell3D's ``diffEnergyLocal`` of Plasticity ignores it).

CompuCell3D 4.8's tracker then, after every write that takes a pixel from a cell ``old``
(not Medium), rebuilds old's list: cleared, then every current NeighborTracker neighbour of old
(Medium skipped) whose type is included is inserted (λ = L0 = 0: a local link's Python values are
lost), and old is inserted into that neighbour's list (an entry already there keeps its values).
Entries a neighbour holds for cells that are no longer in contact stay until that neighbour is
itself rebuilt.  NeighborTracker's sets are read as CompuCell3D's watcher order leaves them: after
this write when NeighborTracker was loaded before PlasticityTracker (the usual case, and always
when cpm loads it for PlasticityTracker), before it otherwise.  The term keeps its own copy of
those sets (ContactLocalFlex's ``track_surfaces``).

A cell losing its last pixel: CompuCell3D leaves it in its neighbours' lists (a dangling
pointer: undefined behaviour); cpm removes it (pair_links.track).

One term owns the lists: Plasticity when declared, else a PlasticityTracker term without energy.
Python: steppables/facades/plasticity.py.  No generic-kernel slot (specialised kernel only).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE
from cpm.energy.contact_local_flex import WIDTH as NT_WIDTH, _grown, _widened, track_surfaces
from cpm.energy.pair_links import (FLT_MAX, P_CNT, P_FLAT1, P_LAM, P_MARGIN1, P_MXL, P_NB, P_OFF1, P_ST, P_TGT,
                                   P_TYPES, ST_OVERFLOW, PairLinks, insert, links_delta, track)
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC

NAME = "Plasticity"
TRACKER = "PlasticityTracker"
# after PairLinks' twelve entries: NeighborTracker's sets and the watcher order
P_TN, P_TA, P_TCNT, P_NFLAGS, P_NTFIRST = range(12, 17)


@hot
def delta(idx, x, y, z, new, old, S, P):
    return links_delta(idx, x, y, z, new, old, S, P)


@hot
def _rebuild(old, ci, P):
    nb, lam, tgt, mxl, cnt, types = P[P_NB], P[P_LAM], P[P_TGT], P[P_MXL], P[P_CNT], P[P_TYPES]
    tn, tcnt, st = P[P_TN], P[P_TCNT], P[P_ST]
    for k in range(cnt[old]):
        nb[old, k] = -1
    cnt[old] = 0
    zero = np.float32(0.0)
    big = np.float32(FLT_MAX)
    for i in range(tcnt[old]):
        n = tn[old, i]
        if n == 0 or types[ci[n, TYPE]] == 0:
            continue
        if not insert(nb, lam, tgt, mxl, cnt, old, n, zero, zero, big):
            st[ST_OVERFLOW] += 1
        if not insert(nb, lam, tgt, mxl, cnt, n, old, zero, zero, big):
            st[ST_OVERFLOW] += 1


@hot
def after(idx, x, y, z, new, old, S, P):
    if new == old:
        return
    track(idx, x, y, z, new, old, S, P)
    field, dims, per, ci = S[FIELD], S[DIMS], S[PERIODIC], S[CI]
    nt_first = P[P_NTFIRST][0] != 0
    if nt_first:
        track_surfaces(idx, x, y, z, new, old, field, dims, per, P[P_OFF1], P[P_FLAT1], P[P_MARGIN1], P[P_TN], P[P_TA], P[P_TCNT],
                       P[P_NFLAGS])
    if old != 0:
        _rebuild(old, ci, P)
    if not nt_first:
        track_surfaces(idx, x, y, z, new, old, field, dims, per, P[P_OFF1], P[P_FLAT1], P[P_MARGIN1], P[P_TN], P[P_TA], P[P_TCNT],
                       P[P_NFLAGS])


class _PlasticLinksTerm(Term):
    hooks = frozenset({"before_sweep", "resize"})
    energy = True

    def __init__(self, sim, tracker_params, params):
        if getattr(sim, "hexagonal", False):
            raise NotImplementedError("Plasticity / PlasticityTracker on the hexagonal lattice is not implemented yet")
        self.sim = sim
        inc = tracker_params.include_types if tracker_params is not None else ()
        self.links = PairLinks(sim, inc, manual=False, local=bool(params.local), local_max=False,
                               lambda_=params.lambda_, target=params.target, max_length=params.max_length)
        self.links.on_repack = self._push
        self.params = params
        cap = max(int(sim.cells.capacity), 1)
        self.tn = np.full((cap, NT_WIDTH), -1, dtype=np.int64)
        self.ta = np.zeros((cap, NT_WIDTH), dtype=np.int64)
        self.tcnt = np.zeros(cap, dtype=np.int64)
        self.nflags = np.zeros(1, dtype=np.int64)
        order = list(sim.model.load_order or ())
        nt_first = ("NeighborTracker" not in order or TRACKER not in order
                    or order.index("NeighborTracker") < order.index(TRACKER))
        self.nt_first = np.array([1 if nt_first else 0], dtype=np.int64)
        self._tk = None
        self._attempts = 0
        self._pack()

    def _pack(self):
        self.P = self.links.P + (self.tn, self.ta, self.tcnt, self.nflags, self.nt_first)
        return self.P

    def _push(self):
        self._pack()
        if self._tk is not None:
            self._tk.params = self.P
            self.sim.refresh_params()

    def kernel(self, sim) -> TermKernel:
        self._pack()
        self._tk = TermKernel(NAME if self.energy else TRACKER, __name__, "delta", self.P, after="after",
                              trackers=frozenset({"com"}), total=self.links.total if self.energy else None,
                              owner=self, in_sum=self.energy)
        return self._tk

    def resize(self, sim):
        rows = max(int(sim.cells.capacity), self.tn.shape[0])
        self.tn = _widened(self.tn, rows, self.tn.shape[1], -1)
        self.ta = _widened(self.ta, rows, self.ta.shape[1], 0)
        self.tcnt = _grown(self.tcnt, rows)
        self.links.resize(sim)
        return self._pack()

    def before_sweep(self, sim):
        arrays = [id(a) for a in self.P]
        swept = sim.stats.attempts != self._attempts
        self._attempts = sim.stats.attempts
        if self.nflags[0]:
            if swept:
                raise RuntimeError(f"PlasticityTracker: a cell touched more than {self.tn.shape[1]} cells within one "
                                   "sweep; its neighbour list was incomplete (a cpm limit, not CompuCell3D's)")
            self._rebuild_neighbors(sim)
        elif int(self.tcnt.max(initial=0)) * 2 > self.tn.shape[1]:
            w = 2 * self.tn.shape[1]
            self.tn = _widened(self.tn, self.tn.shape[0], w, -1)
            self.ta = _widened(self.ta, self.ta.shape[0], w, 0)
        self.links.before_sweep(sim)
        # rebuilds add a neighbour's entry per contact it gains: room for a full neighbour set more
        need = int(self.links.cnt.max(initial=0)) + int(self.tcnt.max(initial=0)) + len(self.links.off1) + 1
        if need > self.links.nb.shape[1]:
            self.links._reshape(int(sim.cells.capacity), 2 * need)
        if [id(a) for a in self.links.P + (self.tn, self.ta, self.tcnt)] != arrays[:len(self.links.P) + 3]:
            self._push()

    def _rebuild_neighbors(self, sim):
        from cpm.trackers.neighbor import neighbor_table
        table = neighbor_table(sim)
        width = max(NT_WIDTH, 2 * max((len(v) for v in table.values()), default=0))
        rows = self.tn.shape[0]
        self.tn = np.full((rows, width), -1, dtype=np.int64)
        self.ta = np.zeros((rows, width), dtype=np.int64)
        self.tcnt = np.zeros(rows, dtype=np.int64)
        for c, nbs in table.items():
            self.tcnt[c] = len(nbs)
            for i, (n, a) in enumerate(nbs):
                self.tn[c, i] = n
                self.ta[c, i] = a
        self.nflags[0] = 0

    def total(self, sim) -> float:
        return self.links.total(sim)


class PlasticityTerm(_PlasticLinksTerm):
    name = NAME
    hooks = frozenset({"before_sweep", "resize"})


class PlasticityTrackerTerm(_PlasticLinksTerm):
    """The lists without the energy (PlasticityTracker declared without Plasticity)."""
    name = TRACKER
    hooks = frozenset({"before_sweep", "resize"})
    energy = False


def make_term(p, sim):
    from cpm.model.plugins.plasticity import PlasticityParams
    tracker = sim.model.plugin(TRACKER)
    if p.name == NAME:
        return PlasticityTerm(sim, None if tracker is None else tracker.params, p.params)
    if sim.model.plugin(NAME) is not None:
        return None                      # the Plasticity term keeps the lists
    return PlasticityTrackerTerm(sim, p.params, PlasticityParams())


GENERIC_SLOTS = ()      # specialised kernel only (no generic-kernel slot: docs/engine-internals.md)
