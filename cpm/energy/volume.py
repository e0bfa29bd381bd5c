"""Volume: E = Σ_cells λ_V (V − V_T)²  (CompuCell3D's Volume plugin, cc3d-semantics §4.1).

Modes (chosen once by the front end): ``global`` (TargetVolume/LambdaVolume),
``by_type`` (VolumeEnergyParameters; CompuCell3D uses |V_T|), ``by_cell`` (neither:
``cell.targetVolume``/``cell.lambdaVolume``, evaluated in float32 as CompuCell3D does).
ΔE for the copy tgt: old → new is λ_n(1 + 2(V_n − T_n)) + λ_o(1 − 2(V_o − T_o)).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.kernels.jit import hot, term

from cpm.cells import LAMBDA_VOLUME, TARGET_VOLUME, TYPE, VOLUME
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8
from cpm.kernels.state import CI, CP

NAME = "Volume"


@term
def delta_global(idx, x, y, z, new, old, S, P):
    ci = S[CI]
    tv = P[0][0]
    lv = P[0][1]
    e = 0.0
    if new != 0:
        e += lv * (1.0 + 2.0 * (ci[new, VOLUME] - tv))
    if old != 0:
        e += lv * (1.0 - 2.0 * (ci[old, VOLUME] - tv))
    return e


@term
def delta_by_type(idx, x, y, z, new, old, S, P):
    ci, tv, lv = S[CI], P[0], P[1]
    e = 0.0
    if new != 0:
        t = ci[new, TYPE]
        e += lv[t] * (1.0 + 2.0 * (ci[new, VOLUME] - tv[t]))
    if old != 0:
        t = ci[old, TYPE]
        e += lv[t] * (1.0 - 2.0 * (ci[old, VOLUME] - tv[t]))
    return e


@term
def delta_by_cell(idx, x, y, z, new, old, S, P):
    # float32 arithmetic, as CompuCell3D's per-cell branch (float targetVolume, lambdaVolume)
    ci, cp = S[CI], S[CP]
    one = np.float32(1.0)
    two = np.float32(2.0)
    e = 0.0
    if new != 0:
        e += np.float64(cp[new, LAMBDA_VOLUME] * (one + two * (np.float32(ci[new, VOLUME]) - cp[new, TARGET_VOLUME])))
    if old != 0:
        e += np.float64(cp[old, LAMBDA_VOLUME] * (one - two * (np.float32(ci[old, VOLUME]) - cp[old, TARGET_VOLUME])))
    return e


class VolumeTerm(Term):
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column

    def kernel(self, sim) -> TermKernel:
        p = self.params
        if p.mode == "global":
            P = (np.array([p.target, p.lambda_], dtype=np.float64),)
            fn = "delta_global"
        elif p.mode == "by_type":
            tv = np.zeros(self.n_types, dtype=np.float64)
            lv = np.zeros(self.n_types, dtype=np.float64)
            for t, (target, lam) in p.by_type.items():
                tv[t], lv[t] = abs(target), lam
            P = (tv, lv)
            fn = "delta_by_type"
        else:
            P = (np.zeros(1),)
            fn = "delta_by_cell"
        self.P = P
        return TermKernel(self.column, __name__, fn, P, total=self.total, owner=self)

    def total(self, sim) -> float:
        ids = sim.cells.created_ids()   # dead cells count with V = S = 0 (CompuCell3D's ΔE for a vanishing cell)
        V = np.bincount(sim.lattice.field, minlength=sim.cells.capacity)[ids].astype(np.float64)
        types = sim.cells.ci[ids, TYPE]
        p = self.params
        if p.mode == "global":
            T = np.full(len(ids), p.target)
            L = np.full(len(ids), p.lambda_)
        elif p.mode == "by_type":
            T, L = self.P[0][types], self.P[1][types]
        else:
            T = sim.cells.cp[ids, TARGET_VOLUME].astype(np.float64)
            L = sim.cells.cp[ids, LAMBDA_VOLUME].astype(np.float64)
        return float(np.sum(L * (V - T) ** 2))


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta_global", ((F8, 1),)),
                 Slot(__name__, "delta_by_type", ((F8, 1), (F8, 1))),
                 Slot(__name__, "delta_by_cell", ((F8, 1),)))


def make_term(p, sim) -> Term:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/); with a
    VolumeEnergyExpression, cpm/energy/volume_expression.py's."""
    if p.params.expression is not None:
        from cpm.energy.volume_expression import make_term as expression_term
        return expression_term(p, sim)
    return VolumeTerm(p.params, sim.n_types, column=p.xml_name or "Volume")
