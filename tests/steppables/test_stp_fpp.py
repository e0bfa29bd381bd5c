"""Per-cell targets and FocalPointPlasticity link parameters changed from steppables: the
fpp_targets example, and the FPP plugin handle / data lists as CompuCell3D shows them."""
import json
from pathlib import Path

import numpy as np
import pytest

from cpm import api
from cpm.cli import main as cli
from steppables import SteppableBasePy, run_steppables
from steppables.compat import aliases

ROOT = Path(__file__).resolve().parents[2]
PROJECT = ROOT / "models" / "fpp_targets" / "fpp_targets.cc3d"



def test_fpp_targets_example(tmp_path):
    out = tmp_path / "out"
    assert cli(["run", str(PROJECT), "--out", str(out), "--quiet", "--steps", "101", "--seed", "4"]) == 0
    ro = json.loads((out / "return_object.json").read_text())
    h = ro["history"]
    assert [r["mcs"] for r in h] == [0, 25, 50, 75, 100]
    assert all(r["links"] > 10 for r in h[1:])
    f32 = lambda v: float(np.float32(v))
    for prev, cur in zip(h[1:], h[2:]):
        # the values set through setFocalPointPlasticityParameters are what the links hold next time
        # (links formed since then carry the XML values, so allow a few of those)
        assert abs(cur["mean_target_before"] - f32(prev["target_set"])) < 0.1
        assert abs(cur["mean_lambda_before"] - f32(prev["lambda_set"])) < 0.5
        assert cur["target_set"] < prev["target_set"] and cur["lambda_set"] > prev["lambda_set"]
    # Grower targets grow by 0.05 per MCS (float32), from step(0) on
    assert h[-1]["grower_target"] == pytest.approx(25 + 0.05 * 101, abs=1e-3)
    assert h[-1]["grower_volume"] > 25


class LinkProbe(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=10)
        self.checked = 0

    def step(self, mcs):
        from cc3d.core.PySteppables import FocalPointPlasticityDataList, CompuCell
        fpp = self.focalPointPlasticityPlugin
        assert fpp is self.focal_point_plasticity_plugin is CompuCell.getFocalPointPlasticityPlugin()
        for cell in self.cell_list:
            a = list(FocalPointPlasticityDataList(fpp, cell))
            b = list(self.get_focal_point_plasticity_data_list(cell))
            assert [(d.neighborAddress, d.targetDistance) for d in a] == \
                   [(d.neighborAddress, d.targetDistance) for d in b]
            for d in a:
                other = d.neighborAddress
                assert other in set(self.cell_list) and other is not cell       # CellG views, live cells
                fpp.setFocalPointPlasticityParameters(cell, other, 7.5, 3.25, 0.0)
                assert fpp.getPlasticityParametersLambdaDistance(cell, other) == 7.5
                assert fpp.getPlasticityParametersTargetDistance(other, cell) == 3.25
                self.checked += 1


def test_fpp_handle_and_data_lists():
    sim = api.simulation(str(PROJECT), seed=2)
    probe = LinkProbe()
    with aliases():
        run_steppables(sim, [probe], steps=31)
    assert probe.checked > 0
