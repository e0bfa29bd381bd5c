"""Chemotaxis scenes of CompuCell3D's recorded test runs: exact-stream regeneration MCS by MCS,
and ChemotaxisCompartment (whose steppable builds the cells and the field) end to end.

The recorded traces were made with ``Steps`` 1000-10000 and stopped after a number of rows
(they span 5 to 53 sweeps); the replay in test_replay_core follows all rows as one sweep,
as CompuCell3D's own TestRun does.  Here the exact sampler (Legacy generator, seed 1)
regenerates each trace from scratch, with DiffusionSolverFE (diffusion, decay, secretion)
running after every sweep as in CompuCell3D's Simulator::step: every attempted site, outcome,
probability and per-term ΔE must agree with the recording (ΔE to 1e-6 / 1e-5 relative, the
CSV's rounding).

What these traces can and cannot show: the chemotaxing cells never sit on sites whose
concentration the solver changed within the recorded rows, so the same traces also regenerate
with the solver switched off (checked below, so that this stays known); the solver itself is
tested in tests/physics/test_diffusion_fe.py.
"""
import shutil

import numpy as np
import pytest

from cpm import api
from cpm.cli import main as cli
from cpm.io.trace import read_trace
from cpm.run import Runner
from tests.conformance.test_exact_stream import compare_traces
from tests.conftest import CONFORMANCE

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")

SCENES = {   # scene: (rows, sweeps the recording spans)
    "amoebae_2D_test_run": (1105, 41),
    "amoebae_2D_secretion_test_run": (952, 41),
    "bacterium_macrophage_test_run": (164, 12),
    "bacterium_macrophage_periodic_test_run": (2313, 5),
    "chemotaxis_by_cell_id_test_run": (1588, 53),
}


class _Stop:
    """Stops the run once the recorded number of rows has been written (before the scene's own
    Steps would: the recordings ran longer than their Steps 1)."""
    frequency = 1
    runBeforeMCS = 0

    def __init__(self, sim, rows, start=None, on_step=None):
        self.sim, self.rows, self.runner, self._start, self._on_step = sim, rows, None, start, on_step

    def start(self):
        if self._start:
            self._start(self.sim)

    def step(self, mcs):
        if self._on_step:
            self._on_step(self.sim, mcs)
        if self.sim._trace.rows >= self.rows:
            self.runner.stop_simulation()

    def finish(self):
        pass


def _copy_as_generate(tmp_path, name):
    dst = tmp_path / name
    shutil.copytree(CONFORMANCE / name, dst)
    (dst / "potts_data_output.csv").rename(dst / "recorded.csv")
    for xml in (dst / "Simulation").glob("*.xml"):
        xml.write_text(xml.read_text().replace("<TestRun/>", "<TestOutputGenerate/>"))
    return dst, read_trace(dst / "recorded.csv")


def regenerate(tmp_path, name, start=None, solver=True, on_step=None):
    dst, rec = _copy_as_generate(tmp_path, name)
    out = tmp_path / "out"
    sim = api.simulation(str(next(dst.glob("*.cc3d"))), sampler="exact", output_dir=str(out))
    if not solver:
        sim.solvers = []
    st = _Stop(sim, rec.n_rows, start, on_step)
    runner = Runner(sim, [st], steps=20000)
    st.runner = runner
    res = api.run(sim, out=str(out), runner=runner)
    return rec, read_trace(out / "potts_data_output.csv"), res, sim


@pytest.mark.parametrize("name", sorted(SCENES))
def test_exact_sampler_regenerates_the_trace_mcs_by_mcs(tmp_path, name):
    rows, sweeps = SCENES[name]
    rec, ours, res, sim = regenerate(tmp_path, name)
    assert rec.n_rows == rows and res.sweeps == sweeps
    assert "Chemotaxis" in ours.energy_columns
    compare_traces(rec, ours)
    assert len(sim.solvers) == 1 and sim.solvers[0].steps == sweeps      # the solver ran after every sweep


