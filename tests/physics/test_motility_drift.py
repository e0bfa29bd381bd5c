"""A motile cell with a constant bias vector drifts along it; one with λ = 0 does not.

Four motile cells (ImplicitMotility λ = 20 by type, as CompuCell3D's Motility demo) and four
with λ = 0, on a periodic 80×80 lattice, bias b = (0.6, 0.8, 0) held constant by a Python
steppable (it writes b in start() and in every step(), after the BiasVectorSteppable that
ImplicitMotility loads has replaced it by white noise, so every sweep sees b).  Fixed seed.

The centroid path (minimum-image increments per MCS) is cut into 10 blocks of 20 MCS; the
40 block displacements per group (4 cells × 10 blocks, taken as independent) give the mean
and its standard error SE = sd/√40.  Checks: motile mean along b > 5 SE (and > 0.1 px/MCS),
motile mean across b and control mean along b within 4 SE of 0.
"""
import math

import numpy as np

from cpm.model.spec import ContactParams, ImplicitMotilityParams, PluginSpec
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables
from tests.helpers import make_model, volume

B = np.array([0.6, 0.8, 0.0])
PERP = np.array([-0.8, 0.6])
DIMS = (80, 80, 1)


def _model():
    e = {(a, b): (0.0 if a == b == 0 else 8.0) for a in range(3) for b in range(3)}
    return make_model(DIMS, ("Periodic", "Periodic", "NoFlux"),
                      [volume(target=25.0, lam=2.0), PluginSpec("Contact", ContactParams(energies=e, neighbor_order=2)),
                       PluginSpec("ImplicitMotility", ImplicitMotilityParams(mode="by_type", by_type={1: 20.0}))],
                      n_types=3, neighbor_order=2, temperature=10.0, implicit=("CenterOfMass",))


class HoldBias(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=1)
        self.track = {}

    def _hold(self):
        for cell in self.cell_list:
            cell.biasVecX, cell.biasVecY, cell.biasVecZ = B

    def start(self):
        self._hold()

    def step(self, mcs):
        for cell in self.cell_list:
            self.track.setdefault(cell.id, []).append((cell.xCOM, cell.yCOM))
        self._hold()


def test_constant_bias_drifts_along_it():
    sim = Simulation(_model(), sampler="boundary", seed=11)
    for k, (x, y) in enumerate([(x, y) for x in (5, 45) for y in (5, 25, 45, 65)]):
        c = sim.create_cell(1 if k % 2 == 0 else 2)           # alternating motile / λ = 0
        sim.set_pixels(sim.lattice.box_indices(x, x + 4, y, y + 4, 0, 0), c)
    hold = HoldBias()
    run_steppables(sim, [hold], steps=201)
    dims = np.array(DIMS[:2], dtype=float)
    groups = {1: [], 2: []}
    for c, tr in hold.track.items():
        d = np.diff(np.array(tr), axis=0)
        d -= dims * np.round(d / dims)                       # minimum image per MCS
        path = np.vstack([[0.0, 0.0], np.cumsum(d, axis=0)])
        blocks = np.diff(path[::20], axis=0)                  # 10 blocks of 20 MCS
        assert len(blocks) == 10
        groups[int(sim.cells.ci[c, 0])].extend(blocks)
    mot, ctl = np.array(groups[1]), np.array(groups[2])
    assert len(mot) == len(ctl) == 40

    def mean_se(v):
        return float(v.mean()), float(v.std(ddof=1)) / math.sqrt(len(v))

    par, se_par = mean_se(mot @ B[:2])
    perp, se_perp = mean_se(mot @ PERP)
    ctl_par, se_ctl = mean_se(ctl @ B[:2])
    assert par > 5 * se_par and par / 20 > 0.1, (par, se_par)
    assert abs(perp) < 4 * se_perp, (perp, se_perp)
    assert abs(ctl_par) < 4 * se_ctl, (ctl_par, se_ctl)
