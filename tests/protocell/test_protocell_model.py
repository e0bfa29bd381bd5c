"""The protocell project follows PROTOCELL-MODEL.md's parameters one by one.

EXPECTED transcribes the tables of shared/paper/PROTOCELL-MODEL.md (the row each value
comes from is named); ``test_expected_values_are_those_of_the_document`` checks the
transcription against the document's text when the document is available, and the other
tests read every value back from the loaded model (the parsed CC3DML the engine runs) and
from the steppables after their start().
"""
import math
import re
from pathlib import Path

import numpy as np
import pytest

from cpm.protocell.replicates import PROJECT_FILE, RunTask, build_simulation, model_spec, steps_for_cycles

DOC = Path(__file__).resolve().parents[3] / "shared" / "paper" / "PROTOCELL-MODEL.md"

TYPES = {"Medium": 0, "Wall": 1, "Protocell": 2, "ProtocellPassive": 3, "ProtocellActiveA": 4,
         "ProtocellActiveB": 5}
EXPECTED = {
    # Lattice and Potts
    "dimension_z": 1, "temperature": 3.0, "potts_neighbor_order": 1, "boundary": ("NoFlux", "NoFlux"),
    "steps_T10": 4100, "steps_T50": 20100, "zone": 400,
    # Cell types
    "types": TYPES, "frozen": {"Wall"},
    # Contact (NeighborOrder 1)
    "contact": {("Medium", "Medium"): 0, ("Medium", "Wall"): 0, ("Medium", "Protocell"): 50, ("Wall", "Wall"): 10,
                ("Wall", "Protocell"): 30, ("Protocell", "Protocell"): 200},
    "contact_neighbor_order": 1,
    # Volume, Surface, LengthConstraint per cell at start (r = 5)
    "target_volume": 78, "lambda_volume": 20, "target_surface": 40, "lambda_surface": 2,
    "lambda_length": 20, "target_length": 10, "minor_target_length": 10,
    # FocalPointPlasticity
    "fpp_local": True, "fpp_lambda": 500, "fpp_activation": 0, "fpp_target": 10, "fpp_max_distance": 100,
    "fpp_max_junctions": 10, "fpp_neighbor_order": 1,
    # Connectivity
    "connectivity_penalty": 100000,
    # declared, no effect
    "external_potential_algorithm": "PixelBased",
    "declared": ("ExternalPotential", "Secretion", "CenterOfMass", "NeighborTracker", "PixelTracker"),
    # Actuation
    "period": 100, "stages": 4, "step_volume": 7.8, "v_min": 78, "v_max": 156, "lambda_volume_actuated": 10,
    "lambda_surface_actuated": 10, "actuation_frequency": 10,
    # Link updater
    "link_gap": 1, "link_max_distance": 100, "link_frequency": 10,
    # Measurement
    "initial_mcs": 100, "trajectory_every": 400,
}


def test_expected_values_are_those_of_the_document():
    if not DOC.exists():
        pytest.skip(f"{DOC} not found")
    text = DOC.read_text()
    flat = re.sub(r"\s+", " ", text)
    for s in ("Temperature | 3.0", "Potts NeighborOrder | 1", "NoFlux", "zone side 400 px",
              "`((2 + 2) * T + 1) * 100` MCS for T actuation cycles (T = 10: 4100; T = 50: 20100)",
              "`Medium` 0, `Wall` 1 (Freeze), `Protocell` 2, `ProtocellPassive` 3, `ProtocellActiveA` 4, "
              "`ProtocellActiveB` 5",
              "Medium–Medium 0, Medium–Wall 0, Medium–Protocell 50, Wall–Wall 10, Wall–Protocell 30, "
              "Protocell–Protocell 200",
              "targetVolume = floor(π r²) with r = 5 → 78, lambdaVolume = 20", "targetSurface = 8 r = 40, lambdaSurface = 2",
              "lambda 20, targetLength = minorTargetLength = 2 r = 10",
              "`Local`; Protocell–Protocell: Lambda 500, ActivationEnergy 0, TargetDistance 10, MaxDistance 100, "
              "MaxNumberOfJunctions 10; NeighborOrder 1",
              "Penalty 100000", "ExternalPotential (Algorithm PixelBased, all lambdaVec 0), Secretion (no fields), "
              "CenterOfMass, NeighborTracker, PixelTracker",
              "stage = floor(mcs / 100) mod 4", "±(scale − 1)/(100/10) × 78 = ±7.8", "clamped to [78, 156]",
              "targetSurface = 4 d; lambdaVolume = 10; lambdaSurface = 10",
              "(targetLength₁ + targetLength₂)/2 + 1, lambda unchanged, max distance 100",
              "Initial position recorded at MCS 100", "trajectories sampled every 400 MCS"):
        assert s in flat, f"PROTOCELL-MODEL.md no longer says: {s}"


