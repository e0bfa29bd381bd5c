"""What the per-cell plugin facades share: CompuCell3D's ``cell.extraAttribPtr`` handle, the
``get...DataAccessorPtr()`` accessor, and the per-cell "Data" view of a plugin's float vector
(AdhesionFlexData, ContactLocalProductData, ContactMultiCadData name its parts).

Cells are given as ids (int) or anything with ``.id`` (a steppable's CellG, an
:class:`ExtraAttribPtr`); None (Medium) raises TypeError where a cell is needed.  The vectors
live in the engine term (``term.vec``: ``cpm.energy.cell_vectors.CellVectors``, float32);
a write that reallocates them re-packs the term's kernel parameters (``term.repack``).
"""
from __future__ import annotations

import numpy as np

from . import TermFacade


class ExtraAttribPtr:
    """What ``cell.extraAttribPtr`` gives in the steppables layer: a handle naming one cell, for
    CompuCell3D's ``accessor.get(cell.extraAttribPtr)`` idiom (the plugin data accessors)."""
    __slots__ = ("id",)

    def __init__(self, cell_id: int):
        self.id = int(cell_id)

    def __repr__(self):
        return f"<extraAttribPtr of cell {self.id}>"


def cell_id(cell, what: str = "cell") -> int:
    """Id of a cell given as an id, or an object with ``.id``; None (Medium) raises TypeError."""
    if cell is None:
        raise TypeError(f"{what}: got None (Medium), which has no per-cell data here")
    if isinstance(cell, (int, np.integer)) and not isinstance(cell, bool):
        return int(cell)
    cid = getattr(cell, "id", None)
    if cid is None:
        raise TypeError(f"{what}: expected a cell (or its extraAttribPtr), got {type(cell).__name__} {cell!r}")
    return int(cid)


class DataAccessor:
    """CompuCell3D's ``get...DataAccessorPtr()`` object: ``get(cell.extraAttribPtr)`` gives the
    plugin's per-cell data view (``data_cls(facade, cell id)``)."""

    def __init__(self, facade, data_cls):
        self._f = facade
        self._cls = data_cls

    def get(self, extra_attrib_ptr):
        return self._cls(self._f, cell_id(extra_attrib_ptr, "accessor.get"))


class VectorFacade(TermFacade):
    """Facade over a term's per-cell vectors (``term.vec``); cells here are ids (0: Medium)."""

    def vector(self, c: int) -> list[float]:
        return self._t.vec.get(c)

    def assign(self, c: int, vec) -> None:
        """The whole vector (any length)."""
        t = self._t
        t.repack(t.vec.assign(c, list(vec)))

    def assign_value(self, c: int, pos, value) -> None:
        """Slot ``pos``, growing the vector with zeros."""
        t = self._t
        t.repack(t.vec.assign_value(c, int(pos), value))

    def value(self, c: int, pos, missing: float = 0.0) -> float:
        return self._t.vec.value(c, int(pos), missing)


class CellVectorData:
    """One cell's vector as a live view (CompuCell3D's per-cell plugin data); subclasses name
    the parts: ``jVec = CellVectorData.vec``, ``assignValue = CellVectorData.assign_value`` ..."""

    def __init__(self, facade: VectorFacade, c: int):
        self._f, self._c = facade, c

    def _get(self):
        return self._f.vector(self._c)

    def _set(self, vec):
        self._f.assign(self._c, vec)

    vec = property(_get, _set, doc="the cell's vector (a copy; assign to replace it)")

    def assign_value(self, _pos, _value):
        self._f.assign_value(self._c, _pos, _value)

    def get_value(self, _pos):
        return self._f.value(self._c, _pos)
