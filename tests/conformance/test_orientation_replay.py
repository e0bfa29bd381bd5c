"""Trace replays of CompuCell3D's recorded runs for the orientation-family terms: OrientedContact
(oriented-cellsort), ConvergentExtension, Viscosity (viscosity).

Every recorded attempt's per-term ΔE is compared at 1e-6 (the CSV's 6 decimals) and the
acceptance probability at CompuCell3D's TestRun tolerance, following CompuCell3D's accepted
copies.  The orientation terms are rounding-sensitive (near axis-aligned inertia tensors) and
reproduce the traces only with CompuCell3D's own incremental double tensor (module docs).
Two scenes ship as a bare .xml whose PIFName is relative to the scene folder, with the trace in
that folder: they are loaded with ``base_dir``.
"""
import json
import subprocess
import sys

import pytest

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import CONFORMANCE

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")

# scene: (model file inside the scene folder, CompuCell3D version, recorded rows, terms compared).
# ConvergentExtension's trace was recorded on 2020-12-12 (CompuCell3D's repository), before 4.2.5
# changed MomentOfInertia's eccentricity update (Semantics.inertia_ecc_from_new_cell); its bare
# .xml would otherwise get the newest semantics.
SCENES = {
    "oriented-cellsort_test_run": ("Simulation/oriented-cellsort.xml", None, 1546, {"OrientedContact", "Volume"}),
    "ConvergentExtension_test_run": ("Simulation/ConvergentExtension.xml", "4.2.4", 1002,
                                     {"Contact", "ConvergentExtansion", "LengthConstraint", "Volume"}),
    # Viscosity is 0 before MCS 100 (every recorded row): this checks that rule and the others' columns
    "viscosity_test_run": ("viscosityDemo.cc3d", None, 19155, {"ExternalPotential", "Surface", "Viscosity", "Volume"}),
}


def replay_scene(name, version="scene"):
    rel, scene_version, rows, terms = SCENES[name]
    d = CONFORMANCE / name
    if not (d / rel).exists():
        pytest.skip(f"conformance scene not found at {d / rel}")
    model = load_model(d / rel, **({"base_dir": str(d)} if rel.endswith(".xml") else {}))
    assert model.not_implemented == []
    sim = Simulation(model, sampler="exact", cc3d_version=scene_version if version == "scene" else version)
    sim.initialize()
    res = replay(sim, read_trace(d / "potts_data_output.csv"), energy_tol={t: 1e-6 for t in terms})
    if version != "scene":
        return res
    assert res.mismatch is None, res.mismatch
    assert res.rows == res.checked == rows
    assert not res.missing_terms and not res.extra_terms
    assert set(res.max_abs_err) == terms
    return res


@pytest.mark.parametrize("name", list(SCENES))
def test_replay_matches_compucell3d(name):
    replay_scene(name)


def test_convergent_extension_trace_needs_the_old_eccentricity_rule():
    """With 4.2.5+'s MomentOfInertia (each cell its own eccentricity; 4.4.0 keeps LengthConstraint's
    float32 formula of the recording) the trace is not reproduced: the first row reading a cell
    that lost a pixel differs (row 10: 11.41 recorded)."""
    res = replay_scene("ConvergentExtension_test_run", version="4.4.0")
    assert res.mismatch is not None and "row 10 " in res.mismatch and "ConvergentExtansion" in res.mismatch


def test_cpm_run_passes_the_viscosity_testrun(tmp_path):
    path = CONFORMANCE / "viscosity_test_run" / "viscosityDemo.cc3d"
    if not path.exists():
        pytest.skip(f"conformance scene not found at {path}")
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(path), "--out", str(tmp_path), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "TestRun passed: 19155 recorded attempts agree with CompuCell3D" in p.stdout
    assert json.loads((tmp_path / "summary.json").read_text())["test_run"]["ok"]
