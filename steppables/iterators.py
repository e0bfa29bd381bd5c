"""CompuCell3D's Python iterators (``cc3d.core.iterators``) over the engine's state.

* :class:`CellList`: live, ascending cell id (the inventory's order); ``len()`` works.
* :class:`CellListByType`: a snapshot of the cells of the given types taken when made
  (no argument = type 1, as CompuCell3D), ascending id; ``refresh()`` retakes it.
* :class:`ClusterList`, :class:`Clusters`, :class:`ClusterCellList`: cells grouped by
  cluster id.
* :class:`CellNeighborListFlex`: (neighbour or None for Medium, common surface area)
  pairs from the NeighborTracker handle.
* :class:`FocalPointPlasticityDataList` and the internal/anchor variants: snapshots of
  the FPP plugin's link data for one cell; :class:`FocalPointPlasticityLinkList` and the
  internal/anchor variants: the link handles (all, or one cell's).
* :class:`CellPixelList`, :class:`CellBoundaryPixelList`: pixels of one cell.
"""
from __future__ import annotations

from collections import defaultdict

import numpy as np

from cpm.cells import ALIVE, CLUSTER, TYPE

from .cells import not_supported_class


class CellList:
    def __init__(self, inventory):
        self.inventory = inventory

    def __iter__(self):
        inv = self.inventory
        cells = inv.sim.cells
        for cid in inv.alive_ids():
            # live: a cell destroyed while iterating is skipped (CompuCell3D would crash)
            if cells.ci[cid, ALIVE]:
                yield inv.view(cid)

    def __len__(self):
        return len(self.inventory)

    def __repr__(self):
        return f"<CellList of {len(self)} cells>"


class CellListByType:
    def __init__(self, inventory, *types):
        self.inventory = inventory
        self.types = [int(t) for t in types] if types else [1]
        self.refresh()

    def refresh(self):
        inv = self.inventory
        ids = inv.alive_ids()
        t = inv.sim.cells.ci[ids, TYPE]
        self._ids = ids[np.isin(t, self.types)]

    def initializeWithType(self, type_id):
        self.types = [int(type_id)]
        self.refresh()

    initialize_with_type = initializeWithType

    def __iter__(self):
        inv = self.inventory
        for cid in self._ids:
            yield inv.view(cid)

    def __len__(self):
        return int(len(self._ids))

    def __repr__(self):
        return f"<CellListByType types={self.types} of {len(self)} cells>"


def _clusters(inventory):
    ids = inventory.alive_ids()
    cl = inventory.sim.cells.ci[ids, CLUSTER]
    groups = defaultdict(list)
    for cid, c in zip(ids.tolist(), cl.tolist()):
        groups[c].append(cid)
    return dict(sorted(groups.items()))


class ClusterCellList:
    """The cells of one cluster (compartments), ascending id."""

    def __init__(self, inventory, ids, cluster_id=None):
        self.inventory = inventory
        self._ids = list(ids)
        self.clusterId = cluster_id

    def __iter__(self):
        for cid in self._ids:
            yield self.inventory.view(cid)

    def __getitem__(self, i):
        return self.inventory.view(self._ids[i])

    def __len__(self):
        return len(self._ids)

    def size(self):
        return len(self._ids)


class CompartmentList:
    """CompuCell3D's ``CompartmentList(compartments)``: iterates the compartments of one cluster as
    handed out by ``ClusterList`` (a :class:`ClusterCellList` here)."""

    def __init__(self, compartments):
        self.inventory = compartments

    def __iter__(self):
        return iter(list(self.inventory))

    def __len__(self):
        return len(list(self.inventory))


class ClusterList:
    """Iterates over clusters; each item is a :class:`ClusterCellList`."""

    def __init__(self, inventory):
        self.inventory = inventory

    def __iter__(self):
        for c, ids in _clusters(self.inventory).items():
            yield ClusterCellList(self.inventory, ids, c)

    def __len__(self):
        return len(_clusters(self.inventory))


