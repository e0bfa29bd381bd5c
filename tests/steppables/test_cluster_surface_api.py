"""ClusterSurface seen from Python (DerivedProperties/CellGDerivedProperties, clusterSurface demos):
cell.clusterSurface equals the demo's manual count over get_cell_pixel_list and
get_pixel_neighbors_based_on_neighbor_order, setTargetAndLambdaClusterSurface sets every member,
the derived properties follow CellG's formulas, and without the plugin the members exist (0)."""
import numpy as np
import pytest

from cpm.model.plugins.cluster_surface import ClusterSurfaceParams, ClusterSurfaceTrackerParams
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables
from tests.helpers import fill_random_cells, make_model, volume
from tests.steppables.stp_helpers import small_sim


class Probe(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=1)
        self.seen = []

    def start(self):
        for compartments in self.clusters:
            manual = 0.0
            for cell in compartments:
                for ptd in self.get_cell_pixel_list(cell):
                    for nb in self.get_pixel_neighbors_based_on_neighbor_order(pixel=ptd.pixel, neighbor_order=1):
                        n_cell = self.cellField.get(nb.pt)
                        if not n_cell or n_cell.clusterId != cell.clusterId:
                            manual += 1.0
            first = next(iter(compartments))
            self.clusterSurfacePlugin.setTargetAndLambdaClusterSurface(first, 80, 2.0)
            self.seen.append((manual, [(c.clusterSurface, c.targetClusterSurface, c.lambdaClusterSurface,
                                        c.clusterSurfaceTension) for c in compartments]))
        cell = next(iter(self.cell_list))
        cell.lambdaVolume, cell.targetVolume = 2.0, 50.0
        self.pressure = (cell.pressure, cell.volume)


def test_cluster_surface_members_and_plugin_methods():
    model = make_model((16, 15, 1), ("NoFlux",) * 3,
                       [volume(target=12.0, lam=1.0), PluginSpec("ClusterSurfaceTracker", ClusterSurfaceTrackerParams(1)),
                        PluginSpec("ClusterSurface", ClusterSurfaceParams())],
                       n_types=3, neighbor_order=2, implicit=("VolumeTracker", "PixelTracker"))
    sim = Simulation(model, sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=12, seed=3, block=3, clusters=True)
    p = Probe()
    run_steppables(sim, [p], steps=0)
    assert len(p.seen) >= 4
    for manual, members in p.seen:
        for cs, tgt, lam, tension in members:
            assert (cs, tgt, lam) == (manual, 80.0, 2.0)
            assert tension == float(np.float32(2.0 * 2.0 * (manual - 80.0)))
    pressure, V = p.pressure
    assert pressure == float(np.float32(2.0 * 2.0 * (V - 50.0)))


class NoPlugin(SteppableBasePy):
    def start(self):
        cell = next(iter(self.cell_list))
        self.before = (cell.clusterSurface, cell.targetClusterSurface, self.clusterSurfacePlugin)
        cell.targetClusterSurface, cell.lambdaClusterSurface = 1.1, 3.0
        self.after = (cell.targetClusterSurface, cell.lambdaClusterSurface, cell.clusterSurfaceTension)


def test_without_the_plugin_the_members_exist_as_in_compucell3d():
    s = NoPlugin(frequency=1)
    run_steppables(small_sim(n_cells=3), [s], steps=0)
    assert s.before == (0.0, 0.0, None)
    t = float(np.float32(1.1))
    assert s.after == (t, 3.0, float(np.float32(2.0 * 3.0 * (0.0 - t))))
