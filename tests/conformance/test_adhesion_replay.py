"""AdhesionFlex, ContactLocalProduct and ContactMultiCad against CompuCell3D's recorded runs.

Each recorded attempt's per-term ΔE (and the acceptance probability) is recomputed while
following CompuCell3D's accepted copies; the molecule-level columns are held to 1e-6 (the
CSV's 6 decimals), Volume too.

What the scenes' Python did at start (the steppables are not part of the conformance data;
CompuCell3D's own test-run scripts, read for facts):

* AdhesionFlexPython: type 1 cells get densities [3.4, 2.1, 12.1], type 2 NCad = 11.2 and
  index 2 = 11.1, Medium [1.4, 3.1, 18.1] then NCam = 2.8 and index 2 = 16.8.  CompuCell3D's
  trace is nevertheless identical to AdhesionFlexXML's, row for row: the plugin replaces every
  cell's (and Medium's) densities by the XML type densities at its first energy evaluation,
  after start().  The replay applies the steppable and passes only because the engine does
  the same (with ``overrideInitialization()`` it fails: tested).
* ContactLocalProductExample(_CustomFunction): ``setJVecValue(cell, 0, table[type])`` with the
  table {1: 20, 2: 30} (the shared README says "none"; without the levels the replay fails at
  row 4: tested).
* ContactMultiCad: ``assignValue(0, v)``, ``assignValue(1, v / 2)`` with v = table[type], the
  same table of plain numbers, so ``random`` (seeded with 10) is never drawn and the levels
  are deterministic: [20, 10] for type 1, [30, 15] for type 2.  All specificities are −1, so the
  trace determines only each type's level sum (30, 45); with these levels every one of the
  1246 rows agrees.  Without them the replay fails at row 1 (tested).

``cpm run`` on each project: the AdhesionFlex scenes run as they are; for the other three the
shared copies carry no-op steppables, so the test copies the project and writes the
steppable described above into it (its own code, CompuCell3D's API: ``setJVecValue``,
``getContactMultiCadDataAccessorPtr().get(cell.extraAttribPtr).assignValue``).
"""
import shutil
import subprocess
import sys

import numpy as np
import pytest

from cpm import api
from cpm.cells import TYPE
from cpm.io.trace import read_trace, replay
from steppables.facades import plugin_of
from tests.conftest import CONFORMANCE, scene

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")

TOL = 1e-6
LEVELS = {1: 20.0, 2: 30.0}
REPLAYS = {   # scene: (rows, its molecule-level column)
    "AdhesionFlexXML_test_run": (4587, "AdhesionFlex"),
    "AdhesionFlexPython_test_run": (4587, "AdhesionFlex"),
    "ContactLocalProductExample_test_run": (4412, "ContactLocalProduct"),
    "ContactLocalProductExampleCustomFunction_test_run": (2104, "ContactLocalProduct"),
    "ContactMultiCad_test_run": (1246, "ContactMultiCad"),
}


def apply_steppable(name, sim):
    """What each scene's Python does in start() (cells as ids)."""
    ci = sim.cells.ci
    cells = [int(c) for c in sim.cells.alive_ids()]
    if name == "AdhesionFlexPython_test_run":
        af = plugin_of(sim, "AdhesionFlex")
        for c in cells:
            if ci[c, TYPE] == 1:
                af.assignNewAdhesionMoleculeDensityVector(c, [3.4, 2.1, 12.1])
            if ci[c, TYPE] == 2:
                af.setAdhesionMoleculeDensity(c, "NCad", 11.2)
                af.setAdhesionMoleculeDensityByIndex(c, 2, 11.1)
        af.assignNewMediumAdhesionMoleculeDensityVector([1.4, 3.1, 18.1])
        af.setMediumAdhesionMoleculeDensity("NCam", 2.8)
        af.setMediumAdhesionMoleculeDensityByIndex(2, 16.8)
    elif name.startswith("ContactLocalProduct"):
        clp = plugin_of(sim, "ContactLocalProduct")
        for c in cells:
            clp.setJVecValue(c, 0, LEVELS[int(ci[c, TYPE])])
    elif name == "ContactMultiCad_test_run":
        acc = plugin_of(sim, "ContactMultiCad").getContactMultiCadDataAccessorPtr()
        for c in cells:
            v = LEVELS[int(ci[c, TYPE])]
            d = acc.get(c)
            d.assignValue(0, v)
            d.assignValue(1, v / 2)


def _sim(name):
    return api.simulation(str(scene(name)), sampler="exact")


def _replay(sim, name):
    trace = read_trace(CONFORMANCE / name / "potts_data_output.csv")
    return replay(sim, trace, energy_tol={c: TOL for c in trace.energy_columns})


@pytest.mark.parametrize("name", list(REPLAYS))
def test_replay_matches_compucell3d(name):
    rows, column = REPLAYS[name]
    sim = _sim(name)
    apply_steppable(name, sim)
    res = _replay(sim, name)
    assert res.mismatch is None, res.mismatch
    assert res.rows == res.checked == rows
    assert not res.missing_terms and not res.extra_terms
    assert set(res.max_abs_err) == {column, "Volume"}
    assert res.max_abs_err[column] <= TOL


