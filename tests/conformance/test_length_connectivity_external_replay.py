"""Trace replays and exact-stream regeneration for LengthConstraint, ConnectivityGlobal and
ExternalPotential scenes of CompuCell3D's recorded test runs.

The scenes' Python steppables (not part of the conformance data) are applied by hand before
the replay: elongationFlexTest: type 1 cells LengthConstraint λ 20 target 20, type 2 λ 20
target 30, both connectivityOn; connectivity_elongation_fast: types 1 and 2 connectivityOn;
connectivity_global_fast_python: cells with id < 100 connectivityOn.

LengthConstraint in the 2D scenes is compared at 1e-6: their project version (3.6.1) selects
CompuCell3D's ≤ 4.4.0 float32 formula, which the engine evaluates from CompuCell3D's own
incremental double tensor, so the numbers agree to the CSV's 6 decimals (with the 4.4.1+
double formula the difference would reach ≈ 1e-3: one float32 ulp of L ≈ 20 is 2e-6, times
dE/dL = 2λ|L − L_T| ≈ 400).  The Connectivity column must match exactly.
"""
import shutil

import numpy as np
import pytest

from cpm import api
from cpm.cells import CONN_ON, TYPE
from cpm.io.trace import read_trace, replay
from cpm.run import Runner
from steppables.facades import of
from tests.conftest import CONFORMANCE, scene
from tests.conformance.test_exact_stream import compare_traces

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")


def apply_steppable(name, sim):
    """What each scene's Python steppable does in start()."""
    ci = sim.cells.ci
    lc = next((tk.owner for tk in sim.term_kernels if tk.name == "LengthConstraint"), None)
    for c in sim.cells.alive_ids():
        t = ci[c, TYPE]
        if name == "elongationFlexTest_test_run" and t in (1, 2):
            of(lc).setLengthConstraintData(int(c), 20, 20 if t == 1 else 30)     # the steppable's call
            ci[c, CONN_ON] = 1
        elif name == "connectivity_elongation_fast_test_run" and t in (1, 2):
            ci[c, CONN_ON] = 1
        elif name == "connectivity_global_fast_python_test_run" and c < 100:
            ci[c, CONN_ON] = 1


REPLAYS = {
    # scene: (rows, terms that must be compared)
    "ExternalPotential_test_run": (1145, {"Contact", "ExternalPotential", "Volume"}),
    "elongationFlexTest_test_run": (674, {"Contact", "LengthConstraint", "Volume"}),
    "elongationTest3D_test_run": (1424, {"Contact", "LengthConstraint", "Volume"}),
    "connectivity_elongation_fast_test_run": (1286, {"Contact", "LengthConstraint", "Volume"}),
    "connectivity_global_fast_test_run": (3540, {"Contact", "Volume"}),
    "connectivity_global_fast_python_test_run": (5588, {"Contact", "Volume"}),
}


@pytest.mark.parametrize("name", list(REPLAYS))
def test_replay_matches_compucell3d(name):
    rows, terms = REPLAYS[name]
    sim = api.simulation(str(scene(name)), sampler="exact")
    apply_steppable(name, sim)
    trace = read_trace(CONFORMANCE / name / "potts_data_output.csv")
    tol = {t: 1e-6 for t in terms}      # the CSV rounds to 6 decimals
    res = replay(sim, trace, energy_tol=tol)
    assert res.mismatch is None, res.mismatch
    assert res.rows == res.checked == rows
    assert not res.missing_terms and not res.extra_terms
    assert set(res.max_abs_err) == terms
    assert trace.has_connectivity == name.startswith(("elongation", "connectivity"))


class _StartAndStop:
    """Applies the scene's steppable at start and stops once the recorded number of rows is
    written (the traces span several sweeps although the XML says Steps 1)."""
    frequency = 1
    runBeforeMCS = 0

    def __init__(self, name, sim, rows):
        self.name, self.sim, self.rows, self.runner = name, sim, rows, None

    def start(self):
        apply_steppable(self.name, self.sim)

    def step(self, mcs):
        if self.sim._trace.rows >= self.rows:
            self.runner.stop_simulation()

    def finish(self):
        pass


@pytest.mark.parametrize("name,sweeps", [("connectivity_global_fast_test_run", 2),
                                         ("elongationFlexTest_test_run", 12)])
def test_exact_sampler_regenerates_trace(tmp_path, name, sweeps):
    dst = tmp_path / name
    shutil.copytree(CONFORMANCE / name, dst)
    (dst / "potts_data_output.csv").rename(dst / "recorded.csv")
    rec = read_trace(dst / "recorded.csv")
    for xml in (dst / "Simulation").glob("*.xml"):
        xml.write_text(xml.read_text().replace("<TestRun/>", "<TestOutputGenerate/>"))
    out = tmp_path / "out"
    sim = api.simulation(str(next(dst.glob("*.cc3d"))), sampler="exact", output_dir=str(out))
    st = _StartAndStop(name, sim, rec.n_rows)
    runner = Runner(sim, [st], steps=100)
    st.runner = runner
    res = api.run(sim, out=str(out), runner=runner)
    assert res.sweeps == sweeps
    ours = read_trace(out / "potts_data_output.csv")
    assert ours.has_connectivity and rec.has_connectivity
    compare_traces(rec, ours)
    np.testing.assert_array_equal(ours.data[:, -1], rec.data[:, -1])      # Connectivity column
