"""BoundaryMonitor: after any sequence of writes (copies, Python assignments, a cell's death) the
per-site flags equal CompuCell3D's rule recomputed from the lattice alone: 1 where a valid
first-order neighbour holds another cell (cpm/trackers/boundary_monitor.py)."""
import numpy as np
import pytest

from cpm.neighbors import offsets as neighbor_offsets
from tests.energy.com_terms_scene import GEOM_IDS, GEOMS, copies, scene, term


def recomputed(sim) -> np.ndarray:
    """uint8 per flat site, from the lattice by shifted copies of the grid."""
    lat = sim.lattice
    grid = lat.grid.astype(np.int64)
    out = np.zeros(grid.shape, dtype=bool)
    for off in neighbor_offsets(1, lat.dims, lat.periodic_arr):
        shifted = grid
        valid = np.ones(grid.shape, dtype=bool)
        for axis, d in enumerate(int(v) for v in off):
            if d == 0:
                continue
            shifted = np.roll(shifted, -d, axis=axis)       # shifted[i] = grid[i + d]
            if not lat.periodic_arr[axis]:
                n = grid.shape[axis]
                idx = np.arange(n) + d
                mask = ((idx >= 0) & (idx < n)).reshape([-1 if a == axis else 1 for a in range(3)])
                valid &= mask
        out |= valid & (shifted != grid)
    return out.astype(np.uint8).ravel(order="F")


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
def test_flags_equal_the_rule_after_random_copies(geom):
    sim = scene(*geom)
    bm = term(sim, "BoundaryMonitor")
    assert np.array_equal(bm.boundary, recomputed(sim))        # the initializer's writes
    assert bm.boundary.any() and not bm.boundary.all()
    rs = np.random.RandomState(19)
    for i, (tgt, new, old) in enumerate(copies(sim, rs, 300)):
        sim.set_pixels([tgt], new)
        if i % 50 == 0:
            assert np.array_equal(bm.boundary, recomputed(sim)), i
    # a block written at once, and a cell removed entirely (its last pixels to Medium)
    sim.set_pixels(sim.lattice.box_indices(1, 4, 1, 4, 0, 0), int(sim.cells.alive_ids()[0]))
    victim = int(sim.cells.alive_ids()[-1])
    sim.set_pixels(np.nonzero(sim.lattice.field == victim)[0], 0)
    assert np.array_equal(bm.boundary, recomputed(sim))
    # sweeps write through the same path
    sim.sweep()
    assert np.array_equal(bm.boundary, recomputed(sim))


def test_python_access_is_a_live_view():
    from steppables.facades import of
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False)
    arr = of(term(sim, "BoundaryMonitor")).getBoundaryArray()

    class Pt:
        def __init__(self, x, y, z=0):
            self.x, self.y, self.z = x, y, z
    assert arr.get(Pt(5, 5)) == 0                   # all Medium: no boundary
    c = sim.create_cell(1)
    sim.set_pixels([int(sim.lattice.index(5, 5, 0))], c)
    assert arr.get(Pt(5, 5)) == 1 and arr.get(Pt(4, 5)) == 1 and arr.get(Pt(4, 4)) == 0   # first order only
    assert arr[(5, 6, 0)] == 1 and arr.get(Pt(7, 5)) == 0
    with pytest.raises(IndexError):
        arr.get(Pt(20, 0))
