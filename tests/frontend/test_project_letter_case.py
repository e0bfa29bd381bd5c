"""A .cc3d file whose paths differ from the files only in letter case (made on Windows/macOS)."""
import os

import pytest

from cc3dml.project import case_insensitive_match, load_project
from cpm.model.errors import ModelErrors


def _project(tmp_path, xml_name, file_names):
    sim = tmp_path / "Simulation"
    sim.mkdir()
    for n in file_names:
        (sim / n).write_text("<CompuCell3D/>")
    cc3d = tmp_path / "p.cc3d"
    cc3d.write_text(f'<Simulation version="4.8.0"><XMLScript Type="XMLScript">{xml_name}</XMLScript></Simulation>')
    return str(cc3d)


def test_path_differing_only_in_case_is_used_with_a_warning(tmp_path):
    spec = load_project(_project(tmp_path, "Simulation/DIffusion.xml", ["Diffusion.xml"]))
    assert spec.xml_script == os.path.join(str(tmp_path), "Simulation", "Diffusion.xml")
    assert any("differs only in letter case" in w and "p.cc3d:1" in w for w in spec.warnings)


def test_folder_component_is_matched_too(tmp_path):
    spec = load_project(_project(tmp_path, "simulation/diffusion.XML", ["Diffusion.xml"]))
    assert spec.xml_script == os.path.join(str(tmp_path), "Simulation", "Diffusion.xml")


def test_two_candidates_are_not_guessed(tmp_path):
    path = _project(tmp_path, "Simulation/DIFFUSION.xml", ["Diffusion.xml", "diffusion.xml"])
    if len(os.listdir(tmp_path / "Simulation")) < 2:
        pytest.skip("case-insensitive file system")
    with pytest.raises(ModelErrors, match="XMLScript not found"):
        load_project(path)


def test_exact_name_needs_no_match(tmp_path):
    p = tmp_path / "a.xml"
    p.write_text("x")
    assert case_insensitive_match(str(p)) is None
    assert case_insensitive_match(str(tmp_path / "missing.xml")) is None
