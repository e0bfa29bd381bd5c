"""Issue 17 item 3: `cpm validate` runs none of a project's Python unless asked (--exec).

Without --exec: the .cc3d file, its XMLScript and referenced files are checked statically and the
Python files only for syntax; a project whose XML is built in Python exits 3 naming the line that
builds it; a script outside the project folder is never run and gets a warning."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from cpm.cli import main as cli

ROOT = Path(__file__).resolve().parents[2]
XML = """<CompuCell3D>
  <Potts><Dimensions x="30" y="30" z="1"/><Steps>5</Steps></Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
  <Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
</CompuCell3D>
"""


def project(tmp_path: Path, script: str, xml: bool = True, script_path: str = "Simulation/main.py") -> Path:
    sim = tmp_path / "Simulation"
    sim.mkdir(parents=True, exist_ok=True)
    if xml:
        (sim / "model.xml").write_text(XML)
    target = Path(script_path) if Path(script_path).is_absolute() else tmp_path / script_path
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(script)
    cc3d = tmp_path / "p.cc3d"
    cc3d.write_text('<Simulation version="4.8.0">\n'
                    + ('  <XMLScript Type="XMLScript">Simulation/model.xml</XMLScript>\n' if xml else "")
                    + f'  <PythonScript Type="PythonScript">{script_path}</PythonScript>\n</Simulation>\n')
    return cc3d


def marker_script(marker: Path, extra: str = "") -> str:
    return (f"from pathlib import Path\nPath({str(marker)!r}).write_text('ran')\n"
            f"from cc3d import CompuCellSetup\n{extra}CompuCellSetup.run()\n")


def test_script_with_steppables_is_not_run_but_the_xml_is_checked(tmp_path, capsys):
    marker = tmp_path / "ran.txt"
    p = project(tmp_path / "proj", marker_script(marker))
    assert cli(["validate", str(p)]) == 0
    out = capsys.readouterr()
    assert not marker.exists()
    assert "OK — lattice 30x30x1" in out.out and "memory: about" in out.out
    assert "was not run" in out.err and "--exec" in out.err
    assert cli(["validate", "--exec", str(p)]) == 0       # asked: run up to CompuCellSetup.run()
    assert marker.read_text() == "ran"


SPECS = """from cc3d import CompuCellSetup
from cc3d.core.PyCoreSpecs import PottsCore, CellTypePlugin

CompuCellSetup.register_specs(PottsCore(dim_x=20, dim_y=20, steps=3))
CompuCellSetup.register_specs(CellTypePlugin("A"))
CompuCellSetup.run()
"""


def test_xml_built_in_python_needs_exec_and_says_where(tmp_path, capsys):
    p = project(tmp_path, SPECS, xml=False)
    assert cli(["validate", str(p)]) == 3
    err = capsys.readouterr().err
    script = tmp_path / "Simulation" / "main.py"
    assert f"this project builds its XML in Python ({script}:4: CompuCellSetup.register_specs(...))" in err
    assert f"run `cpm validate --exec {p}`" in err
    assert cli(["validate", "--exec", str(p)]) == 0
    assert "OK — lattice 20x20x1" in capsys.readouterr().out


def test_xml_description_from_python_with_an_xml_script_checks_that_too(tmp_path, capsys):
    script = "from cc3d import CompuCellSetup\nroot = None\nCompuCellSetup.setSimulationXMLDescription(root)\n" \
             "CompuCellSetup.run()\n"
    p = project(tmp_path, script)
    assert cli(["validate", str(p)]) == 3
    err = capsys.readouterr().err
    assert "main.py:3: CompuCellSetup.setSimulationXMLDescription(...)" in err and "was checked: no problems" in err
    (tmp_path / "Simulation" / "model.xml").write_text(XML.replace('x="30"', 'x="-30"'))
    assert cli(["validate", str(p)]) == 1                 # its problems are still reported
    assert "Dimensions x must be a positive integer" in capsys.readouterr().err


def test_no_xml_script_and_no_specs_call_needs_exec(tmp_path, capsys):
    p = project(tmp_path, "import builder\nfrom cc3d import CompuCellSetup\nCompuCellSetup.run()\n", xml=False)
    assert cli(["validate", str(p)]) == 3
    assert "the project has no XMLScript" in capsys.readouterr().err


def test_script_outside_the_project_is_never_run_without_exec(tmp_path, capsys):
    marker = tmp_path / "ran.txt"
    outside = tmp_path / "elsewhere" / "evil.py"
    for script_path in (str(outside), "../elsewhere/evil.py"):
        p = project(tmp_path / "proj", marker_script(marker), script_path=script_path)
        assert cli(["validate", str(p)]) == 0
        err = capsys.readouterr().err
        assert not marker.exists()
        assert f"PythonScript {outside} lies outside the project folder" in err
        assert "cpm validate does not run a project's Python unless asked (--exec)" in err


def test_syntax_errors_are_reported_without_running(tmp_path, capsys):
    marker = tmp_path / "ran.txt"
    p = project(tmp_path, marker_script(marker, extra="def broken(:\n"))
    assert cli(["validate", str(p)]) == 1
    err = capsys.readouterr().err
    assert f"{tmp_path / 'Simulation' / 'main.py'}:4: the Python script has a syntax error" in err
    assert not marker.exists() and "Traceback" not in err


def test_resource_syntax_error_is_reported(tmp_path, capsys):
    p = project(tmp_path, marker_script(tmp_path / "ran.txt", extra="import steps\n"))
    (tmp_path / "Simulation" / "steps.py").write_text("class X(\n")
    text = p.read_text().replace("</Simulation>", '  <Resource Type="Python">Simulation/steps.py</Resource>\n'
                                                  "</Simulation>")
    p.write_text(text)
    assert cli(["validate", str(p)]) == 1
    assert "steps.py:1: the Python script has a syntax error" in capsys.readouterr().err


def test_bundled_python_project_as_a_subprocess(tmp_path):
    p = ROOT / "models" / "cellsort_python" / "cellsort_python.cc3d"
    r = subprocess.run([sys.executable, "-m", "cpm.cli", "validate", str(p)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 3 and "Traceback" not in r.stderr
    assert "cellsort_python.py:44: CompuCellSetup.setSimulationXMLDescription(...)" in r.stderr
