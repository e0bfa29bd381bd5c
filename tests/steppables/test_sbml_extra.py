"""Without the sbml extra, every SBML call raises one error naming the extra to install.
Runs with or without libRoadRunner installed (its absence is simulated)."""
import sys

import pytest

from steppables import SteppableBasePy
from steppables.sbml import SBMLExtraMissing, sbml_available

HINT = 'pip install -e ".[sbml]"'


@pytest.fixture
def no_roadrunner(monkeypatch):
    monkeypatch.setitem(sys.modules, "roadrunner", None)      # `import roadrunner` raises ImportError
    monkeypatch.delitem(sys.modules, "steppables.sbml.rrpy", raising=False)


@pytest.fixture
def no_antimony(monkeypatch):
    monkeypatch.setitem(sys.modules, "antimony", None)


@pytest.mark.parametrize("call", [
    lambda s: s.add_sbml_to_cell(model_file="Simulation/m.sbml", cell=None),
    lambda s: s.add_sbml_to_cell_types(model_file="Simulation/m.sbml", cell_types=[1]),
    lambda s: s.add_free_floating_sbml(model_file="Simulation/m.sbml", model_name="m"),
    lambda s: s.add_antimony_to_cell(model_string="S -> ; S", cell=None),
    lambda s: s.add_free_floating_antimony(model_string="S -> ; S"),
    lambda s: s.timestep_sbml(),
    lambda s: s.get_sbml_value("m", "S"),
    lambda s: s.set_step_size_for_cell("m", None, 0.1),
    lambda s: s.copy_sbml_simulators(None, None),
])
def test_every_sbml_call_names_the_extra(no_roadrunner, call):
    with pytest.raises(SBMLExtraMissing) as info:
        call(SteppableBasePy())
    msg = str(info.value)
    assert HINT in msg and "libRoadRunner" in msg and msg.startswith(__file__ + ":")
    assert isinstance(info.value, ModuleNotFoundError)
    assert info.value.__cause__ is None and (info.value.__context__ is None or info.value.__suppress_context__)
    assert not sbml_available()


def test_antimony_calls_name_antimony_when_only_it_is_missing(no_antimony):
    pytest.importorskip("roadrunner", reason='libRoadRunner is not installed (the sbml extra)')
    with pytest.raises(SBMLExtraMissing, match="Antimony models need the antimony package.*" + HINT.replace(
            "[", r"\[").replace("]", r"\]").replace(".", r"\.")):
        SteppableBasePy().add_antimony_to_cell(model_string="S -> ; S", cell=None)


def test_the_extra_is_declared_in_pyproject():
    import tomllib
    from pathlib import Path
    data = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())
    extra = " ".join(data["project"]["optional-dependencies"]["sbml"])
    assert "libroadrunner" in extra and "antimony" in extra
