"""get_xml_element (cc3d-semantics §6.2) and steering at the end of the MCS."""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cc3dml.xmlutils import ElementCC3D
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables
from steppables.xmlsteer import XMLIdLocator

XML = """<CompuCell3D>
  <Metadata><NumberOfProcessors id="nproc">1</NumberOfProcessors></Metadata>
  <Potts id="potts_itself">
    <Dimensions x="30" y="30" z="1"/>
    <Steps id="steps">12</Steps>
    <Temperature id="temp">10.5</Temperature>
    <NeighborOrder id="order">2</NeighborOrder>
  </Potts>
  <Plugin Name="CellType">
    <CellType TypeId="0" TypeName="Medium"/>
    <CellType TypeId="1" TypeName="A" id="typeA"/>
  </Plugin>
  <Plugin Name="Volume">
    <TargetVolume id="volA" Unit="px">25</TargetVolume><LambdaVolume>2.0</LambdaVolume>
  </Plugin>
  <Plugin Name="Contact">
    <Energy Type1="Medium" Type2="Medium">0</Energy>
    <Energy Type1="Medium" Type2="A" id="eMA">12</Energy>
    <Energy Type1="A" Type2="A" id="dup">3</Energy>
    <NeighborOrder id="dup">2</NeighborOrder>
  </Plugin>
  <Steppable Type="UniformInitializer">
    <Region>
      <BoxMin x="5" y="5" z="0"/><BoxMax x="25" y="25" z="1"/>
      <Gap>0</Gap><Width id="width">5</Width><Types>A</Types>
    </Region>
  </Steppable>
</CompuCell3D>"""


def make_sim(xml=XML, seed=3):
    m = parse_xml_string(xml)
    sim = Simulation(m, sampler="boundary", seed=seed)
    sim.initialize()
    return sim


def test_id_index_values_and_scope():
    loc = XMLIdLocator(parse_xml_string(XML).xml_root)
    assert loc.get_xml_element("temp").cdata == "10.5"
    assert float(loc.get_xml_element("temp").cdata) == 10.5
    assert loc.get_xml_element("steps").cdata == "12"
    el = loc.get_xml_element("volA")
    assert (el.cdata, el.Unit) == ("25", "px")                        # strings
    assert loc.get_xml_element("eMA").Type2 == "A"
    assert loc.get_xml_element("typeA").TypeName == "A"
    assert loc.get_xml_element("nproc").cdata == "1"                 # inside Metadata
    assert loc.get_xml_element("width").cdata == "5"                 # deep inside a Steppable
    assert loc.get_xml_element("potts_itself") is None               # ids on module elements: not indexed
    assert loc.get_xml_element("nope") is None
    assert loc.get_xml_element("dup").name == "NeighborOrder"        # duplicates: the last one wins


def test_assignment_rules():
    loc = XMLIdLocator(parse_xml_string(XML).xml_root)
    el = loc.get_xml_element("volA")
    el.Unit = 30.5
    assert el.Unit == "30.5" and el.dirty                            # str(value) into the XML
    with pytest.raises(AttributeError, match="not assignable"):
        el.Brand_new = 1
    t = loc.get_xml_element("temp")
    t.cdata = 3
    assert t.cdata == "3" and t._element.text == "3"
    assert [m.tag for m in loc.dirty_modules()] == ["Plugin", "Potts"]


def test_python_built_xml_is_indexed_too():
    root = ElementCC3D("CompuCell3D")
    p = root.ElementCC3D("Potts")
    p.ElementCC3D("Dimensions", {"x": 10, "y": 10, "z": 1})
    p.ElementCC3D("Temperature", {"id": "T"}, 2.5)
    loc = XMLIdLocator(root.CC3DXMLElement)
    assert loc.get_xml_element("T").cdata == "2.5"


class Steer(SteppableBasePy):
    def __init__(self, log):
        SteppableBasePy.__init__(self, frequency=1)
        self.log = log

    def step(self, mcs):
        sim = self._session.sim
        self.log.append((mcs, float(sim.acc[0]), float(sim.TP[0][0][0]), float(sim.TP[1][0][0, 1])))
        if mcs == 2:
            self.get_xml_element("temp").cdata = 4.25
            self.get_xml_element("volA").cdata = 40
            self.get_xml_element("eMA").cdata = 7
            # not applied until the end of the MCS
            assert float(sim.acc[0]) == 10.5
        if mcs == 4:
            self.get_xml_element("steps").cdata = 8


def test_steering_applies_at_end_of_mcs():
    log = []
    sim = make_sim()
    K = sim.K
    r = run_steppables(sim, [Steer(log)])
    assert log[2] == (2, 10.5, 25.0, 12.0)
    assert log[3] == (3, 4.25, 40.0, 7.0)
    assert r.mcs == 8                                 # Potts Steps steered from 12 to 8
    assert sim.K is K                                 # no new kernel


def test_steering_what_is_not_supported_raises():
    class Bad(SteppableBasePy):
        def step(self, mcs):
            self.get_xml_element("order").cdata = 1

    with pytest.raises(NotImplementedError, match="neighbor_order"):
        run_steppables(make_sim(), [Bad(frequency=1)], steps=3)


def test_get_xml_element_from_steppable():
    seen = {}

    class Read(SteppableBasePy):
        def start(self):
            seen["T"] = float(self.get_xml_element("temp").cdata)
            seen["none"] = self.get_xml_element("missing")

    run_steppables(make_sim(), [Read(frequency=1)], steps=1)
    assert seen == {"T": 10.5, "none": None}
