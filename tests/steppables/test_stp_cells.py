"""Cells seen from steppables: CompuCell3D's attribute names and permissions (§1.1, §7.3),
float32 parameters, views over the engine arrays, the cell lists and type constants."""
import numpy as np
import pytest

from cpm.cells import CLUSTER, CONN_ON, FLUCT, LAMBDA_VEC_X, TARGET_VOLUME, TYPE
from steppables import SteppableBasePy, run_steppables
from steppables.cells import READ_ONLY, WRITABLE
from tests.steppables.stp_helpers import small_sim


class Probe(SteppableBasePy):
    """Runs a test body in start() (cells and handles exist from start on)."""

    def __init__(self, body):
        SteppableBasePy.__init__(self, frequency=1)
        self.body = body

    def start(self):
        self.body(self)


def in_start(body, sim=None, steps=1):
    sim = sim or small_sim()
    run_steppables(sim, [Probe(body)], steps=steps)
    return sim


@pytest.mark.parametrize("attr", READ_ONLY)
def test_read_only_attributes_raise_naming_the_attribute(attr):
    def body(s):
        cell = next(iter(s.cell_list))
        getattr(cell, attr)                               # readable
        with pytest.raises(AttributeError, match=rf"cell\.{attr} is read-only in CompuCell3D"):
            setattr(cell, attr, 1)
    in_start(body)


def test_writable_attributes_go_to_the_engine_arrays_in_float32():
    def body(s):
        cell = next(iter(s.cell_list))
        cid = cell.id
        cell.targetVolume = 0.1
        assert s._session.sim.cells.cp[cid, TARGET_VOLUME] == np.float32(0.1)
        assert cell.targetVolume == float(np.float32(0.1)) != 0.1     # float32 semantics
        cell.lambdaVecX = -1.7
        assert cell.lambdaVecX == float(np.float32(-1.7))
        assert s._session.sim.cells.cp[cid, LAMBDA_VEC_X] == np.float32(-1.7)
        assert cell.fluctAmpl == -1.0                                # unset, as CompuCell3D
        cell.fluctAmpl = 0.1
        assert cell.fluctAmpl == 0.1 and s._session.sim.cells.cf[cid, FLUCT] == 0.1   # a double
        assert cell.connectivityOn is False
        cell.connectivityOn = True
        assert cell.connectivityOn is True and s._session.sim.cells.ci[cid, CONN_ON] == 1
        cell.type = s.T2
        assert s._session.sim.cells.ci[cid, TYPE] == 2 and cell.type == 2
        with pytest.raises(ValueError, match="not a cell type"):
            cell.type = 7
        with pytest.raises(TypeError):
            cell.targetVolume = "big"
        with pytest.raises(TypeError):
            cell.lambdaVolume = "3"                               # no string parsing (SWIG's float)
        cell.targetVolume = 7                                     # ints and NumPy numbers are fine
        cell.targetVolume = np.float64(7.5)
        assert cell.targetVolume == 7.5
        for a in WRITABLE:
            setattr(cell, a, getattr(cell, a))
    in_start(body)


def test_views_reread_the_arrays_after_the_table_grows():
    def body(s):
        first = next(iter(s.cell_list))
        sim = s._session.sim
        cap = sim.cells.capacity
        made = [s.new_cell(s.T1) for _ in range(cap + 5)]
        assert sim.cells.capacity > cap                     # reallocated
        first.targetVolume = 33
        assert sim.cells.cp[first.id, TARGET_VOLUME] == 33
        assert made[-1].volume == 0 and made[-1].type == 1
    in_start(body)


def test_dict_new_attributes_identity_and_fetch():
    def body(s):
        cells = list(s.cell_list)
        c = cells[0]
        c.dict["age"] = 3
        assert s.fetch_cell_by_id(c.id) is c and s.fetch_cell_by_id(c.id).dict == {"age": 3}
        assert s.cell_field[*_a_pixel(s, c)] is c
        with pytest.raises(AttributeError, match="can only be modified"):
            c.dict = {}
        with pytest.raises(AttributeError, match="speed"):
            c.speed = 2                                           # no new attributes: use cell.dict
        assert s.fetch_cell_by_id(10 ** 6) is None and s.fetch_cell_by_id(0) is None
        with pytest.raises(NotImplementedError, match="xCOMPrev"):
            c.xCOMPrev
        assert not hasattr(c, "xCOMPrev")
    in_start(body)


def _a_pixel(s, cell):
    sim = s._session.sim
    idx = int(np.nonzero(sim.lattice.field == cell.id)[0][0])
    return tuple(int(v) for v in sim.lattice.coords(idx))


def test_cell_lists():
    def body(s):
        ids = [c.id for c in s.cell_list]
        assert ids == sorted(ids) and len(s.cell_list) == len(ids) > 0
        by1 = s.cell_list_by_type(s.T1)
        assert [c.id for c in by1] == [c.id for c in s.cell_list if c.type == 1]
        assert len(s.cell_list_by_type()) == len(by1)             # no argument: type 1
        both = s.cell_list_by_type(1, 2)
        assert len(both) == len(ids)
        snap = s.cell_list_by_type(s.T2)
        n = len(snap)
        s.new_cell(s.T2)
        assert len(snap) == n                                     # a snapshot
        assert len(s.cell_list_by_type(s.T2)) == n + 1
        c = next(iter(s.cell_list))
        s.reassign_cluster_id(c, 77)
        assert c.clusterId == 77 and s._session.sim.cells.ci[c.id, CLUSTER] == 77
        assert [x.id for x in s.get_cluster_cells(77)] == [c.id]
    in_start(body)


def test_type_constants_and_cell_type_fetcher():
    def body(s):
        assert (s.MEDIUM, s.T1, s.T2) == (0, 1, 2)
        assert (s.t_Medium, s.t_T1, s.t_T2) == (0, 1, 2)
        assert s.cell_type.T2 == 2
        with pytest.raises(KeyError):
            s.cell_type.NOPE
    in_start(body)


def test_type_name_clash_raises_as_compucell3d():
    class Clash(Probe):
        T1 = "mine"

    with pytest.raises(AttributeError, match="Attribute T1 already exists"):
        run_steppables(small_sim(), [Clash(lambda s: None)], steps=1)


def test_new_cell_delete_cell_and_death():
    def body(s):
        sim = s._session.sim
        c = s.new_cell(s.T1)
        assert c.volume == 0 and s.fetch_cell_by_id(c.id) is c      # alive with no pixels, as CompuCell3D
        s.cell_field[0:3, 0:3, 0] = c
        assert c.volume == 9
        s.delete_cell(c)
        assert c.volume == 0 and not c.alive and s.fetch_cell_by_id(c.id) is None
        with pytest.raises(ValueError, match="destroyed"):
            s.cell_field[0, 0, 0] = c
    in_start(body)
