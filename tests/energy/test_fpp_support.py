"""Helpers shared by the FocalPointPlasticity tests (no tests here): small FPP models built as
specs, random links, and an independent recomputation of the link bookkeeping."""
from __future__ import annotations

import numpy as np

from cpm.model.spec import FocalPointPlasticityParams, FPPPairParams, PluginSpec
from cpm.cells import ALIVE, CLUSTER, TYPE, VOLUME
from cpm.energy import focal_point_plasticity as F
from steppables.facades import plugin_of
from tests.helpers import make_model

EPS32 = 2.0 ** -24     # float32 unit roundoff


def fpp_plugin(n_types=3, lam=None, target=None, maxd=1e5, n=0, ea=-50.0, internal=False, local=False,
               law=None, law_vars=None, order=1, overrides=None):
    """A FocalPointPlasticity PluginSpec with every pair of real types listed."""
    rs = np.random.RandomState(11)
    pairs = {}
    for a in range(1, n_types):
        for b in range(a, n_types):
            p = FPPPairParams(lambda_=float(rs.uniform(1, 10)) if lam is None else lam,
                              activation_energy=ea,
                              target_distance=float(rs.uniform(1, 5)) if target is None else target,
                              max_distance=maxd, max_junctions=n)
            pairs[(a, b)] = p
            pairs[(b, a)] = p
    ipairs = {}
    if internal:
        for (a, b), p in pairs.items():
            ipairs[(a, b)] = FPPPairParams(lambda_=p.lambda_ * 1.5, activation_energy=ea - 1,
                                           target_distance=p.target_distance + 1, max_distance=maxd,
                                           max_junctions=n)
    return PluginSpec("FocalPointPlasticity", FocalPointPlasticityParams(
        local=local, neighbor_order=order, pairs=pairs, internal_pairs=ipairs,
        max_total_links=dict(overrides or {}), law_expression=law, law_variables=dict(law_vars or {})))


def fpp_model(dims, boundary, fpp, extra=(), **kw):
    return make_model(dims, boundary, [*extra, fpp], implicit=["VolumeTracker", "CenterOfMass"], **kw)


def get_plugin(sim):
    """The FocalPointPlasticity facade of sim (steppables/facades/focal_point_plasticity.py)."""
    return plugin_of(sim, "FocalPointPlasticity")


def term_of(sim):
    return next(t for t in sim.terms if t.name == "FocalPointPlasticity")


def well_inside_half_box(sim, a, b, margin=2.5):
    """True when on every periodic axis the minimum-image COM offset of a and b is below N/2 − margin
    (distInvariantCM is an approximate minimum image, not symmetric in its arguments near N/2)."""
    ca, cb = np.array(sim.com(a)), np.array(sim.com(b))
    d = cb - ca
    for i, (n, p) in enumerate(zip(sim.lattice.dims, sim.lattice.periodic_arr)):
        if p and abs(d[i] - n * np.round(d[i] / n)) > n / 2 - margin:
            return False
    return True


def check_bookkeeping(sim, formed_by_kernel_only=True):
    """Every invariant of the link table, recomputed from the table rows alone."""
    t = term_of(sim)
    li, lf = t.li, t.lf
    ci = sim.cells.ci
    live = np.nonzero(li[:, F.L_ALIVE])[0]
    assert t.st[F.S_LIVE] == len(live)
    nf = int(t.st[F.S_NFREE])
    assert nf + len(live) == li.shape[0]
    assert set(t.free[:nf].tolist()) == set(np.nonzero(li[:, F.L_ALIVE] == 0)[0].tolist())
    assert t.st[F.S_OVERFLOW] == 0
    seen = set()
    per_cell = {}
    for l in live:
        a, b, kind = int(li[l, F.L_A]), int(li[l, F.L_B]), int(li[l, F.L_KIND])
        assert ci[a, ALIVE] == 1 and ci[a, VOLUME] > 0, ("link of a dead cell", l, a)
        if kind == F.K_ANC:
            key = (kind, a, int(li[l, F.L_ANCHOR]))
        else:
            assert a != b and ci[b, ALIVE] == 1 and ci[b, VOLUME] > 0, ("link of a dead cell", l, b)
            same = ci[a, CLUSTER] == ci[b, CLUSTER]
            if formed_by_kernel_only:
                assert same == (kind == F.K_INT)
            key = (kind, min(a, b), max(a, b))
        assert key not in seen, ("duplicate link", key)
        seen.add(key)
        per_cell.setdefault((a, kind), set()).add(int(l))
        if b >= 0:
            per_cell.setdefault((b, kind), set()).add(int(l))
    # the per-cell lists are exactly the links naming the cell
    ncell = t.head.shape[0]
    for c in range(ncell):
        for kind in range(3):
            walked = []
            l = int(t.head[c, kind])
            while l >= 0:
                walked.append(l)
                assert len(walked) <= li.shape[0]
                l = int(F._next(li, l, c))
            assert len(walked) == len(set(walked))
            assert set(walked) == per_cell.get((c, kind), set()), (c, kind)
            assert t.cnt[c, kind] == len(walked)
    if formed_by_kernel_only:
        # capacities: per partner type <= n(pair); initiator totals <= maxTotal (no overrides here)
        for c in sim.cells.alive_ids():
            for kind in (F.K_REG, F.K_INT):
                tc = ci[c, TYPE]
                parts = [int(F._other(li, l, c)) for l in per_cell.get((int(c), kind), ())]
                assert len(parts) <= t.typ[kind, tc, F.Y_TOTAL] or not parts
                for tb in set(ci[parts, TYPE].tolist()) if parts else ():
                    assert sum(ci[p, TYPE] == tb for p in parts) <= t.tabi[kind, tc, tb, F.T_N]
    return len(live)
