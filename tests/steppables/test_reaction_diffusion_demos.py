"""CompuCell3D's ReactionDiffusionSolverFE demos (read from CompuCell3D's source when available):
which validate, a few run 5 MCS, and one is checked against a float64 re-computation.

Demos that still cannot run, and why (asserted below so a change is noticed):
* FitzhughNagumoSubregion, GiererMeinhardtSubRegion, SchnakengbergSubRegion: their steppables
  import ``cc3d.cpp.PlayerPython`` (not in the compatibility layer);
* Validation/PDESuiteTests/*: ``cc3d.core.Validation`` (CompuCell3D's PDE test harness);
* FluctuationCompensatorDemo: FluctuationCompensator (not implemented yet).

Tolerance of the re-computation (ReactionDiffusion_2D_muparser, periodic, all Medium, D = 0.01,
one sub-step, dt = 1): float32 storage and sums vs float64: ≤ 8 roundings of ≤ 2^-24 relative per
site and step; in max norm a difference (e_F, e_H) grows per step by at most
|2 − 4D − F²| + 4D + 1 ≤ 3 (F² ≤ 4 here) for F and 1 + 0.08 for H, so after t steps
|Δ| ≤ Σ_k 3^k · 8 · 2^-24 · max|c| ≤ 3^(t+1) · 8 · 2^-24 · max|c|.
"""

import numpy as np
import pytest

from cpm.cli import main as cli
from tests import cc3d_source

DEMOS = "CompuCell3D/core/Demos"
VALIDATE = {   # project -> None (validates) or what cpm validate reports instead
    "Models/FitzHughNagumo/FitzHughNagumo.cc3d": None,
    "ReactionDiffusionModels/ThreeComponentModels/FitzhughNagumoThreecomp/FitzhughNagumoThreeComponent.cc3d": None,
    "ReactionDiffusionModels/ThreeComponentModels/SchnackenbergThreeComponent/SchankenbergThreeComponent.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/FitzHughNagumo/FitzHughNagumoV4.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/GiererMeinhardtSimulation1/GiererMeinhardtSimulation1.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/GiererMeinhardtSimulation2/GiererMeinhardtSimulation2.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/GrayScott/GrayScott.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/Oscillatorypattern/OscillatoryPattern.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/Schnakenberg/SchnackenbergCC3D_V4.cc3d": None,
    "ReactionDiffusionModels/TwoComponentRectangular/ThomasModel/ThomasModel.cc3d": None,
    "SteppableDemos/ReactionDiffusionSolverFE/RD_test/ReactionDiffusion_2D.cc3d": None,
    "SteppableDemos/ReactionDiffusionSolverFE/ReactionDiffusion_2D/ReactionDiffusion_2D.cc3d": None,
    "SteppableDemos/ReactionDiffusionSolverFE/ReactionDiffusion_2D_FN/ReactionDiffusion_2D_FN.cc3d": None,
    "SteppableDemos/ReactionDiffusionSolverFE/ReactionDiffusion_2D_muparser/ReactionDiffusion_2D_muparser.cc3d": None,
    "ReactionDiffusionModels/TwoComponentCircularRegions/GiererMeinhardtSubRegion/GiererMeinhardtSubRegion.cc3d":
        "cc3d.cpp.PlayerPython",
    "Validation/PDESuiteTests/PDETestPeriodicFE/PDETestPeriodicFE.cc3d": "cc3d.core.Validation",
    "SteppableDemos/FluctuationCompensator/FluctuationCompensatorDemo/FluctuationCompensatorDemo.cc3d":
        "FluctuationCompensator is not implemented yet",
}
RUN = ["Models/FitzHughNagumo/FitzHughNagumo.cc3d",
       "ReactionDiffusionModels/TwoComponentRectangular/GrayScott/GrayScott.cc3d",
       "SteppableDemos/ReactionDiffusionSolverFE/ReactionDiffusion_2D_muparser/ReactionDiffusion_2D_muparser.cc3d"]


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    parts = sorted({"/".join(p.split("/")[:2]) for p in VALIDATE})
    return cc3d_source.extract([f"{DEMOS}/{p}" for p in parts], tmp_path_factory.mktemp("rd_demos")) / DEMOS


@pytest.mark.parametrize("project", sorted(VALIDATE))
def test_demo_validates(demos, project, capsys):
    rc = cli(["validate", "--exec", str(demos / project)])
    captured = capsys.readouterr()
    if VALIDATE[project] is None:
        assert rc == 0, captured.err
        assert "OK — lattice" in captured.out
    else:
        assert rc == 1 and VALIDATE[project] in captured.err


@pytest.mark.parametrize("project", RUN)
def test_demo_runs_5_mcs(demos, project, tmp_path):
    import json
    out = tmp_path / "out"
    assert cli(["run", str(demos / project), "--steps", "5", "--out", str(out), "--quiet", "--seed", "2"]) == 0
    assert json.loads((out / "summary.json").read_text())["mcs"] == 5


def test_muparser_demo_against_float64(demos):
    from cpm.api import simulation
    sim = simulation(demos / RUN[2], sampler="exact", seed=1)
    F, H = sim.fields.view("F"), sim.fields.view("H")
    f = np.array(F[:, :, 0], dtype=np.float64)
    h = np.array(H[:, :, 0], dtype=np.float64)
    assert f.max() == np.float64(np.float32(0.1)) and h.max() == 0.0          # the pulse file
    D = np.float64(np.float32(0.01))
    t = 5
    for m in range(t):
        sim.solvers[0].step(m)
        lap_f = sum(np.roll(f, s, a) for s in (1, -1) for a in (0, 1)) - 4 * f
        lap_h = sum(np.roll(h, s, a) for s in (1, -1) for a in (0, 1)) - 4 * h
        f, h = (f + D * lap_f + (f - f ** 3 / 3 + 0.3 - h),
                h + D * lap_h + np.where(f > 0.0, 0.08 * f - 0.064 * h + 0.056, 0.08 * f - 0.064 * h))
    cmax = max(np.abs(f).max(), np.abs(h).max())
    tol = 3 ** (t + 1) * 8 * 2.0 ** -24 * cmax
    assert np.abs(F[:, :, 0] - f).max() <= tol and np.abs(H[:, :, 0] - h).max() <= tol
    assert f.max() - f.min() > 0.01                                          # the pulse is still there
