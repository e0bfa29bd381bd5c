"""Trace replay of CompuCell3D's recorded runs for the core terms (Volume, Surface, Contact)
and Chemotaxis.

Every recorded attempt's per-term ΔE and acceptance probability is recomputed while
following CompuCell3D's accepted copies (CompuCell3D's own TestRun tolerances:
3e-4 absolute per term, 1e-4 for the probability).  The chemotaxis scenes (fields from
DiffusionSolverFE: a concentration file, secretion, diffusion) are checked column by
column at 1e-6: the CSV rounds to 6 decimals (≤ 5e-7) and the Chemotaxis ΔE is computed in
float32 operation by operation as CompuCell3D does (in double, the saturation formula with
λ = 2e6 of amoebae_2D_secretion would differ by up to ~0.1).  Like CompuCell3D's own TestRun
(Steps 1), the replay follows all rows as one sweep; tests/conformance/test_chemotaxis_replay.py
regenerates the traces MCS by MCS, with the solver running between the sweeps.
"""
import json
import shutil
import subprocess
import sys

import pytest

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import CONFORMANCE, scene


def replay_scene(name, expect_missing=()):
    path = scene(name)
    model = load_model(path, allow_not_implemented=True)
    sim = Simulation(model, sampler="exact")
    sim.initialize()
    res = replay(sim, read_trace(path.parent / "potts_data_output.csv"))
    assert res.ok, res.mismatch
    assert res.missing_terms == list(expect_missing)
    assert res.checked == res.rows > 100
    return res


def test_cpm_run_passes_cellsort_testrun(tmp_path):
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(scene("cellsort_test_run")), "--out",
                        str(tmp_path), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "TestRun passed: 1556 recorded attempts" in p.stdout
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["test_run"]["ok"] and s["test_run"]["checked"] == 1556
    assert s["energy_evaluations"] == 1556 and s["accepted"] == 476    # the recorded copies followed


def test_cpm_run_stops_at_the_first_disagreement(tmp_path):
    src = scene("cellsort_test_run").parent
    dst = tmp_path / "scene"
    shutil.copytree(src, dst)
    trace = dst / "potts_data_output.csv"
    lines = trace.read_text().split("\n")
    row = lines[101].split(",")                    # CSV line 102 = row 101: Contact recorded 0
    assert row[:6] == ["28", "29", "0", "27", "28", "0"] and float(row[9]) == 0.0
    row[9] = "1"
    lines[101] = ",".join(row)
    trace.write_text("\n".join(lines))
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(dst / "cellsort_2D.cc3d"), "--out",
                        str(tmp_path / "out"), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 1
    assert f"TestRun FAILED: {trace}: row 101 (CSV line 102; target (28,29,0) source (27,28,0)): " \
           "Contact: recorded 1.000000, computed 0.000000 (|diff| 1)" in p.stderr
    assert "Traceback" not in p.stderr


CHEMOTAXIS_SCENES = {"amoebae_2D_test_run": 1105, "amoebae_2D_secretion_test_run": 952,
                     "bacterium_macrophage_periodic_test_run": 2313, "bacterium_macrophage_test_run": 164,
                     "chemotaxis_by_cell_id_test_run": 1588}


@pytest.mark.parametrize("name", sorted(CHEMOTAXIS_SCENES))
def test_replay_chemotaxis_scenes_every_column(name):
    res = replay_scene(name)
    assert res.checked == CHEMOTAXIS_SCENES[name]
    assert not res.extra_terms
    for term in ("Contact", "Volume", "Surface", "Chemotaxis"):
        assert res.max_abs_err[term] <= 1e-6      # the CSV's 6 decimals


def test_cpm_run_passes_a_chemotaxis_testrun(tmp_path):
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(scene("amoebae_2D_secretion_test_run")), "--out",
                        str(tmp_path), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "TestRun passed: 952 recorded attempts agree with CompuCell3D" in p.stdout
