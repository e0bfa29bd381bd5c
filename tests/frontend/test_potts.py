"""<Potts>: values, defaults, CompuCell3D's quirks, and the errors for bad input."""
from __future__ import annotations

import pytest

from fe_helpers import errors, model_xml, one_error, parse


def potts(extra="", dim='x="20" y="20" z="1"'):
    return parse(model_xml(extra, dim=dim)).potts


def test_defaults():
    p = potts()
    assert p.dim == (20, 20, 1) and p.steps == 10
    assert p.temperature == 0.0 and p.neighbor_order == 1 and p.flip2dim_ratio == 1.0
    assert p.boundary == ("NoFlux", "NoFlux", "NoFlux")
    assert p.random_seed is None and p.rng_name is None
    assert (p.offset, p.k_boltzmann, p.acceptance_function) == (0.0, 1.0, "Boltzmann")
    assert p.metropolis_algorithm == "Fast" and p.fluctuation_function == "Min"
    assert not p.test_run and not p.test_output_generate
    assert p.source.line == 2 and p.source.xpath == "/CompuCell3D/Potts"


def test_all_values():
    p = potts("""
    <Temperature>3.5</Temperature><NeighborOrder>2</NeighborOrder><Flip2DimRatio>0.5</Flip2DimRatio>
    <Boundary_x>Periodic</Boundary_x><Boundary_y>NoFlux</Boundary_y><RandomSeed>42</RandomSeed>
    <RandomNumberGenerator Name="Legacy"/><Offset>1.5</Offset><KBoltzman>2</KBoltzman>
    <AcceptanceFunctionName>FirstOrderExpansion</AcceptanceFunctionName>
    <FluctuationAmplitudeFunctionName>ArithmeticAverage</FluctuationAmplitudeFunctionName>
    <MetropolisAlgorithm>Fast</MetropolisAlgorithm><TestOutputGenerate/><TestRun/>
    <DebugOutputFrequency>5</DebugOutputFrequency>""")
    assert p.temperature == 3.5 and p.neighbor_order == 2 and p.flip2dim_ratio == 0.5
    assert p.boundary == ("Periodic", "NoFlux", "NoFlux")
    assert p.random_seed == 42 and p.rng_name == "Legacy"
    assert (p.offset, p.k_boltzmann, p.acceptance_function) == (1.5, 2.0, "FirstOrderExpansion")
    assert p.fluctuation_function == "ArithmeticAverage"
    assert p.test_run and p.test_output_generate and p.debug_output_frequency == 5


def test_boundary_first_occurrence_wins_and_exact_periodic():
    m = parse(model_xml("<Boundary_x>NoFlux</Boundary_x><Boundary_x>Periodic</Boundary_x>"
                        "<Boundary_y>periodic</Boundary_y>"))
    assert m.potts.boundary == ("NoFlux", "NoFlux", "NoFlux")
    assert any("<Boundary_x> is given 2 times; the first one is used, as CompuCell3D does" in w
               for w in m.warnings)
    assert any("Boundary_y 'periodic' is not 'Periodic' (the comparison is case-sensitive)" in w
               for w in m.warnings)


def test_boundary_z_on_2d_lattice_is_an_error():
    msg = one_error(model_xml("<Boundary_z>NoFlux</Boundary_z>"))
    assert msg == ("model.xml:4: /CompuCell3D/Potts/Boundary_z: Boundary_z is given but the lattice "
                   "z-dimension is 1 (hint: remove <Boundary_z> (CompuCell3D rejects it for a flat axis))")
    # fine on a 3D lattice
    assert potts("<Boundary_z>Periodic</Boundary_z>", dim='x="20" y="20" z="5"').boundary[2] == "Periodic"


