"""``self.connectivityGlobalPlugin``: CompuCell3D's legacy per-cell connectivity strength
(``setConnectivityStrength``), written to ``term.strength`` that
``cpm.energy.connectivity_global`` reads (Medium, id 0, has none)."""
from __future__ import annotations

from . import TermFacade


class ConnectivityGlobalPlugin(TermFacade):

    def __repr__(self):
        return "<ConnectivityGlobalPlugin>"

    def setConnectivityStrength(self, cell, strength: float) -> None:
        c = int(getattr(cell, "id", cell))
        if c > 0:
            self._t.strength[c] = float(strength)

    def getConnectivityStrength(self, cell) -> float:
        c = int(getattr(cell, "id", cell))
        return float(self._t.strength[c]) if c > 0 else 0.0
