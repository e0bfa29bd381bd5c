"""Connectivity (2D soft penalty, §4.7) and ConnectivityGlobal (hard constraint).

Connectivity is checked against a brute-force test of the 8 surrounding pixels (old's ring
pixels, taken in geometric order, must form exactly one run; out-of-lattice positions read
the cell at (0,0,0) as CompuCell3D does), plus rule 1 (tgt touches new).  ConnectivityGlobal
is checked against connected components computed from the lattice (legacy algorithm) and a
plain re-implementation of the local block test (FastAlgorithm); long runs keep every subject
cell connected.
"""
import math
from collections import deque

import numpy as np
import pytest

from cpm.model.spec import ConnectivityGlobalParams, ConnectivityParams, PluginSpec
from cpm.cells import CONN_ON, TYPE, VOLUME
from cpm.energy.connectivity import ConnectivityTerm
from cpm.simulation import Simulation
from steppables.facades import of
from tests.helpers import contact, fill_random_cells, make_model, volume


# ------------------------------------------------------------------ lattice helpers
def _step(p, o, dims, per):
    q = []
    for c, d, n, pp in zip(p, o, dims, per):
        c2 = c + d
        if pp:
            c2 %= n
        elif not 0 <= c2 < n:
            return None
        q.append(c2)
    return tuple(q)


def _first_offsets(dims):
    offs = []
    for a in range(3):
        if dims[a] > 1:
            for s in (1, -1):
                o = [0, 0, 0]
                o[a] = s
                offs.append(tuple(o))
    return offs


def _connected(pixels, dims, per):
    """4/6-connectivity of a set of (x, y, z) (empty: True)."""
    pixels = set(pixels)
    if not pixels:
        return True
    start = next(iter(pixels))
    seen = {start}
    dq = deque([start])
    offs = _first_offsets(dims)
    while dq:
        p = dq.popleft()
        for o in offs:
            q = _step(p, o, dims, per)
            if q in pixels and q not in seen:
                seen.add(q)
                dq.append(q)
    return len(seen) == len(pixels)


def _pixels(sim, c):
    x, y, z = sim.lattice.coords(np.flatnonzero(sim.lattice.field == c))
    return set(zip(x.tolist(), y.tolist(), z.tolist()))


def _copies(sim, rs, n):
    dims = sim.lattice.dims
    per = [bool(v) for v in sim.lattice.periodic_arr]
    offs = sim.copy_offsets
    field = sim.lattice.field
    done = 0
    while done < n:
        src = int(rs.randint(sim.lattice.n_sites))
        p = tuple(int(v) for v in sim.lattice.coords(src))
        q = _step(p, tuple(int(v) for v in offs[rs.randint(len(offs))]), dims, per)
        if q is None:
            continue
        tgt = int(sim.lattice.index(*q))
        new, old = int(field[src]), int(field[tgt])
        if new != old:
            yield tgt, new, old
            done += 1


# ------------------------------------------------------------------ Connectivity (2D)
def _ring_geometric(dims):
    """The 8 surrounding offsets of the 2D plane, in angular order (any start, any sense)."""
    axes = [a for a in range(3) if dims[a] > 1]
    if len(axes) < 2:
        axes = [a for a in range(3) if a != 2][:2] if dims[2] == 1 else axes
    a, b = axes[0], axes[1]
    offs = []
    for da in (-1, 0, 1):
        for db in (-1, 0, 1):
            if (da, db) != (0, 0):
                o = [0, 0, 0]
                o[a], o[b] = da, db
                offs.append((math.atan2(db, da), tuple(o)))
    return [o for _, o in sorted(offs)]


def brute_connectivity(sim, tgt, new, old, penalty):
    if old == 0:
        return 0.0
    dims = sim.lattice.dims
    per = [bool(v) for v in sim.lattice.periodic_arr]
    grid = sim.lattice.grid
    t = tuple(int(v) for v in sim.lattice.coords(tgt))
    touch = any(q is not None and int(grid[q]) == new
                for q in (_step(t, o, dims, per) for o in _first_offsets(dims)))
    if not touch:
        return penalty
    ring = []
    for o in _ring_geometric(dims):
        q = _step(t, o, dims, per)
        ring.append(int(grid[q]) if q is not None else int(grid[0, 0, 0]))
    runs = sum(1 for i in range(8) if ring[i] == old and ring[i - 1] != old)
    return 0.0 if runs == 1 else penalty


def _conn_sim(dims, bnd, version="4.8.0", penalty=None, override=None, seed=1, neighbor_order=2):
    p = PluginSpec("Connectivity", ConnectivityParams(penalty=penalty, override=override))
    model = make_model(dims, bnd, [volume(target=10.0, lam=1.0), contact(neighbor_order=2), p],
                       neighbor_order=neighbor_order, temperature=6.0)
    sim = Simulation(model, sampler="exact", seed=seed, cc3d_version=version)
    return sim


