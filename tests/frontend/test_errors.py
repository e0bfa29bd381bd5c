"""Error reporting: format, collection of all problems, malformed XML, safe parsing."""
from __future__ import annotations

import pytest

from cc3dml import ModelError, ModelErrors, load_model, parse_xml_string
from fe_helpers import errors, model_xml


def test_error_line_format():
    e = ModelError("m.xml", 12, "/CompuCell3D/Potts/Steps", "bad value", "write 10")
    assert str(e) == "m.xml:12: /CompuCell3D/Potts/Steps: bad value (hint: write 10)"
    assert str(ModelError(None, None, "/CompuCell3D", "x")) == "<xml>: /CompuCell3D: x"


def test_all_problems_of_one_file_reported_together():
    xml = model_xml(
        potts="<Boundary_z>NoFlux</Boundary_z><Flip2DimRatio>-1</Flip2DimRatio>",
        body="""
  <Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>-1</LambdaVolume></Plugin>
  <Plugin Name="Contact"><Energy Type1="Bdy" Type2="Medium">1</Energy></Plugin>
  <Plugin Name="Volumee"/>
  <Plugin Name="Polarization23"/>
  <Steppable Type="PIFInitializer"><PIFName>missing.piff</PIFName></Steppable>""")
    e = errors(xml, base_dir="/nonexistent-dir")
    msgs = e.messages()
    assert len(msgs) == 7, msgs
    assert [m.split(":")[1] for m in msgs] == ["4", "4", "11", "12", "13", "14", "15"]   # sorted by line
    assert e.not_implemented == ["Polarization23"] and len(e.real_errors) == 6
    text = str(e)
    assert text.splitlines()[0] == "7 problems in model.xml:"
    assert text.splitlines()[-1] == "  not implemented yet: Polarization23"
    assert "model.xml:15: /CompuCell3D/Steppable[@Type='PIFInitializer']/PIFName: PIF file not found: " \
           "/nonexistent-dir/missing.piff" in text


def test_malformed_xml_file_and_line(tmp_path):
    f = tmp_path / "bad.xml"
    f.write_text("<CompuCell3D>\n  <Potts>\n    <Steps>3</Step>\n  </Potts>\n</CompuCell3D>\n")
    with pytest.raises(ModelErrors) as ei:
        load_model(f)
    msgs = ei.value.messages()
    assert msgs[0].startswith(f"{f}:3: malformed XML: Opening and ending tag mismatch: Steps line 3 and Step")
    assert "(hint: every <Element> needs a matching </Element>" in msgs[0]


def test_malformed_xml_string_without_file():
    with pytest.raises(ModelErrors) as ei:
        parse_xml_string('<CompuCell3D><Plugin Name=Volume/></CompuCell3D>')
    assert ei.value.messages()[0].startswith("<xml>:1: malformed XML: ")


def test_root_must_be_compucell3d():
    e = errors("<Simulation><XMLScript>x.xml</XMLScript></Simulation>")
    assert e.messages() == ["model.xml:1: /Simulation: the root element must be <CompuCell3D>, found "
                            "<Simulation> (hint: this is a .cc3d project file: load it with "
                            "load_model(<file>.cc3d))"]


def test_unknown_root_child():
    e = errors(model_xml(body="<Plugn Name='Volume'/>"))
    assert e.messages() == ["model.xml:10: /CompuCell3D/Plugn: unknown element <Plugn> under <CompuCell3D> "
                            "(CompuCell3D's schema rejects it) (hint: did you mean 'Plugin'?)"]


@pytest.mark.parametrize("target", ["file:///etc/passwd", "SECRET"])
def test_external_entity_is_not_resolved(tmp_path, target):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET-4711")
    url = target if target.startswith("file:") else secret.as_uri()
    head = f'<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY e SYSTEM "{url}">]>\n'
    # in element text: left as an unexpanded reference, reported
    xml = head + ('<CompuCell3D><Potts><Dimensions x="10" y="10" z="1"/><Steps>&e;</Steps></Potts>'
                  '</CompuCell3D>')
    f = tmp_path / "evil.xml"
    f.write_text(xml)
    with pytest.raises(ModelErrors) as ei:
        load_model(f)
    text = str(ei.value) + "\n".join(ei.value.warnings)
    assert "TOPSECRET" not in text and "root:" not in text
    assert f"{f}:3: /CompuCell3D/Potts/Steps: XML entity reference &e; is not expanded" in text
    # in an attribute value: libxml2 refuses the document
    xml = head + ('<CompuCell3D><Potts><Dimensions x="&e;" y="10" z="1"/></Potts></CompuCell3D>')
    f.write_text(xml)
    with pytest.raises(ModelErrors) as ei:
        load_model(f)
    text = str(ei.value)
    assert "TOPSECRET" not in text and "root:" not in text
    assert f"{f}:3: malformed XML: Attribute references external entity 'e'" in text


def test_load_model_missing_file(tmp_path):
    with pytest.raises(ModelErrors) as ei:
        load_model(tmp_path / "nope.xml")
    assert ei.value.messages() == [f"{tmp_path / 'nope.xml'}: file not found: {tmp_path / 'nope.xml'}"]


def test_warnings_travel_with_errors():
    e = errors(model_xml(potts="<Temprature>3</Temprature>", body='<Plugin Name="Volum"/>'))
    assert any("Temprature" in w for w in e.warnings)


def test_allow_not_implemented_returns_partial_spec():
    xml = model_xml(body='<Plugin Name="Volume"/><Plugin Name="Polarization23"><Lambda>10</Lambda></Plugin>')
    m = parse_xml_string(xml, None, "model.xml", allow_not_implemented=True)
    assert m.not_implemented == ["Polarization23"]
    assert [p.name for p in m.plugins] == ["CellType", "Volume"]
    assert any("plugin Polarization23 is a CompuCell3D plugin that is not implemented yet (skipped)" in w
               for w in m.warnings)


def test_model_errors_pickle():
    import pickle
    e = errors(model_xml(body='<Plugin Name="Volum"/><Plugin Name="Polarization23"/>'))
    e2 = pickle.loads(pickle.dumps(e))
    assert e2.messages() == e.messages() and e2.not_implemented == ["Polarization23"] and str(e2) == str(e)
