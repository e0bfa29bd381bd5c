"""Hard cases stay numerically stable.  After each run: no NaN/inf in any tracked array,
every tracked quantity equals recomputation (tests/engine check_tracked_state), every
term's energy is finite, and no cell is lost or duplicated (ids unique per pixel,
alive ⟺ volume > 0)."""
import numpy as np
import pytest

from cpm.cells import TYPE, VOLUME
from cpm.simulation import Simulation
from tests.engine.test_bookkeeping import check_tracked_state
from tests.helpers import contact, fill_random_cells, make_model, surface, volume


def assert_stable(sim):
    cells = sim.cells
    assert np.isfinite(cells.cf).all() and np.isfinite(cells.cp).all()
    check_tracked_state(sim)
    for name, e in sim.energy_terms().items():
        assert np.isfinite(e), name


def run(model, sweeps=15, sampler="boundary", seed=3, n_cells=12, block=4):
    sim = Simulation(model, sampler=sampler, seed=seed)
    fill_random_cells(sim, n_cells=n_cells, seed=seed, block=block)
    assert_stable(sim)
    for _ in range(sweeps):
        sim.sweep()
    assert_stable(sim)
    return sim


@pytest.mark.parametrize("lam", [1e-9, 1e9])
@pytest.mark.parametrize("sampler", ["exact", "boundary"])
def test_extreme_lambdas(lam, sampler):
    run(make_model((24, 24, 1), plugins=[volume("global", target=16, lam=lam), surface("global", lam=lam),
                                         contact()], implicit=["CenterOfMass"]), sampler=sampler)


@pytest.mark.parametrize("T", [1e-9, 1e9])
def test_extreme_temperatures(T):
    sim = run(make_model((24, 24, 1), plugins=[volume("global", target=16, lam=2.0), contact()], temperature=T,
                         implicit=["CenterOfMass"]))
    if T > 1:
        assert sim.stats.accepted > 0.4 * sim.stats.evaluated     # almost everything is accepted


def test_target_volume_far_beyond_the_lattice():
    sim = run(make_model((20, 20, 1), plugins=[volume("global", target=1e12, lam=1.0), contact()],
                         implicit=["CenterOfMass"]), sweeps=30)
    assert sim.cells.ci[sim.cells.alive_ids(), VOLUME].sum() > 12 * 16   # cells grew into the Medium


def test_cells_touching_noflux_edges_and_frozen_walls():
    model = make_model((22, 22, 1), plugins=[volume("global", target=20, lam=1.0), contact()], frozen=(2,),
                       temperature=20.0, implicit=["CenterOfMass"])
    sim = Simulation(model, sampler="boundary", seed=1)
    wall = sim.create_cell(2)
    lat = sim.lattice
    ring = [lat.index(x, y) for x in range(22) for y in range(22) if x in (0, 21) or y in (0, 21)]
    sim.set_pixels(ring, wall)
    for i in range(4):                       # cells pressed against the wall
        c = sim.create_cell(1)
        sim.set_pixels(lat.box_indices(1 + 5 * i, 4 + 5 * i, 1, 4, 0, 0), c)
    before = lat.field[ring].copy()
    for _ in range(40):
        sim.sweep()
    assert np.array_equal(lat.field[ring], before)       # frozen pixels never change
    assert_stable(sim)


def test_more_than_65535_cells():
    model = make_model((300, 300, 1), plugins=[volume("global", target=1, lam=1.0), contact()], temperature=5.0)
    sim = Simulation(model, sampler="boundary", seed=9)
    lat = sim.lattice
    for i in range(0, 300, 1):
        for j in range(0, 300, 3):          # 30 000 three-pixel cells ...
            c = sim.create_cell(1 + (i + j) % 2)
            sim.set_pixels(lat.box_indices(i, i, j, j + 2, 0, 0), c)
    for i in range(0, 300):                 # ... and 45 000 more one-pixel cells overwriting some
        for j in range(1, 300, 2):
            c = sim.create_cell(1)
            sim.set_pixels([lat.index(i, j)], c)
    assert sim.cells.next_id > 70000
    for _ in range(2):
        sim.sweep()
    ids = np.unique(lat.field)
    assert ids.max() > 65535
    V = np.bincount(lat.field, minlength=sim.cells.capacity)
    assert np.array_equal(sim.cells.ci[: sim.cells.next_id, VOLUME][1:], V[1: sim.cells.next_id])
