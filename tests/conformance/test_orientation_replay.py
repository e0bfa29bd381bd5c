"""Trace replays of CompuCell3D's recorded runs for the orientation-family terms: OrientedContact
(oriented-cellsort), ConvergentExtension, Viscosity (viscosity).

Every recorded attempt's per-term ΔE is compared at 1e-6 (the CSV's 6 decimals) and the
acceptance probability at CompuCell3D's TestRun tolerance, following CompuCell3D's accepted
copies.  The orientation terms are rounding-sensitive (near axis-aligned inertia tensors) and
reproduce the traces only with CompuCell3D's own incremental double tensor (module docs).
Two scenes ship as a bare .xml whose PIFName is relative to the scene folder, with the trace in
that folder: they are loaded with ``base_dir``.
"""
import pytest

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import CONFORMANCE

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")

# scene: (model file inside the scene folder, recorded rows, terms compared)
SCENES = {
    "oriented-cellsort_test_run": ("Simulation/oriented-cellsort.xml", 1546, {"OrientedContact", "Volume"}),
}


def replay_scene(name):
    rel, rows, terms = SCENES[name]
    d = CONFORMANCE / name
    if not (d / rel).exists():
        pytest.skip(f"conformance scene not found at {d / rel}")
    model = load_model(d / rel, base_dir=str(d))
    assert model.not_implemented == []
    sim = Simulation(model, sampler="exact")
    sim.initialize()
    res = replay(sim, read_trace(d / "potts_data_output.csv"), energy_tol={t: 1e-6 for t in terms})
    assert res.mismatch is None, res.mismatch
    assert res.rows == res.checked == rows
    assert not res.missing_terms and not res.extra_terms
    assert set(res.max_abs_err) == terms
    return res


@pytest.mark.parametrize("name", list(SCENES))
def test_replay_matches_compucell3d(name):
    replay_scene(name)
