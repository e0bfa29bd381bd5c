"""FocalPointPlasticity link life cycle (cc3d-semantics §4.5.3-4.5.5): formation (ΔE = only the
ActivationEnergy, capacities, candidate order), the junction consumed only by its own copy,
breaking beyond int(MaxDistance) (anchors first, one per cell per copy), links of a dying
cell, bookkeeping after long random runs, and the Python plugin API."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from cpm.model.expr import compile_law, evaluate_law
from cpm.model.spec import ContactParams, PluginSpec
from cpm.energy import focal_point_plasticity as F
from cpm.kernels.expr import evaluate
from cpm.simulation import Simulation
from steppables.facades import of
from tests.energy.test_fpp_support import check_bookkeeping, fpp_model, fpp_plugin, get_plugin, term_of
from tests.helpers import fill_random_cells, volume

NOFLUX = ("NoFlux",) * 3


def two_cells(fpp, dims=(20, 20, 1), gap=1, types=(1, 2), **kw):
    """Cell a on x 3..5, cell b starting gap+1 pixels to its right, both y 3..5."""
    sim = Simulation(fpp_model(dims, NOFLUX, fpp, **kw), sampler="exact", seed=2)
    a, b = sim.create_cell(types[0]), sim.create_cell(types[1])
    sim.set_pixels(sim.lattice.box_indices(3, 5, 3, 5, 0, 0), a)
    x0 = 6 + gap
    sim.set_pixels(sim.lattice.box_indices(x0, x0 + 2, 3, 5, 0, 0), b)
    return sim, a, b


def fpp_column(sim):
    return [i for i, tk in enumerate(sim.term_kernels) if tk.name == "FocalPointPlasticity"][0]


# ------------------------------------------------------------------------------ formation
def test_formation_costs_only_the_activation_energy_and_makes_the_link():
    sim, a, b = two_cells(fpp_plugin(lam=10.0, target=7.0, maxd=20.0, n=1, ea=-50.0))
    plugin = get_plugin(sim)
    sim.mcs = 7
    term_of(sim).before_sweep(sim)
    tgt = int(sim.lattice.index(6, 4))           # Medium between the cells; (7, 4) belongs to b
    dE, per = sim.delta_energy(tgt, a)
    assert per[fpp_column(sim)] == -50.0
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0     # only on acceptance
    sim.set_pixels([tgt], a)
    (link,) = plugin.getLinkInventory().getLinkList()
    assert (link.getObj0(), link.getObj1()) == (a, b)
    assert link.getInitMCS() == 7 and link.getLambdaDistance() == 10.0 and link.getMaxDistance() == 20.0
    (da,) = plugin.getFPPDataVec(a)
    (db,) = plugin.getFPPDataVec(b)
    assert da.neighborAddress == b and not da.isInitiator          # CompuCell3D's inverted naming
    assert db.neighborAddress == a and db.isInitiator
    assert (db.lambdaDistance, db.targetDistance, db.maxDistance, db.activationEnergy, db.maxNumberOfJunctions,
            db.neighborOrder, db.initMCS) == (10.0, 7.0, 20.0, -50.0, 1, 1, 7)
    # capacity n = 1 reached: the next attempt is elastic again
    dE, per = sim.delta_energy(int(sim.lattice.index(6, 5)), a)
    assert per[fpp_column(sim)] != -50.0 and term_of(sim).st[F.S_JKIND] == -1
    check_bookkeeping(sim)


def test_cells_one_medium_pixel_apart_link_but_not_farther():
    for gap, expect in ((1, -50.0), (2, 0.0)):
        sim, a, b = two_cells(fpp_plugin(n=1, ea=-50.0), gap=gap)
        assert sim.delta_energy(int(sim.lattice.index(6, 4)), a)[1][0] == expect


def test_only_the_expanding_cell_initiates_and_medium_never():
    sim, a, b = two_cells(fpp_plugin(n=1, ea=-50.0), gap=0)
    # Medium copying into a's pixel: no formation, and a has no links: 0
    assert sim.delta_energy(int(sim.lattice.index(3, 4)), 0)[1][0] == 0.0
    assert term_of(sim).st[F.S_JKIND] == -1
    # b copying into a's edge pixel (5, 4), whose other neighbours are a's: b initiates with a
    assert sim.delta_energy(int(sim.lattice.index(5, 4)), b)[1][0] == -50.0
    assert term_of(sim).st[F.S_JPART] == a


def test_unlisted_pair_and_zero_capacity_do_not_link():
    fpp = fpp_plugin(n=1)
    del fpp.params.pairs[(1, 2)], fpp.params.pairs[(2, 1)]
    sim, a, b = two_cells(fpp)
    assert sim.delta_energy(int(sim.lattice.index(6, 4)), a)[1][0] == 0.0
    sim, a, b = two_cells(fpp_plugin(n=1, overrides={1: 0}))     # MaxTotalNumberOfLinks A = 0
    assert sim.delta_energy(int(sim.lattice.index(6, 4)), a)[1][0] == 0.0
    assert sim.delta_energy(int(sim.lattice.index(6, 4)), b)[1][0] == -50.0


def test_internal_links_form_within_a_cluster_first():
    fpp = fpp_plugin(n=1, ea=-50.0, internal=True)               # internal Ea = -51
    sim = Simulation(fpp_model((20, 20, 1), NOFLUX, fpp), sampler="exact", seed=2)
    a = sim.create_cell(1, cluster_id=1)
    b = sim.create_cell(2, cluster_id=1)
    c = sim.create_cell(2, cluster_id=2)
    sim.set_pixels(sim.lattice.box_indices(3, 5, 3, 5, 0, 0), a)
    sim.set_pixels(sim.lattice.box_indices(7, 9, 3, 5, 0, 0), b)
    sim.set_pixels(sim.lattice.box_indices(6, 6, 0, 2, 0, 0), c)
    tgt = int(sim.lattice.index(6, 3))          # neighbours: b (7,3) same cluster, c (6,2) other cluster
    assert sim.delta_energy(tgt, a)[1][0] == -51.0
    sim.set_pixels([tgt], a)
    plugin = get_plugin(sim)
    assert plugin.getNumberOfInternalFocalPointPlasticityLinks() == 1
    assert plugin.getInternalLinkInventory().getLinkByCells(b, a) is not None
    # internal capacity used: now the regular pair with c
    tgt2 = int(sim.lattice.index(5, 2))
    assert sim.delta_energy(tgt2, a)[1][0] == -50.0
    sim.set_pixels([tgt2], a)
    assert plugin.getLinkInventory().getLinkByCells(a, c) is not None
    check_bookkeeping(sim)


def test_junction_is_consumed_only_by_its_own_copy():
    sim, a, b = two_cells(fpp_plugin(n=1, ea=-50.0))
    plugin = get_plugin(sim)
    tgt = int(sim.lattice.index(6, 4))
    assert sim.delta_energy(tgt, a)[1][0] == -50.0
    sim.set_pixels([int(sim.lattice.index(6, 3))], a)      # another site: a Python write
    sim.set_pixels([tgt], a)                              # the site, but the decision was reset
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0
    sim.set_pixels([tgt], 0)
    assert sim.delta_energy(tgt, a)[1][0] == -50.0
    sim.set_pixels([tgt], b)                              # same site, another cell: not the decision
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0
    sim.set_pixels([tgt], 0)
    assert sim.delta_energy(tgt, a)[1][0] == -50.0
    sim.set_pixels([tgt], a)
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 1


def test_candidate_order_unshuffled_in_test_modes_shuffled_otherwise():
    def partners(test_run):
        fpp = fpp_plugin(n=1, ea=-50.0)
        sim = Simulation(fpp_model((20, 20, 1), NOFLUX, fpp, test_run=test_run), sampler="exact", seed=2)
        a, b, c = sim.create_cell(1), sim.create_cell(2), sim.create_cell(2)
        sim.set_pixels(sim.lattice.box_indices(3, 5, 3, 5, 0, 0), a)
        sim.set_pixels(sim.lattice.box_indices(7, 9, 3, 5, 0, 0), b)       # (+1, 0) of the target
        sim.set_pixels(sim.lattice.box_indices(5, 7, 0, 2, 0, 0), c)       # (0, -1) of the target
        tgt = int(sim.lattice.index(6, 3))
        seen = []
        for _ in range(60):
            sim.delta_energy(tgt, a)
            seen.append(int(term_of(sim).st[F.S_JPART]))
        return set(seen), b, c
    seen, b, c = partners(True)
    assert seen == {b}                 # offset order (+1,0) (-1,0) (0,+1) (0,-1): b comes first
    seen, b, c = partners(False)
    assert seen == {b, c}


# ------------------------------------------------------------------------------ breaking
def test_break_beyond_truncated_max_distance():
    sim, a, b = two_cells(fpp_plugin(n=0), gap=4)             # COMs (4, 4) and (11, 4)
    plugin = get_plugin(sim)
    plugin.createFocalPointPlasticityLink(a, b, 1.0, 7.0, 7.9)   # int(7.9) = 7
    sim.set_pixels([int(sim.lattice.index(6, 4))], a)            # a's COM x 4.2: d = 6.8, kept
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 1
    sim.set_pixels([int(sim.lattice.index(6, 4))], 0)            # back to d = 7.0: not > 7, kept
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 1
    sim.set_pixels([int(sim.lattice.index(13, 4))], b)           # b's COM x (99 + 13) / 10: d = 7.2 > 7
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0


def test_default_max_distance_zero_from_python_breaks_at_next_copy():
    sim, a, b = two_cells(fpp_plugin(n=0))
    plugin = get_plugin(sim)
    plugin.createFocalPointPlasticityLink(a, b, 1.0)                  # maxDistance 0 (CompuCell3D's default)
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 1
    sim.set_pixels([int(sim.lattice.index(3, 6))], a)
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0


def test_one_break_per_cell_per_copy_anchors_first_internal_independent():
    fpp = fpp_plugin(n=0, internal=True)
    sim = Simulation(fpp_model((30, 20, 1), NOFLUX, fpp), sampler="exact", seed=2)
    x = sim.create_cell(1, cluster_id=1)
    i1 = sim.create_cell(2, cluster_id=1)
    r1, r2 = sim.create_cell(2, cluster_id=2), sim.create_cell(2, cluster_id=3)
    for c, x0 in ((x, 10), (i1, 2), (r1, 20), (r2, 25)):
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + 2, 3, 5, 0, 0), c)
    plugin = get_plugin(sim)
    plugin.createFocalPointPlasticityLink(x, r1, 1.0, 1.0, 2.0)
    plugin.createFocalPointPlasticityLink(x, r2, 1.0, 1.0, 2.0)
    plugin.createInternalFocalPointPlasticityLink(x, i1, 1.0, 1.0, 2.0)
    plugin.createAnchor(x, 1.0, 1.0, 2.0, 0.0, 19.0, 0.0)
    counts = lambda: (plugin.getNumberOfFocalPointPlasticityLinks(x),
                      plugin.getNumberOfInternalFocalPointPlasticityLinks(x), plugin.getNumberOfAnchors(x))
    assert counts() == (2, 1, 1)
    # anchor first (then no regular link is checked), the internal one independently
    sim.set_pixels([int(sim.lattice.index(11, 6))], x)
    assert counts() == (2, 0, 0)
    sim.set_pixels([int(sim.lattice.index(12, 6))], x)
    assert counts() == (1, 0, 0)
    sim.set_pixels([int(sim.lattice.index(10, 6))], x)
    assert counts() == (0, 0, 0)
    check_bookkeeping(sim, formed_by_kernel_only=False)


def test_a_cell_that_loses_its_last_pixel_takes_its_links():
    fpp = fpp_plugin(n=0, internal=True)
    sim = Simulation(fpp_model((20, 20, 1), NOFLUX, fpp), sampler="exact", seed=2)
    a = sim.create_cell(1, cluster_id=1)
    b = sim.create_cell(2, cluster_id=1)
    c = sim.create_cell(2, cluster_id=2)
    for cell, x0 in ((a, 2), (b, 8), (c, 14)):
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + 2, 3, 5, 0, 0), cell)
    plugin = get_plugin(sim)
    plugin.createInternalFocalPointPlasticityLink(a, b, 1.0, 1.0, 1e5)
    plugin.createFocalPointPlasticityLink(c, a, 1.0, 1.0, 1e5)
    plugin.createFocalPointPlasticityLink(b, c, 1.0, 1.0, 1e5)
    plugin.createAnchor(a, 1.0, 1.0, 1e5, 1.0, 1.0, 0.0)
    pix = sim.lattice.box_indices(2, 4, 3, 5, 0, 0)
    sim.set_pixels(pix[:-1], 0)
    assert plugin.getNumberOfFocalPointPlasticityLinks(a) == 1 and plugin.getNumberOfAnchors(a) == 1
    sim.set_pixels(pix[-1:], 0)                      # volume 0: the cell dies with its links
    assert not sim.cells.is_alive(a)
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 1           # b-c stays
    assert plugin.getNumberOfInternalFocalPointPlasticityLinks() == 0 and plugin.getNumberOfAnchors() == 0
    assert plugin.getNumberOfFocalPointPlasticityLinks(c) == 1
    check_bookkeeping(sim, formed_by_kernel_only=False)


# ------------------------------------------------------------------------------ long runs
def adhesive_contact(n_types=3, medium=8.0, cells=4.0):
    e = {(a, b): 0.0 if a == b == 0 else (medium if 0 in (a, b) else cells)
         for a in range(n_types) for b in range(n_types)}
    return PluginSpec("Contact", ContactParams(energies=e, neighbor_order=2))


@pytest.mark.parametrize("sampler", ["exact", "boundary"])
@pytest.mark.parametrize("dims, bnd", [((40, 36, 1), NOFLUX), ((40, 36, 1), ("Periodic", "Periodic", "NoFlux")),
                                       ((16, 15, 14), ("Periodic", "NoFlux", "Periodic"))])
def test_links_stay_consistent_over_long_random_runs(sampler, dims, bnd):
    """Links form (n = 2 per pair), break (MaxDistance 5.5) and die with their cells; after every
    sweep the table equals its recomputation (check_bookkeeping)."""
    fpp = fpp_plugin(n=2, ea=-15.0, maxd=5.5, internal=True, lam=2.0, target=3.0)
    model = fpp_model(dims, bnd, fpp, extra=[volume("global", target=9 if dims[2] == 1 else 27, lam=2.0),
                                             adhesive_contact()], neighbor_order=2, temperature=10.0)
    sim = Simulation(model, sampler=sampler, seed=9)
    fill_random_cells(sim, n_cells=40 if dims[2] == 1 else 30, seed=3, block=3, clusters=True)
    term = term_of(sim)
    cells0 = len(sim.cells.alive_ids())
    for mcs in range(25):
        sim.mcs = mcs
        sim.sweep()
        check_bookkeeping(sim)
    created = int(term.st[F.S_SERIAL])
    live = int(term.st[F.S_LIVE])
    assert created > 30 and 10 < live < created - 5                 # links formed, and broke or died
    assert sorted(set(term.li[term.live_links(), F.L_MCS].tolist()))[-1] > 10     # initMCS = the sweep's MCS
    if dims[2] == 1:
        assert len(sim.cells.alive_ids()) < cells0                   # some cells died, their links with them
    assert sim.energy_terms()["FocalPointPlasticity"] >= 0.0


# ------------------------------------------------------------------------------ the Python API
def test_python_api_links_anchors_inventories():
    sim, a, b = two_cells(fpp_plugin(n=2, lam=4.0, target=2.0, ea=-7.0), gap=3, types=(1, 1))
    c = sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(3, 5, 12, 14, 0, 0), c)
    plugin = get_plugin(sim)
    A = SimpleNamespace(id=a)                                   # objects with .id work as cells
    link = plugin.createFocalPointPlasticityLink(A, b, 3.0, 5.0, 50.0)
    assert plugin.createFocalPointPlasticityLink(b, a, 1.0, 1.0, 1.0) is None     # existing pair: no-op
    assert link.getLambdaDistance() == 3.0 and link.getMaxNumberOfJunctions() == 2
    assert link.getActivationEnergy() == -7.0 and link.getType() == "REGULAR"
    assert plugin.getPlasticityParametersTargetDistance(b, A) == 5.0
    plugin.setFocalPointPlasticityParameters(b, a, 6.0, 0.0, 0.0)
    assert (link.getLambdaDistance(), link.getTargetDistance(), link.getMaxDistance()) == (6.0, 5.0, 50.0)
    plugin.setFocalPointPlasticityParameters(a, b, 1.5, 2.5, 9.25)
    assert (link.getLambdaDistance(), link.getTargetDistance(), link.getMaxDistance()) == (1.5, 2.5, 9.25)
    plugin.setFocalPointPlasticityParameters(a, c, 99.0)                     # no link: nothing
    assert plugin.getPlasticityParametersLambdaDistance(a, c) == 0.0
    link.setLambdaDistance(0.1)
    assert link.getLambdaDistance() == float(np.float32(0.1))                 # stored as float32
    assert link.length == pytest.approx(6.0) and link.tension == pytest.approx(0.1 * (6.0 - 2.5), rel=1e-6)
    inv = plugin.getLinkInventory()
    assert inv.getLinkInventorySize() == 1 and inv.getLinkedCells(b) == [a]
    assert inv.getNumberOfJunctionsByType(a, 1) == 1 and inv.getNumberOfJunctionsByType(a, 2) == 0
    assert len(inv.getCellLinkInventory(a)) == 1 and inv.getLinkByCells(b, a) == link
    plugin.createFocalPointPlasticityLink(c, a, 1.0, 1.0, 100.0)
    assert inv.getLinkedCells(a) == [b, c]
    # anchors: ids per cell 0, 1, ...
    assert plugin.createAnchor(a, 2.0, 3.0, 40.0, 1.0, 2.0, 0.0) == 0
    assert plugin.createAnchor(a, 2.0) == 1
    (d0, d1) = plugin.getAnchorFPPDataVec(a)
    assert d0.anchor and d0.anchorId == 0 and d0.anchorPoint == [1.0, 2.0, 0.0] and d0.maxDistance == 40.0
    assert d1.anchorId == 1 and d1.maxDistance == 100000.0 and d1.neighborAddress is None
    plugin.setAnchorParameters(a, 0, 5.0, x=7.0)                             # maxDistance default 100000
    anc = plugin.getAnchorInventory().getAnchor(a, 0)
    assert anc.getAnchorPoint() == [7.0, 2.0, 0.0] and anc.getMaxDistance() == 100000.0
    assert anc.getLambdaDistance() == 5.0 and anc.getTargetDistance() == 3.0 and anc.isAnchor()
    plugin.deleteAnchor(a, 0)
    assert not anc.valid and plugin.getNumberOfAnchors(a) == 1
    with pytest.raises(ReferenceError):
        anc.getLambdaDistance()
    assert plugin.createAnchor(a, 1.0) == 2
    plugin.deleteFocalPointPlasticityLink(b, a)
    assert not link.valid and plugin.getNumberOfFocalPointPlasticityLinks() == 1
    with pytest.raises(ValueError):
        plugin.createFocalPointPlasticityLink(a, 999, 1.0)
    with pytest.raises(ValueError):
        plugin.createFocalPointPlasticityLink(a, a, 1.0)
    plugin.getLinkInventory().removeCellLinks(c)
    assert plugin.getNumberOfFocalPointPlasticityLinks() == 0
    # a resolver turns ids into the steppables layer's cell objects
    plugin.set_cell_resolver(lambda cid: ("cell", cid))
    plugin.createFocalPointPlasticityLink(a, b, 1.0, 1.0, 100.0)
    assert plugin.getFPPDataVec(b)[0].neighborAddress == ("cell", a)
    check_bookkeeping(sim, formed_by_kernel_only=False)
    assert get_plugin(sim) is of(sim.terms[0])                 # one facade per term


def test_tables_grow_for_python_links_and_new_cells():
    fpp = fpp_plugin(n=1, ea=-50.0)
    sim = Simulation(fpp_model((60, 60, 1), NOFLUX, fpp), sampler="exact", seed=2)
    term = term_of(sim)
    cap0, ccap0 = term.li.shape[0], term.head.shape[0]
    ids = []
    for i in range(150):                                       # beyond the initial cell table (64)
        c = sim.create_cell(1 + i % 2)
        sim.set_pixels(sim.lattice.box_indices((i % 15) * 4, (i % 15) * 4 + 1, (i // 15) * 6, (i // 15) * 6 + 1, 0, 0), c)
        ids.append(c)
    plugin = get_plugin(sim)
    for i in range(len(ids)):
        for j in range(i + 1, min(i + 9, len(ids))):
            plugin.createFocalPointPlasticityLink(ids[i], ids[j], 0.01, 5.0, 1e5)
    assert term.head.shape[0] > ccap0 and term.li.shape[0] > cap0
    assert plugin.getNumberOfFocalPointPlasticityLinks() == sum(min(8, len(ids) - 1 - i) for i in range(len(ids)))
    assert sim.TP[0] is term.P
    for mcs in range(3):
        sim.mcs = mcs
        sim.sweep()
    check_bookkeeping(sim, formed_by_kernel_only=False)


def test_compiled_custom_law_matches_reference():
    rs = np.random.RandomState(0)
    for expr in ("Lambda*(Length-TargetLength)^2", "Lambda*abs(Length-TargetLength)^1.5 + 2*sin(Length)",
                 "min(Lambda, Length)*max(1, TargetLength)/avg(1, Length) - sum(1, 2) + sqrt(Length)*exp(-1)",
                 "(Length > TargetLength)*Lambda*(Length-TargetLength)^2 + atan2(Length, 2) + log2(8)+_pi"):
        prog, consts, depth = compile_law(expr, {"k": 2.0})
        code = np.array(prog, dtype=np.int64).reshape(-1, 2)
        cst = np.array(consts + [0.0])
        stack = np.zeros(depth + 1)
        for _ in range(20):
            lam, L, T = (np.float32(v) for v in rs.uniform(0.1, 20, 3))
            got = evaluate(code, cst, stack, stack, np.float64(lam), np.float64(L), np.float64(T))
            assert got == pytest.approx(evaluate_law(prog, consts, float(lam), float(L), float(T)), rel=1e-13)
