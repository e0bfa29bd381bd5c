"""Cells as CompuCell3D's Python layer shows them: views over the engine's cell table.

A :class:`CellG` holds only its id and the :class:`CellInventory` it belongs to; every
attribute read or write goes to the engine's arrays (``sim.cells.ci/cf/cp``), re-read
on each access because the table is reallocated when it grows.  Nothing is cached on
the view, so an engine write (a sweep, a pixel write) is visible at once, and a
steppable write is seen by the next kernel call without recompiling (the parameters
are runtime arrays).

Names and permissions follow CompuCell3D's ``CellG`` (cc3d-semantics §1.1):

* read-only (assignment raises AttributeError, as CompuCell3D's ``CELLG_ATTRIB``):
  ``id``, ``clusterId``, ``volume``, ``surface``, ``xCM/yCM/zCM``, ``xCOM/yCOM/zCOM``,
  ``iXX, iYY, iZZ, iXY, iXZ, iYZ``;
* writable: ``type``, ``targetVolume``, ``lambdaVolume``, ``targetSurface``,
  ``lambdaSurface``, ``lambdaVecX/Y/Z`` (float32, as CompuCell3D stores them),
  ``fluctAmpl`` (double, negative = unset), ``connectivityOn`` (bool), ``lambdaMotility``
  and ``biasVecX/Y/Z`` (double; ImplicitMotility; a new cell's bias is (1, 0, 0));
* ``dict``: the per-cell Python dictionary (mutable; ``cell.dict = ...`` raises).

Medium is not a cell: the field returns ``None`` for it, as CompuCell3D does.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import (ALIVE, BIAS_VEC_X, BIAS_VEC_Y, BIAS_VEC_Z, CLUSTER, CONN_ON, FLUCT, LAMBDA_MOTILITY,
                       LAMBDA_SURFACE, LAMBDA_VEC_X, LAMBDA_VEC_Y, LAMBDA_VEC_Z, LAMBDA_VOLUME, SURFACE,
                       TARGET_SURFACE, TARGET_VOLUME, TYPE, VOLUME, XCM, YCM, ZCM)

READ_ONLY = ("id", "clusterId", "volume", "surface", "xCM", "yCM", "zCM", "xCOM", "yCOM", "zCOM",
             "iXX", "iYY", "iZZ", "iXY", "iXZ", "iYZ", "ecc", "lX", "lY", "lZ")
WRITABLE = ("type", "targetVolume", "lambdaVolume", "targetSurface", "lambdaSurface",
            "lambdaVecX", "lambdaVecY", "lambdaVecZ", "fluctAmpl", "connectivityOn",
            "lambdaMotility", "biasVecX", "biasVecY", "biasVecZ")
# CompuCell3D CellG members this engine does not provide (yet)
NOT_PROVIDED = ("xCOMPrev", "yCOMPrev", "zCOMPrev", "subtype", "pyAttrib", "maboss")


class NotSupportedYet(NotImplementedError, AttributeError):
    """A CompuCell3D API this engine does not provide yet (an AttributeError too, so ``hasattr`` is False)."""


def not_supported_class(name: str, feature: str) -> type:
    """A stand-in for CompuCell3D class ``name`` whose construction raises NotSupportedYet
    naming ``feature`` (so star-imports and isinstance checks of user code still resolve)."""
    def __init__(self, *args, **kwargs):
        raise NotSupportedYet(f"{name}: {feature} is not supported yet by cpm's CompuCell3D layer")
    return type(name, (), {"__init__": __init__, "__doc__": f"Not supported yet: {feature}."})


def not_supported_property(attr: str, feature: str) -> property:
    """A steppable attribute whose reading raises NotSupportedYet naming ``feature``."""
    def get(self):
        raise NotSupportedYet(f"self.{attr}: {feature} not supported yet by cpm's CompuCell3D layer")
    return property(get, doc=f"Not supported yet: {feature}.")


def _read_only(name):
    def setter(self, value):
        raise AttributeError(f"cell.{name} is read-only in CompuCell3D (the engine computes it); "
                             f"assigning it is illegal")
    return setter


def _not_provided(name):
    def getter(self):
        raise NotSupportedYet(f"cell.{name} is not supported yet by cpm's CompuCell3D layer")

    def setter(self, value):
        raise NotSupportedYet(f"cell.{name} is not supported yet by cpm's CompuCell3D layer")
    return property(getter, setter)


def _cp_property(col, name):
    """A float32 per-cell parameter (CompuCell3D ``float``): stored rounded to float32."""
    def getter(self):
        return float(self._inv.sim.cells.cp[self._id, col])

    def setter(self, value):
        if value.__class__ is not float:
            value = _real(value, name)
        self._inv.sim.cells.cp[self._id, col] = value
    return property(getter, setter, doc=f"cell.{name} (float32, writable)")


def _cf_property(col, name):
    """A double per-cell parameter (CompuCell3D ``double``), stored as written."""
    def getter(self):
        return float(self._inv.sim.cells.cf[self._id, col])

    def setter(self, value):
        if value.__class__ is not float:
            value = _real(value, name)
        self._inv.sim.cells.cf[self._id, col] = value
    return property(getter, setter, doc=f"cell.{name} (double, writable)")


def _real(value, name):
    if not isinstance(value, (str, bytes)):
        try:
            return float(value)
        except (TypeError, ValueError):
            pass
    raise TypeError(f"cell.{name} takes a number, got {type(value).__name__} {value!r}")


class CellG:
    """A live view of one cell (CompuCell3D's ``CellG``)."""

    __slots__ = ("_inv", "_id")

    def __init__(self, inventory, cell_id):
        object.__setattr__(self, "_inv", inventory)
        object.__setattr__(self, "_id", int(cell_id))

    # ---------------------------------------------------------------- identifiers
    id = property(lambda self: self._id, _read_only("id"))
    clusterId = property(lambda self: int(self._inv.sim.cells.ci[self._id, CLUSTER]), _read_only("clusterId"))

    # ---------------------------------------------------------------- tracked quantities
    volume = property(lambda self: int(self._inv.sim.cells.ci[self._id, VOLUME]), _read_only("volume"))

    def _surface(self):
        sim = self._inv.sim
        if "surface" in sim.trackers:
            return float(sim.cells.ci[self._id, SURFACE])
        return float(self._inv.lattice_surface(self._id))

    surface = property(_surface, _read_only("surface"))

    def _cm(col):
        def getter(self):
            sim = self._inv.sim
            if "com" in sim.trackers:
                return float(sim.cells.cf[self._id, col])
            return float(self._inv.lattice_coordinate_sum(self._id, col))
        return getter

    xCM = property(_cm(XCM), _read_only("xCM"))
    yCM = property(_cm(YCM), _read_only("yCM"))
    zCM = property(_cm(ZCM), _read_only("zCM"))

    def _com(axis):
        def getter(self):
            sim = self._inv.sim
            V = int(sim.cells.ci[self._id, VOLUME])      # Python numbers: numpy scalar mixing is slow
            if V <= 0:
                return 0.0
            if "com" in sim.trackers:
                return float(sim.cells.cf[self._id, XCM + axis]) / V
            return self._inv.lattice_coordinate_sum(self._id, axis) / V
        return getter

    xCOM = property(_com(0), _read_only("xCOM"))
    yCOM = property(_com(1), _read_only("yCOM"))
    zCOM = property(_com(2), _read_only("zCOM"))
    del _cm, _com

    def _inertia(k):
        def getter(self):
            return float(self._inv.inertia(self._id)[k])
        return getter

    iXX = property(_inertia(0), _read_only("iXX"))
    iYY = property(_inertia(1), _read_only("iYY"))
    iZZ = property(_inertia(2), _read_only("iZZ"))
    iXY = property(_inertia(3), _read_only("iXY"))
    iXZ = property(_inertia(4), _read_only("iXZ"))
    iYZ = property(_inertia(5), _read_only("iYZ"))
    del _inertia

    def _orientation(k):
        def getter(self):
            return self._inv.orientation(self._id)[k]
        return getter

    # MomentOfInertia's 2D orientation (eccentricity, orientation vector); 0 in 3D or without the plugin
    ecc = property(_orientation(0), _read_only("ecc"))
    lX = property(_orientation(1), _read_only("lX"))
    lY = property(_orientation(2), _read_only("lY"))
    lZ = property(_orientation(3), _read_only("lZ"))
    del _orientation

    # ---------------------------------------------------------------- writable parameters
    def _get_type(self):
        return int(self._inv.sim.cells.ci[self._id, TYPE])

    def _set_type(self, value):
        sim = self._inv.sim
        try:
            t = int(value)
        except (TypeError, ValueError):
            raise TypeError(f"cell.type takes an integer type id, got {value!r}") from None
        if t != value or not 0 <= t < sim.n_types or t not in sim.type_names:
            known = ", ".join(f"{i}={n}" for i, n in sorted(sim.type_names.items()))
            raise ValueError(f"cell.type = {value!r}: not a cell type of this model ({known})")
        sim.set_cell_type(self._id, t)

    type = property(_get_type, _set_type, doc="cell type id (writable; no plugin is notified, as in CompuCell3D)")

    targetVolume = _cp_property(TARGET_VOLUME, "targetVolume")
    lambdaVolume = _cp_property(LAMBDA_VOLUME, "lambdaVolume")
    targetSurface = _cp_property(TARGET_SURFACE, "targetSurface")
    lambdaSurface = _cp_property(LAMBDA_SURFACE, "lambdaSurface")
    lambdaVecX = _cp_property(LAMBDA_VEC_X, "lambdaVecX")
    lambdaVecY = _cp_property(LAMBDA_VEC_Y, "lambdaVecY")
    lambdaVecZ = _cp_property(LAMBDA_VEC_Z, "lambdaVecZ")

    def _get_fluct(self):
        return float(self._inv.sim.cells.cf[self._id, FLUCT])

    def _set_fluct(self, value):
        self._inv.sim.cells.cf[self._id, FLUCT] = value if value.__class__ is float else _real(value, "fluctAmpl")

    fluctAmpl = property(_get_fluct, _set_fluct, doc="per-cell fluctuation amplitude (negative = unset)")

    # ImplicitMotility (by cell id) and the BiasVectorSteppable's vectors
    lambdaMotility = _cf_property(LAMBDA_MOTILITY, "lambdaMotility")
    biasVecX = _cf_property(BIAS_VEC_X, "biasVecX")
    biasVecY = _cf_property(BIAS_VEC_Y, "biasVecY")
    biasVecZ = _cf_property(BIAS_VEC_Z, "biasVecZ")

    def _get_conn(self):
        return bool(self._inv.sim.cells.ci[self._id, CONN_ON])

    def _set_conn(self, value):
        self._inv.sim.cells.ci[self._id, CONN_ON] = 1 if value else 0

    connectivityOn = property(_get_conn, _set_conn, doc="ConnectivityGlobal per-cell switch")

    # ClusterSurface(Tracker)'s members: the term's arrays (steppables/facades/cluster_surface.py);
    # without the plugin they exist as in CompuCell3D (0 until written), kept on the inventory
    def _cluster_member(name, arr, f32):
        def getter(self):
            from .facades.cluster_surface import owner_term
            t = owner_term(self._inv.sim)
            if t is None:
                return float(self._inv.__dict__.setdefault("_cluster_members", {}).get((self._id, name), 0.0))
            return float(getattr(t, arr)[self._id])

        def setter(self, value):
            from .facades.cluster_surface import owner_term
            v = _real(value, name)
            t = owner_term(self._inv.sim)
            if t is None:
                self._inv.__dict__.setdefault("_cluster_members", {})[(self._id, name)] = (
                    float(np.float32(v)) if f32 else v)
            else:
                getattr(t, arr)[self._id] = v
        return property(getter, setter, doc=f"cell.{name} ({'float32' if f32 else 'double'}, writable)")

    clusterSurface = _cluster_member("clusterSurface", "cs", False)
    targetClusterSurface = _cluster_member("targetClusterSurface", "tcs", True)
    lambdaClusterSurface = _cluster_member("lambdaClusterSurface", "lcs", True)
    del _cluster_member

    # CompuCell3D's derived properties (CellG::getPressure ...: float results of its mixed arithmetic)
    @property
    def pressure(self):
        v = np.float32(np.int64(self.volume)) - np.float32(self.targetVolume)     # long - float: float
        return float(np.float32(2.0 * self.lambdaVolume * float(v)))

    @property
    def surfaceTension(self):
        return float(np.float32(2.0 * self.lambdaSurface * (self.surface - self.targetSurface)))

    @property
    def clusterSurfaceTension(self):
        return float(np.float32(2.0 * self.lambdaClusterSurface * (self.clusterSurface - self.targetClusterSurface)))

    # ---------------------------------------------------------------- Python-side data
    def _get_dict(self):
        return self._inv.cell_dict(self._id)

    def _set_dict(self, value):
        raise AttributeError(f'ASSIGNMENT cell.dict={value!r} is illegal: the dictionary "dict" can only be '
                             f'modified, not replaced (as in CompuCell3D)')

    dict = property(_get_dict, _set_dict)

    def _get_sbml(self):
        from .sbml import cell_fetcher       # cell.sbml.<model>['S'] (steppables/sbml/fetchers.py)
        return cell_fetcher(self)

    def _set_sbml(self, value):
        raise AttributeError(f'ASSIGNMENT cell.sbml = {value!r} is illegal: "sbml" can only be modified, '
                             f'not replaced (as in CompuCell3D)')

    sbml = property(_get_sbml, _set_sbml, doc="the cell's SBML models by name (CompuCell3D's cell.sbml)")

    @property
    def extraAttribPtr(self):
        """The handle CompuCell3D's plugin data accessors take: ``accessor.get(cell.extraAttribPtr)``
        (AdhesionFlex, ContactLocalProduct, ContactMultiCad)."""
        from .facades.cell_data import ExtraAttribPtr
        return ExtraAttribPtr(self._id)

    for _n in NOT_PROVIDED:
        locals()[_n] = _not_provided(_n)
    del _n

    # ---------------------------------------------------------------- misc
    # No __setattr__ override (it would double the cost of every parameter write): a new
    # attribute fails through __slots__ ("'CellG' object has no attribute ..."), as
    # CompuCell3D's SWIG cells refuse new attributes; per-cell data goes in cell.dict.

    @property
    def alive(self) -> bool:
        """cpm extension: False once the cell has lost its last pixel (or was never alive)."""
        return bool(self._inv.sim.cells.is_alive(self._id))

    def __repr__(self):
        sim = self._inv.sim
        if not sim.cells.is_alive(self._id):
            return f"<CellG id={self._id} (destroyed)>"
        t = int(sim.cells.ci[self._id, TYPE])
        return (f"<CellG id={self._id} type={t} ({sim.type_names.get(t, '?')}) "
                f"volume={int(sim.cells.ci[self._id, VOLUME])}>")

    def __reduce__(self):
        raise TypeError("a CellG is a view on a running simulation and cannot be pickled; store cell.id instead")


class CellInventory:
    """The cells of one simulation as :class:`CellG` views (one view object per id, so
    identity and ``==`` behave as CompuCell3D's cell pointers) and their Python dicts."""

    def __init__(self, sim):
        self.sim = sim
        self._views: dict[int, CellG] = {}
        self._dicts: dict[int, dict] = {}
        self._lattice_cache = None          # (key, per-cell surfaces) when no tracker keeps them
        self.writes = 0                     # pixel writes made from Python (cache keys of lattice queries)
        self._sums_cache = None
        self._coords = None

    # ---------------------------------------------------------------- views
    def view(self, cell_id):
        """The view of ``cell_id`` (0 -> None: Medium is not a cell)."""
        cell_id = int(cell_id)
        if cell_id == 0:
            return None
        v = self._views.get(cell_id)
        if v is None:
            v = CellG(self, cell_id)
            self._views[cell_id] = v
        return v

    def fetch(self, cell_id):
        """CompuCell3D's ``attemptFetchingCellById``: the live cell or None."""
        try:
            cell_id = int(cell_id)
        except (TypeError, ValueError):
            return None
        if not self.sim.cells.is_alive(cell_id):
            return None
        return self.view(cell_id)

    def alive_ids(self):
        return self.sim.cells.alive_ids()

    def __len__(self):
        return len(self.sim.cells)

    def cell_dict(self, cell_id):
        d = self._dicts.get(cell_id)
        if d is None:
            d = {}
            self._dicts[cell_id] = d
        return d

    def created(self, cell_id):
        """A new cell took ``cell_id``: fresh dict (CompuCell3D deep-copies an empty template)."""
        self._dicts[int(cell_id)] = {}

    # ---------------------------------------------------------------- lattice fallbacks
    def _field_key(self):
        return lattice_key(self.sim, self.writes)

    def lattice_surface(self, cell_id):
        """Surface counted from the lattice (when no SurfaceTracker is compiled in)."""
        key = self._field_key()
        if self._lattice_cache is None or self._lattice_cache[0] != key:
            from cpm.energy.base import surfaces_from_lattice
            sim = self.sim
            lat = sim.lattice
            s = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets,
                                      sim.cells.capacity)
            self._lattice_cache = (key, s)
        return int(self._lattice_cache[1][cell_id])

    def lattice_coordinate_sum(self, cell_id, axis):
        """Σ of the cell's pixel coordinates on ``axis`` (plain sums: no CenterOfMass tracker is
        compiled in; CompuCell3D would report 0 then).  One pass over the lattice for all cells,
        cached until the lattice changes."""
        key = self._field_key()
        if self._sums_cache is None or self._sums_cache[0] != key:
            lat = self.sim.lattice
            n = self.sim.cells.capacity
            if self._coords is None:
                self._coords = [c.astype(np.float64) for c in lat.coords(np.arange(lat.n_sites, dtype=np.int64))]
            sums = [np.bincount(lat.field, weights=c, minlength=n) for c in self._coords]
            self._sums_cache = (key, sums)
        return float(self._sums_cache[1][axis][cell_id])

    def inertia(self, cell_id):
        """(iXX, iYY, iZZ, iXY, iXZ, iYZ) with CompuCell3D's convention (§5.4)."""
        from cpm.trackers.inertia import recompute_sums, tensor, tensor_from_sums
        sim = self.sim
        if "inertia" in sim.trackers:
            return tensor(sim.cells.ci, cell_id)
        V = int(np.count_nonzero(sim.lattice.field == cell_id))
        return tensor_from_sums(V, *recompute_sums(sim.lattice.field, sim.lattice.dims, cell_id))

    def orientation(self, cell_id):
        """(ecc, lX, lY, lZ) as CompuCell3D's MomentOfInertia plugin keeps them (float32 members,
        set after every copy from the current tensor): only on a 2D lattice (the flat axis
        chosen as it does: x = 1, else y = 1, else z = 1), from the plane's components i11, i22,
        i12: λmin/λmax = ½(i11 + i22) ∓ ½√((i11 − i22)² + 4·i12²), ecc = √(1 − λmin/λmax) (1 when
        |λmin/λmax| > 1), the vector (i12, λmax − i11) on the plane's two axes.  All 0 in 3D,
        without the plugin, or for a cell with no pixels."""
        from .plugins import is_loaded
        sim = self.sim
        if int(sim.cells.ci[cell_id, VOLUME]) <= 0 or not is_loaded(sim, "MomentOfInertia"):
            return 0.0, 0.0, 0.0, 0.0
        nx, ny, nz = sim.lattice.dims
        axes = (1, 2) if nx == 1 else (0, 2) if ny == 1 else (0, 1) if nz == 1 else None
        if axes is None:
            return 0.0, 0.0, 0.0, 0.0
        t = self.inertia(cell_id)
        diag = (t[0], t[1], t[2])
        off = {(0, 1): t[3], (0, 2): t[4], (1, 2): t[5]}[axes]
        i11, i22, i12 = diag[axes[0]], diag[axes[1]], off
        rad = 0.5 * math.sqrt((i11 - i22) ** 2 + 4.0 * i12 * i12)
        lmin, lmax = 0.5 * (i11 + i22) - rad, 0.5 * (i11 + i22) + rad
        ratio = lmin / lmax if lmax != 0.0 else (math.nan if lmin == 0.0 else math.copysign(math.inf, lmin))
        ecc = 1.0 if abs(ratio) > 1.0 else math.sqrt(1.0 - ratio) if ratio <= 1.0 else math.nan
        f32 = lambda v: float(np.float32(v))                    # noqa: E731  (CellG's float members)
        vec = [0.0, 0.0, 0.0]
        vec[axes[0]], vec[axes[1]] = f32(i12), f32(lmax - i11)
        return (f32(ecc), *vec)


def cell_id_of(value, what="cell") -> int:
    """Id of a CellG view, 0 for None (Medium)."""
    if value is None:
        return 0
    if isinstance(value, CellG):
        return value._id
    raise TypeError(f"{what}: expected a cell (or None for Medium), got {type(value).__name__} {value!r}")


def lattice_key(sim, writes=0):
    """Changes whenever the lattice may have changed (a sweep with accepted copies, a Python write)."""
    return (sim.mcs, sim.stats.accepted, sim.stats.attempts, writes, sim.cells.next_id)
