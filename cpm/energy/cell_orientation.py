"""CellOrientation: ΔE = 0 for every copy attempt, as in CompuCell3D.

CompuCell3D's CellOrientationPlugin registers its ``changeEnergy`` with Potts, and that
function returns 0; the pixel-based (−λ p·(target − source)) and centre-of-mass-based
functions it also defines are never called (its recorded traces show
CellOrientationEnergy = 0 on every row).  The term exists so the column and the Python
API (per-cell λ) are there; its kernel gate is permanently closed, so the kernel never
calls it: a scene pays one load and a branch per attempt for declaring it.  The per-cell λ
storage is CompuCell3D's Python plugin object, in ``steppables/facades/cell_orientation.py``.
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


class CellOrientationTerm(Term):
    name = "CellOrientation"

    def __init__(self, params):
        self.params = params

    def kernel(self, sim) -> TermKernel:
        self.P = (np.zeros(1, dtype=np.int64),)          # gate: always closed
        return TermKernel(NAME, __name__, "delta", self.P, total=self.total, owner=self, gate=0)

    def total(self, sim) -> float:
        return 0.0


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((I8, 1),), gate=0),)


def make_term(p, sim) -> CellOrientationTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return CellOrientationTerm(p.params)
