"""The protocell model at 2 pixels per µm (20 px cells): lengths × 2, λ rescaled so that the
energy of the same physical configuration is unchanged (cpm.protocell.resolution's table),
layout in pixels, measurements in µm."""
import numpy as np
import pytest

from cpm.protocell import evaluate, resolve_genome
from cpm.protocell.genome import CELL_DIAMETER, build_layout, cell_lines, Genome
from cpm.protocell.replicates import RunTask, build_simulation, model_spec, steppable_module
from cpm.protocell.resolution import check_resolution, rescale_model, steppable_params

HAND = "hand-crafted-right"


def test_steppable_parameters_follow_the_table():
    base = steppable_module().PARAMETERS
    p = steppable_params(base, 2)
    assert p["cell_diameter"] == 2 * base["cell_diameter"] == 20.0
    assert p["lambda_volume"] == base["lambda_volume"] / 16
    assert p["lambda_volume_actuated"] == base["lambda_volume_actuated"] / 16
    assert p["lambda_surface"] == base["lambda_surface"] / 4
    assert p["lambda_surface_actuated"] == base["lambda_surface_actuated"] / 4
    assert p["lambda_length"] == base["lambda_length"] / 4
    assert p["link_gap"] == 2 * base["link_gap"] and p["link_max_distance"] == 2 * base["link_max_distance"]
    assert p["actuate_period"] == base["actuate_period"]          # time is not rescaled
    assert steppable_params(base, 1) == base


def test_contact_and_fpp_are_rescaled_and_nothing_else():
    m = model_spec()
    m2 = rescale_model(m, 2)
    by = {pl.name: pl.params for pl in m.plugins}
    by2 = {pl.name: pl.params for pl in m2.plugins}
    assert all(by2["Contact"].energies[k] == v / 2 for k, v in by["Contact"].energies.items())
    for k, v in by["FocalPointPlasticity"].pairs.items():
        w = by2["FocalPointPlasticity"].pairs[k]
        assert (w.lambda_, w.target_distance, w.max_distance) == (v.lambda_ / 4, 2 * v.target_distance,
                                                                   2 * v.max_distance)
        assert (w.activation_energy, w.max_junctions) == (v.activation_energy, v.max_junctions)
    for name in by:
        if name not in ("Contact", "FocalPointPlasticity"):
            assert by2[name] == by[name]
    assert m2.potts == m.potts and rescale_model(m, 1) is m


def test_layout_in_pixels_scales_every_box():
    g = Genome.parse("4" * 25)
    one = cell_lines(g, (0, 0), 1)
    two = cell_lines(g, (0, 0), 1, resolution=2)
    assert [(2 * a.x0, 2 * a.y0) for a in one] == [(b.x0, b.y0) for b in two]
    assert all(b.x1 - b.x0 == 2 * CELL_DIAMETER for b in two)
    lay = build_layout(g, 800, resolution=2)
    assert lay.dims == (800, 800, 1) and lay.resolution == 2
    with pytest.raises(ValueError):
        check_resolution(3)


def test_a_run_at_two_pixels_per_um_keeps_the_cells_and_reports_um():
    from steppables import run_steppables
    from cpm.cells import ALIVE, TYPE, VOLUME
    task = RunTask(genome=str(resolve_genome(HAND)[0]), cycles=1, seed=3, zone=800, resolution=2)
    sim, stp, lay = build_simulation(task)
    run_steppables(sim, stp)
    ci = sim.cells.ci
    ids = [c for c in range(1, sim.cells.next_id) if ci[c, ALIVE] and ci[c, TYPE] == stp[-1].PROTOCELL]
    assert len(ids) == resolve_genome(HAND)[0].n_cells                 # no cell lost
    assert stp[0].neutral_volume == 314                                # floor(π·10²)
    assert 250 < ci[ids, VOLUME].mean() < 650                          # 314 at rest, up to 628 expanded
    ev = evaluate(HAND, runs=1, cycles=1, seed=3, jobs=1, resolution=2)
    assert ev.zone == 800 and np.isfinite(ev.vectors).all()
    assert 150 < ev.tracks[0, 0].mean() < 250          # µm: the morphology starts mid-zone (400 µm zone)
