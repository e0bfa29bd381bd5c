"""``self.plasticityTrackerPlugin`` (and ``self.get_plasticity_data_list(cell)``): CompuCell3D's
PlasticityTracker objects over the pair lists of ``cpm.energy.plasticity`` (the Plasticity term,
or the PlasticityTracker term alone): Elasticity's facade (steppables/facades/elasticity.py) with
PlasticityTrackerData / plasticityNeighbors names.  CompuCell3D's PlasticityTrackerPlugin has no
pair-editing methods; ``getPlasticityTrackerAccessorPtr`` and ``getPlasticityTrackerData`` it has."""
from __future__ import annotations

from .elasticity import LinkData, LinksTrackerFacade


class PlasticityTrackerData(LinkData):
    _fields = {"lambdaLength": "lam", "targetLength": "tgt"}


class PlasticityTrackerFacade(LinksTrackerFacade):
    data_cls = PlasticityTrackerData
    neighbors_attr = "plasticityNeighbors"

    def getPlasticityTrackerData(self, data):
        return data

    def getPlasticityTrackerAccessorPtr(self):
        return self.getElasticityTrackerAccessorPtr()

    def initializePlasticityNeighborList(self):
        raise NotImplementedError("PlasticityTrackerPlugin.initializePlasticityNeighborList is not supported yet "
                                  "(the lists are made at the first copy of MCS 0)")


class PlasticityDataList:
    """``self.get_plasticity_data_list(cell)``: iterates the cell's entries (live views)."""

    def __init__(self, plugin, cell):
        self.plugin = plugin
        self.cell = cell

    def __iter__(self):
        return iter(self.plugin.data_list(self.cell))

    def __len__(self):
        return len(self.plugin.data_list(self.cell))


def tracker_facade(session, term):
    if term is None:
        from . import of
        owner = next((t for t in session.sim.terms if t.name in ("Plasticity", "PlasticityTracker")), None)
        if owner is None:
            raise LookupError("PlasticityTracker: no term keeps the pair lists in this simulation")
        return of(owner, session)
    return PlasticityTrackerFacade(session, term)
