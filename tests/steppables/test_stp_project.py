"""``cpm run project.cc3d`` for projects with Python (cc3d-semantics §3.1, §6.4): the main
script's exec semantics, Python-built XML versus XMLScript, sibling and relative steppable
imports, return_object.json, and the error path (the steppable's traceback, outputs still
written, non-zero exit)."""
import json
import os
import sys
import textwrap
from pathlib import Path

import pytest

from cpm.cli import main as cli

ROOT = Path(__file__).resolve().parents[2]

XML = """<CompuCell3D>
  <Potts><Dimensions x="{n}" y="{n}" z="1"/><Steps>{steps}</Steps><Temperature id="T">{T}</Temperature>
         <NeighborOrder>2</NeighborOrder></Potts>
  <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/>
      <CellType TypeId="2" TypeName="B"/></Plugin>
  <Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2.0</LambdaVolume></Plugin>
  <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="A" Type2="A">2</Energy>
      <Energy Type1="B" Type2="B">16</Energy><Energy Type1="A" Type2="B">11</Energy>
      <Energy Type1="Medium" Type2="A">16</Energy><Energy Type1="Medium" Type2="B">16</Energy>
      <NeighborOrder>2</NeighborOrder></Plugin>
  <Steppable Type="UniformInitializer"><Region><BoxMin x="4" y="4" z="0"/><BoxMax x="20" y="20" z="1"/>
      <Gap>0</Gap><Width>4</Width><Types>A,B</Types></Region></Steppable>
</CompuCell3D>"""

STEPPABLES = '''
from cc3d.core.PySteppables import *


class Probe(SteppableBasePy):
    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)

    def start(self):
        self.shared_steppable_vars["T"] = float(self.get_xml_element("T").cdata)

    def step(self, mcs):
        {step_body}

    def finish(self):
        self.external_output = {{"T": self.shared_steppable_vars["T"], "cells": len(self.cell_list),
                                "ids": np.array([c.id for c in self.cell_list]), "mcs": self.mcs,
                                "not_json": object()}}
'''


def make_project(tmp, xml_in_python=False, xml_script=True, step_body="pass", main=None, T=10, steps=5,
                 import_line="from ProbeSteppables import Probe"):
    sim = tmp / "Simulation"
    sim.mkdir(parents=True, exist_ok=True)
    (sim / "ProbeSteppables.py").write_text(STEPPABLES.format(step_body=step_body))
    if xml_script:
        (sim / "m.xml").write_text(XML.format(n=24, steps=steps, T=T))
    if main is None:
        py_xml = ""
        if xml_in_python:
            py_xml = textwrap.dedent(f'''
                from cc3d.core.XMLUtils import ElementCC3D
                from lxml import etree
                src = etree.fromstring({XML.format(n=24, steps=steps, T=99)!r})

                def build(e, parent=None):
                    attrs = dict(e.attrib)
                    el = ElementCC3D(e.tag, attrs, (e.text or "").strip()) if parent is None else \\
                        parent.ElementCC3D(e.tag, attrs, (e.text or "").strip())
                    for c in e:
                        if isinstance(c.tag, str):
                            build(c, el)
                    return el
                CompuCellSetup.setSimulationXMLDescription(build(src))
                ''')
        main = textwrap.dedent(f'''
            from cc3d import CompuCellSetup
            {import_line}
            ''') + py_xml + textwrap.dedent('''
            CompuCellSetup.register_steppable(steppable=Probe(frequency=1))
            CompuCellSetup.run()
            ''')
    (sim / "main.py").write_text(main)
    parts = ['<Simulation version="4.8.0">']
    if xml_script:
        parts.append('<XMLScript Type="XMLScript">Simulation/m.xml</XMLScript>')
    parts += ['<PythonScript Type="PythonScript">Simulation/main.py</PythonScript>',
              '<Resource Type="Python">Simulation/ProbeSteppables.py</Resource>', "</Simulation>"]
    (tmp / "p.cc3d").write_text("\n".join(parts))
    return tmp / "p.cc3d"


def run_cli(project, out, *extra):
    return cli(["run", str(project), "--out", str(out), "--quiet", "--seed", "2", *extra])


def test_project_with_xml_script_and_return_object(tmp_path):
    p = make_project(tmp_path / "proj")
    out = tmp_path / "out"
    assert run_cli(p, out) == 0
    ro = json.loads((out / "return_object.json").read_text())
    assert ro["T"] == 10.0 and ro["mcs"] == 4 and ro["cells"] == len(ro["ids"]) > 0
    assert "not_json" not in ro                                   # left out, not fatal
    assert ro["ids"] == sorted(ro["ids"])                         # the NumPy array as a list
    s = json.loads((out / "summary.json").read_text())
    assert s["mcs"] == 5 and s["sweeps"] == 4 and s["steppables"] == ["Probe"] and "error" not in s
    assert (out / "cells.csv").exists() and (out / "field.png").exists()
    assert not any(k == "cc3d" or k.startswith("cc3d.") for k in sys.modules)
    assert "ProbeSteppables" not in sys.modules                   # project modules dropped afterwards