def test_adhesion_flex_densities_replaced_at_first_evaluation():
    """The AdhesionFlexPython steppable's densities are overwritten by the XML's type densities
    before the first ΔE (CompuCell3D's initializeAdhesionMoleculeDensityVector)."""
    name = "AdhesionFlexPython_test_run"
    sim = _sim(name)
    apply_steppable(name, sim)
    af = plugin_of(sim, "AdhesionFlex")
    ci = sim.cells.ci
    c1 = next(int(c) for c in sim.cells.alive_ids() if ci[c, TYPE] == 1)
    c2 = next(int(c) for c in sim.cells.alive_ids() if ci[c, TYPE] == 2)
    f32 = lambda v: [float(np.float32(x)) for x in v]
    # before: what start() left (a new cell's vector has one element: index 2 was ignored)
    assert af.getAdhesionMoleculeDensityVector(c1) == f32([3.4, 2.1, 12.1])
    assert af.getAdhesionMoleculeDensityVector(c2) == f32([11.2])
    assert af.getAdhesionMoleculeDensityByIndex(c2, 2) == -1000000.0
    assert af.getMediumAdhesionMoleculeDensityVector() == f32([1.4, 2.8, 16.8])
    res = _replay(sim, name)
    assert res.ok
    assert af.getAdhesionMoleculeDensityVector(c1) == f32([6.1, 4.1, 8.1])
    assert af.getAdhesionMoleculeDensityVector(c2) == f32([2.1, 3.1, 0.0])
    assert af.getMediumAdhesionMoleculeDensityVector() == f32([0.0, 0.0, 3.1])


def test_adhesion_flex_python_densities_kept_with_override_disagree():
    name = "AdhesionFlexPython_test_run"
    sim = _sim(name)
    apply_steppable(name, sim)
    plugin_of(sim, "AdhesionFlex").overrideInitialization()
    res = _replay(sim, name)
    assert not res.ok and "AdhesionFlex: recorded" in res.mismatch


@pytest.mark.parametrize("name,row", [("ContactLocalProductExample_test_run", 4),
                                      ("ContactLocalProductExampleCustomFunction_test_run", 1),
                                      ("ContactMultiCad_test_run", 1)])
def test_replay_needs_the_steppable_levels(name, row):
    res = _replay(_sim(name), name)
    column = REPLAYS[name][1]
    assert not res.ok and f"row {row} " in res.mismatch and f"{column}: recorded" in res.mismatch


# ---------------------------------------------------------------------------------- cpm run
STEPPABLES = {   # scene: the steppable module the copy gets (its main script imports it)
    "ContactLocalProductExample_test_run": "ContactLocalProductExampleModules.py",
    "ContactLocalProductExampleCustomFunction_test_run": "ContactLocalProductExampleModules.py",
    "ContactMultiCad_test_run": "ContactMultiCadSteppables.py",
}

CLP_STEPPABLE = '''
from cc3d.core.PySteppables import *


class LevelsSteppable(SteppableBasePy):
    def start(self):
        for cell in self.cell_list:
            self.contactLocalProductPlugin.setJVecValue(cell, 0, {1: 20, 2: 30}[cell.type])
'''

CMC_STEPPABLE = '''
from cc3d.core.PySteppables import *


class LevelsSteppable(SteppableBasePy):
    def start(self):
        accessor = self.contactMultiCadPlugin.getContactMultiCadDataAccessorPtr()
        for cell in self.cell_list:
            level = {1: 20, 2: 30}[cell.type]
            data = accessor.get(cell.extraAttribPtr)
            data.assignValue(0, level)
            data.assignValue(1, level / 2)
'''

MAIN = '''
from cc3d import CompuCellSetup
from {module} import LevelsSteppable

CompuCellSetup.register_steppable(steppable=LevelsSteppable(frequency=10))
CompuCellSetup.run()
'''


def _cpm_run(project, out):
    return subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(project), "--out", str(out), "--quiet"],
                          capture_output=True, text=True)


@pytest.mark.parametrize("name", list(REPLAYS))
def test_cpm_run_passes_testrun(tmp_path, name):
    rows = REPLAYS[name][0]
    project = scene(name)
    if name in STEPPABLES:
        dst = tmp_path / name
        shutil.copytree(project.parent, dst)
        module = STEPPABLES[name]
        sim_dir = dst / "Simulation"
        (sim_dir / module).write_text(CMC_STEPPABLE if "MultiCad" in name else CLP_STEPPABLE)
        main = sim_dir / (project.stem + ".py")
        assert main.exists()
        main.write_text(MAIN.format(module=module[:-3]))
        project = dst / project.name
    p = _cpm_run(project, tmp_path / "out")
    assert p.returncode == 0, p.stderr + p.stdout
    assert f"TestRun passed: {rows} recorded attempts agree with CompuCell3D" in p.stdout