C2D = [((13, 12, 1), ("NoFlux", "NoFlux", "NoFlux")),
       ((13, 12, 1), ("Periodic", "Periodic", "NoFlux")),
       ((12, 1, 11), ("NoFlux", "NoFlux", "NoFlux")),
       ((1, 11, 12), ("NoFlux", "Periodic", "NoFlux"))]


@pytest.mark.parametrize("dims,bnd", C2D, ids=["xy-NoFlux", "xy-Periodic", "xz-NoFlux", "yz-Periodic"])
def test_connectivity_matches_brute_force_ring(dims, bnd):
    sim = _conn_sim(dims, bnd)
    rs = np.random.RandomState(3)
    for _ in range(14):                                 # random cells, often touching the edges
        c = sim.create_cell(int(rs.randint(1, 3)))
        lo = [int(rs.randint(0, max(n - 3, 0) + 1)) for n in dims]
        hi = [l + (2 if n > 1 else 0) for l, n in zip(lo, dims)]
        hi = [min(h, n - 1) for h, n in zip(hi, dims)]
        sim.set_pixels(sim.lattice.box_indices(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]), c)
    i = [tk.name for tk in sim.term_kernels].index("Connectivity")
    hits = 0
    for tgt, new, old in _copies(sim, rs, 400):
        dE, per_term = sim.delta_energy(tgt, new)
        want = brute_connectivity(sim, tgt, new, old, 64.0)
        assert per_term[i] == want, (tgt, new, old)
        hits += want != 0
        if want == 0 and rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert hits > 20


def test_connectivity_origin_quirk_at_noflux_edges():
    sim = _conn_sim((10, 10, 1), ("NoFlux",) * 3)
    a = sim.create_cell(1)
    b = sim.create_cell(1)
    idx = sim.lattice.index
    sim.set_pixels([idx(0, 0), idx(1, 0)], b)                 # the cell at the origin
    sim.set_pixels([idx(4, 0), idx(5, 0), idx(4, 1), idx(5, 1)], a)
    # remove (4,0) from a: its ring has three out-of-lattice positions, which read σ(0,0,0) = b
    i = [tk.name for tk in sim.term_kernels].index("Connectivity")
    _, per = sim.delta_energy(int(idx(4, 0)), 0)
    assert per[i] == brute_connectivity(sim, int(idx(4, 0)), 0, a, 64.0)


def test_connectivity_penalty_by_version_and_override():
    dims, bnd = (12, 12, 1), ("NoFlux",) * 3
    s47 = _conn_sim(dims, bnd, "4.7.0", penalty=100000.0)
    s46 = _conn_sim(dims, bnd, "4.6.2", penalty=100000.0)
    sov = _conn_sim(dims, bnd, "4.8.0", penalty=100000.0, override=7.5)
    terms = [next(tk.owner for tk in s.term_kernels if tk.name == "Connectivity") for s in (s47, s46, sov)]
    assert [t.penalty for t in terms] == [64.0, 100000.0, 7.5]
    with pytest.raises(ValueError, match="Penalty"):
        _conn_sim(dims, bnd, "4.6.0", penalty=None)
    with pytest.raises(ValueError, match="2D"):
        ConnectivityTerm(ConnectivityParams(), (5, 6, 7), True)
    # set_penalty changes a running simulation without recompiling
    s = s47
    c = s.create_cell(1)
    s.set_pixels([s.lattice.index(5, 5)], c)
    i = [tk.name for tk in s.term_kernels].index("Connectivity")
    assert s.delta_energy(int(s.lattice.index(5, 5)), 0)[1][i] == 64.0     # a vanishing cell
    terms[0].set_penalty(3.0)
    assert s.delta_energy(int(s.lattice.index(5, 5)), 0)[1][i] == 3.0


def test_large_penalty_keeps_cells_connected():
    # copies to 1st-order neighbours only: with NeighborOrder 2 a cell may gain a Medium pixel
    # that touches it only diagonally (old = Medium costs nothing), as in CompuCell3D
    sim = _conn_sim((24, 22, 1), ("Periodic", "NoFlux", "NoFlux"), override=1e9, seed=5, neighbor_order=1)
    fill_random_cells(sim, n_cells=10, seed=2, block=4)
    dims, per = sim.lattice.dims, [bool(v) for v in sim.lattice.periodic_arr]
    start = {int(c): _connected(_pixels(sim, c), dims, per) for c in sim.cells.alive_ids()}
    for _ in range(30):
        sim.sweep()
    for c in sim.cells.alive_ids():
        if start.get(int(c)):
            assert _connected(_pixels(sim, int(c)), dims, per), c