def test_python_xml_wins_over_xml_script(tmp_path):
    p = make_project(tmp_path / "proj", xml_in_python=True)
    assert run_cli(p, tmp_path / "out") == 0
    assert json.loads((tmp_path / "out" / "return_object.json").read_text())["T"] == 99.0


def test_python_xml_without_xml_script(tmp_path):
    p = make_project(tmp_path / "proj", xml_in_python=True, xml_script=False)
    assert run_cli(p, tmp_path / "out", "--steps", "3") == 0
    ro = json.loads((tmp_path / "out" / "return_object.json").read_text())
    assert ro["T"] == 99.0 and ro["mcs"] == 2


def test_no_xml_at_all_is_an_error(tmp_path, capsys):
    p = make_project(tmp_path / "proj", xml_script=False)
    assert run_cli(p, tmp_path / "out") == 1
    assert "No CC3D core specification available" in capsys.readouterr().err


def test_relative_steppable_import_and_script_namespace(tmp_path):
    main = textwrap.dedent('''
        from .ProbeSteppables import Probe      # relative: resolved as CompuCell3D's importer does
        assert __name__ == "cc3d.CompuCellSetup.sim_runner"
        assert join("a", "b") == "a/b" and dirname("x/y") == "x"   # os.path's names, as in sim_runner
        CompuCellSetup.register_steppable(steppable=Probe(frequency=2))   # CompuCellSetup given, as CC3D
        sys.stdout.write("")
        CompuCellSetup.run()
        ''')
    p = make_project(tmp_path / "proj", main=main)
    assert run_cli(p, tmp_path / "out") == 0


def test_steppable_error_stops_with_traceback_and_keeps_outputs(tmp_path, capsys):
    body = 'if mcs == 3:\n            raise ValueError("boom at three")'
    p = make_project(tmp_path / "proj", step_body=body, steps=10)
    out = tmp_path / "out"
    assert run_cli(p, out) == 1
    err = capsys.readouterr().err
    assert "Probe.step(3)" in err and "ValueError: boom at three" in err
    assert "ProbeSteppables.py\", line" in err                   # the steppable's file and line
    assert "steppables/project.py" not in err                    # our own frames are left out
    s = json.loads((out / "summary.json").read_text())
    assert s["error"] == "ValueError: boom at three" and s["error_in"] == "Probe.step(3)"
    assert s["mcs"] == 3 and "ProbeSteppables.py" in s["error_traceback"]
    assert (out / "cells.csv").exists() and (out / "field.png").exists()
    assert (out / "return_object.json").read_text().strip() == "null"


def test_finish_skipped_after_stop_simulation(tmp_path):
    body = 'if mcs == 2:\n            self.stop_simulation()'
    p = make_project(tmp_path / "proj", step_body=body, steps=10)
    out = tmp_path / "out"
    assert run_cli(p, out) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["stopped_by_steppable"] and s["mcs"] == 3
    assert json.loads((out / "return_object.json").read_text()) is None     # finish() never ran


def test_cellsort_python_example(tmp_path):
    out = tmp_path / "out"
    p = ROOT / "models" / "cellsort_python" / "cellsort_python.cc3d"
    assert cli(["run", str(p), "--out", str(out), "--quiet", "--steps", "51", "--seed", "1"]) == 0
    ro = json.loads((out / "return_object.json").read_text())
    assert ro["cells"] == ro["initial_cells"] > 50
    assert ro["condensing"] + ro["noncondensing"] == ro["cells"]
    assert [h[0] for h in ro["unlike_fraction"]] == [0, 50]
    assert 0 < ro["unlike_fraction"][-1][1] < 1


def test_error_in_core_init_is_reported_with_where(tmp_path, capsys):
    main = textwrap.dedent('''
        from cc3d import CompuCellSetup
        from cc3d.core.PySteppables import SteppableBasePy


        class Clash(SteppableBasePy):
            A = "a class attribute named like the cell type A"


        CompuCellSetup.register_steppable(steppable=Clash(frequency=1))
        CompuCellSetup.run()
        ''')
    p = make_project(tmp_path / "proj", main=main)
    out = tmp_path / "out"
    assert run_cli(p, out) == 1
    assert "Attribute A already exists" in capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["error_in"] == "Clash.core_init()" and s["mcs"] == 0


def test_load_project_model_without_running(tmp_path):
    from steppables.project import load_project_model
    m = load_project_model(ROOT / "models" / "cellsort_python" / "cellsort_python.cc3d")
    assert m.potts.dim == (80, 80, 1) and m.plugin("NeighborTracker") is not None
    p = make_project(tmp_path / "proj", xml_in_python=True, xml_script=False)
    assert load_project_model(p).potts.temperature == 99.0
    assert not any(k == "cc3d" or k.startswith("cc3d.") for k in sys.modules)
