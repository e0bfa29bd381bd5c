"""``self.boundaryMonitorPlugin``: CompuCell3D's BoundaryMonitorPlugin over the engine's
per-site boundary flags (cpm/trackers/boundary_monitor.py).

``getBoundaryArray()`` is CompuCell3D's ``Array3DCUDA<unsigned char>``: ``get(pt)`` and
``set(pt, value)`` with a Point3D (anything with ``.x``, ``.y``, ``.z``) or an (x, y, z) tuple,
and ``array[x, y, z]``.  It is a live view: it reads the flags the kernel keeps.
"""
from __future__ import annotations

from . import TermFacade


def _xyz(pt):
    if hasattr(pt, "x"):
        return int(pt.x), int(pt.y), int(getattr(pt, "z", 0))
    x, y, *z = pt
    return int(x), int(y), int(z[0]) if z else 0


class BoundaryArray:
    """The flags as CompuCell3D's Array3DCUDA<unsigned char> (x fastest, as the lattice)."""

    def __init__(self, term):
        self._flags = term.boundary
        self._dims = term.sim_dims

    def _index(self, pt) -> int:
        x, y, z = _xyz(pt)
        nx, ny, nz = self._dims
        if not (0 <= x < nx and 0 <= y < ny and 0 <= z < nz):
            raise IndexError(f"point ({x}, {y}, {z}) is outside the lattice {nx}x{ny}x{nz}")
        return x + nx * (y + ny * z)

    def get(self, pt) -> int:
        return int(self._flags[self._index(pt)])

    def set(self, pt, value) -> None:
        self._flags[self._index(pt)] = int(value)

    __getitem__ = get

    def __setitem__(self, pt, value):
        self.set(pt, value)

    def getDim(self):
        return self._dims

    def __repr__(self):
        return f"<BoundaryArray {self._dims[0]}x{self._dims[1]}x{self._dims[2]}>"


class BoundaryMonitorPlugin(TermFacade):

    def __repr__(self):
        return "<BoundaryMonitorPlugin>"

    def getBoundaryArray(self) -> BoundaryArray:
        return BoundaryArray(self._t)

    get_boundary_array = getBoundaryArray
