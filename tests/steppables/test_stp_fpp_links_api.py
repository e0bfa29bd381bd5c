"""CompuCell3D 4.x's FPP link API on steppables (get_fpp_links_by_cell, new_fpp_link,
delete_fpp_link, the link lists ...) and the rest of ``cc3d.core.PySteppables``'s
star-import surface (iterator names, enums, typing names)."""
from pathlib import Path

import pytest

from cpm import api
from steppables import SteppableBasePy, run_steppables
from steppables.compat import aliases

ROOT = Path(__file__).resolve().parents[2]
PROJECT = ROOT / "models" / "fpp_targets" / "fpp_targets.cc3d"


class LinkApiProbe(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=10)
        self.checked = []

    def step(self, mcs):
        from cc3d.core.PySteppables import FocalPointPlasticityLinkList
        n = self.get_number_of_fpp_links()
        all_links = list(self.get_focal_point_plasticity_link_list())
        assert n == len(all_links) == len(FocalPointPlasticityLinkList(self.focalPointPlasticityPlugin))
        per_cell = 0
        for cell in self.cell_list:
            mine = list(self.get_fpp_links_by_cell(cell))
            assert len(mine) == len(self.get_fpp_links_by_cell(cell))
            per_cell += len(mine)
            linked = self.get_fpp_linked_cells(cell)
            data = self.get_focal_point_plasticity_data_list(cell)
            assert sorted(c.id for c in linked) == sorted(d.neighborAddress.id for d in data)
            by_type = sum(self.get_number_of_fpp_junctions_by_type(cell, t) for t in (self.TISSUE, self.GROWER))
            assert by_type == len(mine)
            for other in linked:
                link = self.get_fpp_link_by_cells(cell, other)
                assert link is not None and {link.getObj0().id, link.getObj1().id} == {cell.id, other.id}
        assert per_cell == 2 * n                      # each link belongs to both of its cells
        if mcs == 20:
            assert all_links, "the scene should have formed links by MCS 20"
            # delete one link, make one, and an anchor; the counts follow
            victim = all_links[0]
            a, b = victim.getObj0(), victim.getObj1()
            self.delete_fpp_link(victim)
            assert self.get_fpp_link_by_cells(a, b) is None
            assert self.get_number_of_fpp_links() == n - 1
            link = self.new_fpp_link(a, b, 3.0, 4.0, 15.0)
            assert link is not None and self.get_number_of_fpp_links() == n
            anchor = self.new_fpp_anchor(a, 2.0, 1.0, 50.0, x=a.xCOM, y=a.yCOM)
            assert self.get_number_of_fpp_anchors() == 1 and len(self.get_fpp_anchors_by_cell(a)) == 1
            assert self.get_fpp_anchor_by_cell_and_id(a, anchor.getAnchorId()) == anchor
            self.delete_fpp_link(anchor)
            assert self.get_number_of_fpp_anchors() == 0 and self.get_number_of_fpp_links() == n
            self.remove_all_cell_fpp_links(a)
            assert len(self.get_fpp_links_by_cell(a)) == 0
        self.checked.append(mcs)


def test_fpp_link_api_as_compucell3d():
    sim = api.simulation(str(PROJECT), seed=3)
    probe = LinkApiProbe()
    with aliases():
        run_steppables(sim, [probe], steps=41)
    assert probe.checked == [0, 10, 20, 30, 40]


def test_without_fpp_the_link_helpers_answer_none():
    class NoFpp(SteppableBasePy):
        def start(self):
            self.answers = (self.get_fpp_links_by_cell(None), self.get_focal_point_plasticity_link_list(),
                            self.new_fpp_link(None, None, 1.0))
            with pytest.raises(AttributeError, match="FocalPointPlasticity"):
                self.get_number_of_fpp_links()

    from tests.steppables.stp_helpers import small_sim
    s = NoFpp()
    run_steppables(small_sim(), [s], steps=1)
    assert s.answers == (None, None, None)


def test_star_import_surface_has_compucell3d_names():
    with aliases():
        ns = {}
        exec("from cc3d.core.PySteppables import *", ns)
    for name in ("FocalPointPlasticityLinkList", "FocalPointPlasticityInternalLinkList",
                 "FocalPointPlasticityAnchorList", "CellListIterator", "CellNeighborIteratorFlex",
                 "Optional", "Union", "TextIO", "contextmanager", "deepcopy", "sqrt", "np",
                 "LEGACY_FORMAT", "CSV_FORMAT", "STOP_STATE", "RUN_STATE", "CELL_FIELD", "SimType",
                 "extract_type_names_and_ids", "SteppableBasePy", "RunBeforeMCSSteppableBasePy", "CompuCell",
                 "CompuCellSetup"):
        assert name in ns, name
    # trackers this engine lacks: constructing their lists names the feature
    with pytest.raises(NotImplementedError, match="ElasticityTracker plugin is not supported yet"):
        ns["ElasticityDataList"](None, None)
    with pytest.raises(NotImplementedError, match="not supported yet"):
        ns["ServiceSteppableBasePy"]()
