"""ParameterScan projects run their first parameter set (steppables/param_scan.py): the project is copied
and its *.py / *xml files rendered with each parameter's first value, as CompuCell3D's param scan renders
them (jinja2 {{NAME}}); cc3d.cpp.PlayerPython calls are no-ops said once."""
import json
import sys

import pytest

from steppables.param_scan import ParameterScanError, first_parameters, rendered_project

XML = """<CompuCell3D>
 <Potts><Dimensions x="{{x_dim}}" y="20" z="1"/><Steps>{{ steps }}</Steps></Potts>
 <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
</CompuCell3D>
"""
SCRIPT = """from cc3d import CompuCellSetup
from cc3d.cpp.PlayerPython import *
from cc3d.cpp import PlayerPython
from Steps import MYVAR, MYVAR1
PlayerPython.FieldStorage().setDim(1)
CompuCellSetup.run()
"""


def make(tmp_path, params, xml=XML, steppables="MYVAR = {{MYVAR}}\nMYVAR1 = {{MYVAR1}}\n"):
    sim = tmp_path / "P" / "Simulation"
    sim.mkdir(parents=True)
    (sim / "m.xml").write_text(xml)
    (sim / "run.py").write_text(SCRIPT)
    (sim / "Steps.py").write_text(steppables)
    (sim / "scan.json").write_text(json.dumps({"version": "4.0.0", "parameter_list": params}))
    cc3d = tmp_path / "P" / "P.cc3d"
    cc3d.write_text('<Simulation version="4.0.0"><XMLScript>Simulation/m.xml</XMLScript>'
                    '<PythonScript>Simulation/run.py</PythonScript><Resource Type="Python">Simulation/Steps.py'
                    '</Resource><ParameterScan Type="ParameterScan">Simulation/scan.json</ParameterScan></Simulation>')
    return cc3d


PARAMS = {"x_dim": {"values": [30, 40]}, "steps": {"code": "list(range(5, 9))"},
          "MYVAR": {"code": "np.linspace(0, 2.3, 10)"}, "MYVAR1": {"values": ["'abc1,abc2'", "'abc'"]}}


def test_first_parameter_set_rendered_into_a_copy(tmp_path):
    cc3d = make(tmp_path, PARAMS)
    assert first_parameters(cc3d.parent / "Simulation" / "scan.json") == {
        "x_dim": 30, "steps": 5, "MYVAR": 0.0, "MYVAR1": "'abc1,abc2'"}
    out = rendered_project(str(cc3d), note=False)
    assert out != str(cc3d)
    sim = __import__("pathlib").Path(out).parent / "Simulation"
    assert '<Dimensions x="30" y="20" z="1"/><Steps>5</Steps>' in (sim / "m.xml").read_text()
    assert (sim / "Steps.py").read_text() == "MYVAR = 0.0\nMYVAR1 = 'abc1,abc2'\n"
    assert "{{" in (cc3d.parent / "Simulation" / "m.xml").read_text()        # the template is untouched
    assert rendered_project(str(cc3d), note=False) != out                     # a fresh copy each time


def test_project_runs_its_first_set_and_player_calls_are_no_ops(tmp_path, capsys):
    from steppables.project import load_project_model
    m = load_project_model(make(tmp_path, PARAMS))
    assert m.potts.dim == (30, 20, 1) and m.potts.steps == 5
    err = capsys.readouterr().err
    assert "running its first parameter set" in err
    assert err.count("cc3d.cpp.PlayerPython.FieldStorage configures CompuCell3D's Player") == 1
    assert not any(k == "cc3d" or k.startswith("cc3d.") for k in sys.modules)


def test_unknown_macro_and_other_jinja_syntax_name_file_and_line(tmp_path):
    cc3d = make(tmp_path, {"x_dim": {"values": [30]}, "steps": {"values": [2]}})
    with pytest.raises(ParameterScanError, match=r"Steps.py:1: \{\{MYVAR\}\} is not a parameter"):
        rendered_project(str(cc3d), note=False)
    cc3d = make(tmp_path / "b", PARAMS, steppables="{% for i in x %}\nMYVAR = {{MYVAR}}\n")
    with pytest.raises(ParameterScanError, match=r"Steps.py:1: jinja2 syntax"):
        rendered_project(str(cc3d), note=False)
    cc3d = make(tmp_path / "c", {"x_dim": {"values": []}})
    with pytest.raises(ParameterScanError, match="x_dim has no values"):
        rendered_project(str(cc3d), note=False)


def test_steering_param_module_headless():
    from steppables.compat import aliases
    with aliases():
        from cc3d.core.SteeringParam import SteeringParam
        p = SteeringParam("target_surface", 20, enum=[10, 30], widget_name="ComboBox")
        assert p.widget_name == "combobox" and p.enum == ["20", 10, 30] and p.val == 20 and p.item_type is int
        assert SteeringParam("v", 2.0, 0, 10.0, 2, widget_name="slider").enum is None
        with pytest.raises(AssertionError, match="not supported"):
            SteeringParam("v", 1, widget_name="dial")
        with pytest.raises(AssertionError, match="same type"):
            SteeringParam("v", 1, enum=["a"], widget_name="pull-down")
