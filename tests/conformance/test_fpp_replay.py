"""FocalPointPlasticity against CompuCell3D's recorded runs (trace replay, cc3d-semantics §4.5, §11).

Every recorded attempt's FPP ΔE is recomputed while following CompuCell3D's accepted
copies: link formation (ΔE = ActivationEnergy only), float32 elastic terms in type mode,
<Local/> mode, with the custom LinkConstituentLaw, internal (compartment) links in 2D and
3D, and an anchor.  CompuCell3D computed FPP in single precision and wrote 6 decimals;
the float32 arithmetic is reproduced operation by operation, so the only difference left
is the CSV rounding (≤ 5e-7): the FPP column is held to 1e-6, well below one float32 ulp
of the larger energies in these traces (≈ 4e-6 at |E| ≈ 50), so a different rounding
order would show.

Beyond the replay, the exact sampler regenerates each whole trace (TestOutputGenerate,
Legacy stream, seed 1): links then form and break inside our own sweeps.

ExternalPotential (in every one of these scenes) was written concurrently: until
``cpm.energy.term_names()`` has it, the replay adds its recorded ΔE to ours for the probability
check and lists it in ``missing_terms``; once it exists its column is checked too.
"""
import subprocess
import sys

import pytest

from cc3dml.parse import load_model
from cpm.energy import term_names
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import CONFORMANCE, scene
from tests.energy.test_fpp_support import check_bookkeeping, get_plugin

FPP_TOL = 1e-6

SCENES = {   # scene: (rows, links left at the end: regular, internal, anchors)
    "FocalPointPlasticity_test_run": (541, (5, 0, 0)),
    "FocalPointPlasticityCustom_test_run": (541, (5, 0, 0)),
    "FocalPointPlasticityAnchorsPython_test_run": (758, (5, 0, 1)),
    "FocalPointPlasticityCompartmentsPython_test_run": (1078, (2, 6, 0)),
    "FocalPointPlasticityCompartmentsPython3D_test_run": (2046, (2, 6, 0)),
}


def _sim(name):
    if not CONFORMANCE.exists():
        pytest.skip(f"conformance data not found at {CONFORMANCE}")
    model = load_model(scene(name), allow_not_implemented=True)
    sim = Simulation(model, sampler="exact")
    sim.initialize()
    return sim


def _steppable_start(name, sim):
    """What the scene's Python does at start (the steppables package is separate)."""
    if name == "FocalPointPlasticityAnchorsPython_test_run":
        # cell id 5: anchor lambda 20, target length 30, max length 1000, at (1, 1, 0)
        assert get_plugin(sim).createAnchor(5, 20, 30, 1000, 1, 1, 0) == 0


@pytest.mark.parametrize("name", list(SCENES))
def test_fpp_trace_replay(name):
    rows, links = SCENES[name]
    sim = _sim(name)
    _steppable_start(name, sim)
    res = replay(sim, read_trace(scene(name).parent / "potts_data_output.csv"))
    assert res.ok, res.mismatch
    assert res.checked == res.rows == rows
    assert "FocalPointPlasticity" not in res.missing_terms
    assert res.max_abs_err["FocalPointPlasticity"] <= FPP_TOL
    # terms still missing are only those nobody has implemented yet
    assert all(t not in term_names() for t in res.missing_terms), res.missing_terms
    for t in ("Contact", "Volume", "ExternalPotential"):
        if t in res.max_abs_err:
            assert res.max_abs_err[t] <= 1e-5, (t, res.max_abs_err[t])
    plugin = get_plugin(sim)
    assert (plugin.getNumberOfFocalPointPlasticityLinks(), plugin.getNumberOfInternalFocalPointPlasticityLinks(),
            plugin.getNumberOfAnchors()) == links
    check_bookkeeping(sim, formed_by_kernel_only=False)


def test_anchor_scene_needs_the_anchor():
    name = "FocalPointPlasticityAnchorsPython_test_run"
    res = replay(_sim(name), read_trace(scene(name).parent / "potts_data_output.csv"))
    assert not res.ok and "row 4 " in res.mismatch and "FocalPointPlasticity" in res.mismatch