def test_secretion_happened_between_the_sweeps(tmp_path):
    """amoebae_2D_secretion: D = 0, so no sub-step: Secretion runs once per MCS, 20 on every site
    an Amoeba owns after that MCS's sweep (what a Python steppable, which runs after the solver,
    sees).  So the field must have risen by exactly 20 × (number of MCS the site was Amoeba),
    nowhere else (the file's values are integers: the float32 sums are exact)."""
    seen = []

    def record(sim, mcs):
        seen.append((sim.cells.ci[sim.lattice.grid, 0] == sim.type_ids["Amoeba"]) & (sim.lattice.grid != 0))

    rec, ours, res, sim = regenerate(tmp_path, "amoebae_2D_secretion_test_run", on_step=record)
    assert len(seen) == 41
    from cpm.model.concentration import read_concentration_file
    xyz, v = read_concentration_file(str(CONFORMANCE / "amoebae_2D_secretion_test_run" / "Simulation" /
                                         "amoebaConcentrationField_2D.txt"))
    start = np.zeros(sim.lattice.dims, dtype=np.float32)
    start[xyz[:, 0], xyz[:, 1], xyz[:, 2]] = v
    gain = np.asarray(sim.fields.view("FGF")) - start
    expected = 20.0 * np.sum(seen, axis=0)
    assert expected.max() > 0
    np.testing.assert_array_equal(gain, expected)


def test_these_traces_do_not_depend_on_the_solver(tmp_path):
    """Known limitation of the recorded data (see the module doc): without the solver the traces
    regenerate too, so the solver is tested by the physics tests, not by these traces."""
    rec, ours, _, _ = regenerate(tmp_path, "bacterium_macrophage_periodic_test_run", solver=False)
    compare_traces(rec, ours)


def _compartment_start(sim):
    """ChemotaxisCompartment's steppable (conformance README): cells A, B, C as 20x10 blocks at
    x 60-79, 40-59, 20-39, y 50-59; B and C join cluster 1; FGF[x, :, :] = x for x in 20..74."""
    from cpm.cells import CLUSTER
    ids = {}
    for name, x0 in (("A", 60), ("B", 40), ("C", 20)):
        c = sim.create_cell(sim.type_ids[name])
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + 19, 50, 59, 0, 0), c)
        ids[name] = c
    sim.cells.ci[ids["B"], CLUSTER] = 1
    sim.cells.ci[ids["C"], CLUSTER] = 1
    fgf = sim.fields.view("FGF")
    for x in range(20, 75):
        fgf[x, :, :] = x


def test_chemotaxis_compartment_regenerates(tmp_path):
    rec, ours, res, sim = regenerate(tmp_path, "ChemotaxisCompartment_test_run", start=_compartment_start)
    assert rec.n_rows == 1627 and res.sweeps == 11
    compare_traces(rec, ours)
    chem = ours.data[:, 9 + ours.energy_columns.index("Chemotaxis")]
    assert np.count_nonzero(chem) == 164 and np.abs(chem).max() == 7400.0     # λ 100 × FGF 74


def test_chemotaxis_compartment_needs_the_compartment_rule(tmp_path):
    """Negative control: without DisallowChemotaxisBetweenCompartments the replay disagrees."""
    dst = tmp_path / "scene"
    shutil.copytree(CONFORMANCE / "ChemotaxisCompartment_test_run", dst)
    xml = dst / "Simulation" / "ChemotaxisCompartment.xml"
    xml.write_text(xml.read_text().replace('DisallowChemotaxisBetweenCompartments=""', ""))
    assert cli(["run", str(dst / "ChemotaxisCompartment.cc3d"), "--out", str(tmp_path / "o"), "--quiet"]) == 1


def test_cpm_run_chemotaxis_compartment_with_its_steppable(tmp_path, capsys):
    project = CONFORMANCE / "ChemotaxisCompartment_test_run" / "ChemotaxisCompartment.cc3d"
    assert cli(["run", str(project), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    assert "TestRun passed: 1627 recorded attempts agree with CompuCell3D" in capsys.readouterr().out
