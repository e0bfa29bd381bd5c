"""Elasticity and its ElasticityTracker (cpm/energy/elasticity.py, cpm/energy/pair_links.py).

* ΔE = E(after) − E(before) with E = Σ_pairs λ(L − L0)² from the tracked COMs, in 2D and 3D,
  NoFlux and periodic, global and <Local/> parameters, on attempts where CompuCell3D's formula is
  that difference: the two cells of the copy are not linked and the gaining cell has more than
  one pixel.  Where they are linked, CompuCell3D adds old's entry in new's list again with the
  distances left from the previous entry (pair_links module doc); those attempts are checked
  against that rule, evaluated here in double precision.
* Tolerance: the kernel works in float32 as CompuCell3D (COMs, lengths, the sum).  A float32
  coordinate below D (the largest lattice side) is off by at most D·2⁻²⁴, so a length or length
  change by at most 4·D·2⁻²⁴ ≈ 2.4e-7·D and each link's term λΔL(2(L − L0) + ΔL) by
  λ(2|L − L0| + |ΔL| + 1)·2.4e-7·D; the float32 sum adds 2⁻²³ of the running |sum| per term.
  The bound used is 4 times the sum of these.
* The tracker: the first write once a sweep has begun links exactly the first-order touching pairs
  of included types on the lattice after that write; a cell losing its last pixel leaves its
  neighbours' lists; the Python facade edits and reads the same entries.
"""
import numpy as np
import pytest

from cpm.cells import TYPE, VOLUME, XCM
from cpm.energy.focal_point_plasticity import dist_inv
from cpm.energy.pair_links import G_LAM, G_MAX, G_TGT
from cpm.model.plugins.elasticity import ElasticityParams, ElasticityTrackerParams
from cpm.model.spec import PluginSpec
from cpm.neighbors import offsets
from cpm.simulation import Simulation
from tests.helpers import fill_random_cells, make_model, random_copy, volume

GEOMS = [((16, 15, 1), ("NoFlux",) * 3), ((16, 15, 1), ("Periodic", "Periodic", "NoFlux")),
         ((9, 8, 7), ("NoFlux",) * 3), ((9, 8, 7), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-periodic", "3D-NoFlux", "3D-periodic"]
LAM, L0 = 7.5, 3.0
EPS32 = 2.0 ** -24


def _sim(dims, bnd, local=False, include=(1, 2), seed=5):
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0),
                                   PluginSpec("ElasticityTracker", ElasticityTrackerParams(include_types=include)),
                                   PluginSpec("Elasticity", ElasticityParams(local=local, lambda_=LAM, target=L0))],
                       n_types=4, neighbor_order=2, implicit=("VolumeTracker", "CenterOfMass"))
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=14 if dims[2] == 1 else 24, seed=seed, block=3)
    term = next(t for t in sim.terms if t.name == "Elasticity")
    col = [tk.name for tk in sim.term_kernels].index("Elasticity")
    return sim, term, col


def _com(sim, c):
    v = float(sim.cells.ci[c, VOLUME])
    return sim.cells.cf[c, XCM:XCM + 3] / v


def _length(sim, a, b):
    pa, pb = _com(sim, a), _com(sim, b)
    return float(dist_inv(pa[0], pa[1], pa[2], pb[0], pb[1], pb[2], sim.lattice.dims_arr, sim.lattice.periodic_arr))


def _params(links, c, k):
    if links.cfg[0]:
        return float(links.lam[c, k]), float(links.tgt[c, k]), float(links.mxl[c, k])
    return float(links.gl[G_LAM]), float(links.gl[G_TGT]), float(links.gl[G_MAX])