def test_replay_formation_rows_create_links_with_initiator():
    """The recorded -50 rows (ActivationEnergy) that were accepted are exactly the links made."""
    name = "FocalPointPlasticity_test_run"
    sim = _sim(name)
    trace = read_trace(scene(name).parent / "potts_data_output.csv")
    col = 9 + trace.energy_columns.index("FocalPointPlasticity")
    formed = [r for r in trace.data if r[col] == -50.0 and r[7] == 1.0]
    created = []
    plugin = get_plugin(sim)
    res = replay(sim, trace)
    assert res.ok
    links = plugin.getLinkInventory().getLinkList()
    assert len(formed) == 5 == len(links) == plugin.getNumberOfFocalPointPlasticityLinks()   # none broke
    for link in links:
        a, b = link.getObj0(), link.getObj1()
        assert link.isInitiator(b) and not link.isInitiator(a)          # CompuCell3D's inverted naming
        assert link.getLambdaDistance() == 10.0 and link.getTargetDistance() == 7.0
        assert link.getMaxDistance() == 20.0 and link.getActivationEnergy() == -50.0
        assert link.getMaxNumberOfJunctions() == 2 and link.getNeighborOrder() == 1
        created.append((a, b))
    assert len(set(frozenset(p) for p in created)) == len(created)


@pytest.mark.parametrize("name", ["FocalPointPlasticity_test_run", "FocalPointPlasticityCustom_test_run",
                                  "FocalPointPlasticityCompartmentsPython_test_run",
                                  "FocalPointPlasticityCompartmentsPython3D_test_run"])
def test_cpm_run_passes_fpp_testrun(tmp_path, name):
    """Scenes whose Python only calls run(): the XML alone defines the run."""
    from cpm.api import script_only_runs
    if not CONFORMANCE.exists():
        pytest.skip("conformance data not available")
    if "ExternalPotential" not in term_names():
        pytest.skip("these scenes also need ExternalPotential, not implemented yet")
    project = scene(name)
    scripts = sorted((project.parent / "Simulation").glob("*.py"))
    assert scripts and all(script_only_runs(str(s)) for s in scripts)
    rows = SCENES[name][0]
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(project), "--out", str(tmp_path), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr + p.stdout
    assert f"TestRun passed: {rows} recorded attempts" in p.stdout


SWEEPS = {   # whole sweeps each recorded trace covers (tests/unit/test_site_selection.py)
    "FocalPointPlasticity_test_run": 12,
    "FocalPointPlasticityCustom_test_run": 12,
    "FocalPointPlasticityAnchorsPython_test_run": 12,
    "FocalPointPlasticityCompartmentsPython_test_run": 11,
    "FocalPointPlasticityCompartmentsPython3D_test_run": 3,
}


@pytest.mark.parametrize("name", list(SWEEPS))
def test_exact_sampler_regenerates_fpp_trace(tmp_path, name):
    """With <TestOutputGenerate/> the exact sampler (Legacy stream, seed 1) writes CompuCell3D's
    trace again row for row: same attempts, outcomes, probabilities and per-term ΔE (links
    formed and broken inside the sweeps, not by replaying the recorded outcomes)."""
    import shutil
    from cpm import api
    from tests.conformance.test_exact_stream import compare_traces
    if not CONFORMANCE.exists():
        pytest.skip("conformance data not available")
    if "ExternalPotential" not in term_names():
        pytest.skip("these scenes also need ExternalPotential, not implemented yet")
    dst = tmp_path / name
    shutil.copytree(CONFORMANCE / name, dst)
    (dst / "potts_data_output.csv").rename(dst / "recorded.csv")
    for xml in (dst / "Simulation").glob("*.xml"):
        xml.write_text(xml.read_text().replace("<TestRun/>", "<TestOutputGenerate/>"))
    out = tmp_path / "out"
    sim = api.simulation(str(next(dst.glob("*.cc3d"))), sampler="exact", output_dir=str(out))
    _steppable_start(name, sim)
    api.run(sim, steps=SWEEPS[name], out=str(out))
    rec, ours = read_trace(dst / "recorded.csv"), read_trace(out / "potts_data_output.csv")
    assert rec.n_rows == SCENES[name][0]
    compare_traces(rec, ours)