def test_connectivity_parser():
    from tests.frontend.fe_helpers import errors, model_xml, parse
    m = parse(model_xml(body='<Plugin Name="Connectivity"><Penalty>100000</Penalty></Plugin>'))
    assert m.plugin("Connectivity").params.penalty == 100000.0
    assert any("Penalty> is ignored" in w for w in m.warnings)           # newest semantics
    xml = model_xml(body='<Plugin Name="Connectivity"/>')
    m = parse(xml)
    assert m.plugin("Connectivity").params.penalty is None
    assert "needs <Penalty>" in str(errors(xml, cc3d_version="4.6.0"))
    assert "only on 2D lattices" in str(errors(model_xml(body='<Plugin Name="Connectivity"/>',
                                                          dim='x="20" y="20" z="20"')))


# ------------------------------------------------------------------ ConnectivityGlobal
def brute_legacy(sim, tgt, new, old, by_type, no_precheck=False, strength=None):
    dims = sim.lattice.dims
    per = [bool(v) for v in sim.lattice.periodic_arr]
    ci = sim.cells.ci
    t = tuple(int(v) for v in sim.lattice.coords(tgt))
    strength = strength or {}

    def subject(c):
        return c != 0 and (ci[c, CONN_ON] != 0 or by_type.get(int(ci[c, TYPE]), 0.0) != 0.0)

    pen = 0.0
    if subject(new) and (no_precheck or _connected(_pixels(sim, new), dims, per)):
        pen += 0.0 if _connected(_pixels(sim, new) | {t}, dims, per) else 1.0
    w = 1.0
    sub_old = subject(old)
    if old and ci[old, CONN_ON] == 0 and strength.get(old, 0.0) != 0.0:
        sub_old, w = True, strength[old]
    if sub_old and (no_precheck or _connected(_pixels(sim, old), dims, per)):
        grid = sim.lattice.grid
        nbrs = [_step(t, o, dims, per) for o in _first_offsets(dims)]
        if new == 0 and not any(q is not None and int(grid[q]) == 0 for q in nbrs):
            pen += w
        rest = _pixels(sim, old) - {t}
        pen += 0.0 if _connected(rest, dims, per) else w
    return pen


def brute_fast(sim, tgt, new, old, by_type):
    dims = sim.lattice.dims
    per = [bool(v) for v in sim.lattice.periodic_arr]
    grid = sim.lattice.grid
    ci = sim.cells.ci
    t = tuple(int(v) for v in sim.lattice.coords(tgt))
    flat = [a for a in range(3) if dims[a] == 1]
    block = []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                o = (dx, dy, dz)
                if o == (0, 0, 0) or any(o[a] != 0 for a in flat):
                    continue
                q = _step(t, o, dims, per)
                if q is not None:
                    block.append(q)

    def local_ok(c, add):
        members = {q for q in block if int(grid[q]) == c}
        if add:
            if not any(q is not None and int(grid[q]) == c
                       for q in (_step(t, o, dims, per) for o in _first_offsets(dims))):
                return False
            members.add(t)
        return _connected(members, dims, per)

    def subject(c):
        return ci[c, CONN_ON] != 0 or by_type.get(int(ci[c, TYPE]), 0.0) != 0.0

    pen = 0.0
    if new and not local_ok(new, True) and subject(new):
        pen += 1.0
    if old and not local_ok(old, False) and subject(old):
        pen += 1.0
    return pen


def _global_sim(dims, bnd, fast, by_type, seed=1, no_precheck=False, sampler="exact"):
    p = PluginSpec("ConnectivityGlobal", ConnectivityGlobalParams(fast=fast, by_type=dict(by_type),
                                                                  do_not_precheck=no_precheck))
    model = make_model(dims, bnd, [volume(target=14.0, lam=1.0), contact(neighbor_order=2), p],
                       neighbor_order=2, temperature=12.0)
    sim = Simulation(model, sampler=sampler, seed=seed)
    fill_random_cells(sim, n_cells=10, seed=seed + 3, block=3)
    return sim


