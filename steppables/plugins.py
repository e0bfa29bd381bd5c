"""Plugin handles for steppables, from the plugin descriptors (cpm/model/plugins/).

:data:`PLUGIN_ATTRIBUTES` maps a CompuCell3D plugin name to the steppable attributes that
hold its handle, in both spellings (CompuCell3D's ``plugin_init_dict``): each descriptor's
``handle_attributes``, plus :data:`CC3D_ONLY_ATTRIBUTES` for CompuCell3D plugins this engine
does not have (their handles are always None here).  ``SteppableBasePy.core_init`` sets every
one of them: the plugin object when the model loads the plugin (declared or as a dependency),
``None`` otherwise, as CompuCell3D does.  ``cc3d.cpp.CompuCell.get<Name>Plugin()`` returns the
same objects.

Where the object comes from (:func:`plugin_object`):

1. for a plugin with an engine term (the term of that name in ``sim.terms``) and a
   descriptor ``facade``: the term's one facade, :func:`steppables.facades.of` (CompuCell3D's
   plugin methods over the term's tables, ``steppables/facades/<term module>.py``; shared by
   every session over that term);
2. for a tracker (no term): the descriptor's ``facade(session, None)``, e.g.
   :class:`NeighborTrackerPlugin` answering from the lattice (declaring a tracker costs nothing
   per copy; a query costs one pass over the lattice, cached until it changes);
3. a term without a facade: the engine term itself (it has no CompuCell3D methods);
4. otherwise a :class:`LoadedPlugin` placeholder whose methods raise NotImplementedError
   naming the plugin.

An object with ``set_cell_resolver(fn)`` is given the session's id -> CellG view function, so
the cells it hands back (FPP's ``neighborAddress`` ...) are the steppables' cells.
"""
from __future__ import annotations

from collections import defaultdict

import numpy as np

from cpm.model import plugins as descriptors_
from . import facades
from .cells import NotSupportedYet, cell_id_of, lattice_key
from .field import Point3D

# CompuCell3D plugins without a descriptor here: their steppable handles exist and are None.
CC3D_ONLY_ATTRIBUTES: dict[str, tuple[str, ...]] = {
    "BoundaryMonitor": ("boundary_monitor_plugin", "boundaryMonitorPlugin"),
    "Polarization23": ("polarization_23_plugin", "polarization23Plugin"),
    "ContactOrientation": ("contact_orientation_plugin", "contactOrientationPlugin"),
    "ConnectivityLocalFlex": ("connectivity_local_flex_plugin", "connectivityLocalFlexPlugin"),
    "ClusterSurface": ("cluster_surface_plugin", "clusterSurfacePlugin"),
    "ClusterSurfaceTracker": ("cluster_surface_tracker_plugin", "clusterSurfaceTrackerPlugin"),
    "ElasticityTracker": ("elasticity_tracker_plugin", "elasticityTrackerPlugin"),
    "PlasticityTracker": ("plasticity_tracker_plugin", "plasticityTrackerPlugin"),
    "OrientedGrowth": ("oriented_growth_plugin", "orientedGrowthPlugin"),
    "OrientedGrowth2": ("oriented_growth2_plugin",),
}

PLUGIN_ATTRIBUTES: dict[str, tuple[str, ...]] = {
    **{d.name: d.handle_attributes for d in descriptors_.descriptors()
       if d.kind == descriptors_.PLUGIN and d.handle_attributes},
    **{k: v for k, v in CC3D_ONLY_ATTRIBUTES.items() if descriptors_.get(k) is None},
}

ALL_ATTRIBUTES = tuple(a for names in PLUGIN_ATTRIBUTES.values() for a in names)


def is_loaded(sim, name: str) -> bool:
    """Whether the model loads plugin ``name`` (declared, or as a dependency as CompuCell3D does)."""
    m = sim.model
    if name == "VolumeTracker":
        return True                        # always: the engine tracks volumes
    if m.has(name) or name in (m.load_order or ()):
        return True
    return any(t.name == name for t in sim.terms)


def plugin_object(session, name: str):
    """The handle for plugin ``name`` in this run, or None when it is not loaded."""
    cache = session.plugin_cache
    if name in cache:
        return cache[name]
    sim = session.sim
    obj = None
    if is_loaded(sim, name):
        d = descriptors_.get(name)
        term = next((t for t in sim.terms if t.name == name), None)
        if d is not None and d.facade:
            obj = facades.of(term, session) if term is not None else descriptors_.resolve(d.facade)(session, None)
        elif term is not None:
            obj = term
        else:
            obj = LoadedPlugin(name)
        if callable(getattr(obj, "set_cell_resolver", None)):
            obj.set_cell_resolver(session.inventory.view)      # cells handed back are CellG views
    cache[name] = obj
    return obj


class LoadedPlugin:
    """A loaded plugin with no Python-side object in this engine yet."""

    def __init__(self, name):
        self._name = name

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        raise NotSupportedYet(f"{self._name}Plugin.{attr}: the {self._name} plugin's Python interface is "
                                  f"not supported yet")

    def __repr__(self):
        return f"<{self._name}Plugin (no Python interface yet)>"


