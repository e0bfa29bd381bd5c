"""Trace replay of CompuCell3D's compartment scenes (3D, 200x200x50, clusters from the PIF).

CompartmentExample uses ContactCompartment (J between clusters, InternalEnergy within
one); CompartmentExampleNewStyle the same energies split over Contact and
ContactInternal.  Every recorded attempt's per-term ΔE is recomputed while following
CompuCell3D's accepted copies; these terms are double precision in CompuCell3D with
integer energies, so the only error allowed is the CSV's 6 decimals (1e-5).
"""
import pytest

from cc3dml.parse import load_model
from cpm.io.trace import read_trace, replay
from cpm.simulation import Simulation
from tests.conftest import scene

SCENES = {
    "CompartmentExample_test_run": ("ContactCompartment", "SurfaceFlex", "VolumeFlex"),
    "CompartmentExampleNewStyle_test_run": ("Contact", "ContactInternal", "SurfaceFlex", "VolumeFlex"),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_compartment_scene_replays_every_recorded_attempt(name):
    path = scene(name)
    sim = Simulation(load_model(path), sampler="exact")
    sim.initialize()
    trace = read_trace(path.parent / "potts_data_output.csv")
    res = replay(sim, trace)
    assert res.ok, res.mismatch
    assert res.missing_terms == [] and res.extra_terms == []
    assert res.checked == res.rows > 3000
    for term in SCENES[name]:
        assert res.max_abs_err[term] <= 1e-5, term
    # the compartment energies were exercised: some recorded attempts change them
    col = "ContactInternal" if "NewStyle" in name else "ContactCompartment"
    changes = trace.data[:, 9 + trace.energy_columns.index(col)]
    assert (changes != 0.0).sum() > 100
