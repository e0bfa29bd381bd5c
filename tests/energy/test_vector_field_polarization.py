"""VectorFieldPolarization: ΔE = −Σ_c |λ f(⌊COM_c⌉)·d_c| over the old and the new cell
(cpm/energy/vector_field_polarization.py).

No total energy exists (−|·| of each step: a cycle of copies sums to a negative ΔE), so ΔE is
compared with a recomputation: the centroid step d_c from the cell's pixels (unwrapped by
minimum image on periodic axes) and the field at the tracked COM rounded half away from zero,
on 2D and 3D lattices, NoFlux and periodic (agreement to rounding: CompuCell3D's shifted sums
against plain means)."""
import math

import numpy as np
import pytest

from cc3dml.plugins.vector_field_polarization import VectorFieldPolarizationParams
from cpm.cells import VOLUME
from tests.energy.com_terms_scene import GEOM_IDS, GEOMS, column, copies, scene, term, unwrapped


def _cround(v):
    return int(math.floor(v + 0.5)) if v >= 0 else int(math.ceil(v - 0.5))


def reference(sim, vfp, tgt, new, old):
    e = 0.0
    dims = sim.lattice.dims
    for c, gain in ((old, False), (new, True)):
        if c == 0:
            continue
        com = sim.com(c)
        i, j, k = (_cround(v) % int(n) for v, n in zip(com, dims))
        f = vfp.field[i, j, k].astype(np.float64)
        if not gain and sim.cells.ci[c, VOLUME] <= 1:
            d = np.zeros(3)                  # CompuCell3D: a one-pixel cell keeps its COM
        else:
            before = unwrapped(sim, c)
            after = unwrapped(sim, c, gain=tgt) if gain else unwrapped(sim, c, lose=tgt)
            d = after.mean(axis=0) - before.mean(axis=0)
        e += -abs(vfp.lam[0] * float(f @ d))
    return e


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
def test_delta_is_minus_the_field_along_the_centroid_step(geom):
    sim = scene(*geom)
    vfp, col = term(sim, "VectorFieldPolarization"), column(sim, "VectorFieldPolarization")
    rs = np.random.RandomState(13)
    nonzero = 0
    for tgt, new, old in copies(sim, rs, 200):
        _, per = sim.delta_energy(tgt, new)
        exp = reference(sim, vfp, tgt, new, old)
        assert per[col] == pytest.approx(exp, rel=1e-9, abs=1e-12), (tgt, new, old)
        assert per[col] <= 0.0
        nonzero += exp != 0
        if rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert nonzero > 100


def test_hand_computed_and_the_initial_fields():
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False,
                vfp=VectorFieldPolarizationParams(polarization_lambda=2.0, field_name="Fibers"))
    vfp, col = term(sim, "VectorFieldPolarization"), column(sim, "VectorFieldPolarization")
    # CompuCell3D's extraInit: the field is (x, y, 0), the int field x·y; both are shared fields
    assert vfp.field[7, 3, 0].tolist() == [7.0, 3.0, 0.0] and vfp.field.dtype == np.float32
    assert sim.shared_fields["Fibers"] is vfp.field and sim.shared_fields["intNpyFieldCpp"][7, 3, 0] == 21
    c = sim.create_cell(1)
    sim.set_pixels(sim.lattice.box_indices(4, 6, 4, 6, 0, 0), c)      # COM (5, 5)
    vfp.field[5, 5, 0] = (1.0, 2.0, 0.0)
    # gaining (7, 5): COM -> ((45 + 7)/10, 5) = (5.2, 5): d = (0.2, 0) -> −|2·(1·0.2)| = −0.4
    _, per = sim.delta_energy(int(sim.lattice.index(7, 5, 0)), c)
    assert per[col] == pytest.approx(-0.4, rel=1e-12)
    # losing (6, 6) to Medium: COM -> (4.875, 4.875): d = (−0.125, −0.125) -> −|2·(−0.375)| = −0.75
    _, per = sim.delta_energy(int(sim.lattice.index(6, 6, 0)), 0)
    assert per[col] == pytest.approx(-0.75, rel=1e-12)
    # a write from Python acts at once (the kernel reads the same array)
    sim.shared_fields["Fibers"][5, 5, 0] = (0.0, 0.0, 0.0)
    _, per = sim.delta_energy(int(sim.lattice.index(6, 6, 0)), 0)
    assert per[col] == 0.0


def test_parse_field_name_and_the_required_lambda(tmp_path):
    from cc3dml.parse import load_model
    from cpm.model.errors import ModelErrors
    xml = tmp_path / "m.xml"

    def write(body):
        xml.write_text('<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/></Potts><Plugin Name="CellType">'
                       '<CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>'
                       f'<Plugin Name="CenterOfMass"/><Plugin Name="VectorFieldPolarization">{body}</Plugin>'
                       '</CompuCell3D>')
    write('<PolarizationLambda>2.5</PolarizationLambda>')
    p = load_model(str(xml)).plugin("VectorFieldPolarization").params
    assert (p.polarization_lambda, p.field_name) == (2.5, "VectorFieldCpp")
    write('<Field Name="Fibers"/>')
    with pytest.raises(ModelErrors, match="PolarizationLambda"):
        load_model(str(xml))


def test_refused_without_center_of_mass():
    from cpm.model.spec import PluginSpec
    from cpm.simulation import Simulation
    from tests.helpers import make_model
    model = make_model((10, 10, 1), plugins=[PluginSpec("VectorFieldPolarization",
                                                        VectorFieldPolarizationParams(polarization_lambda=1.0))])
    with pytest.raises(NotImplementedError, match="CenterOfMass"):
        Simulation(model, sampler="boundary", seed=1)
