"""Extra visualisation fields: ``create_scalar_field_py`` and its siblings.

In CompuCell3D these are fields a steppable fills for the Player to draw; they never
feed back into the dynamics.  Here they are the same objects without a Player:

* voxel fields (``create_scalar_field_py``, ``create_shared_scalar_numpy_field``): numpy
  float32 arrays of shape (nx, ny, nz) (``precision_type`` for the shared one; its
  ``padding=p`` adds p voxels on every side and ``self.field.NAME`` returns the
  unpadded view, as CompuCell3D); vector fields: shape (nx, ny, nz, 3);
* cell-level fields (``create_scalar_field_cell_level_py`` / ``_vector_``): maps
  cell -> value (``field[cell] = 2.5``, ``field[cell] = [vx, vy, vz]``, ``field.clear()``);
  entries of cells that no longer exist are dropped when read.

A field created in a steppable's ``__init__`` (before the simulation exists) is an
adapter whose storage appears when the run starts, as in CompuCell3D.  Every field is
also ``self.field.NAME``.  cpm has no Player, so nothing is drawn; the fields can be
read and saved from Python (numpy arrays).  Names: spaces become underscores.
"""
from __future__ import annotations

import numpy as np

from . import compucellsetup as _setup
from .cells import cell_id_of

SCALAR_FIELD_NPY = "scalar"
SCALAR_FIELD_CELL_LEVEL = "scalar_cell_level"
VECTOR_FIELD_NPY = "vector"
VECTOR_FIELD_CELL_LEVEL = "vector_cell_level"
SHARED_SCALAR_NUMPY_FIELD = "shared_scalar"
SHARED_VECTOR_NUMPY_FIELD = "shared_vector"
FIELD_TYPES = (SCALAR_FIELD_NPY, SCALAR_FIELD_CELL_LEVEL, VECTOR_FIELD_NPY, VECTOR_FIELD_CELL_LEVEL,
               SHARED_SCALAR_NUMPY_FIELD, SHARED_VECTOR_NUMPY_FIELD)


class CellLevelField:
    """Cell -> value (a float, or a float32 3-vector for vector fields)."""

    def __init__(self, session, vector: bool):
        self._session = session
        self._vector = vector
        self._data: dict[int, object] = {}

    def _alive(self, cid):
        return self._session.sim.cells.is_alive(cid)

    def __setitem__(self, cell, value):
        cid = cell_id_of(cell, "cell-level field")
        if cid == 0:
            raise KeyError("cell-level field: Medium is not a cell")
        if self._vector:
            v = np.asarray(value, dtype=np.float32).ravel()
            if v.shape != (3,):
                raise ValueError(f"vector cell-level field: expected 3 components, got {v.shape[0]}")
            self._data[cid] = v
        else:
            self._data[cid] = float(value)

    def __getitem__(self, cell):
        cid = cell_id_of(cell, "cell-level field")
        if cid in self._data and self._alive(cid):
            return self._data[cid]
        raise KeyError(f"cell-level field: no value for cell {cid}")

    def get(self, cell, default=None):
        try:
            return self[cell]
        except KeyError:
            return default

    def __contains__(self, cell):
        cid = cell_id_of(cell, "cell-level field")
        return cid in self._data and self._alive(cid)

    def __delitem__(self, cell):
        self._data.pop(cell_id_of(cell, "cell-level field"), None)

    def clear(self):
        self._data.clear()

    def _prune(self):
        for cid in [c for c in self._data if not self._alive(c)]:
            del self._data[cid]

    def __len__(self):
        self._prune()
        return len(self._data)

    def items(self):
        """(cell, value) pairs of living cells."""
        self._prune()
        inv = self._session.inventory
        return [(inv.view(c), v) for c, v in self._data.items()]

    def as_dict(self) -> dict[int, object]:
        """cpm extension: {cell id: value} of living cells."""
        self._prune()
        return dict(self._data)