class Clusters(ClusterList):
    pass


class CellNeighborListFlex:
    def __init__(self, neighbor_plugin, cell):
        self.neighborPlugin = neighbor_plugin
        self.cell = cell
        self.commonSurfaceAreaWithCellTypes = self.common_surface_area_with_cell_types
        self.commonSurfaceAreaByType = self.common_surface_area_by_type
        self.neighborCountByType = self.neighbor_count_by_type

    def _data(self):
        return self.neighborPlugin.neighbor_data(self.cell)

    def __len__(self):
        return len(self._data())

    def __getitem__(self, idx):
        data = self._data()
        if idx > len(data) - 1:
            raise IndexError(f"Out of bounds index: CellNeighborListAuto index = {idx} is out of bounds")
        return data[idx]

    def __iter__(self):
        return iter(self._data())

    def common_surface_area_with_cell_types(self, cell_type_list):
        area = 0
        for n, a in self._data():
            t = 0 if n is None else n.type
            if t in cell_type_list:
                area += a
        return area

    def common_surface_area_by_type(self):
        d = defaultdict(int)
        for n, a in self._data():
            d[0 if n is None else n.type] += a
        return d

    def neighbor_count_by_type(self):
        d = defaultdict(int)
        for n, a in self._data():
            d[0 if n is None else n.type] += 1
        return d


# ---------------------------------------------------------------- focal point plasticity
class _FPPDataListBase:
    _method = "getFPPData"

    def __init__(self, fpp_plugin, cell):
        self.cell = cell
        if fpp_plugin is None:
            raise AttributeError("FocalPointPlasticity plugin is not loaded")
        self._data = list(self._get(fpp_plugin, cell))

    @classmethod
    def _get(cls, plugin, cell):
        # CompuCell3D's route first (plugin.getLinkInventory().getFPPTrackerDataSet(cell)), then a direct
        # per-cell query if the plugin object offers one
        inv = getattr(plugin, cls._inventory, None)
        if inv is not None:
            return inv().getFPPTrackerDataSet(cell)
        fn = getattr(plugin, cls._method, None)
        if fn is not None:
            return fn(cell)
        raise NotImplementedError(f"{cls.__name__}: the FocalPointPlasticity plugin object does not provide "
                                  f"{cls._inventory}() yet")

    def __len__(self):
        return len(self._data)

    def __getitem__(self, idx):
        return self._data[idx]

    def __iter__(self):
        return iter(self._data)


class FocalPointPlasticityDataList(_FPPDataListBase):
    """Snapshot of a cell's FPP links (copies; assigning to them changes nothing)."""
    _method = "getFPPData"
    _inventory = "getLinkInventory"


class InternalFocalPointPlasticityDataList(_FPPDataListBase):
    _method = "getInternalFPPData"
    _inventory = "getInternalLinkInventory"


class AnchorFocalPointPlasticityDataList(_FPPDataListBase):
    _method = "getAnchorFPPData"
    _inventory = "getAnchorInventory"


FocalPointPlasticityDataIterator = iter
InternalFocalPointPlasticityDataIterator = iter
AnchorFocalPointPlasticityDataIterator = iter


# ---------------------------------------------------------------- pixels
class CellPixelList:
    def __init__(self, pixel_tracker_plugin, cell):
        self.pixelTrackerPlugin = pixel_tracker_plugin
        self.cell = cell

    def __iter__(self):
        return iter(self.pixelTrackerPlugin.pixel_data(self.cell))

    def numberOfPixels(self):
        return len(self.pixelTrackerPlugin.pixel_data(self.cell))

    number_of_pixels = numberOfPixels

    def __len__(self):
        return self.numberOfPixels()


