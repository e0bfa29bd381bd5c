"""Bad SBML input gets one clear error naming the user's file:line (the call in the steppable),
with no libRoadRunner/Antimony exception chained to it.  Needs the sbml extra."""
import os

import pytest

pytest.importorskip("roadrunner", reason='libRoadRunner is not installed (the sbml extra: pip install -e ".[sbml]")')
pytest.importorskip("antimony", reason='Antimony is not installed (the sbml extra: pip install -e ".[sbml]")')

from steppables import SteppableBasePy, run_steppables  # noqa: E402
from steppables.sbml import SBMLError, SBMLModelNotFound, SBMLNameError  # noqa: E402
from tests.steppables.stp_helpers import small_sim  # noqa: E402

THIS = os.path.abspath(__file__)
DECAY = "model decay()\n  S -> ; k*S\n  k = 0.3; S = 2\nend"


def _raise_in_start(body):
    """Run ``body(steppable)`` in start(); return (exception, the line Python's traceback gives for
    the failing call in this file)."""
    class Probe(SteppableBasePy):
        def start(self):
            body(self)

    with pytest.raises(Exception) as info:
        run_steppables(small_sim(n_cells=3), [Probe()], steps=1)
    e = info.value
    # the innermost frame of this file in the traceback is the call in body
    line = [t.lineno for t in _tb_frames(e) if os.path.abspath(t.filename) == THIS][-1]
    return e, line


def _tb_frames(e):
    import traceback
    return traceback.extract_tb(e.__traceback__)


def _assert_clear(e, cls, *fragments):
    assert isinstance(e, cls), repr(e)
    msg = str(e)
    assert msg.startswith(f"{THIS}:"), msg
    line = int(msg[len(THIS) + 1:].split(":", 1)[0])
    for f in fragments:
        assert f in msg, (f, msg)
    assert e.__cause__ is None and (e.__context__ is None or e.__suppress_context__), "no chained exception"
    # the frames after the user's are cpm's own: the API method that raised, nothing deeper
    own = [t for t in _tb_frames(e) if "steppables" + os.sep + "sbml" in t.filename]
    assert len(own) <= 2, own
    return line


def test_missing_sbml_file_names_the_call_site_and_where_it_looked():
    e, at = _raise_in_start(lambda s: s.add_sbml_to_cell(model_file="Simulation/nope.sbml", model_name="m",
                                                        cell=next(iter(s.cell_list))))
    line = _assert_clear(e, SBMLError, "add_sbml_to_cell", "'Simulation/nope.sbml' not found", "working directory")
    assert line == at


def test_malformed_sbml_string_is_reported_with_libroadrunner_reason():
    bad = "<?xml version='1.0'?><sbml><model><listOfSpecies>"
    e, at = _raise_in_start(lambda s: s.add_sbml_to_cell(model_string=bad, model_name="m",
                                                        cell=next(iter(s.cell_list))))
    line = _assert_clear(e, SBMLError, "add_sbml_to_cell", "not a valid SBML model", "not well-formed")
    assert line == at


def test_malformed_sbml_file(tmp_path):
    f = tmp_path / "broken.xml"
    f.write_text("<sbml><model>")
    e, at = _raise_in_start(lambda s: s.add_sbml_to_cell_types(model_file=str(f), cell_types=[1, 2]))
    line = _assert_clear(e, SBMLError, "add_sbml_to_cell_types", f"SBML file {str(f)!r} is not a valid SBML model")
    assert line == at


def test_antimony_passed_as_sbml_gets_a_hint():
    e, at = _raise_in_start(lambda s: s.add_sbml_to_cell(model_string=DECAY, model_name="m",
                                                        cell=next(iter(s.cell_list))))
    _assert_clear(e, SBMLError, "add_antimony_")


def test_malformed_antimony_string_names_antimonys_line():
    bad = "model m()\n  S -> ; k*S\n  k = = 1\nend"
    e, at = _raise_in_start(lambda s: s.add_antimony_to_cell(model_string=bad, model_name="m",
                                                            cell=next(iter(s.cell_list))))
    line = _assert_clear(e, SBMLError, "add_antimony_to_cell", "Antimony model string is malformed", "line 3")
    assert line == at


def test_missing_antimony_file():
    e, at = _raise_in_start(lambda s: s.add_antimony_to_cell_types(model_file="Simulation/none.txt", cell_types=[1]))
    _assert_clear(e, SBMLError, "Antimony file 'Simulation/none.txt' not found")


def test_unknown_species_read_and_write():
    def body(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string=DECAY, model_name="m", cell=c)
        c.sbml.m["s"]

    e, at = _raise_in_start(body)
    line = _assert_clear(e, SBMLNameError, "SBML model 'm' of cell", "has no species or parameter 's'",
                         "did you mean 'S'", "floating species: S", "parameters: k")
    assert line == at
    assert isinstance(e, RuntimeError) and isinstance(e, LookupError)

    def body2(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string=DECAY, model_name="m", cell=c)
        s.set_sbml_value("m", "X", 1.0, cell=c)

    e, at = _raise_in_start(body2)
    assert _assert_clear(e, SBMLNameError, "'X'") == at


def test_writing_a_reaction_rate_passes_libroadrunners_reason():
    def body(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string="model m()\n  J0: S -> ; k*S\n  k = 1; S = 1\nend", model_name="m", cell=c)
        c.sbml.m["J0"] = 3.0

    e, at = _raise_in_start(body)
    _assert_clear(e, SBMLError, "'J0'", "reaction")