def test_fluctuation_amplitude():
    # a global FluctuationAmplitude replaces Temperature
    m = parse(model_xml("<Temperature>3</Temperature><FluctuationAmplitude>7</FluctuationAmplitude>"))
    assert m.potts.temperature == 7.0 and m.potts.fluctuation_by_type == {}
    assert any("Temperature is ignored" in w for w in m.warnings)
    # per type: Temperature still sets the global value
    p = potts("""<Temperature>3</Temperature><FluctuationAmplitude>
        <FluctuationAmplitudeParameters CellType="Body" FluctuationAmplitude="5"/></FluctuationAmplitude>""")
    assert p.temperature == 3.0 and p.fluctuation_by_type == {1: 5.0}
    # legacy CellMotility
    p = potts('<CellMotility><MotilityParameters CellType="Wall" Motility="2"/></CellMotility>')
    assert p.fluctuation_by_type == {2: 2.0}
    msg = one_error(model_xml('<FluctuationAmplitude><FluctuationAmplitudeParameters CellType="Bodyy" '
                              'FluctuationAmplitude="5"/></FluctuationAmplitude>'))
    assert "unknown cell type 'Bodyy' (hint: did you mean 'Body'?)" in msg


@pytest.mark.parametrize("dist, dim, order", [
    (1.0, 'x="20" y="20" z="1"', 1),
    (1.75, 'x="20" y="20" z="1"', 2),      # 1, sqrt2
    (2.0, 'x="20" y="20" z="1"', 3),       # + 2
    (2.3, 'x="20" y="20" z="1"', 4),       # + sqrt5
    (1.75, 'x="20" y="20" z="20"', 3),     # 1, sqrt2, sqrt3
    (2.0, 'x="20" y="20" z="20"', 4),
])
def test_flip_neighbor_max_distance_to_order(dist, dim, order):
    p = potts(f"<FlipNeighborMaxDistance>{dist}</FlipNeighborMaxDistance>", dim=dim)
    assert p.neighbor_order == order and p.flip_neighbor_max_distance == dist


def test_neighbor_order_wins_over_flip_distance():
    m = parse(model_xml("<NeighborOrder>1</NeighborOrder><FlipNeighborMaxDistance>3</FlipNeighborMaxDistance>"))
    assert m.potts.neighbor_order == 1
    assert any("FlipNeighborMaxDistance is ignored because NeighborOrder is given" in w for w in m.warnings)


def test_flip_distance_below_one_is_an_error():
    assert "FlipNeighborMaxDistance 0.5 selects no neighbours" in one_error(
        model_xml("<FlipNeighborMaxDistance>0.5</FlipNeighborMaxDistance>"))


def test_numbers_are_read_like_cc3d():
    m = parse(model_xml("<Steps>1000.0</Steps>", dim='x="20.0" y="20" z="1"'))
    assert m.potts.steps == 10            # first <Steps> wins (model_xml already has one)
    m = parse(model_xml("<NeighborOrder>2.7</NeighborOrder><RandomSeed>7abc</RandomSeed>"))
    assert m.potts.neighbor_order == 2 and m.potts.random_seed == 7
    assert any("'2.7' read as 2" in w for w in m.warnings)
    assert any("'7abc' read as 7: trailing text ignored" in w for w in m.warnings)
    xml = ('<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/><Steps>1000.0</Steps></Potts>'
           '</CompuCell3D>')
    m = parse(xml)
    assert m.potts.steps == 1000 and m.warnings == []     # 1000.0 is exactly 1000: no remark


def test_garbage_number_is_an_error_with_hint():
    msg = one_error(model_xml("<Temperature>abc</Temperature>"))
    assert msg == ("model.xml:4: /CompuCell3D/Potts/Temperature: Temperature: 'abc' is not a number "
                   "(hint: write a number, e.g. 2.5)")
    msg = one_error(model_xml("<NeighborOrder>two</NeighborOrder>"))
    assert "NeighborOrder: 'two' is not a non-negative integer (hint: write a non-negative integer" in msg