# ---------------------------------------------------------------- on-demand trackers
class _LatticePlugin:
    """A tracker's CompuCell3D object (a descriptor facade: ``cls(session, term=None)``)."""
    name = ""

    def __init__(self, session, term=None):
        self._session = session
        self._key = None
        self._data = None

    @property
    def _sim(self):
        return self._session.sim

    def _cached(self, build):
        key = lattice_key(self._sim, self._session.inventory.writes)
        if self._key != key:
            self._data = build()
            self._key = key
        return self._data

    def __repr__(self):
        return f"<{self.name}Plugin (on demand from the lattice)>"


class VolumeTrackerPlugin(_LatticePlugin):
    name = "VolumeTracker"

    def step(self):
        """CompuCell3D destroys emptied cells here; the engine's write path already did."""


class CenterOfMassPlugin(_LatticePlugin):
    name = "CenterOfMass"


class NeighborTrackerPlugin(_LatticePlugin):
    """Neighbours of a cell with the common surface area (first-order pixel-pair contacts,
    cc3d-semantics §5.5), Medium as ``None``; from ``cpm.trackers.neighbor`` (one pass over
    the lattice for all cells, cached until the lattice changes)."""
    name = "NeighborTracker"

    def _table(self):
        from cpm.trackers.neighbor import neighbor_table
        return self._cached(lambda: neighbor_table(self._sim))

    def neighbor_data(self, cell):
        """[(neighbour cell or None, common surface area), ...], Medium first, then ascending id."""
        cid = cell_id_of(cell, "neighbor data")
        inv = self._session.inventory
        return [(inv.view(n), a) for n, a in self._table().get(cid, [])]

    def getCommonSurfaceArea(self, cell, neighbor):
        nid = cell_id_of(neighbor)
        for n, a in self._table().get(cell_id_of(cell), []):
            if n == nid:
                return a
        return 0


class PixelTrackerData:
    """CompuCell3D's ``PixelTrackerData``: ``.pixel`` (a Point3D)."""
    __slots__ = ("pixel",)

    def __init__(self, x, y, z):
        self.pixel = Point3D(x, y, z)

    def __repr__(self):
        return f"PixelTrackerData({self.pixel})"


def _pixel_data(xyz):
    return [PixelTrackerData(a, b, c) for a, b, c in xyz.tolist()]


class PixelTrackerPlugin(_LatticePlugin):
    """A cell's pixels in CompuCell3D's PixelTracker order (x, then y, then z ascending), from
    ``cpm.trackers.pixel`` (one index of every cell's pixels, cached until the lattice changes)."""
    name = "PixelTracker"

    def _index(self):
        from cpm.trackers.pixel import PixelIndex
        return self._cached(lambda: PixelIndex(self._sim))

    def pixel_indices(self, cell) -> np.ndarray:
        """cpm extension: flat indices of the cell's pixels, ascending."""
        return self._index().pixel_indices(cell_id_of(cell, "pixels"))

    def pixel_xyz(self, cell) -> np.ndarray:
        """cpm extension: (n, 3) pixel coordinates in CompuCell3D's order."""
        return self._index().pixels(cell_id_of(cell, "pixels"))

    def pixel_data(self, cell):
        return _pixel_data(self.pixel_xyz(cell))

    def getPixelTrackerData(self, data):
        return data


class BoundaryPixelTrackerPlugin(PixelTrackerPlugin):
    """Pixels of a cell with a valid neighbour (shells 1..order; default: the tracker's XML
    NeighborOrder, else 1) owned by another cell or Medium, from ``cpm.trackers.pixel``."""
    name = "BoundaryPixelTracker"

    def boundary_pixel_data(self, cell, neighbor_order=-1):
        order = None if neighbor_order is None or neighbor_order <= 0 else int(neighbor_order)
        return _pixel_data(self._index().boundary(cell_id_of(cell, "boundary pixels"), order))


class MomentOfInertiaPlugin(_LatticePlugin):
    name = "MomentOfInertia"

    def getSemiaxes(self, cell):
        """CompuCell3D's semi-axes of the cell's ellipse/ellipsoid (cpm.energy.length_constraint.semiaxes):
        2D (minor, 0, major), 3D the three sorted ascending."""
        from cpm.energy.length_constraint import semiaxes
        cid = cell_id_of(cell, "getSemiaxes")
        if cid == 0:
            raise ValueError("getSemiaxes: Medium has no semi-axes")
        return list(semiaxes(self._sim, cid))


class PolarizationVectorPlugin:
    """CompuCell3D's ``polarizationVectorPlugin``: a float32 (x, y, z) per cell, (0, 0, 0) until
    set.  Pure storage: no engine term reads it (CellOrientation's energy is 0, as in
    CompuCell3D)."""

    def __init__(self, session, term=None):
        self._session = session
        self._vec: dict[int, tuple[float, float, float]] = {}

    def setPolarizationVector(self, cell, x, y, z):
        cid = cell_id_of(cell, "setPolarizationVector")
        if cid == 0:
            raise ValueError("setPolarizationVector: Medium has no polarization vector")
        self._vec[cid] = tuple(float(np.float32(v)) for v in (x, y, z))

    def getPolarizationVector(self, cell) -> list[float]:
        return list(self._vec.get(cell_id_of(cell, "getPolarizationVector"), (0.0, 0.0, 0.0)))

    set_polarization_vector = setPolarizationVector
    get_polarization_vector = getPolarizationVector

    def __repr__(self):
        return "<PolarizationVectorPlugin>"