def test_unknown_model_name_on_a_cell_and_free_floating():
    def body(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string=DECAY, model_name="decay", cell=c)
        assert not hasattr(c.sbml, "decai")         # hasattr answers False (an AttributeError too)
        c.sbml.decai["S"]

    e, at = _raise_in_start(body)
    _assert_clear(e, SBMLModelNotFound, "id=decai", "did you mean 'decay'")
    assert isinstance(e, KeyError)

    def body2(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string=DECAY, model_name="decay", cell=c)
        s.get_sbml_value("decai", "S", cell=c)

    e, at = _raise_in_start(body2)
    assert _assert_clear(e, SBMLNameError, "get_sbml_value: Could not find model decai attached to cell.id=",
                         "did you mean 'decay'") == at
    assert isinstance(e, RuntimeError)                # what CompuCell3D raises there

    e, at = _raise_in_start(lambda s: s.sbml.nothing)
    _assert_clear(e, SBMLModelNotFound, '"free floating" SBML solver with id=nothing', "there are none")


def test_bad_option_and_integrator_names():
    e, at = _raise_in_start(lambda s: s.add_antimony_to_cell(model_string=DECAY, model_name="m",
                                                            cell=next(iter(s.cell_list)),
                                                            options={"relativ": 1e-8}))
    _assert_clear(e, SBMLError, "'relativ' is not a setting of the cvode integrator", "relative_tolerance")
    e, at = _raise_in_start(lambda s: s.add_antimony_to_cell(model_string=DECAY, model_name="m",
                                                            cell=next(iter(s.cell_list)), integrator="gilespie"))
    _assert_clear(e, SBMLError, "integrator='gilespie'", "gillespie")


def test_model_name_required_with_a_model_string_and_cell_required():
    e, at = _raise_in_start(lambda s: s.add_sbml_to_cell(model_string="<sbml/>", cell=next(iter(s.cell_list))))
    _assert_clear(e, SBMLError, "model_name is needed")
    e, at = _raise_in_start(lambda s: s.add_antimony_to_cell(model_string=DECAY, cell=None))
    _assert_clear(e, SBMLError, "cell is None")


def test_cpm_run_prints_only_the_users_frames(tmp_path, capsys):
    """Through `cpm run`, the report shows the steppable's file:line and no cpm frame."""
    from cpm.cli import main as cli
    proj = tmp_path / "P"
    (proj / "Simulation").mkdir(parents=True)
    (proj / "P.cc3d").write_text('<Simulation version="4.8.0"><PythonScript Type="PythonScript">'
                                 'Simulation/P.py</PythonScript></Simulation>')
    (proj / "Simulation" / "P.py").write_text(
        "from cc3d import CompuCellSetup\n"
        "from cc3d.core.XMLUtils import ElementCC3D\n"
        "from PSteppables import S\n"
        "root = ElementCC3D('CompuCell3D')\n"
        "p = root.ElementCC3D('Potts')\n"
        "p.ElementCC3D('Dimensions', {'x': 20, 'y': 20, 'z': 1}); p.ElementCC3D('Steps', {}, 3)\n"
        "ct = root.ElementCC3D('Plugin', {'Name': 'CellType'})\n"
        "ct.ElementCC3D('CellType', {'TypeId': '0', 'TypeName': 'Medium'})\n"
        "ct.ElementCC3D('CellType', {'TypeId': '1', 'TypeName': 'A'})\n"
        "v = root.ElementCC3D('Plugin', {'Name': 'Volume'})\n"
        "v.ElementCC3D('VolumeEnergyParameters', {'CellType': 'A', 'TargetVolume': 20, 'LambdaVolume': 2})\n"
        "u = root.ElementCC3D('Steppable', {'Type': 'UniformInitializer'})\n"
        "r = u.ElementCC3D('Region'); r.ElementCC3D('BoxMin', {'x': 5, 'y': 5, 'z': 0})\n"
        "r.ElementCC3D('BoxMax', {'x': 15, 'y': 15, 'z': 1}); r.ElementCC3D('Gap', {}, 0)\n"
        "r.ElementCC3D('Width', {}, 5); r.ElementCC3D('Types', {}, 'A')\n"
        "CompuCellSetup.setSimulationXMLDescription(root)\n"
        "CompuCellSetup.register_steppable(steppable=S(frequency=1))\n"
        "CompuCellSetup.run()\n")
    (proj / "Simulation" / "PSteppables.py").write_text(
        "from cc3d.core.PySteppables import *\n"
        "class S(SteppableBasePy):\n"
        "    def start(self):\n"
        "        self.add_sbml_to_cell_types(model_file='Simulation/missing.sbml', model_name='m',\n"
        "                                    cell_types=[self.A])\n")
    rc = cli(["run", str(proj / "P.cc3d"), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 1
    steppables_file = str(proj / "Simulation" / "PSteppables.py")
    assert f"{steppables_file}:4: add_sbml_to_cell_types: SBML file 'Simulation/missing.sbml' not found" in err
    assert str(proj) in err                                  # where it looked: the project folder
    assert os.sep + "steppables" + os.sep + "sbml" not in err and "roadrunner" not in err.lower(), err


def test_an_integration_failure_names_the_model_and_the_timestep_call():
    """S' = S² from S = 1 blows up at t = 1: CVODE fails inside a step of 2; the error names the
    model and cell, libRoadRunner's reason, and the user's timestep_sbml() line."""
    blow = "model blow()\n  -> S; S*S\n  S = 1\nend"

    def body(s):
        c = next(iter(s.cell_list))
        s.add_antimony_to_cell(model_string=blow, model_name="b", cell=c, step_size=2.0)
        s.timestep_sbml()

    e, at = _raise_in_start(body)
    assert _assert_clear(e, SBMLError, "timestep_sbml: SBML model 'b' of cell", "libRoadRunner failed") == at
