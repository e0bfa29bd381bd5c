"""``self.cellOrientationPlugin``: CompuCell3D's per-cell λ storage of CellOrientation.  Pure
Python-side storage: the engine term's ΔE is 0 whatever λ is, as in CompuCell3D
(``cpm.energy.cell_orientation``)."""
from __future__ import annotations

from . import TermFacade


def _id(cell) -> int:
    cid = getattr(cell, "id", None)
    if cid is None:
        raise TypeError(f"expected a cell, got {cell!r}")
    return int(cid)


class CellOrientationPlugin(TermFacade):

    def __init__(self, session, term):
        super().__init__(session, term)
        self._lambda: dict[int, float] = {}

    def __repr__(self):
        return "<CellOrientationPlugin>"

    def setLambdaCellOrientation(self, cell, lam):
        self._lambda[_id(cell)] = float(lam)

    def getLambdaCellOrientation(self, cell) -> float:
        return self._lambda.get(_id(cell), 0.0)

    set_lambda_cell_orientation = setLambdaCellOrientation
    get_lambda_cell_orientation = getLambdaCellOrientation