G = [((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux")),
     ((14, 13, 1), ("Periodic", "Periodic", "NoFlux")),
     ((7, 8, 6), ("NoFlux", "Periodic", "NoFlux"))]
G_IDS = ["2D-NoFlux", "2D-Periodic", "3D"]


@pytest.mark.parametrize("geom", G, ids=G_IDS)
@pytest.mark.parametrize("fast", [False, True], ids=["legacy", "fast"])
def test_connectivity_global_matches_brute_force(geom, fast):
    by_type = {1: 1.0}                         # type 1 by type; one type-2 cell by connectivityOn
    sim = _global_sim(*geom, fast, by_type)
    ids = [int(c) for c in sim.cells.alive_ids() if sim.cells.ci[c, TYPE] == 2]
    if ids:
        sim.cells.ci[ids[0], CONN_ON] = 1
    rs = np.random.RandomState(8)
    K = sim.K
    vetoes = 0
    for tgt, new, old in _copies(sim, rs, 300):
        got = K.constraint_energy(np.int64(tgt), np.int32(new), np.int32(old), sim.S, sim.TP)
        want = (brute_fast if fast else brute_legacy)(sim, tgt, new, old, by_type)
        assert got == want, (tgt, new, old)
        vetoes += got != 0
        if got == 0 and rs.rand() < 0.7:
            sim.set_pixels([tgt], new)
    assert vetoes > 10


@pytest.mark.parametrize("geom", G, ids=G_IDS)
@pytest.mark.parametrize("fast,sampler", [(False, "exact"), (True, "exact"), (False, "boundary"),
                                          (True, "boundary")])
def test_connectivity_global_keeps_subject_cells_connected(geom, fast, sampler):
    sim = _global_sim(*geom, fast, {1: 1.0, 2: 0.0}, seed=4, sampler=sampler)
    dims, per = sim.lattice.dims, [bool(v) for v in sim.lattice.periodic_arr]
    ci = sim.cells.ci
    subject = [int(c) for c in sim.cells.alive_ids()
               if ci[c, TYPE] == 1 and _connected(_pixels(sim, int(c)), dims, per)]
    assert subject
    for _ in range(25):
        sim.sweep()
    for c in subject:
        if ci[c, VOLUME] > 0:
            assert _connected(_pixels(sim, c), dims, per), c


def test_connectivity_global_no_precheck():
    sim = _global_sim((14, 13, 1), ("NoFlux",) * 3, False, {1: 1.0, 2: 1.0}, no_precheck=True)
    rs = np.random.RandomState(2)
    for tgt, new, old in _copies(sim, rs, 200):
        got = sim.K.constraint_energy(np.int64(tgt), np.int32(new), np.int32(old), sim.S, sim.TP)
        assert got == brute_legacy(sim, tgt, new, old, {1: 1.0, 2: 1.0}, no_precheck=True) or \
            not _connected(_pixels(sim, old), sim.lattice.dims, [False] * 3)
        if got == 0:
            sim.set_pixels([tgt], new)


def test_connectivity_global_parser():
    from tests.frontend.fe_helpers import errors, model_xml, parse
    m = parse(model_xml(body='<Plugin Name="ConnectivityGlobal"><FastAlgorithm/>'
                             '<ConnectivityOn Type="Body"/></Plugin>'))
    p = m.plugin("ConnectivityGlobal").params
    assert p.fast and p.by_type == {1: 1.0} and not p.do_not_precheck
    m = parse(model_xml(body='<Plugin Name="ConnectivityGlobal"><Penalty Type="Body">-1e6</Penalty>'
                             '<Penalty Type="Body">0</Penalty></Plugin>'))
    assert m.plugin("ConnectivityGlobal").params.by_type == {1: 1e6}      # first wins, |value|
    assert "cannot be used together" in str(errors(model_xml(
        body='<Plugin Name="ConnectivityGlobal"><Penalty Type="Body">1</Penalty>'
             '<ConnectivityOn Type="Wall"/></Plugin>')))


def test_connectivity_global_legacy_strength():
    sim = _global_sim((14, 13, 1), ("NoFlux",) * 3, False, {}, seed=6)
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "ConnectivityGlobal")
    api = of(term)                                        # steppables/facades/connectivity_global.py
    ids = [int(c) for c in sim.cells.alive_ids()]
    strength = {ids[0]: 2.5, ids[1]: 7.0}
    for c, v in strength.items():
        api.setConnectivityStrength(c, v)
    assert api.getConnectivityStrength(ids[1]) == 7.0 and api.getConnectivityStrength(ids[2]) == 0.0
    sim.cells.ci[ids[1], CONN_ON] = 1                     # connectivityOn wins: counts 1
    rs = np.random.RandomState(1)
    seen = set()
    for tgt, new, old in _copies(sim, rs, 300):
        got = sim.K.constraint_energy(np.int64(tgt), np.int32(new), np.int32(old), sim.S, sim.TP)
        assert got == brute_legacy(sim, tgt, new, old, {}, strength={ids[0]: 2.5}), (tgt, new, old)
        seen.add(got)
        if got == 0:
            sim.set_pixels([tgt], new)
    assert 2.5 in seen
    # the strength array follows the cell table when it grows
    for _ in range(80):
        sim.create_cell(1)
    assert term.strength.shape[0] == sim.cells.capacity and api.getConnectivityStrength(ids[0]) == 2.5
