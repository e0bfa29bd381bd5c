"""``self.elasticityTrackerPlugin`` (and ``self.get_elasticity_data_list(cell)``): CompuCell3D's
ElasticityTracker methods (``ElasticityTrackerPlugin.h``) over the pair lists of the term that
keeps them (``cpm.energy.elasticity``: the Elasticity term, or the ElasticityTracker term when
Elasticity is not declared; ``term.links`` is a ``cpm.energy.pair_links.PairLinks``).

The PlasticityTracker facade (steppables/facades/plasticity.py) is the same class with
CompuCell3D's other names.

Data objects (:class:`ElasticityTrackerData`) are *live* views of one entry (cell, neighbour),
as CompuCell3D's set elements are: assigning ``lambdaLength`` / ``targetLength`` /
``maxLengthElasticity`` changes the stored float32 value the energy reads (the demos set local
link parameters this way).  A view whose entry is gone raises ReferenceError.  Iterating a
data list gives the entries in the list's order (by neighbour id).
"""
from __future__ import annotations

import numpy as np

from . import TermFacade
from .cell_data import cell_id


def _id_or_none(c):
    """Id of a cell, 0 for None (Medium: CompuCell3D's pair methods do nothing then)."""
    return 0 if c is None else cell_id(c)


class LinkData:
    """One entry of a cell's list (CompuCell3D's ElasticityTrackerData / PlasticityTrackerData)."""
    _fields = {"lambdaLength": "lam", "targetLength": "tgt", "maxLengthElasticity": "mxl"}

    def __init__(self, facade, owner: int, neighbor: int):
        object.__setattr__(self, "_f", facade)
        object.__setattr__(self, "_owner", int(owner))
        object.__setattr__(self, "_neighbor", int(neighbor))

    def _pos(self):
        links = self._f._links
        k = links.position(self._owner, self._neighbor)
        if k < 0:
            raise ReferenceError(f"cell {self._owner} no longer lists cell {self._neighbor}")
        return links, k

    @property
    def neighborAddress(self):
        return self._f.cell(self._neighbor)

    def __getattr__(self, name):
        arr = type(self)._fields.get(name)
        if arr is None:
            raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")
        links, k = self._pos()
        return float(getattr(links, arr)[self._owner, k])

    def __setattr__(self, name, value):
        arr = type(self)._fields.get(name)
        if arr is None:
            raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")
        links, k = self._pos()
        getattr(links, arr)[self._owner, k] = np.float32(float(value))

    def __repr__(self):
        return f"<{type(self).__name__} cell {self._owner} -> cell {self._neighbor}>"


class ElasticityTrackerData(LinkData):
    pass


class _Neighbors:
    """``accessor.get(cell.extraAttribPtr)``: the cell's tracker object, whose
    ``elasticityNeighbors`` / ``plasticityNeighbors`` is its list of data views."""

    def __init__(self, facade, c):
        self._f = facade
        self._c = int(c)

    def __getattr__(self, name):
        if name == self._f.neighbors_attr:
            return self._f.data_list(self._c)
        raise AttributeError(name)


class _Accessor:
    def __init__(self, facade):
        self._f = facade

    def get(self, extra_attrib_ptr):
        return _Neighbors(self._f, cell_id(extra_attrib_ptr, "accessor.get"))


class LinksTrackerFacade(TermFacade):
    """The tracker object; cells are ids or CellG views (None = Medium)."""
    data_cls = ElasticityTrackerData
    neighbors_attr = "elasticityNeighbors"

    @property
    def _links(self):
        return self._t.links

    def data_list(self, c) -> list:
        c = cell_id(c, "data list")
        return [self.data_cls(self, c, n) for n in self._links.entries(c)]

    # ---------------------------------------------------------------- CompuCell3D's names
    def findTrackerData(self, cell1, cell2):
        a, b = _id_or_none(cell1), _id_or_none(cell2)
        if not a or not b or self._links.position(a, b) < 0:
            return None
        return self.data_cls(self, a, b)

    def assignElasticityPair(self, cell1, cell2):
        self._links.add(_id_or_none(cell1), _id_or_none(cell2))

    def addNewElasticLink(self, cell1, cell2, lambdaElasticityLink=0.0, targetLinkLength=0.0):
        self._links.add(_id_or_none(cell1), _id_or_none(cell2), lambdaElasticityLink, targetLinkLength)

    def removeElasticityPair(self, cell1, cell2):
        self._links.drop(_id_or_none(cell1), _id_or_none(cell2))

    def getElasticityTrackerData(self, data):
        return data

    def getElasticityTrackerAccessorPtr(self):
        return _Accessor(self)


class ElasticityDataList:
    """``self.get_elasticity_data_list(cell)``: iterates the cell's entries (live views)."""

    def __init__(self, plugin, cell):
        self.plugin = plugin
        self.cell = cell

    def __iter__(self):
        return iter(self.plugin.data_list(self.cell))

    def __len__(self):
        return len(self.plugin.data_list(self.cell))


def tracker_facade(session, term):
    """The descriptor's facade: the tracker object of the term keeping the lists (the Elasticity
    term, or the ElasticityTracker term), whichever plugin name asks."""
    if term is None:
        from . import of
        owner = next((t for t in session.sim.terms if t.name in ("Elasticity", "ElasticityTracker")), None)
        if owner is None:
            raise LookupError("ElasticityTracker: no term keeps the pair lists in this simulation")
        return of(owner, session)
    return LinksTrackerFacade(session, term)
