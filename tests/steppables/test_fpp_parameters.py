"""``set_focal_point_plasticity_parameters`` as CompuCell3D 4.8 defines it (PySteppables): a parameter
given as None stays unchanged; with ``n_cell`` the one link gets the new values; without it
CompuCell3D loops over ``get_fpp_linked_cells(cell)`` (the linked cells, not the links) and calls the
link setters on them, an AttributeError as soon as the cell has a link (so the demo
FocalPointPlasticityOscillator fails in CompuCell3D too); a cell without links is a no-op."""
from pathlib import Path

import pytest

from cpm import api
from steppables import SteppableBasePy, run_steppables
from steppables.compat import aliases

PROJECT = Path(__file__).resolve().parents[2] / "models" / "fpp_targets" / "fpp_targets.cc3d"


class SetParams(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=20)
        self.done = False

    def step(self, mcs):
        if mcs != 20:
            return
        linked = [c for c in self.cell_list if len(self.get_fpp_linked_cells(c))]
        assert linked, "the scene should have formed links by MCS 20"
        cell = linked[0]
        other = self.get_fpp_linked_cells(cell)[0]
        link = self.get_fpp_link_by_cells(cell, other)
        lam, mx = link.getLambdaDistance(), link.getMaxDistance()
        self.set_focal_point_plasticity_parameters(cell, n_cell=other, target_distance=7.5)
        assert (link.getLambdaDistance(), link.getTargetDistance(), link.getMaxDistance()) == (lam, 7.5, mx)
        self.set_focal_point_plasticity_parameters(cell, n_cell=other, lambda_distance=2.0, max_distance=40.0)
        assert (link.getLambdaDistance(), link.getTargetDistance(), link.getMaxDistance()) == (2.0, 7.5, 40.0)
        self.set_focal_point_plasticity_parameters(cell)                   # nothing given: nothing to set
        with pytest.raises(AttributeError, match="setTargetDistance"):
            self.set_focal_point_plasticity_parameters(cell, target_distance=5.0)
        lonely = [c for c in self.cell_list if not len(self.get_fpp_linked_cells(c))]
        for c in lonely:
            self.set_focal_point_plasticity_parameters(c, target_distance=5.0)   # no links: no-op
        self.done = True


def test_set_fpp_parameters_as_compucell3d_4_8():
    sim = api.simulation(str(PROJECT), seed=3)
    probe = SetParams()
    with aliases():
        run_steppables(sim, [probe], steps=21)
    assert probe.done


def test_without_the_plugin_it_does_nothing():
    from tests.steppables.stp_helpers import small_sim

    class NoFpp(SteppableBasePy):
        def start(self):
            self.answer = self.set_focal_point_plasticity_parameters(next(iter(self.cell_list)), target_distance=3)

    s = NoFpp()
    run_steppables(small_sim(), [s], steps=0)
    assert s.answer is None
