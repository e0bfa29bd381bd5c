"""CompuCell3D's SBML demos (SBMLSolverExamples/*, the book chapter's DeltaNotch, the
FocalPointPlasticityLinks plugin demo, whose links carry Antimony models) run 20 MCS unchanged.

CompuCell3D's source is read from $CPM_CC3D_SOURCE: a source tree (with CompuCell3D/core/Demos)
or a bare git repository (read with ``git archive``).  Skipped when it is unset or the sbml
extra is missing."""
import io
import json
import math
import os
import subprocess
import tarfile
from pathlib import Path

import pytest

pytest.importorskip("roadrunner", reason='libRoadRunner is not installed (the sbml extra: pip install -e ".[sbml]")')
pytest.importorskip("antimony", reason='Antimony is not installed (the sbml extra: pip install -e ".[sbml]")')

from cpm.cli import main as cli  # noqa: E402

DEMOS = "CompuCell3D/core/Demos"
RUNS = {
    "SBMLSolver": "SBMLSolverExamples/SBMLSolver/SBMLSolver.cc3d",
    "SBMLSolverLegacy": "SBMLSolverExamples/SBMLSolverLegacy/SBMLSolverLegacy.cc3d",
    "DeltaNotch": "SBMLSolverExamples/DeltaNotch/DeltaNotch.cc3d",
    "Gillespie_FixedRandomSeed": "SBMLSolverExamples/Gillespie_FixedRandomSeed/Gillespie_FixedRandomSeed.cc3d",
    "Gillespie_Randomized": "SBMLSolverExamples/Gillespie_Randomized/Gillespie_randomized.cc3d",
    "SBMLSolverAntimony": "SBMLSolverExamples/SBMLSolverAntimony/SBMLSolverAntimony/SBMLSolverAntimony.cc3d",
    "SBMLSolverAntimony3": "SBMLSolverExamples/SBMLSolverAntimony/SBMLSolverAntimony3/SBMLSolverAntimony3.cc3d",
    "SBMLSolverOscilatorDemo": "SBMLSolverExamples/SBMLSolverOscilatorDemo/SBMLSolverOscilatorDemo.cc3d",
    "BookDeltaNotch": "BookChapterDemos_ComputationalMethodsInCellBiology/DeltaNotch/DeltaNotch.cc3d",
    "FocalPointPlasticityLinks": "PluginDemos/FocalPointPlasticityLinks/FocalPointPlasticityLinks.cc3d",
}
ANTIMONY2 = "SBMLSolverExamples/SBMLSolverAntimony/SBMLSolverAntimony2/SBMLSolverAntimony2.cc3d"


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    src = os.environ.get("CPM_CC3D_SOURCE")
    if not src:
        pytest.skip("CPM_CC3D_SOURCE is not set (CompuCell3D's source tree or bare git repository)")
    src = Path(src)
    if (src / DEMOS).is_dir():
        return src / DEMOS
    dest = tmp_path_factory.mktemp("cc3d_sbml_demos")
    try:
        data = subprocess.run(["git", "--git-dir", str(src), "archive", "HEAD", f"{DEMOS}/SBMLSolverExamples",
                               f"{DEMOS}/BookChapterDemos_ComputationalMethodsInCellBiology/DeltaNotch",
                               f"{DEMOS}/PluginDemos/FocalPointPlasticityLinks"],
                              check=True, capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        pytest.skip(f"cannot read CompuCell3D's demos from CPM_CC3D_SOURCE={src}: {e}")
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest / DEMOS


def _run(demos, name, tmp_path, capsys, steps=20):
    out = tmp_path / name
    rc = cli(["run", str(demos / RUNS[name]), "--steps", str(steps), "--seed", "3", "--out", str(out), "--quiet"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["mcs"] == steps and "error" not in summary
    return cap.out, summary


@pytest.mark.parametrize("name", ["SBMLSolver", "SBMLSolverLegacy", "DeltaNotch", "SBMLSolverAntimony3",
                                  "SBMLSolverOscilatorDemo", "BookDeltaNotch", "FocalPointPlasticityLinks"])
def test_demo_runs_20_mcs(demos, name, tmp_path, capsys):
    _run(demos, name, tmp_path, capsys)


def _gillespie_rows(text):
    rows = [ln.split() for ln in text.splitlines() if len(ln.split()) == 4]
    return [(int(m), int(c), float(a), float(b)) for m, c, a, b in rows]


def test_gillespie_fixed_seed_demo_moves_its_two_cells_in_lock_step(demos, tmp_path, capsys):
    """The demo's own docstring: with set_gillespie_integrator_seed(20) both cells' identical
    models get the same seed, so their A and B agree at every MCS; molecules are conserved."""
    out, _ = _run(demos, "Gillespie_FixedRandomSeed", tmp_path, capsys)
    rows = _gillespie_rows(out)
    assert len(rows) == 40
    by_mcs = {}
    for m, c, a, b in rows:
        assert a + b == 100 and a == int(a)
        by_mcs.setdefault(m, []).append((a, b))
    assert all(v[0] == v[1] for v in by_mcs.values()) and by_mcs[19][0][0] < 100
    again, _ = _run(demos, "Gillespie_FixedRandomSeed", tmp_path / "again", capsys)
    assert _gillespie_rows(again) == rows


def test_gillespie_randomized_demo_gives_each_cell_its_own_stream(demos, tmp_path, capsys):
    out, _ = _run(demos, "Gillespie_Randomized", tmp_path, capsys)
    rows = _gillespie_rows(out)
    assert len(rows) == 40 and all(a + b == 100 for _, _, a, b in rows)
    per_cell = {}
    for m, c, a, _ in rows:
        per_cell.setdefault(c, []).append(a)
    first, second = per_cell.values()
    assert first != second


def test_antimony_demo_follows_exponential_decay(demos, tmp_path, capsys):
    """S1 => S2 at k1 = 1, S1(0) = 1, step 0.0025: cell 1 prints S1, S2 after each step; with the
    demo's tolerances (relative 1e-10, applied) S1 = exp(-0.0025 n) within 100 n rtol (the CVODE
    restart bound of test_sbml_solver.py) and S1 + S2 = 1."""
    out, _ = _run(demos, "SBMLSolverAntimony", tmp_path, capsys)
    pairs = [tuple(map(float, ln.split())) for ln in out.splitlines() if len(ln.split()) == 2]
    assert len(pairs) == 20
    for n, (s1, s2) in enumerate(pairs, start=1):
        assert s1 == pytest.approx(math.exp(-0.0025 * n), rel=100 * n * 1e-10) and s1 + s2 == pytest.approx(1.0, rel=1e-12)


def test_antimony2_demo_is_reported_for_its_missing_solver(demos, tmp_path, capsys):
    """SBMLSolverAntimony2 also uses FastDiffusionSolver2DFE, which cpm does not have yet."""
    rc = cli(["run", str(demos / ANTIMONY2), "--steps", "20", "--out", str(tmp_path / "a2"), "--quiet"])
    assert rc == 1 and "FastDiffusionSolver2DFE" in capsys.readouterr().err
