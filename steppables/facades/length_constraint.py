"""``self.lengthConstraintPlugin`` (also ``lengthConstraintLocalFlexPlugin``): CompuCell3D's
per-cell LengthConstraint parameters, written to the cell table's ``cf`` columns LEN_LAMBDA,
LEN_TARGET, LEN_MINOR that ``cpm.energy.length_constraint`` reads (a cell with λ ≠ 0 ignores
its type's row).  Cells are ids or objects with ``.id``."""
from __future__ import annotations

from cpm.cells import LEN_LAMBDA, LEN_MINOR, LEN_TARGET

from . import TermFacade


def _id(cell) -> int:
    return int(getattr(cell, "id", cell))


class LengthConstraintPlugin(TermFacade):

    def __repr__(self):
        return "<LengthConstraintPlugin>"

    def _cf(self):
        return self._t.sim.cells.cf

    def setLengthConstraintData(self, cell, lambdaLength, targetLength, minorTargetLength=0.0):
        c, cf = _id(cell), self._cf()
        cf[c, LEN_LAMBDA] = float(lambdaLength)
        cf[c, LEN_TARGET] = float(targetLength)
        cf[c, LEN_MINOR] = float(minorTargetLength)

    def getLambdaLength(self, cell) -> float:
        return float(self._cf()[_id(cell), LEN_LAMBDA])

    def getTargetLength(self, cell) -> float:
        return float(self._cf()[_id(cell), LEN_TARGET])

    def getMinorTargetLength(self, cell) -> float:
        return float(self._cf()[_id(cell), LEN_MINOR])

    set_length_constraint_data = setLengthConstraintData
