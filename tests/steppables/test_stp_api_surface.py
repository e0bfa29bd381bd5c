"""Every public method CompuCell3D's SteppableBasePy has either works here or raises
NotImplementedError naming the feature (never a bare "no attribute"); the small helpers."""
import ast

import numpy as np
import pytest

from steppables import SteppableBasePy, run_steppables
from tests import cc3d_source
from tests.steppables.stp_helpers import small_sim



def _cc3d_steppable_methods():
    src = cc3d_source.read_text("cc3d/core/PySteppables.py")
    for n in ast.parse(src).body:
        if isinstance(n, ast.ClassDef) and n.name == "SteppableBasePy":
            return {m.name for m in n.body if isinstance(m, ast.FunctionDef) and not m.name.startswith("_")}
    pytest.skip("SteppableBasePy not found in CompuCell3D's PySteppables.py")


def test_every_compucell3d_method_exists_or_names_the_feature():
    s = SteppableBasePy()
    bare = []
    for name in sorted(_cc3d_steppable_methods()):
        try:
            getattr(s, name)
        except NotImplementedError:
            pass
        except AttributeError as e:
            if "object has no attribute" in str(e):
                bare.append(name)
        except RuntimeError:
            pass                                    # needs a running simulation
    assert bare == []


def test_helpers():
    class H(SteppableBasePy):
        def start(self):
            c = next(iter(self.cell_list))
            c.dict["age"] = 3
            assert self.fetch_attribute(c, "age") == 3 and self.fetch_attribute(c, "volume") == c.volume
            with pytest.raises(KeyError):
                self.fetch_attribute(c, "nope")
            pt = self.numpy_to_point_3d(np.array([1, 2, 0]))
            assert self.point3d_to_tuple(pt) == (1, 2, 0)
            assert list(self.point_3d_to_numpy(pt)) == [1.0, 2.0, 0.0]
            # 24x24 lattice: the unconditional vector wraps on every axis, whatever the boundaries
            assert list(self.unconditional_invariant_distance_vector([1, 1, 0], [23, 2, 0])) == [-2.0, 1.0, 0.0]
            assert self.parameter_scan_main_output_folder() is None
            assert type(self.sbml).__name__ == "GlobalSBMLFetcher"     # SBML models: tests/steppables/test_sbml_*.py
            with pytest.raises(KeyError, match="The requested field FGF does not exist"):
                self.field.FGF                      # the scene declares no chemical field
            assert self.field.cell_field is self.cell_field
            with pytest.raises(NotImplementedError, match="hexagonal lattices is not supported yet"):
                self.hex2Cartesian(None)
            self.done = True

    h = H()
    run_steppables(small_sim(), [h], steps=1)
    assert h.done
