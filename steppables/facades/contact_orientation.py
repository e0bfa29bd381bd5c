"""``self.contactOrientationPlugin``: CompuCell3D's ContactOrientationPlugin methods over the
term's per-cell data (cpm/energy/contact_orientation.py).  Cells are CellG objects or ids.
``getOriantationVector`` (CompuCell3D's spelling) returns a Vector3-like (fX, fY, fZ, x, y, z)."""
from __future__ import annotations

from cpm.energy.contact_orientation import ALPHA, OX, OY, OZ

from . import TermFacade


def _id(cell) -> int:
    return int(getattr(cell, "id", cell))


class Vector3:
    """The components of CompuCell3D's Vector3 (read-only copy)."""

    def __init__(self, x, y, z):
        self.fX, self.fY, self.fZ = float(x), float(y), float(z)

    x = property(lambda self: self.fX)
    y = property(lambda self: self.fY)
    z = property(lambda self: self.fZ)

    def X(self):
        return self.fX

    def Y(self):
        return self.fY

    def Z(self):
        return self.fZ

    def __iter__(self):
        return iter((self.fX, self.fY, self.fZ))

    def __repr__(self):
        return f"Vector3({self.fX}, {self.fY}, {self.fZ})"


class ContactOrientationPlugin(TermFacade):

    def __repr__(self):
        return "<ContactOrientationPlugin>"

    def setOriantationVector(self, cell, x, y, z):
        d = self._t.data
        c = _id(cell)
        d[c, OX], d[c, OY], d[c, OZ] = float(x), float(y), float(z)

    def getOriantationVector(self, cell) -> Vector3:
        d = self._t.data[_id(cell)]
        return Vector3(d[OX], d[OY], d[OZ])

    def setAlpha(self, cell, alpha):
        self._t.data[_id(cell), ALPHA] = float(alpha)

    def getAlpha(self, cell) -> float:
        return float(self._t.data[_id(cell), ALPHA])

    set_orientation_vector = setOriantationVector
    get_orientation_vector = getOriantationVector
    set_alpha = setAlpha
    get_alpha = getAlpha