class CellBoundaryPixelList:
    def __init__(self, boundary_pixel_tracker_plugin, cell, neighbor_order=-1):
        self.boundary_pixel_tracker_plugin = boundary_pixel_tracker_plugin
        self.cell = cell
        self.neighbor_order = neighbor_order

    def __iter__(self):
        return iter(self.boundary_pixel_tracker_plugin.boundary_pixel_data(self.cell, self.neighbor_order))

    def numberOfPixels(self):
        return len(self.boundary_pixel_tracker_plugin.boundary_pixel_data(self.cell, self.neighbor_order))

    number_of_pixels = numberOfPixels

    def __len__(self):
        return self.numberOfPixels()


# ---------------------------------------------------------------- FPP link lists (CompuCell3D 4.x link API)
class _FPPLinkListBase:
    """Every link of one kind, or one cell's links (``cell``): live over the plugin's inventory
    (``len()`` counts them now; iterating yields the link handles)."""
    _inventory = "getLinkInventory"

    def __init__(self, fpp_plugin, cell=None):
        if fpp_plugin is None:
            raise AttributeError("FocalPointPlasticity plugin is not loaded")
        self._cell = cell
        inv = getattr(fpp_plugin, self._inventory)()
        self._inv = inv if cell is None else inv.getCellLinkInventory(cell)

    @property
    def cell(self):
        return self._cell

    def __len__(self):
        return int(self._inv.getLinkInventorySize())

    def __iter__(self):
        return iter(list(self._inv))


class FocalPointPlasticityLinkList(_FPPLinkListBase):
    _inventory = "getLinkInventory"


class FocalPointPlasticityInternalLinkList(_FPPLinkListBase):
    _inventory = "getInternalLinkInventory"


class FocalPointPlasticityAnchorList(_FPPLinkListBase):
    _inventory = "getAnchorInventory"


FocalPointPlasticityLinkListItr = FocalPointPlasticityInternalLinkListItr = FocalPointPlasticityAnchorListItr = iter

# CompuCell3D's iterator classes: the lists here are plain Python iterables, so these are iter()
CellListIterator = CellListByTypeIterator = ClusterListIterator = ClustersIterator = iter
ClusterCellListIterator = CompartmentListIterator = CellNeighborIteratorFlex = iter
CellPixelIterator = CellBoundaryPixelIterator = iter


ElasticityDataList = not_supported_class("ElasticityDataList", "the ElasticityTracker plugin")
ElasticityDataIterator = not_supported_class("ElasticityDataIterator", "the ElasticityTracker plugin")
PlasticityDataList = not_supported_class("PlasticityDataList", "the PlasticityTracker plugin")
PlasticityDataIterator = not_supported_class("PlasticityDataIterator", "the PlasticityTracker plugin")
from .energy_records import EnergyDataList  # noqa: E402  (self.get_energy_calculations())
EnergyDataListIterator = iter


__all__ = ["CellList", "CellListByType", "ClusterList", "Clusters", "ClusterCellList", "CompartmentList",
           "CellNeighborListFlex", "FocalPointPlasticityDataList", "InternalFocalPointPlasticityDataList",
           "AnchorFocalPointPlasticityDataList", "FocalPointPlasticityDataIterator",
           "InternalFocalPointPlasticityDataIterator", "AnchorFocalPointPlasticityDataIterator",
           "CellPixelList", "CellBoundaryPixelList",
           "FocalPointPlasticityLinkList", "FocalPointPlasticityInternalLinkList", "FocalPointPlasticityAnchorList",
           "FocalPointPlasticityLinkListItr", "FocalPointPlasticityInternalLinkListItr",
           "FocalPointPlasticityAnchorListItr", "CellListIterator", "CellListByTypeIterator", "ClusterListIterator",
           "ClustersIterator", "ClusterCellListIterator", "CompartmentListIterator", "CellNeighborIteratorFlex",
           "CellPixelIterator", "CellBoundaryPixelIterator", "ElasticityDataList", "ElasticityDataIterator",
           "PlasticityDataList", "PlasticityDataIterator", "EnergyDataList", "EnergyDataListIterator"]