@pytest.fixture(scope="module")
def model():
    return model_spec()


def test_potts_and_types(model):
    p = model.potts
    assert p.dim[2] == EXPECTED["dimension_z"]
    assert p.dim[:2] == (EXPECTED["zone"], EXPECTED["zone"])        # the project file: one zone
    assert p.temperature == EXPECTED["temperature"]
    assert p.neighbor_order == EXPECTED["potts_neighbor_order"]
    assert tuple(p.boundary[:2]) == EXPECTED["boundary"]
    assert p.steps == EXPECTED["steps_T10"] == steps_for_cycles(10)
    assert steps_for_cycles(50) == EXPECTED["steps_T50"]
    assert {t.name: t.id for t in model.cell_types} == EXPECTED["types"]
    assert {t.name for t in model.cell_types if t.frozen} == EXPECTED["frozen"]
    assert model.cc3d_version == "4.2.4"


def test_plugins(model):
    ids = EXPECTED["types"]
    c = model.plugin("Contact").params
    for (a, b), e in EXPECTED["contact"].items():
        assert c.energies[(ids[a], ids[b])] == e and c.energies[(ids[b], ids[a])] == e
    assert c.neighbor_order == EXPECTED["contact_neighbor_order"]
    assert model.plugin("Volume").params.mode == "by_cell"
    assert model.plugin("Surface").params.mode == "by_cell"
    assert not model.plugin("LengthConstraint").params.by_type          # per cell only
    f = model.plugin("FocalPointPlasticity").params
    assert f.local is EXPECTED["fpp_local"] and f.neighbor_order == EXPECTED["fpp_neighbor_order"]
    pp = f.pairs[(ids["Protocell"], ids["Protocell"])]
    assert (pp.lambda_, pp.activation_energy, pp.target_distance, pp.max_distance, pp.max_junctions) == (
        EXPECTED["fpp_lambda"], EXPECTED["fpp_activation"], EXPECTED["fpp_target"], EXPECTED["fpp_max_distance"],
        EXPECTED["fpp_max_junctions"])
    assert set(f.pairs) == {(2, 2)}
    assert model.plugin("Connectivity").params.penalty == EXPECTED["connectivity_penalty"]
    ep = model.plugin("ExternalPotential").params
    assert ep.mode == "by_cell" and ep.algorithm == EXPECTED["external_potential_algorithm"]
    for name in EXPECTED["declared"]:
        assert model.has(name), name


def test_version_semantics():
    """4.2.4 (the project's): a sweep at MCS 0 and Connectivity = Penalty; 4.8: neither."""
    for version, sweep0, penalty in ((None, True, 100000.0), ("4.8", False, 64.0)):
        sim, stp, lay = build_simulation(RunTask(genome="4" + "0" * 24, cycles=1, seed=1, zone=64,
                                                 cc3d_version=version))
        assert sim.semantics.sweep_at_mcs0 is sweep0
        conn = [t for t in sim.terms if t.name == "Connectivity"][0]
        assert conn.penalty == penalty


