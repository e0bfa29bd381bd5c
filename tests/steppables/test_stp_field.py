"""``self.cell_field`` reads and writes (slices included) go through the engine's single write
path: after many steppable writes every tracked quantity equals a recomputation (volumes,
surfaces, centre-of-mass sums, inertia sums, boundary set; tests/engine/test_bookkeeping)."""
import numpy as np
import pytest

from steppables import SteppableBasePy, run_steppables
from tests.engine.test_bookkeeping import check_tracked_state
from tests.helpers import contact, surface, volume
from tests.steppables.stp_helpers import small_sim, tracked_plugins
from tests.steppables.test_stp_cells import in_start


def test_reads_medium_none_rounding_and_outside():
    def body(s):
        sim = s._session.sim
        nx, ny, _ = sim.lattice.dims
        s.cell_field[0:nx, 0:ny, 0] = None                        # clear the lattice
        c = s.new_cell(s.T1)
        s.cell_field[3, 4, 0] = c
        assert s.cell_field[3, 4, 0] is c and c.volume == 1
        assert s.cell_field[2.6, 3.5, 0.2] is c                  # floats round (floor(x + 0.5))
        assert s.cell_field[2, 4, 0] is None                     # Medium
        assert s.cell_field[-1, 0, 0] is None and s.cell_field[nx, 0, 0] is None   # outside: Medium
        with pytest.raises(TypeError, match="slices"):
            s.cell_field[0:2, 0, 0]
        with pytest.raises(TypeError):
            s.cell_field[0, 0]
    in_start(body)


def test_slice_writes_cover_compucell3d_ranges():
    def body(s):
        sim = s._session.sim
        nx, ny, _ = sim.lattice.dims
        s.cell_field[:, :, :] = None
        assert len(s.cell_list) == 0                              # every cell lost its last pixel
        a = s.new_cell(s.T1)
        s.cell_field[10:20, 5:15, 0] = a
        assert a.volume == 100
        grid = sim.lattice.grid[:, :, 0]
        assert (grid[10:20, 5:15] == a.id).all() and (grid != 0).sum() == 100
        b = s.new_cell(s.T2)
        s.cell_field[0:nx:5, 0, 0] = b                            # stepped slice
        assert b.volume == len(range(0, nx, 5))
        s.cell_field[nx + 2, 1, 0] = b                            # an integer >= dim wraps (C %)
        assert s.cell_field[2, 1, 0] is b
        v = b.volume
        s.cell_field[-1, 1, 0] = b                                # a negative integer writes nothing (C)
        assert b.volume == v
        s.cell_field[0:1000, 20, 0] = b                           # slices clip to the lattice
        assert (sim.lattice.grid[:, 20, 0] == b.id).all()
        with pytest.raises(TypeError):
            s.cell_field[0, 0, 0] = 5
    in_start(body)


def test_write_order_is_x_outer_z_inner():
    sim = small_sim(dims=(6, 5, 4), n_cells=0)
    seen = []
    orig = sim.set_pixels
    sim.set_pixels = lambda idx, cid: (seen.append(np.array(idx)), orig(idx, cid))

    def body(s):
        s.cell_field[1:3, 0:2, 0:2] = s.new_cell(s.T1)
    in_start(body, sim)
    nx, ny = 6, 5
    want = [x + nx * (y + ny * z) for x in (1, 2) for y in (0, 1) for z in (0, 1)]
    assert seen[-1].tolist() == want


class Scrambler(SteppableBasePy):
    """Random writes every MCS: boxes of existing cells, new cells, Medium; deletions; type and
    parameter changes."""

    def __init__(self, seed):
        SteppableBasePy.__init__(self, frequency=1)
        self.rs = np.random.RandomState(seed)

    def step(self, mcs):
        rs, d = self.rs, self.dim
        cells = list(self.cell_list)
        for _ in range(3):
            x0, y0, z0 = rs.randint(0, d.x), rs.randint(0, d.y), rs.randint(0, d.z)
            w = rs.randint(1, 5)
            zs = slice(z0, z0 + w) if d.z > 1 else 0
            pick = rs.randint(4)
            if pick == 0 or not cells:
                target = self.new_cell(int(rs.randint(1, 3)))
            elif pick == 1:
                target = None
            else:
                target = cells[rs.randint(len(cells))]
                if not target.alive:
                    continue
                # grow the cell from one of its own pixels, so it stays compact (CompuCell3D's
                # periodic centre of mass is only meaningful for cells much smaller than the lattice)
                px = self.get_copy_of_cell_pixels(target, self.TUPLE_FORMAT)
                x0, y0, z0 = px[rs.randint(len(px))]
                w = rs.randint(1, 3)
                zs = slice(z0, z0 + w) if d.z > 1 else 0
            self.cell_field[x0:x0 + w, y0:y0 + w, zs] = target
        cells = [c for c in self.cell_list]
        if cells and mcs % 4 == 1:
            self.delete_cell(cells[rs.randint(len(cells))])
        for c in self.cell_list:
            c.targetVolume = 10 + rs.rand() * 20
            c.lambdaVolume = 1 + rs.rand()
            if rs.rand() < 0.05:
                c.type = int(rs.randint(1, 3))


GEOMS = [((26, 24, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((26, 24, 1), ("Periodic", "Periodic", "NoFlux")),
         ((11, 10, 9), ("Periodic", "NoFlux", "Periodic"))]


@pytest.mark.parametrize("sampler", ["exact", "boundary"])
@pytest.mark.parametrize("geom", GEOMS, ids=["2D-noflux", "2D-periodic", "3D-mixed"])
def test_steppable_writes_keep_every_tracked_quantity_exact(geom, sampler):
    dims, bnd = geom
    sim = small_sim(dims=dims, boundary=bnd, sampler=sampler, n_cells=10, temperature=8.0, **tracked_plugins())
    assert {"surface", "com", "inertia"} <= sim.trackers
    run_steppables(sim, [Scrambler(5)], steps=30)
    assert sim.stats.accepted > 0
    check_tracked_state(sim)