def _quirk_reference(sim, links, tgt, new, old):
    """CompuCell3D's loop (double precision) for a copy between two linked cells: old's entries,
    new's entries with old's entry re-using the previous entry's (lBefore, ΔL).  Returns
    (ΔE, tolerance scale)."""
    field = sim.lattice.field
    before = {c: _length(sim, *c) for c in [(old, n) for n in links.entries(old)] + [(new, n) for n in links.entries(new)]}
    sim.set_pixels([tgt], new)
    after = {c: _length(sim, *c) for c in before}
    sim.set_pixels([tgt], old)
    assert int(field[tgt]) == old
    e, scale = 0.0, 0.0
    lb = dl = 0.0
    for owner, vol in ((old, int(sim.cells.ci[old, VOLUME])), (new, int(sim.cells.ci[new, VOLUME]))):
        for k, n in enumerate(links.entries(owner)):
            if not (owner == new and n == old):
                lb = before[(owner, n)]
                dl = after[(owner, n)] - lb
            lam, l0, mx = _params(links, owner, k)
            if lb < mx:
                t = lam * dl * (2 * (lb - l0) + dl) if vol > 1 else -lam * (lb - l0) ** 2
                e += t
                scale += lam * (2 * abs(lb - l0) + abs(dl) + 1) + abs(e)
    return e, scale


def _check(sim, term, col, n=160, seed=11):
    rs = np.random.RandomState(seed)
    links = term.links
    D = float(max(sim.lattice.dims))
    plain = quirk = 0
    while plain + quirk < n:
        c = random_copy(sim, rs)
        if c is None:
            continue
        src, tgt = c
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old:
            continue
        linked = new != 0 and old != 0 and links.position(old, new) >= 0
        if new != 0 and sim.cells.ci[new, VOLUME] <= 1:
            continue                     # CompuCell3D's V <= 1 test on the gaining cell (pair_links doc)
        if linked and sim.cells.ci[old, VOLUME] <= 1:
            continue                     # (undoing it would need the vanished cell back)
        _, per_term = sim.delta_energy(tgt, new)
        got = float(per_term[col])
        if linked and sim.cells.ci[old, VOLUME] > 1:
            expect, scale = _quirk_reference(sim, links, tgt, new, old)
            tol = 4 * 2.4e-7 * D * scale
            assert got == pytest.approx(expect, abs=tol), ("linked", tgt, new, old)
            quirk += 1
            if rs.rand() < 0.5 and sim.cells.ci[old, VOLUME] > 1:
                sim.set_pixels([tgt], new)
            continue
        scale = 0.0
        for owner in (old, new):
            for k, nb in enumerate(links.entries(owner) if owner else []):
                lam, l0, _ = _params(links, owner, k)
                scale += lam * (2 * abs(_length(sim, owner, nb) - l0) + 2)
        e0 = term.total(sim)
        sim.set_pixels([tgt], new)
        e1 = term.total(sim)
        tol = 4 * (2.4e-7 * D * scale + 2.0 ** -23 * (abs(e0) + abs(e1)))
        assert got == pytest.approx(e1 - e0, abs=tol), ("plain", tgt, new, old)
        plain += 1
        if rs.rand() < 0.5 and (old == 0 or sim.cells.ci[old, VOLUME] > 0):
            sim.set_pixels([tgt], old)   # undo half of them: the state wanders, cells keep their size
    return plain, quirk


def _scan(sim):
    """Arm the tracker (as a sweep does) and make one write: the scan runs after it."""
    term = next(t for t in sim.terms if t.name in ("Elasticity", "ElasticityTracker"))
    term.before_sweep(sim)
    field = sim.lattice.field
    idx = int(np.nonzero(field != 0)[0][0])
    c = int(field[idx])
    other = next(int(field[j]) for j in range(field.size) if field[j] not in (0, c))
    sim.set_pixels([idx], other)
    return term


def _touching_pairs(sim, include):
    dims = sim.lattice.dims
    field = sim.lattice.field
    ci = sim.cells.ci
    pairs = set()
    for idx in range(field.size):
        a = int(field[idx])
        if a == 0 or ci[a, TYPE] not in include:
            continue
        p = np.array([int(v) for v in sim.lattice.coords(idx)])
        for o in offsets(1, dims):
            q = p + o
            for ax in range(3):
                if sim.lattice.periodic_arr[ax]:
                    q[ax] %= dims[ax]
            if np.any(q < 0) or np.any(q >= dims):
                continue
            b = int(field[sim.lattice.index(*q)])
            if b not in (0, a) and ci[b, TYPE] in include:
                pairs.add((min(a, b), max(a, b)))
    return pairs