class ExtraFieldAdapter:
    """CompuCell3D's ExtraFieldAdapter: a handle whose storage (``get_ref()``) exists once the run does."""

    def __init__(self, name, field_type, precision_type="float32", **kwds):
        self.name = name
        self.field_type = field_type
        self.precision_type = precision_type
        self.kwds = kwds
        self.field_ref = None

    # storage ---------------------------------------------------------------
    def _bind(self, session):
        if self.field_ref is not None:
            return
        nx, ny, nz = (int(d) for d in session.sim.lattice.dims)
        t = self.field_type
        if t in (SCALAR_FIELD_CELL_LEVEL, VECTOR_FIELD_CELL_LEVEL):
            self.field_ref = CellLevelField(session, vector=(t == VECTOR_FIELD_CELL_LEVEL))
            return
        shape = (nx, ny, nz) if t in (SCALAR_FIELD_NPY, SHARED_SCALAR_NUMPY_FIELD) else (nx, ny, nz, 3)
        dtype = np.float32
        if t == SHARED_SCALAR_NUMPY_FIELD:
            try:
                dtype = np.dtype(self.precision_type)
            except TypeError:
                raise ValueError(f"create_shared_scalar_numpy_field({self.name!r}): precision_type "
                                 f"{self.precision_type!r} is not a numpy type (e.g. 'float32', 'float64')") from None
            pad = int(self.kwds.get("padding", 0))
            if pad < 0:
                raise ValueError(f"create_shared_scalar_numpy_field({self.name!r}): padding must be >= 0")
            shape = tuple(n + 2 * pad for n in shape)
        self.field_ref = np.zeros(shape, dtype=dtype)

    def _ref(self):
        if self.field_ref is None:
            self._bind(_setup.current_session())
        return self.field_ref

    def set_ref(self, field_ref):
        self.field_ref = field_ref

    def get_ref(self):
        return self._ref()

    def user_view(self):
        """What ``self.field.NAME`` returns: the array without padding, or the cell-level map."""
        ref = self._ref()
        pad = int(self.kwds.get("padding", 0)) if self.field_type == SHARED_SCALAR_NUMPY_FIELD else 0
        return ref[pad:-pad, pad:-pad, pad:-pad] if pad > 0 else ref

    # numpy / mapping behaviour ------------------------------------------------
    def clear(self):
        ref = self._ref()
        if isinstance(ref, np.ndarray):
            ref[...] = 0
        else:
            ref.clear()

    def __getitem__(self, item):
        return self._ref().__getitem__(item)

    def __setitem__(self, key, value):
        self._ref().__setitem__(key, value)

    def __array__(self, dtype=None, copy=None):
        ref = self._ref()
        if not isinstance(ref, np.ndarray):
            raise TypeError(f"{self.name} is a cell-level field, not an array")
        return ref if dtype is None else ref.astype(dtype)

    def __getattr__(self, attr):
        if attr.startswith("__") or attr in ("field_ref", "name", "field_type", "kwds", "precision_type"):
            raise AttributeError(attr)
        return getattr(self._ref(), attr)

    def __len__(self):
        return len(self._ref())

    def __contains__(self, item):
        return item in self._ref()

    def __iter__(self):
        return iter(self._ref())

    def __repr__(self):
        state = "unbound" if self.field_ref is None else type(self.field_ref).__name__
        return f"<ExtraFieldAdapter {self.name!r} {self.field_type} ({state})>"


# fields created before a run's globals exist (in a steppable's __init__): the next run takes them
_PENDING: list[ExtraFieldAdapter] = []


def _adapters() -> dict:
    """The run's extra fields by name (kept in the persistent globals: reset per run)."""
    pg = _setup.persistent_globals
    reg = getattr(pg, "extra_fields", None)
    if reg is None:
        reg = {}
        pg.extra_fields = reg
    if _PENDING and pg.session is not None:
        for a in _PENDING:
            reg.setdefault(a.name, a)
        _PENDING.clear()
    return reg


def create_extra_field(field_name: str, field_type: str, precision_type="float32", session=None,
                       **kwds) -> ExtraFieldAdapter:
    """A new extra field (or the existing one of that name and type).  ``session``: the
    calling steppable's run; None before the run (the storage then appears on first use)."""
    if field_type not in FIELD_TYPES:
        raise ValueError(f"unknown extra field type {field_type!r}; expected one of {', '.join(FIELD_TYPES)}")
    name = str(field_name).replace(" ", "_")
    if session is None:
        adapter = ExtraFieldAdapter(name, field_type, precision_type=precision_type, **kwds)
        _PENDING.append(adapter)
        return adapter
    reg = _adapters()
    old = reg.get(name)
    if old is not None and old.field_type == field_type:
        return old                                  # CompuCell3D returns the existing field
    adapter = ExtraFieldAdapter(name, field_type, precision_type=precision_type, **kwds)
    adapter._bind(session)
    reg[name] = adapter
    return adapter


def lookup(name: str):
    """``self.field.NAME`` for an extra field: its user view, or None when there is none."""
    a = _adapters().get(name)
    return None if a is None else a.user_view()


def names() -> list[str]:
    return list(_adapters())


def _session_of(steppable):
    """The run the steppable belongs to (None in its __init__, before core_init)."""
    return getattr(steppable, "_session", None)


class ExtraFieldMethods:
    """Mixed into SteppableBasePy: CompuCell3D's create_*_field methods (snake and camel case)."""

    def create_scalar_field_py(self, fieldName: str) -> ExtraFieldAdapter:
        return create_extra_field(fieldName, SCALAR_FIELD_NPY, session=_session_of(self))

    def create_shared_scalar_numpy_field(self, fieldName: str, precision_type: str = "float32",
                                         **kwds) -> ExtraFieldAdapter:
        unknown = set(kwds) - {"padding"}
        if unknown:
            raise TypeError(f"create_shared_scalar_numpy_field: unknown keyword(s) {sorted(unknown)}; "
                            "the one allowed is padding=")
        return create_extra_field(fieldName, SHARED_SCALAR_NUMPY_FIELD, precision_type=precision_type,
                                  session=_session_of(self), **kwds)

    def create_scalar_field_cell_level_py(self, field_name: str) -> ExtraFieldAdapter:
        return create_extra_field(field_name, SCALAR_FIELD_CELL_LEVEL, session=_session_of(self))

    def create_vector_field_py(self, field_name: str) -> ExtraFieldAdapter:
        return create_extra_field(field_name, VECTOR_FIELD_NPY, session=_session_of(self))

    def create_shared_vector_numpy_field(self, field_name: str) -> ExtraFieldAdapter:
        return create_extra_field(field_name, SHARED_VECTOR_NUMPY_FIELD, session=_session_of(self))

    def create_vector_field_cell_level_py(self, field_name: str) -> ExtraFieldAdapter:
        return create_extra_field(field_name, VECTOR_FIELD_CELL_LEVEL, session=_session_of(self))

    createScalarFieldPy = create_scalar_field_py
    createScalarFieldCellLevelPy = create_scalar_field_cell_level_py
    createVectorFieldPy = create_vector_field_py
    createVectorFieldCellLevelPy = create_vector_field_cell_level_py
