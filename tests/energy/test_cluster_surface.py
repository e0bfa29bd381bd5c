"""ClusterSurface and ClusterSurfaceTracker (cpm/energy/cluster_surface.py).

* The tracker keeps every member of every cluster at the cluster's lattice surface (pixel–neighbour
  pairs leaving the cluster) through random copies, in 2D and 3D, NoFlux and periodic.
* ΔE = E(after) − E(before), E = Σ_clusters λ(s·S − |S_T|)² from the lattice, by cell id (every
  member given the same target and λ, as setTargetAndLambdaClusterSurface does) and global.  All
  double arithmetic on integer surfaces: the tolerance is 1e-9 of the energies' size.
* CompuCell3D's stale value after reassigning a cluster id, and updateClusterSurface.
"""
import numpy as np
import pytest

from cpm.cells import CLUSTER
from cpm.model.plugins.cluster_surface import ClusterSurfaceParams, ClusterSurfaceTrackerParams
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from tests.helpers import fill_random_cells, make_model, random_copy, volume

GEOMS = [((14, 13, 1), ("NoFlux",) * 3), ((14, 13, 1), ("Periodic", "Periodic", "NoFlux")),
         ((7, 8, 6), ("NoFlux",) * 3), ((7, 8, 6), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-periodic", "3D-NoFlux", "3D-periodic"]


def _sim(dims, bnd, params, order=1, seed=3):
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0),
                                   PluginSpec("ClusterSurfaceTracker", ClusterSurfaceTrackerParams(order)),
                                   PluginSpec("ClusterSurface", params)],
                       n_types=3, neighbor_order=2, implicit=("VolumeTracker", "PixelTracker"))
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=12, seed=seed, block=3, clusters=True)
    term = next(t for t in sim.terms if t.name == "ClusterSurface")
    col = [tk.name for tk in sim.term_kernels].index("ClusterSurface")
    rs = np.random.RandomState(seed)
    for cl in np.unique(sim.cells.ci[sim.cells.alive_ids(), CLUSTER]):
        term.set_target_and_lambda(int(term.members(int(cl))[0]), rs.uniform(-30, 30), rs.uniform(0.5, 3))
    return sim, term, col


def _clusters_consistent(sim, term):
    for cl in np.unique(sim.cells.ci[sim.cells.alive_ids(), CLUSTER]):
        expect = term.lattice_surface(int(cl))
        assert all(term.cs[c] == expect for c in term.members(int(cl))), (cl, expect)


def _walk(sim, term, col, n=150, seed=9):
    rs = np.random.RandomState(seed)
    done = 0
    while done < n:
        c = random_copy(sim, rs)
        if c is None:
            continue
        src, tgt = c
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old:
            continue
        e0 = term.total(sim)
        _, per_term = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        e1 = term.total(sim)
        assert per_term[col] == pytest.approx(e1 - e0, abs=1e-9 * max(1.0, abs(e0), abs(e1))), (tgt, new, old)
        done += 1
    _clusters_consistent(sim, term)


@pytest.mark.parametrize("geom", range(len(GEOMS)), ids=GEOM_IDS)
def test_delta_matches_total_difference_by_cell(geom):
    sim, term, col = _sim(*GEOMS[geom], ClusterSurfaceParams(), order=1 + geom % 2)
    _clusters_consistent(sim, term)
    _walk(sim, term, col)


@pytest.mark.parametrize("geom", [0, 2], ids=["2D", "3D"])
def test_delta_matches_total_difference_global(geom):
    sim, term, col = _sim(*GEOMS[geom], ClusterSurfaceParams(global_=True, target=25.0, lambda_=1.5, scale=0.7))
    _walk(sim, term, col)


def test_reassigned_cluster_keeps_stale_surfaces_until_updated():
    sim, term, col = _sim(*GEOMS[0], ClusterSurfaceParams())
    a, b = (int(c) for c in sim.cells.alive_ids()[:2])
    if sim.cells.ci[a, CLUSTER] == sim.cells.ci[b, CLUSTER]:
        b = int(next(c for c in sim.cells.alive_ids() if sim.cells.ci[c, CLUSTER] != sim.cells.ci[a, CLUSTER]))
    before_b = term.cs[b]
    sim.cells.ci[b, CLUSTER] = sim.cells.ci[a, CLUSTER]      # what reassignClusterId changes
    assert term.cs[b] == before_b                              # not recomputed (CompuCell3D)
    term.update_cluster_surface(int(sim.cells.ci[a, CLUSTER]))
    assert term.cs[a] == term.cs[b] == term.lattice_surface(int(sim.cells.ci[a, CLUSTER]))