@pytest.mark.parametrize("geom", range(len(GEOMS)), ids=GEOM_IDS)
def test_delta_matches_total_difference_global(geom):
    sim, term, col = _sim(*GEOMS[geom])
    sim.sweep()                          # the first accepted copy links the touching cells
    assert term.links.cnt.sum() > 10
    plain, quirk = _check(sim, term, col)
    assert plain >= 60 and quirk >= 5, (plain, quirk)


@pytest.mark.parametrize("geom", [0, 2], ids=["2D", "3D"])
def test_delta_matches_total_difference_local(geom):
    sim, term, col = _sim(*GEOMS[geom], local=True)
    sim.sweep()
    rs = np.random.RandomState(2)
    links = term.links
    for c in range(1, links.nb.shape[0]):     # each link its own (symmetric) λ and L0
        for k in range(int(links.cnt[c])):
            n = int(links.nb[c, k])
            if n > c:
                lam, l0 = np.float32(rs.uniform(1, 10)), np.float32(rs.uniform(1, 5))
                links.lam[c, k], links.tgt[c, k] = lam, l0
                j = links.position(n, c)
                links.lam[n, j], links.tgt[n, j] = lam, l0
    plain, quirk = _check(sim, term, col)
    assert plain >= 60 and quirk >= 5, (plain, quirk)


@pytest.mark.parametrize("geom", [0, 3], ids=["2D", "3D-periodic"])
def test_scan_links_touching_included_types_after_the_first_write_of_a_sweep(geom):
    sim, term, _ = _sim(*GEOMS[geom], include=(1, 3))
    assert term.links.cnt.sum() == 0                # initializer writes (before MCS 0) link nothing
    _scan(sim)
    got = {(a, int(b)) for a in range(1, term.links.nb.shape[0]) for b in term.links.entries(a) if a < b}
    assert got == _touching_pairs(sim, (1, 3)) and got
    for a, b in got:                                 # both directions
        assert term.links.position(b, a) >= 0
    # no second scan: a new contact is not linked
    before = {a: term.links.entries(a) for a in range(term.links.nb.shape[0])}
    sim.sweep()
    after = {a: term.links.entries(a) for a in range(term.links.nb.shape[0])}
    assert all(set(after[a]) <= set(before[a]) for a in before)


def test_a_vanishing_cell_leaves_its_neighbours_lists():
    sim, term, _ = _sim(*GEOMS[0])
    _scan(sim)
    links = term.links
    c = max(range(1, links.nb.shape[0]), key=lambda a: int(links.cnt[a]))
    nbs = links.entries(c)
    assert nbs
    sim.set_pixels(np.nonzero(sim.lattice.field == c)[0], 0)
    assert links.entries(c) == []
    assert all(links.position(n, c) < 0 for n in nbs)


def test_facade_reads_and_writes_the_entries_the_energy_uses():
    from steppables.facades import of
    sim, term, col = _sim(*GEOMS[0], local=True)
    _scan(sim)
    f = of(term)
    a = next(c for c in range(1, term.links.nb.shape[0]) if term.links.cnt[c])
    b = term.links.entries(a)[0]
    d = f.findTrackerData(a, b)
    assert d.neighborAddress == b and d.lambdaLength == 0.0 and d.maxLengthElasticity == np.finfo(np.float32).max
    d.lambdaLength, d.targetLength = 2.5, 1.25
    k = term.links.position(a, b)
    assert (term.links.lam[a, k], term.links.tgt[a, k]) == (np.float32(2.5), np.float32(1.25))
    assert [x._neighbor for x in f.data_list(a)] == term.links.entries(a)
    far = next(c for c in sim.cells.alive_ids() if c != a and term.links.position(a, int(c)) < 0)
    f.addNewElasticLink(a, int(far), 4.0, 2.0)
    assert f.findTrackerData(int(far), a).lambdaLength == 4.0
    f.addNewElasticLink(a, int(far), 9.0, 9.0)           # an existing entry keeps its values (std::set)
    assert f.findTrackerData(a, int(far)).targetLength == 2.0
    f.removeElasticityPair(a, int(far))
    assert f.findTrackerData(a, int(far)) is None and f.findTrackerData(int(far), a) is None
    with pytest.raises(ReferenceError):
        d2 = f.findTrackerData(a, b)
        f.removeElasticityPair(a, b)
        d2.lambdaLength