def test_steppables_set_the_documented_constraints():
    from steppables import run_steppables
    from cpm.cells import (LAMBDA_SURFACE, LAMBDA_VOLUME, LEN_LAMBDA, LEN_MINOR, LEN_TARGET, TARGET_SURFACE,
                           TARGET_VOLUME, TYPE)
    sim, stp, lay = build_simulation(RunTask(genome="3450000000000000000000000", cycles=1, seed=1, zone=64))
    init, act, link, rec = stp
    assert [s.frequency for s in stp] == [1, EXPECTED["actuation_frequency"], EXPECTED["link_frequency"], 100]
    run_steppables(sim, stp, steps=1)            # start() and step(0)
    ci, cf, cp = sim.cells.arrays()
    cells = [c for c in sim.cells.alive_ids() if ci[c, TYPE] != EXPECTED["types"]["Wall"]]
    assert len(cells) == 3
    pheno = {}
    for c in cells:
        assert ci[c, TYPE] == EXPECTED["types"]["Protocell"]
        assert cf[c, LEN_LAMBDA] == EXPECTED["lambda_length"]
        pheno[c] = init._session.inventory.cell_dict(int(c))["Phenotype"]
    passive = [c for c in cells if pheno[c] == "Passive"][0]
    assert sorted(pheno.values()) == ["Active1", "Active2", "Passive"]
    # the passive cell keeps the start values; step(0) (stage 0: contract, clamped) touched the active ones
    assert cp[passive, TARGET_VOLUME] == EXPECTED["target_volume"] == math.floor(math.pi * 25)
    assert cp[passive, LAMBDA_VOLUME] == EXPECTED["lambda_volume"]
    assert cp[passive, TARGET_SURFACE] == EXPECTED["target_surface"]
    assert cp[passive, LAMBDA_SURFACE] == EXPECTED["lambda_surface"]
    assert cf[passive, LEN_TARGET] == EXPECTED["target_length"] and cf[passive, LEN_MINOR] == EXPECTED[
        "minor_target_length"]
    d = 2 * math.sqrt(78 / math.pi)
    for c in cells:
        if c == passive:
            continue
        assert cp[c, TARGET_VOLUME] == EXPECTED["v_min"]
        assert cf[c, LEN_TARGET] == pytest.approx(d) and cf[c, LEN_MINOR] == pytest.approx(d)
        assert cp[c, TARGET_SURFACE] == pytest.approx(4 * d, rel=1e-6)
        assert cp[c, LAMBDA_VOLUME] == EXPECTED["lambda_volume_actuated"]
        assert cp[c, LAMBDA_SURFACE] == EXPECTED["lambda_surface_actuated"]
    assert act.my_period == EXPECTED["period"] and act.my_num_act + 2 == EXPECTED["stages"]
    assert act.my_rate_per_vol * act.neutral_volume == pytest.approx(EXPECTED["step_volume"])
    assert (act.neutral_volume, act.my_max_vol) == (EXPECTED["v_min"], EXPECTED["v_max"])
    assert link.params["link_gap"] == EXPECTED["link_gap"]
    assert link.params["link_max_distance"] == EXPECTED["link_max_distance"]
    assert rec.start_time == EXPECTED["initial_mcs"] and rec.cycle == EXPECTED["trajectory_every"]


@pytest.mark.parametrize("mcs, early, late", [(0, -1, -1), (99, -1, -1), (100, 1, -1), (199, 1, -1), (200, 1, 1),
                                              (299, 1, 1), (300, -1, 1), (399, -1, 1), (400, -1, -1),
                                              (500, 1, -1)])
def test_actuation_schedule(mcs, early, late):
    """Active1 expands in stages 1-2, Active2 in stages 2-3 (stage = floor(mcs/100) mod 4)."""
    from cpm.protocell.replicates import steppable_module
    act = steppable_module().ActuationSteppable(frequency=10)
    act.my_period, act.my_num_act = EXPECTED["period"], 2
    stage = act.stage(mcs)
    assert stage == (mcs // 100) % 4
    for active_type, want in ((1, early), (2, late)):
        switch = active_type <= stage <= active_type + act.my_num_act - 1
        assert (1 if switch else -1) == want


def test_project_runs_with_cpm_run(tmp_path):
    """The .cc3d project itself (its script, XML, PIF and steppables) runs, T = 1 via CC3DCaller's input."""
    import json
    from steppables.caller import CC3DCaller
    from steppables.compat import aliases
    with aliases():
        ret = CC3DCaller(cc3d_sim_fname=PROJECT_FILE, output_dir=str(tmp_path), sim_input={"cycles": 1}).run()
    res = ret["result"]
    assert len(res["initial data"]) == 25 and len(res["final data"]) == 25
    assert res["track_mcs"] == [0, 400]
    disp = np.asarray(res["zone_displacements"])
    assert disp.shape == (1, 2) and np.isfinite(disp).all()
    assert np.allclose(disp[0], (np.asarray(res["final data"]) - np.asarray(res["initial data"])).mean(axis=0))
