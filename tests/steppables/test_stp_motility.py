"""ImplicitMotility from Python: the CellG attributes lambdaMotility and biasVecX/Y/Z, where the
BiasVectorSteppable runs in the MCS, XML steering of both, and CompuCell3D's Motility demos."""
import json
import math

import numpy as np
import pytest

from cc3dml import parse_xml_string
from cpm.cells import BIAS_VEC_X, BIAS_VEC_Y, LAMBDA_MOTILITY
from cpm.cli import main as cli
from tests import cc3d_source
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables
from steppables.cells import WRITABLE

XML = """<CompuCell3D>
  <Potts><Dimensions x="40" y="40" z="1"/><Steps>6</Steps><Temperature>10</Temperature>
    <NeighborOrder>2</NeighborOrder></Potts>
  <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>
  <Plugin Name="Volume"><VolumeEnergyParameters CellType="A" LambdaVolume="2" TargetVolume="25"/></Plugin>
  <Plugin Name="Contact"><Energy Type1="Medium" Type2="A">8</Energy><Energy Type1="A" Type2="A">8</Energy>
    <NeighborOrder>2</NeighborOrder></Plugin>
  <Plugin Name="ImplicitMotility">{mot}</Plugin>
  {bv}
  <Steppable Type="UniformInitializer"><Region><BoxMin x="5" y="5" z="0"/><BoxMax x="35" y="35" z="1"/>
    <Gap>5</Gap><Width>5</Width><Types>A</Types></Region></Steppable>
</CompuCell3D>"""


def _sim(mot='<MotilityEnergyParameters CellType="A" LambdaMotility="20"/>', bv="", seed=2):
    sim = Simulation(parse_xml_string(XML.format(mot=mot, bv=bv), None, "m.xml"), sampler="boundary", seed=seed)
    sim.initialize()
    return sim


class Body(SteppableBasePy):
    def __init__(self, start=None, step=None):
        SteppableBasePy.__init__(self, frequency=1)
        self._start, self._step = start, step

    def start(self):
        if self._start:
            self._start(self)

    def step(self, mcs):
        if self._step:
            self._step(self, mcs)


def test_attributes_are_writable_doubles_in_the_cell_table():
    assert {"lambdaMotility", "biasVecX", "biasVecY", "biasVecZ"} <= set(WRITABLE)

    def start(s):
        cell = next(iter(s.cell_list))
        assert (cell.biasVecX, cell.biasVecY, cell.biasVecZ, cell.lambdaMotility) == (1.0, 0.0, 0.0, 0.0)
        cell.biasVecX = 0.3                                   # a double: no float32 rounding
        cell.biasVecY = np.float32(0.25)
        cell.lambdaMotility = 7
        cf = s._session.sim.cells.cf
        assert cf[cell.id, BIAS_VEC_X] == 0.3 and cell.biasVecX == 0.3
        assert cf[cell.id, BIAS_VEC_Y] == 0.25 and cf[cell.id, LAMBDA_MOTILITY] == 7.0
        with pytest.raises(TypeError, match="biasVecZ takes a number"):
            cell.biasVecZ = "up"
        new = s.new_cell(s.A)
        assert (new.biasVecX, new.biasVecY, new.biasVecZ, new.lambdaMotility) == (1.0, 0.0, 0.0, 0.0)
    run_steppables(_sim(), [Body(start=start)], steps=1)


def test_bias_steppable_runs_after_the_sweep_before_python_steps():
    seen = []

    def start(s):
        for cell in s.cell_list:
            cell.biasVecX, cell.biasVecY = 0.6, 0.8

    def step(s, mcs):
        cell = next(iter(s.cell_list))
        seen.append((cell.biasVecX, cell.biasVecY, cell.biasVecZ))
        cell.biasVecX, cell.biasVecY = 0.6, 0.8              # replaced again after the next sweep
    run_steppables(_sim(), [Body(start, step)], steps=4)
    assert len(seen) == 4
    assert seen[0] == (0.6, 0.8, 0.0)            # 4.8: no sweep at MCS 0, so no C++ steppable either
    for b in seen[1:]:                           # after each sweep: white noise, not the value written
        assert math.isclose(b[0] ** 2 + b[1] ** 2, 1.0) and b[2] == 0.0 and b[:2] != (0.6, 0.8)


def test_xml_steering_of_both():
    bv = ('<Steppable Type="BiasVectorSteppable"><BiasChange id="bc" Type="white">'
          '<BiasChangeParameters CellType="A" Alpha="1.0"/></BiasChange></Steppable>')
    mot = '<MotilityEnergyParameters id="mp" CellType="A" LambdaMotility="20"/>'
    log = []

    def step(s, mcs):
        sim = s._session.sim
        term = next(t for t in sim.terms if t.name == "ImplicitMotility")
        cell = next(iter(s.cell_list))
        log.append((mcs, float(term.lam_by_type[1]), (cell.biasVecX, cell.biasVecY)))
        if mcs == 1:
            s.get_xml_element("bc").Type = "persistent"      # Alpha 1 then keeps the vector
            s.get_xml_element("mp").LambdaMotility = "5"
    run_steppables(_sim(mot, bv), [Body(step=step)], steps=5)
    assert [r[1] for r in log] == [20.0, 20.0, 5.0, 5.0, 5.0]
    # steering applies at the end of MCS 1: from the MCS 2 sweep on, persistent with Alpha 1 keeps
    # the vector MCS 1's white step drew
    assert log[1][2] == log[2][2] == log[3][2] == log[4][2] != log[0][2]


# ------------------------------------------------------------------ CompuCell3D's Motility demos
DEMOS = "CompuCell3D/core/Demos/PluginDemos/Motility"


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    return cc3d_source.extract([DEMOS], tmp_path_factory.mktemp("cc3d_motility")) / DEMOS


@pytest.mark.parametrize("demo", ["Motility2D", "Motility3D"])
def test_motility_demos_validate(demos, demo, capsys):
    assert cli(["validate", "--exec", str(demos / demo / f"{demo}.cc3d")]) == 0
    out = capsys.readouterr().out
    assert "OK — lattice" in out and "ImplicitMotility" in out


def _run_demo(demos, demo, tmp_path, capsys, steps):
    out = tmp_path / demo
    assert cli(["run", str(demos / demo / f"{demo}.cc3d"), "--steps", str(steps), "--seed", "3",
                "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())
    assert s["mcs"] == steps and s["steppables"] == [f"{demo}Steppable"]
    norms = [float(line.split("=")[1]) for line in printed.splitlines() if line.strip().startswith("norm =")]
    assert len(norms) == steps and all(math.isclose(n, 1.0) for n in norms)   # white unit vectors
    return out


def test_motility2d_demo_runs(demos, tmp_path, capsys):
    _run_demo(demos, "Motility2D", tmp_path, capsys, 20)


@pytest.mark.slow
def test_motility3d_demo_runs(demos, tmp_path, capsys):
    """256³ lattice (about 6 GB with the boundary sampler's pair arrays, ~40 s): slow."""
    _run_demo(demos, "Motility3D", tmp_path, capsys, 20)
