"""CompuCell3D's recorded test runs whose projects need their Python steppables: ``cpm run``
execs the project's script, the steppables set per-cell parameters (LengthConstraint data,
connectivityOn, an FPP anchor) in start(), and the replay agrees with CompuCell3D's trace.
A negative control shows the steppable matters: without it the replay fails."""
import shutil

import pytest

from cpm.cli import main as cli
from cpm.energy import term_names

SCENES = {
    "FocalPointPlasticityAnchorsPython_test_run": ("FocalPointPlasticity", "ExternalPotential"),
    "connectivity_global_fast_python_test_run": ("ConnectivityGlobal",),
    "elongationFlexTest_test_run": ("LengthConstraint", "Connectivity"),
    "connectivity_elongation_fast_test_run": ("LengthConstraint", "Connectivity"),
}


def _need(terms):
    missing = [t for t in terms if t not in term_names()]
    if missing:
        pytest.skip(f"engine terms not available: {missing}")


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_python_scene_replays(scene, conformance_dir, tmp_path, capsys):
    _need(SCENES[scene])
    project = sorted((conformance_dir / scene).glob("*.cc3d"))[0]
    assert cli(["run", str(project), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    assert "TestRun passed" in capsys.readouterr().out


def test_without_the_steppable_the_replay_fails(conformance_dir, tmp_path, capsys):
    _need(SCENES["elongationFlexTest_test_run"])
    src = conformance_dir / "elongationFlexTest_test_run"
    dst = tmp_path / "scene"
    shutil.copytree(src, dst)
    main = dst / "Simulation" / "elongationFlexTest.py"
    main.write_text("from cc3d import CompuCellSetup\nCompuCellSetup.register_steppable  # nothing registered\n"
                    "x = 1\nCompuCellSetup.run()\n")
    assert cli(["run", str(dst / "elongationFlexTest.cc3d"), "--out", str(tmp_path / "out"), "--quiet"]) == 1
    assert "TestRun FAILED" in capsys.readouterr().err
