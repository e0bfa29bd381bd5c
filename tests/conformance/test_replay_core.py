"""Trace replay of CompuCell3D's recorded runs for the core terms (Volume, Surface, Contact).

Every recorded attempt's per-term ΔE and acceptance probability is recomputed while
following CompuCell3D's accepted copies (CompuCell3D's own TestRun tolerances:
3e-4 absolute per term, 1e-4 for the probability).  Scenes with Chemotaxis (not
implemented yet) are loaded with ``allow_not_implemented``; its recorded ΔE is added
to ours for the probability check, and every other column must match.
"""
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


@pytest.mark.parametrize("name", ["amoebae_2D_test_run", "bacterium_macrophage_periodic_test_run",
                                  "bacterium_macrophage_test_run"])
def test_replay_contact_volume_surface_columns(name):
    res = replay_scene(name, expect_missing=["Chemotaxis"])
    for term in ("Contact", "Volume", "Surface"):
        assert res.max_abs_err[term] <= 1e-5      # the CSV's 6 decimals
