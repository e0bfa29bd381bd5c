""".cc3d projects, version selection and path resolution."""
from __future__ import annotations

import pytest

from cc3dml import ElementCC3D, ModelErrors, load_model, load_project
from fe_helpers import CONFORMANCE, model_xml

PIF = "1 Body 0 4 0 4 0 0\n"


def make_project(tmp_path, cc3d_body, xml=None, pif=True):
    sim = tmp_path / "Simulation"
    sim.mkdir(exist_ok=True)
    if xml is None:
        xml = model_xml(body='<Steppable Type="PIFInitializer"><PIFName>Simulation/cells.piff</PIFName>'
                             '</Steppable>')
    (sim / "model.xml").write_text(xml)
    (sim / "model.py").write_text("# steering script\n")
    (sim / "steppables.py").write_text("# steppables\n")
    if pif:
        (sim / "cells.piff").write_text(PIF)
    p = tmp_path / "model.cc3d"
    p.write_text(cc3d_body)
    return p


FULL = """<Simulation version="4.6.0">
  <XMLScript Type="XMLScript">Simulation/model.xml</XMLScript>
  <PythonScript Type="PythonScript">Simulation/model.py</PythonScript>
  <Resource Type="Python" Module="steppables" Origin="Generated" Copy="No">Simulation/steppables.py</Resource>
  <PIFFile>Simulation/cells.piff</PIFFile>
</Simulation>"""


def test_load_project(tmp_path):
    p = make_project(tmp_path, FULL)
    proj = load_project(p)
    assert proj.path == str(p) and proj.folder == str(tmp_path) and proj.version == "4.6.0"
    assert proj.xml_script == str(tmp_path / "Simulation" / "model.xml")
    assert proj.python_script == str(tmp_path / "Simulation" / "model.py")
    assert proj.resources == [str(tmp_path / "Simulation" / "steppables.py")]
    (r,) = proj.resource_specs
    assert (r.type, r.module, r.origin, r.copy) == ("Python", "steppables", "Generated", False)
    assert proj.pif_file == str(tmp_path / "Simulation" / "cells.piff")


def test_load_model_from_project_resolves_pif_against_project_folder(tmp_path):
    p = make_project(tmp_path, FULL)
    m = load_model(p)
    assert m.project is not None and m.project.version == "4.6.0"
    assert m.cc3d_version == "4.6.0"
    assert m.source_file == str(tmp_path / "Simulation" / "model.xml")
    assert m.initializers[0].path == str(tmp_path / "Simulation" / "cells.piff")
    assert load_model(p, cc3d_version="4.8.0").cc3d_version == "4.8.0"      # explicit override wins


def test_bare_xml_in_simulation_folder_resolves_pif_against_the_project_folder(tmp_path):
    """A bare Simulation/model.xml of a project: PIFName (written relative to the project folder, as
    CompuCell3D projects do) is not beside the XML, so it is found in the project folder above."""
    p = make_project(tmp_path, FULL)
    m = load_model(tmp_path / "Simulation" / "model.xml")
    assert m.cc3d_version is None and m.project is None
    assert m.initializers[0].path == str(tmp_path / "Simulation" / "cells.piff")
    m = load_model(tmp_path / "Simulation" / "model.xml", base_dir=tmp_path)
    assert m.initializers[0].path == str(tmp_path / "Simulation" / "cells.piff")
    (tmp_path / "Simulation" / "cells.piff").unlink()
    with pytest.raises(ModelErrors) as ei:
        load_model(tmp_path / "Simulation" / "model.xml")
    (msg,) = ei.value.messages()
    assert f"PIF file not found: {tmp_path / 'Simulation' / 'Simulation' / 'cells.piff'}" in msg
    assert f"not at {tmp_path / 'Simulation' / 'cells.piff'} in the project folder" in msg     # both places named
    assert p.exists()


def test_project_without_xml_script(tmp_path):
    p = make_project(tmp_path, """<Simulation version="4.8.0">
      <PythonScript>Simulation/model.py</PythonScript></Simulation>""")
    proj = load_project(p)
    assert proj.xml_script is None and proj.python_script.endswith("model.py")
    with pytest.raises(ModelErrors) as ei:
        load_model(p)
    assert ei.value.messages() == [
        f"{p}: /Simulation: the project has no XMLScript, so the model XML must come from its Python script "
        f"(hint: run the project through the Python API, or pass xml= to load_model)"]
    # the caller (Python API) supplies the XML, built with ElementCC3D
    root = ElementCC3D("CompuCell3D")
    potts = root.ElementCC3D("Potts")
    potts.ElementCC3D("Dimensions", {"x": 20, "y": 20, "z": 1})
    potts.ElementCC3D("Steps", {}, 5)
    ct = root.ElementCC3D("Plugin", {"Name": "CellType"})
    ct.ElementCC3D("CellType", {"TypeId": 0, "TypeName": "Medium"})
    ct.ElementCC3D("CellType", {"TypeId": 1, "TypeName": "Body"})
    s = root.ElementCC3D("Steppable", {"Type": "PIFInitializer"})
    s.ElementCC3D("PIFName", {}, "Simulation/cells.piff")
    m = load_model(p, xml=root)
    assert m.cc3d_version == "4.8.0" and m.potts.steps == 5
    assert m.initializers[0].path == str(tmp_path / "Simulation" / "cells.piff")
    assert m.source_file == proj.python_script          # errors name the script that built the XML


def test_project_errors(tmp_path):
    p = make_project(tmp_path, """<Simulation version="4.8.0">
      <XMLScript>Simulation/missing.xml</XMLScript></Simulation>""")
    with pytest.raises(ModelErrors) as ei:
        load_project(p)
    assert ei.value.messages() == [f"{p}:2: /Simulation/XMLScript: XMLScript not found: "
                                   f"{tmp_path / 'Simulation' / 'missing.xml'}"]
    p.write_text("<Simulation><XMLScript>Simulation/model.xml</XMLScript>")
    with pytest.raises(ModelErrors) as ei:
        load_project(p)
    assert ei.value.messages()[0].startswith(f"{p}:1: malformed XML")
    p.write_text("<CompuCell3D/>")
    with pytest.raises(ModelErrors) as ei:
        load_model(p)
    assert "a .cc3d project must have the root element <Simulation>, found <CompuCell3D>" in str(ei.value)


def test_bad_version(tmp_path):
    p = make_project(tmp_path, FULL)
    with pytest.raises(ModelErrors) as ei:
        load_model(p, cc3d_version="latest")
    assert ei.value.messages() == ["<xml>: cc3d_version 'latest' is not a version number like 4.8.0"]


@pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")
def test_conformance_project():
    proj = load_project(CONFORMANCE / "elongationFlexTest_test_run" / "elongationFlexTest.cc3d")
    assert proj.version == "3.6.1"
    assert proj.xml_script.endswith("Simulation/elongationFlexTest.xml")
    assert proj.resources[0].endswith("Simulation/elongationFlexSteppables.py")
    assert proj.pif_file.endswith("Simulation/elongationFlexTest.piff")
