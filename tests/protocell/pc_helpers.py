"""Helpers for the protocell tests: run one replicate with an extra probe steppable."""
from __future__ import annotations

import numpy as np

from cpm.protocell.replicates import RunTask, build_simulation


def run_with_probe(genome, cycles=1, seed=1, zone=120, cc3d_version=None, vectorised=True, every=10,
                   probe_fn=None, scale=1, layout="cartesian"):
    """Run one replicate; ``probe_fn(steppable, mcs)`` is called every ``every`` MCS after the
    project's steppables.  Returns (sim, steppables, probe)."""
    from steppables import SteppableBasePy, run_steppables

    class Probe(SteppableBasePy):
        def __init__(self):
            SteppableBasePy.__init__(self, every)
            self.rows = []

        def step(self, mcs):
            if probe_fn is not None:
                self.rows.append(probe_fn(self, mcs))

    task = RunTask(genome=str(genome), cycles=cycles, seed=seed, zone=zone, cc3d_version=cc3d_version,
                   vectorised=vectorised, scale=scale, layout=layout)
    sim, stp, lay = build_simulation(task)
    probe = Probe()
    run_steppables(sim, stp + [probe])
    return sim, stp, probe


def fpp_links(sim):
    """[(a, b, target, lambda, maxd)] of the live regular links."""
    from cpm.energy import focal_point_plasticity as F
    from cpm.protocell.fastpath import fpp_term
    t = fpp_term(sim)
    live = np.flatnonzero((t.li[:, F.L_ALIVE] != 0) & (t.li[:, F.L_KIND] == F.K_REG))
    return [(int(t.li[l, F.L_A]), int(t.li[l, F.L_B]), float(t.lf[l, F.F_L0]), float(t.lf[l, F.F_LAM]),
             float(t.lf[l, F.F_MAXD])) for l in live]


def protocell_ids(sim, ptype=2):
    from cpm.cells import ALIVE, TYPE
    ci = sim.cells.ci
    n = sim.cells.next_id
    return np.flatnonzero((ci[:n, ALIVE] != 0) & (ci[:n, TYPE] == ptype))


def components(nodes, edges):
    """Connected components (sets) of an undirected graph."""
    parent = {n: n for n in nodes}

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for a, b in edges:
        if a in parent and b in parent:
            ra, rb = find(a), find(b)
            if ra != rb:
                parent[ra] = rb
    groups = {}
    for n in nodes:
        groups.setdefault(find(n), set()).add(n)
    return list(groups.values())


def contact_edges(sim):
    """Pairs of different cells sharing a first-order pixel edge."""
    nx, ny, _ = sim.lattice.dims
    f = sim.lattice.field.reshape(ny, nx)
    pairs = set()
    for a, b in ((f[:, 1:], f[:, :-1]), (f[1:, :], f[:-1, :])):
        m = (a != b) & (a > 0) & (b > 0)
        for u, v in zip(a[m].tolist(), b[m].tolist()):
            pairs.add((min(u, v), max(u, v)))
    return pairs
