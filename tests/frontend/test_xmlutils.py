"""ElementCC3D (Python-built CC3DML) and parse_element."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from cc3dml import ElementCC3D, ModelErrors, parse_element


def build():
    root = ElementCC3D("CompuCell3D", {"Revision": 2, "Version": "4.8.0"})
    potts = root.ElementCC3D("Potts")
    potts.ElementCC3D("Dimensions", {"x": 200, "y": 100, "z": 1})
    potts.ElementCC3D("Steps", {}, 10000)
    potts.ElementCC3D("Temperature", {}, 3.0)
    potts.ElementCC3D("NeighborOrder", {}, 1)
    potts.ElementCC3D("Boundary_x", {}, "NoFlux")
    ct = root.ElementCC3D("Plugin", {"Name": "CellType"})
    ct.ElementCC3D("CellType", {"TypeId": "0", "TypeName": "Medium"})
    ct.ElementCC3D("CellType", {"Freeze": "", "TypeId": "1", "TypeName": "Wall"})
    ct.ElementCC3D("CellType", {"TypeId": 2, "TypeName": "Protocell"})
    root.ElementCC3D("Plugin", {"Name": "Volume"})
    return root


def test_str_conversion_and_child_return():
    root = build()
    potts = root.CC3DXMLElement.find("Potts")
    assert potts.find("Temperature").text == "3.0"
    assert potts.find("Dimensions").attrib == {"x": "200", "y": "100", "z": "1"}
    assert root.CC3DXMLElement.get("Revision") == "2"
    child = root.ElementCC3D("Plugin", {"Name": "Contact", "Flag": True})
    assert isinstance(child, ElementCC3D) and child.name == "Plugin" and child.attributes["Flag"] == "True"
    assert child.CC3DXMLElement.getparent() is root.CC3DXMLElement


def test_parse_element_accepts_elementcc3d_and_lxml():
    root = build()
    for obj in (root, root.CC3DXMLElement):
        m = parse_element(obj)
        assert m.potts.dim == (200, 100, 1) and m.potts.temperature == 3.0 and m.potts.steps == 10000
        assert [(t.id, t.name, t.frozen) for t in m.cell_types] == [
            (0, "Medium", False), (1, "Wall", True), (2, "Protocell", False)]
        assert m.plugin("Volume").params.mode == "by_cell"
        assert m.source_file is None and m.xml_root is root.CC3DXMLElement
    # errors from Python-built XML carry the element path (no line numbers)
    root.ElementCC3D("Plugin", {"Name": "Contactt"})
    try:
        parse_element(root)
    except ModelErrors as e:
        assert e.messages() == ["<xml>: /CompuCell3D/Plugin[@Name='Contactt']: unknown plugin 'Contactt' "
                                "(hint: did you mean 'Contact'?)"]
    else:
        raise AssertionError("expected ModelErrors")


def test_comments_and_serialisation():
    root = build()
    root.addComment("contact energies follow")
    c = root.ElementCC3D("Plugin", {"Name": "Contact"})
    c.ElementCC3D("Energy", {"Type1": "Medium", "Type2": "Wall"}, 0)
    c.commentOutElement()
    text = root.getCC3DXMLElementString()
    assert "<!-- contact energies follow -->" in text
    assert '<!-- <Plugin Name="Contact"><Energy Type1="Medium" Type2="Wall">0</Energy></Plugin> -->' in text
    m = parse_element(root)
    assert m.plugin("Contact") is None               # commented out: not parsed
    # a detached element commented out before being attached
    d = ElementCC3D("Plugin", {"Name": "Surface"})
    d.commentOutElement()
    root.add_child(d)
    assert parse_element(root).plugin("Surface") is None
    e = ElementCC3D("Plugin", {"Name": "Surface"})
    root.add_child(e)
    assert parse_element(root).plugin("Surface") is not None


def test_frontend_does_not_import_numba():
    code = ("import sys, cc3dml, cc3dml.parse; cc3dml.parse_xml_string('<CompuCell3D><Potts><Dimensions "
            "x=\"3\" y=\"3\" z=\"1\"/></Potts></CompuCell3D>'); from cc3dml.plugins import registry; "
            "registry.lookup('Plugin', 'Volume'); assert 'numba' not in sys.modules, 'numba imported'")
    repo = Path(__file__).resolve().parents[2]
    subprocess.run([sys.executable, "-c", code], check=True, cwd=repo)
