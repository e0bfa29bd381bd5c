"""``self.orientedGrowthPlugin``: CompuCell3D's OrientedGrowthPlugin methods over the term's
per-cell data (cpm/energy/oriented_growth.py).  Cells are CellG objects or ids."""
from __future__ import annotations

from cpm.energy.oriented_growth import ENABLED, EX, EY, WIDTH

from . import TermFacade


def _id(cell) -> int:
    return int(getattr(cell, "id", cell))


class OrientedGrowthPlugin(TermFacade):

    def __repr__(self):
        return "<OrientedGrowthPlugin>"

    def setConstraintWidth(self, cell, constraint):
        self._t.set_width(_id(cell), constraint)

    def setElongationAxis(self, cell, elongX, elongY):
        self._t.set_axis(_id(cell), elongX, elongY)

    def setElongationEnabled(self, cell, enabled):
        self._t.set_enabled(_id(cell), enabled)

    def getElongationAxis_X(self, cell) -> float:
        return float(self._t.data[_id(cell), EX])

    def getElongationAxis_Y(self, cell) -> float:
        return float(self._t.data[_id(cell), EY])

    def getElongationEnabled(self, cell) -> bool:
        return bool(self._t.data[_id(cell), ENABLED])

    def getConstraintWidth(self, cell) -> float:        # not in CompuCell3D's API: for tests and users
        return float(self._t.data[_id(cell), WIDTH])
