"""The boundary sampler's active-pair set (cpm/kernels/pairset.py): in the compact layout (lattices
whose dense layout would pass ``DENSE_LIMIT``) its memory grows with the boundary (plus one int
per site), not with sites x copy offsets; growing it in the middle of a sweep (the kernel pauses,
Python grows the arrays, the kernel resumes) changes nothing in the chain, and the compact and
dense layouts run the same chain.  The tests lower ``DENSE_LIMIT`` to get the compact layout on
small lattices."""
import numpy as np
import pytest

from cpm.kernels import pairset
from cpm.kernels.pairset import PairSet
from cpm.simulation import Simulation
from tests.engine.test_bookkeeping import check_active_pairs
from tests.helpers import contact, fill_random_cells, make_model, volume

PER3 = ("Periodic", "Periodic", "Periodic")


def _cubes_3d(L, n=2, w=4, mcs=3):
    """n^3 cells of w^3 in the middle of an L^3 periodic lattice, 26 copy neighbours, after a few MCS."""
    model = make_model(dims=(L, L, L), boundary=PER3, neighbor_order=3, temperature=10.0,
                       plugins=[volume(target=w ** 3, lam=2.0), contact(neighbor_order=3)])
    sim = Simulation(model, sampler="boundary", seed=3)
    lo = L // 2 - n * w // 2
    for i in range(n):
        for j in range(n):
            for k in range(n):
                c = sim.create_cell(1)
                x, y, z = lo + w * i, lo + w * j, lo + w * k
                sim.set_pixels(sim.lattice.box_indices(x, x + w - 1, y, y + w - 1, z, z + w - 1), c)
    for _ in range(mcs):
        sim.sweep()
    return sim


@pytest.fixture
def compact(monkeypatch):
    monkeypatch.setattr(pairset, "DENSE_LIMIT", 0)


def test_large_lattices_get_the_compact_layout():
    assert not PairSet(120 ** 3, 26).dense and PairSet(1000 * 1000, 8).dense


def test_3d_allocation_is_proportional_to_the_boundary_not_to_the_lattice(compact):
    # the same 8 cells in lattices of 16^3 and 48^3 sites (27x the sites): the former dense
    # layout allocated two index arrays of sites x 26 entries each (27x the bytes)
    small, big = _cubes_3d(16), _cubes_3d(48)
    # one int32 per site says where a site's row is (the size of the cell field); all the rest
    # follows the boundary: both hold about the same one, and capacities double as they grow
    per_site = [sim.lattice.n_sites * 4 for sim in (small, big)]
    assert [sim._bnd.site_row.nbytes for sim in (small, big)] == per_site
    assert not small._bnd.dense and not big._bnd.dense
    b_small, b_big = (sim._bnd.nbytes() - n for sim, n in zip((small, big), per_site))
    assert b_big <= 2 * b_small + 4096, (b_small, b_big)
    dense_big = 2 * big.lattice.n_sites * 26 * 4
    assert big._bnd.nbytes() < dense_big / 20, (big._bnd.nbytes(), dense_big)
    empty = PairSet(big.lattice.n_sites, 26).nbytes() - per_site[1]      # a fresh set's first capacity
    for sim, n in zip((small, big), per_site):
        # what is allocated follows what is in use: one row of 26 + 2 ints per boundary site,
        # one int per active pair; x2 for capacity doubling, x2 for the peak of the run over its end
        ps, nk = sim._bnd, 26
        live, nb = int(ps.count[3]), int(ps.count[0])
        assert live > 0 and nb > 0
        needed = (live * (nk + 2) + nb) * ps.rows.itemsize
        assert ps.nbytes() - n <= 4 * needed + empty, (ps.nbytes(), needed)
    check_active_pairs(small)


def _tighten(ps: PairSet) -> None:
    """Shrink the arrays to exactly what is in use plus room for one write: the next write that
    adds a pair or a row makes the kernel pause for room."""
    nk, c = ps.nk, ps.count
    nb, hw, live = int(c[0]), int(c[1]), int(c[3])
    ps.plist = ps.plist[: nb + 2 * nk].copy()
    rows = np.empty((max(hw, live + nk + 1), nk + 2), dtype=ps.idx_t)
    rows[:hw] = ps.rows[:hw]
    ps.rows = rows


@pytest.mark.parametrize("batched", [False, True], ids=["sweep", "sweeps"])
def test_pausing_for_room_mid_sweep_gives_the_same_chain(batched, monkeypatch):
    def run(tight):
        monkeypatch.setattr(pairset, "DENSE_LIMIT", 0 if tight else pairset.DENSE_LIMIT)
        model = make_model(dims=(40, 36, 1), boundary=("Periodic", "Periodic", "NoFlux"), neighbor_order=2,
                           plugins=[volume(target=16, lam=2.0), contact(neighbor_order=2)], temperature=12.0)
        sim = Simulation(model, sampler="boundary", seed=11)
        fill_random_cells(sim, n_cells=12, seed=2, block=4)
        grown = 0
        for _ in range(6):
            if tight:
                _tighten(sim._bnd)
                before = sim._bnd.plist.shape[0]
            if batched:
                sim.sweeps(3)
                sim.mcs += 1
            else:
                sim.sweep()
            if tight:
                grown += sim._bnd.plist.shape[0] > before
        return sim, grown

    limit = pairset.DENSE_LIMIT
    a, _ = run(False)                          # dense layout, never pauses
    b, grown = run(True)                       # compact layout, shrunk before every call
    monkeypatch.setattr(pairset, "DENSE_LIMIT", limit)
    assert a._bnd.dense and not b._bnd.dense
    assert grown >= 3                          # the tight runs did pause and grow mid-sweep
    assert np.array_equal(a.lattice.field, b.lattice.field)
    assert np.array_equal(a.rng_state, b.rng_state)
    assert (a.stats.accepted, a.stats.evaluated) == (b.stats.accepted, b.stats.evaluated)
    na = int(a._bnd.count[0])
    assert np.array_equal(a._bnd.plist[:na], b._bnd.plist[: int(b._bnd.count[0])])   # same sampling order
    check_active_pairs(b)
