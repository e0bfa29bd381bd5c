"""Division of compartmental cells (MitosisSteppableClustersBase, steppables/cluster_mitosis.py):
the cluster's pixels are conserved and split by the plane into the parent cluster (same id, the old
compartments) and a child cluster (a new id, one new cell per compartment with its type, in
compartment order); the halves are the plane's sides as CompuCell3D's position flag says; every
tracked quantity equals a recomputation from the lattice afterwards."""
import numpy as np
import pytest

from cpm.cells import CLUSTER
from steppables.mitosis import MitosisSteppableClustersBase
from steppables import run_steppables
from tests.engine.test_bookkeeping import check_tracked_state
from tests.steppables.stp_helpers import small_sim, tracked_plugins


def cluster_scene(dims=(30, 30, 1), boundary=("NoFlux", "NoFlux", "NoFlux"), x0=8):
    """Cluster 5: compartment A (type 1, 8x8) beside B (type 2, 4x8); a lone cell of cluster 9 elsewhere."""
    sim = small_sim(dims=dims, n_cells=0, boundary=boundary, **tracked_plugins())
    nx = dims[0]
    a = sim.create_cell(1, cluster_id=5)
    b = sim.create_cell(2, cluster_id=5)
    lone = sim.create_cell(1, cluster_id=9)
    box = sim.lattice.box_indices
    sim.set_pixels(box(x0 % nx, (x0 + 7) % nx, 10, 17, 0, 0) if x0 + 7 < nx else
                   np.r_[box(x0, nx - 1, 10, 17, 0, 0), box(0, (x0 + 7) % nx, 10, 17, 0, 0)], a)
    sim.set_pixels(box((x0 + 8) % nx, (x0 + 11) % nx, 10, 17, 0, 0), b)
    sim.set_pixels(box(2, 4, 2, 4, 0, 0), lone)
    return sim, (a, b, lone)


class Divide(MitosisSteppableClustersBase):
    def __init__(self, how, flag=1):
        MitosisSteppableClustersBase.__init__(self, frequency=1)
        self.how, self.flag, self.seen = how, flag, {}

    def start(self):
        sim = self._session.sim
        self.set_parent_child_position_flag(self.flag)
        before = {c: set(np.nonzero(sim.lattice.field == c)[0].tolist()) for c in sim.cells.alive_ids()}
        done = self.how(self)
        after = {c: set(np.nonzero(sim.lattice.field == c)[0].tolist()) for c in sim.cells.alive_ids()}
        self.seen = dict(done=done, before=before, after=after,
                         parent=None if self.parent_cell is None else self.parent_cell.id,
                         child=None if self.child_cell is None else self.child_cell.id,
                         clusters={c: int(sim.cells.ci[c, CLUSTER]) for c in sim.cells.alive_ids()},
                         types={c.id: c.type for c in self.cell_list})
        check_tracked_state(sim)


def _check_conserved(seen, comps, lone):
    a, b = comps
    old = seen["before"][a] | seen["before"][b]
    new_cells = sorted(set(seen["after"]) - set(seen["before"]))
    assert len(new_cells) == 2                                   # one child per compartment
    assert seen["clusters"][a] == seen["clusters"][b] == 5
    child_cluster = seen["clusters"][new_cells[0]]
    assert seen["clusters"][new_cells[1]] == child_cluster and child_cluster not in (5, 9)
    assert [seen["types"][c] for c in new_cells] == [1, 2]       # compartment order, types copied
    parent_px = seen["after"][a] | seen["after"][b]
    child_px = seen["after"][new_cells[0]] | seen["after"][new_cells[1]]
    assert parent_px | child_px == old and not parent_px & child_px   # volumes conserved, nothing else touched
    assert seen["after"][lone] == seen["before"][lone]
    assert seen["parent"] in (a, b) and seen["child"] in new_cells
    return parent_px, child_px


@pytest.mark.parametrize("flag", [1, -1])
def test_vector_division_splits_by_the_plane_and_conserves_the_cluster(flag):
    sim, (a, b, lone) = cluster_scene()
    s = Divide(lambda self: self.divide_cluster_orientation_vector_based(5, 1, 0, 0), flag=flag)
    run_steppables(sim, [s], steps=0)
    assert s.seen["done"] is True
    parent_px, child_px = _check_conserved(s.seen, (a, b), lone)
    nx = sim.lattice.dims[0]
    xs = lambda px: {i % nx for i in px}                          # noqa: E731
    com_x = np.mean([i % nx for i in parent_px | child_px])      # the cluster centre: 13.5
    left, right = {x for x in xs(parent_px | child_px) if x - com_x <= 0}, {x for x in xs(parent_px | child_px)
                                                                             if x - com_x > 0}
    # positive flag: the child takes n·p + d <= 0 (the left side), negative: the right side
    assert xs(child_px) == (left if flag > 0 else right) and xs(parent_px) == (right if flag > 0 else left)


def test_axis_and_random_divisions_conserve_the_cluster():
    for how in (lambda self: self.divide_cluster_along_major_axis(5),
                lambda self: self.divide_cluster_along_minor_axis(5),
                lambda self: self.divide_cluster_random_orientation(5)):
        sim, (a, b, lone) = cluster_scene()
        s = Divide(how, flag=0)
        run_steppables(sim, [s], steps=0)
        assert s.seen["done"] is True
        _check_conserved(s.seen, (a, b), lone)


def test_periodic_cluster_across_the_edge_divides_through_its_real_centre():
    sim, (a, b, lone) = cluster_scene(boundary=("Periodic", "Periodic", "NoFlux"), x0=24)   # A wraps x = 29 -> 0
    s = Divide(lambda self: self.divide_cluster_orientation_vector_based(5, 1, 0, 0), flag=1)
    run_steppables(sim, [s], steps=0)
    assert s.seen["done"] is True
    parent_px, child_px = _check_conserved(s.seen, (a, b), lone)
    # unwrapped, the cluster spans x = 24 .. 35; the child (left) half is x = 24 .. 29
    assert {i % 30 for i in child_px} == set(range(24, 30))


def test_a_zero_vector_divides_nothing():
    sim, (a, b, lone) = cluster_scene()
    s = Divide(lambda self: self.divide_cluster_orientation_vector_based(5, 0, 0, 1))   # z is flat: zeroed
    run_steppables(sim, [s], steps=0)
    assert s.seen["done"] is False and s.seen["after"] == s.seen["before"]
