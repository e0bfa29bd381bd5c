"""A ParameterScan project's run is the scan's iteration 0 (steppables/param_scan.py): the steppable's
``param_scan_iteration`` is 0 and ``open_file_in_parameter_scan_main_output_folder`` opens files in
the run's output folder (cpm's one-iteration scan has one folder; CompuCell3D's main folder is the
one above scan_iteration_N/<project>); outside a scan both answer None as in CompuCell3D."""
import json

from steppables.project import run_project_in_process

XML = """<CompuCell3D>
 <Potts><Dimensions x="{{x_dim}}" y="12" z="1"/><Steps>2</Steps></Potts>
 <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
</CompuCell3D>
"""
SCRIPT = """from cc3d import CompuCellSetup
from Steps import Probe
CompuCellSetup.register_steppable(steppable=Probe(frequency=1))
CompuCellSetup.run()
"""
STEPS = """from cc3d.core.PySteppables import *

class Probe(SteppableBasePy):
    def start(self):
        fh, path = self.open_file_in_parameter_scan_main_output_folder(f"scan_{self.param_scan_iteration}")
        if fh is not None:
            fh.write(str(self.dim.x))
            fh.close()
        self.external_output = {"iteration": self.param_scan_iteration, "path": None if path is None else str(path),
                                "main": None if self.parameter_scan_main_output_folder() is None
                                else str(self.parameter_scan_main_output_folder())}
"""


def make(tmp_path, scan=True):
    sim = tmp_path / "P" / "Simulation"
    sim.mkdir(parents=True)
    (sim / "m.xml").write_text(XML if scan else XML.replace("{{x_dim}}", "14"))
    (sim / "run.py").write_text(SCRIPT)
    (sim / "Steps.py").write_text(STEPS)
    (sim / "scan.json").write_text(json.dumps({"version": "4.0.0", "parameter_list": {"x_dim": {"values": [13, 15]}}}))
    cc3d = tmp_path / "P" / "P.cc3d"
    cc3d.write_text('<Simulation version="4.0.0"><XMLScript>Simulation/m.xml</XMLScript>'
                    '<PythonScript>Simulation/run.py</PythonScript><Resource Type="Python">Simulation/Steps.py'
                    '</Resource>' + ('<ParameterScan Type="ParameterScan">Simulation/scan.json</ParameterScan>'
                                     if scan else '') + '</Simulation>')
    return cc3d


def test_scan_run_is_iteration_0_with_its_main_folder_the_run_folder(tmp_path):
    out = tmp_path / "out"
    got = run_project_in_process(make(tmp_path), out=out)["result"]
    assert got == {"iteration": 0, "path": str(out / "scan_0"), "main": str(out)}
    assert (out / "scan_0").read_text() == "13"                   # the first parameter set's x_dim


def test_outside_a_scan_there_is_no_main_folder(tmp_path):
    got = run_project_in_process(make(tmp_path, scan=False), out=tmp_path / "out")["result"]
    assert got == {"iteration": None, "path": None, "main": None}
