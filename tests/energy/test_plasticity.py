"""Plasticity and its PlasticityTracker (cpm/energy/plasticity.py): Elasticity's energy over lists
that CompuCell3D 4.8 rebuilds from NeighborTracker after every copy.

* ΔE = E(after) − E(before) over the pre-copy links, in 2D and 3D, NoFlux and periodic, global and
  <Local/> (tests/energy/pair_links_check.py: CompuCell3D's rule where it is not that difference,
  the float32 tolerance, the skipped ill-conditioned attempts).
* After a copy that takes a pixel from a cell, its list is exactly its current touching neighbours
  of included types (from the lattice), each listing it back; entries made by the rebuild have
  λ = L0 = 0; a vanished cell is in no list (CompuCell3D leaves a dangling pointer there).
"""
import numpy as np
import pytest

from cpm.cells import TYPE
from cpm.model.plugins.plasticity import PlasticityParams, PlasticityTrackerParams
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from cpm.trackers.neighbor import neighbor_table
from tests.energy.pair_links_check import check
from tests.helpers import fill_random_cells, make_model, random_copy, volume

GEOMS = [((16, 15, 1), ("NoFlux",) * 3), ((16, 15, 1), ("Periodic", "Periodic", "NoFlux")),
         ((9, 8, 7), ("NoFlux",) * 3), ((9, 8, 7), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-periodic", "3D-NoFlux", "3D-periodic"]


def _sim(dims, bnd, local=False, include=(1, 2), seed=5):
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0),
                                   PluginSpec("PlasticityTracker", PlasticityTrackerParams(include_types=include)),
                                   PluginSpec("Plasticity", PlasticityParams(local=local, lambda_=7.5, target=3.0))],
                       n_types=4, neighbor_order=2, implicit=("VolumeTracker", "CenterOfMass", "NeighborTracker"))
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=14 if dims[2] == 1 else 24, seed=seed, block=3)
    term = next(t for t in sim.terms if t.name == "Plasticity")
    col = [tk.name for tk in sim.term_kernels].index("Plasticity")
    return sim, term, col


@pytest.mark.parametrize("geom", range(len(GEOMS)), ids=GEOM_IDS)
def test_delta_matches_total_difference_global(geom):
    sim, term, col = _sim(*GEOMS[geom])
    sim.sweep()
    plain, quirk, ill = check(sim, term, col)
    assert plain >= 60 and quirk >= 5 and ill <= 40, (plain, quirk, ill)


def test_delta_matches_total_difference_local():
    sim, term, col = _sim(*GEOMS[0], local=True)
    sim.sweep()
    links = term.links
    rs = np.random.RandomState(4)
    for c in range(1, links.nb.shape[0]):
        for k in range(int(links.cnt[c])):
            links.lam[c, k], links.tgt[c, k] = rs.uniform(1, 10), rs.uniform(1, 5)
    plain, quirk, ill = check(sim, term, col, n=60)
    assert plain >= 20 and ill <= 15, (plain, quirk, ill)


@pytest.mark.parametrize("geom", [0, 3], ids=["2D", "3D-periodic"])
def test_a_cell_losing_a_pixel_is_relinked_to_its_touching_neighbours(geom):
    sim, term, _ = _sim(*GEOMS[geom], include=(1, 3))
    sim.sweep()
    links, ci = term.links, sim.cells.ci
    rs = np.random.RandomState(1)
    done = 0
    while done < 25:
        c = random_copy(sim, rs)
        if c is None:
            continue
        src, tgt = c
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old or old == 0 or ci[old, 2] == 0 or ci[old, 3] <= 1:
            continue
        sim.set_pixels([tgt], new)
        touching = sorted(n for n, _ in neighbor_table(sim).get(old, []) if n and ci[n, TYPE] in (1, 3))
        assert links.entries(old) == touching
        assert all(links.position(n, old) >= 0 for n in touching)
        assert all(links.lam[old, k] == 0.0 and links.tgt[old, k] == 0.0 for k in range(int(links.cnt[old])))
        done += 1
    sim.sweeps(2)
    dead = [c for c in range(1, links.nb.shape[0]) if ci[c, 3] == 0]
    assert not any(links.position(a, d) >= 0 for a in range(1, links.nb.shape[0]) for d in dead)
