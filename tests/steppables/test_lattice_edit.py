"""build_wall / destroy_wall / move_cell (CompuCell3D 4.8's PySteppables semantics, steppables/lattice_edit.py):
the wall is one new cell on the lattice's border (2D: the flat axis excluded; 3D: six faces); destroy_wall puts
Medium there and the wall cell disappears; move_cell shifts a cell's pixels, drops those leaving the lattice,
and frees the old ones.  After each, every tracked quantity equals a recomputation from the lattice."""
import numpy as np
import pytest

from cpm.model.spec import PluginSpec
from steppables import SteppableBasePy, run_steppables
from steppables.lattice_edit import wall_mask
from tests.engine.test_bookkeeping import check_tracked_state
from tests.steppables.stp_helpers import small_sim, tracked_plugins


def test_wall_mask_is_the_border_of_the_non_flat_axes():
    m = wall_mask((5, 4, 1)).reshape(1, 4, 5)[0]
    assert m.sum() == 2 * 5 + 2 * 4 - 4 and not m[1:-1, 1:-1].any() and m[0].all() and m[:, 0].all()
    m = wall_mask((1, 4, 3)).reshape(3, 4, 1)[:, :, 0]           # yz plane: x is flat
    assert m.sum() == 2 * 4 + 2 * 3 - 4 and not m[1:-1, 1:-1].any()
    m3 = wall_mask((4, 5, 6)).reshape(6, 5, 4)
    assert m3.sum() == 4 * 5 * 6 - 2 * 3 * 4 and not m3[1:-1, 1:-1, 1:-1].any()


class Edits(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=1)
        self.seen = {}

    def start(self):
        sim = self._session.sim
        field = lambda: sim.lattice.field.reshape(self.dim.z, self.dim.y, self.dim.x)[0].T   # noqa: E731  [x, y]
        before = {c.id for c in self.cell_list}
        self.build_wall(self.T2)
        wall = [c for c in self.cell_list if c.id not in before]
        assert len(wall) == 1 and wall[0].type == self.T2
        w = wall[0]
        assert w.volume == 2 * self.dim.x + 2 * self.dim.y - 4
        assert (field()[0, :] == w.id).all() and (field()[:, -1] == w.id).all()
        check_tracked_state(sim)
        self.destroy_wall()
        assert not w.alive and (field()[0, :] == 0).all() and (field()[-1, :] == 0).all()
        check_tracked_state(sim)

        cell = next(c for c in self.cell_list if c.id in before)
        old = np.argwhere(field() == cell.id)
        for other in list(self.cell_list):                      # an empty lattice but this cell
            if other.id != cell.id:
                self.delete_cell(other)
        com = (cell.xCOM, cell.yCOM)
        self.move_cell(cell, [3, -2, 0])
        assert sorted(map(tuple, np.argwhere(field() == cell.id))) == sorted(map(tuple, old + [3, -2]))
        assert (cell.xCOM, cell.yCOM) == pytest.approx((com[0] + 3, com[1] - 2))
        check_tracked_state(sim)
        # a shift past the edge drops the pixels outside; one past everything destroys the cell
        self.move_cell(cell, [self.dim.x - int(old[:, 0].min()) - 4, 0, 0])
        assert 0 < cell.volume < len(old)
        check_tracked_state(sim)
        self.move_cell(cell, (self.dim.x, 0, 0))
        assert not cell.alive and (field() == 0).all()
        check_tracked_state(sim)
        self.seen["done"] = True


def test_build_destroy_wall_and_move_cell_keep_tracked_state_exact():
    p = tracked_plugins()
    p["plugins"] = p["plugins"] + [PluginSpec("PixelTracker")]
    s = Edits()
    run_steppables(small_sim(dims=(20, 18, 1), n_cells=6, **p), [s], steps=0)
    assert s.seen == {"done": True}


def test_move_cell_needs_the_pixel_tracker_as_in_compucell3d():
    class Move(SteppableBasePy):
        def start(self):
            with pytest.raises(AttributeError, match="PixelTracker"):
                self.move_cell(next(iter(self.cell_list)), [1, 0, 0])
            with pytest.raises(TypeError, match="non existing cell"):
                self.move_cell(None, [1, 0, 0])
            self.ok = True
    s = Move()
    run_steppables(small_sim(), [s], steps=0)
    assert s.ok
