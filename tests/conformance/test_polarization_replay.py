"""PolarizationOrientationExample: CompuCell3D's CellOrientation energy is 0 on every row.

The scene's steppable sets every cell's polarization vector to (1, 1, 0) with
LambdaCellOrientation 5; CompuCell3D still recorded CellOrientationEnergy = 0 for all 899
attempts (its registered changeEnergy returns 0).  The replay checks that column and
Contact/Surface/Volume to the CSV's 6 decimals, following the recorded copies; `cpm run`
with the scene's own steppable must pass CompuCell3D's TestRun.
"""
import subprocess
import sys

import numpy as np

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import scene

NAME = "PolarizationOrientationExample_test_run"


def test_cell_orientation_column_is_zero_and_other_terms_agree():
    path = scene(NAME)
    sim = Simulation(load_model(path), sampler="exact")
    sim.initialize()
    trace = read_trace(path.parent / "potts_data_output.csv")
    assert np.all(trace.data[:, 9 + trace.energy_columns.index("CellOrientationEnergy")] == 0.0)
    res = replay(sim, trace)
    assert res.ok, res.mismatch
    assert res.missing_terms == [] and res.extra_terms == []
    assert res.checked == res.rows == 899
    for term in ("CellOrientationEnergy", "Contact", "Surface", "Volume"):
        assert res.max_abs_err[term] <= 1e-5, term


def test_cpm_run_with_the_scenes_steppable_passes_testrun(tmp_path):
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(scene(NAME)), "--out", str(tmp_path),
                        "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "TestRun passed: 899 recorded attempts" in p.stdout
