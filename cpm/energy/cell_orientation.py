"""CellOrientation: ΔE = 0 for every copy attempt, as in CompuCell3D.

CompuCell3D's CellOrientationPlugin registers its ``changeEnergy`` with Potts, and that
function returns 0; the pixel-based (−λ p·(target − source)) and centre-of-mass-based
functions it also defines are never called (its recorded traces show
CellOrientationEnergy = 0 on every row).  The term exists so the column and the Python
API (per-cell λ) are there; its kernel gate is permanently closed, so the kernel never
calls it: a scene pays one load and a branch per attempt for declaring it.
"""
from __future__ import annotations

import numpy as np

from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, I8
from cpm.kernels.jit import term

NAME = "CellOrientationEnergy"


@term
def delta(idx, x, y, z, new, old, S, P):
    return 0.0


class CellOrientationPlugin:
    """CompuCell3D's ``cellOrientationPlugin``: per-cell λ storage (no effect on the energy)."""

    def __init__(self, params):
        self.params = params
        self._lambda: dict[int, float] = {}
        self._resolve = None

    def set_cell_resolver(self, fn):
        self._resolve = fn

    @staticmethod
    def _id(cell) -> int:
        cid = getattr(cell, "id", None)
        if cid is None:
            raise TypeError(f"expected a cell, got {cell!r}")
        return int(cid)

    def setLambdaCellOrientation(self, cell, lam):
        self._lambda[self._id(cell)] = float(lam)

    def getLambdaCellOrientation(self, cell) -> float:
        return self._lambda.get(self._id(cell), 0.0)

    set_lambda_cell_orientation = setLambdaCellOrientation
    get_lambda_cell_orientation = getLambdaCellOrientation


class CellOrientationTerm(Term):
    name = "CellOrientation"
    hooks = frozenset({"python_plugin"})

    def __init__(self, params):
        self.params = params
        self.plugin = CellOrientationPlugin(params)

    def kernel(self, sim) -> TermKernel:
        self.P = (np.zeros(1, dtype=np.int64),)          # gate: always closed
        return TermKernel(NAME, __name__, "delta", self.P, total=self.total, owner=self, gate=0)

    def total(self, sim) -> float:
        return 0.0

    def python_plugin(self, sim):
        return self.plugin


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((I8, 1),), gate=0),)


def make_term(p, sim) -> CellOrientationTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return CellOrientationTerm(p.params)
