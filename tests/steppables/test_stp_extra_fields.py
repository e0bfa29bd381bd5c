"""Extra visualisation fields (create_scalar_field_py and siblings): CompuCell3D's shapes,
dtypes and cell-level maps; creation from __init__ binds when the run starts."""
import numpy as np
import pytest

from steppables import SteppableBasePy, run_steppables
from steppables.extra_fields import ExtraFieldAdapter
from tests.steppables.stp_helpers import small_sim
from tests.steppables.test_stp_cells import in_start


def test_voxel_fields_are_float32_arrays_of_the_lattice_shape():
    def body(s):
        f = s.create_scalar_field_py("my field")
        assert f.name == "my_field" and isinstance(f, ExtraFieldAdapter)
        a = f.get_ref()
        assert a.shape == (24, 24, 1) and a.dtype == np.float32 and not a.any()
        f[3, 4, 0] = 2.5
        f[:, 0, 0] = 1.0
        assert a[3, 4, 0] == 2.5 and a[:, 0, 0].sum() == 24
        assert np.asarray(f) is a
        assert s.create_scalar_field_py("my field") is f            # the same field again
        v = s.createVectorFieldPy("vel")
        assert v.get_ref().shape == (24, 24, 1, 3)
        v[1, 1, 0] = [1, 2, 3]
        assert list(v[1, 1, 0]) == [1.0, 2.0, 3.0]
        f.clear()
        assert not a.any()
    in_start(body)


def test_shared_numpy_field_precision_and_padding():
    def body(s):
        f = s.create_shared_scalar_numpy_field("pad", precision_type="float64", padding=2)
        assert f.get_ref().shape == (28, 28, 5) and f.get_ref().dtype == np.float64
        with pytest.raises(TypeError, match="padding="):
            s.create_shared_scalar_numpy_field("bad", pads=1)
    in_start(body)


def test_cell_level_fields_map_cells_to_values():
    def body(s):
        cells = list(s.cell_list)
        f = s.create_scalar_field_cell_level_py("vol")
        for c in cells:
            f[c] = c.volume
        assert len(f) == len(cells) and f[cells[0]] == cells[0].volume and cells[1] in f
        with pytest.raises(KeyError, match="Medium"):
            f[None] = 1.0
        vf = s.create_vector_field_cell_level_py("dir")
        vf[cells[0]] = (1, 0, 0)
        assert list(vf[cells[0]]) == [1.0, 0.0, 0.0]
        with pytest.raises(ValueError, match="3 components"):
            vf[cells[1]] = (1, 2)
        # a cell that disappears drops out
        s.delete_cell(cells[0])
        assert cells[0] not in f and len(f) == len(cells) - 1
        f.clear()
        assert len(f) == 0
    in_start(body)


class FromInit(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=1)
        self.f = self.create_scalar_field_py("early")      # before the simulation exists

    def step(self, mcs):
        self.f[0, 0, 0] = mcs + 1


def test_field_created_in_init_binds_when_the_run_starts():
    st = FromInit()
    assert st.f.field_ref is None
    run_steppables(small_sim(), [st], steps=3)
    assert st.f.get_ref().shape == (24, 24, 1) and st.f[0, 0, 0] == 3.0


def test_extra_fields_are_reachable_as_self_field():
    def body(s):
        f = s.create_scalar_field_py("heat")
        c = s.create_scalar_field_cell_level_py("tag")
        assert s.field.heat is f.get_ref()
        s.field.heat[1, 2, 0] = 4.0
        assert f[1, 2, 0] == 4.0
        assert s.field.tag is c.get_ref()
        assert "heat" in dir(s.field)
        with pytest.raises(KeyError, match="nothere"):
            s.field.nothere
        p = s.create_shared_scalar_numpy_field("padded", padding=1)
        assert s.field.padded.shape == (24, 24, 1) and p.get_ref().shape == (26, 26, 3)
    in_start(body)
