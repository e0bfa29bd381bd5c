"""The effective temperature of an attempt (cc3d-semantics §2.6), as the kernel computes it:
per-cell fluctAmpl >= 0, else the type's FluctuationAmplitude, else the global value; the two
cells combined by Min (Medium ignored), Max (Medium the smallest positive double) or
ArithmeticAverage (a Medium side takes the other side's value).  Checked through the
kernel's own evaluate(), which the sweeps use, and through a CC3DML model."""
import pytest

from cc3dml import parse_xml_string
from cpm.cells import FLUCT
from cpm.simulation import Simulation
from tests.helpers import contact, make_model


def two_cells(by_type, function="Min", temperature=3.0):
    model = make_model((10, 10, 1), plugins=[contact()], temperature=temperature,
                       fluctuation_by_type=by_type, fluctuation_function=function)
    sim = Simulation(model, sampler="exact", seed=1)
    a, b = sim.create_cell(1), sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(2, 4, 2, 4, 0, 0), a)
    sim.set_pixels(sim.lattice.box_indices(5, 7, 2, 4, 0, 0), b)
    return sim, a, b


def T_of(sim, tgt_xyz, new):
    tgt = int(sim.lattice.index(*tgt_xyz))
    old = int(sim.lattice.field[tgt])
    _, T, _ = sim.K.evaluate(tgt, -1, new, old, sim.S, sim.TP, sim.A, sim.term_out)
    return T


@pytest.mark.parametrize("function, cell_cell, medium_onto_cell, cell_onto_medium", [
    ("Min", 5.0, 5.0, 9.0),
    ("Max", 9.0, 5.0, 9.0),
    ("ArithmeticAverage", 7.0, 5.0, 9.0),
])
def test_combination_functions(function, cell_cell, medium_onto_cell, cell_onto_medium):
    sim, a, b = two_cells({1: 5.0, 2: 9.0}, function)
    assert T_of(sim, (4, 3, 0), b) == cell_cell            # b (type 2) copies onto a's pixel (type 1)
    assert T_of(sim, (4, 3, 0), 0) == medium_onto_cell     # Medium onto a
    assert T_of(sim, (8, 3, 0), b) == cell_onto_medium     # b onto a Medium pixel


def test_unlisted_type_takes_the_global_value_and_fluctampl_overrides():
    sim, a, b = two_cells({1: 5.0}, "Min", temperature=3.0)
    assert T_of(sim, (4, 3, 0), b) == 3.0                  # type 2 unlisted: global 3 < 5
    assert T_of(sim, (8, 3, 0), a) == 5.0
    sim.cells.cf[a, FLUCT] = 1.5                            # per-cell amplitude wins over the type
    assert T_of(sim, (4, 3, 0), b) == 1.5
    sim.cells.cf[a, FLUCT] = -1.0                           # unset again
    assert T_of(sim, (4, 3, 0), b) == 3.0


def test_no_table_means_the_global_temperature():
    sim, a, b = two_cells({}, "Max", temperature=4.0)
    assert T_of(sim, (4, 3, 0), b) == 4.0 and T_of(sim, (8, 3, 0), a) == 4.0


def test_cc3dml_fluctuation_amplitude_parameters_reach_the_kernel():
    xml = """<CompuCell3D>
  <Potts><Dimensions x="10" y="10" z="1"/><Steps>1</Steps><Temperature>3</Temperature>
    <FluctuationAmplitude><FluctuationAmplitudeParameters CellType="A" FluctuationAmplitude="6"/>
    </FluctuationAmplitude>
    <FluctuationAmplitudeFunctionName>Max</FluctuationAmplitudeFunctionName></Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>
    <CellType TypeName="B" TypeId="2"/></Plugin>
  <Plugin Name="Contact"><Energy Type1="A" Type2="B">1</Energy><Energy Type1="A" Type2="Medium">1</Energy>
    <Energy Type1="B" Type2="Medium">1</Energy><Energy Type1="A" Type2="A">1</Energy>
    <Energy Type1="B" Type2="B">1</Energy></Plugin>
</CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml), sampler="exact", seed=1)
    a, b = sim.create_cell(1), sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(2, 4, 2, 4, 0, 0), a)
    sim.set_pixels(sim.lattice.box_indices(5, 7, 2, 4, 0, 0), b)
    assert T_of(sim, (4, 3, 0), b) == 6.0                  # Max(6, global 3)
    assert T_of(sim, (8, 3, 0), b) == 3.0                  # B unlisted, Medium the smallest
