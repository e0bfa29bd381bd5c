"""Curvature_test_run: CompuCell3D's recorded run of Curvature on the hexagonal lattice (Volume,
Contact, FocalPointPlasticity, Curvature, ExternalPotential; 884 energy-evaluated attempts).

Every recorded attempt's per-term ΔE is recomputed while following CompuCell3D's accepted copies,
compared at 1e-6 (the CSV's 6 decimals; FPP and Curvature reproduce CompuCell3D's float32 steps),
and ``cpm run`` of the bare .xml passes its <TestRun/> (with ``--cc3d-version 4.2.4``: the trace
was recorded before 4.7, when Steps 1 swept at MCS 0).  This checks the hexagonal lattice's copy
and Contact tables (neighbour order 2), HexCoord centres of mass, precalculateCentroid in hex
coordinates (FPP and Curvature), junction making within a cluster and the bending energy.
"""
import subprocess
import sys

import pytest

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import CONFORMANCE

SCENE = CONFORMANCE / "Curvature_test_run"
XML = SCENE / "Simulation" / "Curvature.xml"
TERMS = {"Contact", "Curvature", "ExternalPotential", "FocalPointPlasticity", "Volume"}

pytestmark = pytest.mark.skipif(not XML.exists(), reason="conformance data not available")


def test_curvature_replay_matches_compucell3d():
    model = load_model(XML, base_dir=str(SCENE))
    assert model.not_implemented == [] and model.potts.lattice_type == "Hexagonal"
    # the replay follows the trace's own sites (no random stream): the boundary kernel is the one
    # `cpm run` compiles too
    sim = Simulation(model, sampler="boundary", cc3d_version="4.2.4")
    sim.initialize()
    res = replay(sim, read_trace(SCENE / "potts_data_output.csv"), energy_tol={t: 1e-6 for t in TERMS})
    assert res.mismatch is None, res.mismatch
    assert res.rows == res.checked == 884
    assert not res.missing_terms and not res.extra_terms
    assert set(res.max_abs_err) == TERMS


def test_cpm_run_passes_the_curvature_testrun(tmp_path):
    # recorded by CompuCell3D < 4.7, which swept at MCS 0 (Steps 1): --cc3d-version 4.2.4
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(XML), "--out", str(tmp_path), "--quiet",
                        "--cc3d-version", "4.2.4"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "TestRun passed: 884 recorded attempts agree with CompuCell3D" in p.stdout
