"""Elasticity and its ElasticityTracker (cpm/energy/elasticity.py, cpm/energy/pair_links.py).

* ΔE = E(after) − E(before) with E = Σ_pairs λ(L − L0)² from the tracked COMs, in 2D and 3D,
  NoFlux and periodic, global and <Local/> parameters (tests/energy/pair_links_check.py: where
  CompuCell3D's formula is not that difference, its own rule; the float32 tolerance).
* The tracker: the first write once a sweep has begun links exactly the first-order touching pairs
  of included types on the lattice after that write; a cell losing its last pixel leaves its
  neighbours' lists; the Python facade edits and reads the same entries.
"""
import numpy as np
import pytest

from cpm.cells import TYPE
from cpm.model.plugins.elasticity import ElasticityParams, ElasticityTrackerParams
from cpm.model.spec import PluginSpec
from cpm.neighbors import offsets
from cpm.simulation import Simulation
from tests.energy.pair_links_check import check
from tests.helpers import fill_random_cells, make_model, volume

GEOMS = [((16, 15, 1), ("NoFlux",) * 3), ((16, 15, 1), ("Periodic", "Periodic", "NoFlux")),
         ((9, 8, 7), ("NoFlux",) * 3), ((9, 8, 7), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-periodic", "3D-NoFlux", "3D-periodic"]
LAM, L0 = 7.5, 3.0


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


def _check(sim, term, col):
    return check(sim, term, col)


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
    plain, quirk, ill = _check(sim, term, col)
    assert plain >= 60 and quirk >= 5 and ill <= 40, (plain, quirk, ill)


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
    plain, quirk, ill = _check(sim, term, col)
    assert plain >= 60 and quirk >= 5 and ill <= 40, (plain, quirk, ill)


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