def test_negative_and_zero_dimensions():
    e = errors(model_xml(dim='x="-5" y="0" z="1"'))
    assert e.messages() == [
        'model.xml:3: /CompuCell3D/Potts/Dimensions: Dimensions x must be a positive integer, got -5 '
        '(hint: use 1 for a flat axis (z="1" for a 2D model))',
        'model.xml:3: /CompuCell3D/Potts/Dimensions: Dimensions y must be a positive integer, got 0 '
        '(hint: use 1 for a flat axis (z="1" for a 2D model))',
    ]


def test_missing_dimensions():
    xml = "<CompuCell3D><Potts><Steps>3</Steps></Potts></CompuCell3D>"
    assert "<Potts> needs <Dimensions x= y= z=/>" in one_error(xml)
    xml = '<CompuCell3D><Potts><Dimensions x="3" y="4"/></Potts></CompuCell3D>'
    assert "<Dimensions> needs the attribute z=" in one_error(xml)
    assert "the model has no <Potts> section" in one_error("<CompuCell3D/>")


def test_impossible_values():
    msgs = errors(model_xml("<Flip2DimRatio>-0.5</Flip2DimRatio><KBoltzman>-1</KBoltzman>"
                            "<NeighborOrder>0</NeighborOrder><Steps>-3</Steps>")).messages()
    text = "\n".join(msgs)
    assert "Flip2DimRatio must be >= 0, got -0.5" in text
    assert "KBoltzman must be > 0, got -1" in text
    assert "NeighborOrder must be >= 1, got 0" in text
    assert len(msgs) == 3           # the second <Steps> is ignored (first wins), with a warning


def test_values_compucell3d_tolerates():
    # Flip2DimRatio 0 (field-only demos) and a negative DebugOutputFrequency (read as unsigned)
    m = parse(model_xml("<Flip2DimRatio>0</Flip2DimRatio><DebugOutputFrequency>-1</DebugOutputFrequency>"))
    assert m.potts.flip2dim_ratio == 0.0 and m.potts.debug_output_frequency == 0
    assert any("Flip2DimRatio 0: no copy attempts" in w for w in m.warnings)
    assert any("DebugOutputFrequency -1: CompuCell3D reads it as unsigned" in w for w in m.warnings)


def test_unknown_potts_child_warns_with_suggestion():
    m = parse(model_xml("<Temprature>3</Temprature>"))
    assert m.potts.temperature == 0.0
    assert m.warnings == ["model.xml:4: /CompuCell3D/Potts/Temprature: unknown element <Temprature> in "
                          "<Potts> is ignored (hint: did you mean 'Temperature'?)"]


def test_metropolis_algorithms():
    e = errors(model_xml("<MetropolisAlgorithm>List</MetropolisAlgorithm>"))
    assert e.only_not_implemented and e.not_implemented == ["MetropolisAlgorithm List"]
    assert "MetropolisAlgorithm List is not implemented yet (only Fast is)" in e.messages()[0]
    msg = one_error(model_xml("<MetropolisAlgorithm>Fsat</MetropolisAlgorithm>"))
    assert "unknown MetropolisAlgorithm 'Fsat' (hint: did you mean 'Fast'?)" in msg


def test_unknown_names_fall_back_like_cc3d_with_warning():
    m = parse(model_xml("<AcceptanceFunctionName>Boltzman</AcceptanceFunctionName>"
                        "<RandomNumberGenerator Name=\"Mersenne\"/>"))
    assert m.potts.acceptance_function == "Boltzmann" and m.potts.rng_name is None
    assert len(m.warnings) == 2


def test_metadata():
    xml = model_xml().replace("<Potts>", "<Metadata><NumberOfProcessors>4</NumberOfProcessors>"
                                         "<DebugOutputFrequency>7</DebugOutputFrequency></Metadata><Potts>")
    m = parse(xml)
    assert m.potts.debug_output_frequency == 7
    assert any("NumberOfProcessors 4" in w for w in m.warnings)
