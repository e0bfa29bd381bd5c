"""``self.field`` / ``self.raw_field``: the chemical fields as CompuCell3D's Python layer shows them.

``self.field.FGF`` is the field a PDE solver of the model (DiffusionSolverFE) declared: a
numpy float32 view (shape (nx, ny, nz), ``[x, y, z]``, slices included) of the engine's
array, so ``self.field.FGF[x, :, :] = x`` changes what the next copy attempt's Chemotaxis
reads and what the solver diffuses; no copy is ever made.  ``self.field.cell_field`` is the
cell field.  An unknown name raises KeyError, as CompuCell3D.  ``CompuCell.getConcentrationField
(simulator, "FGF")`` returns the same view (None for an unknown name).
"""
from __future__ import annotations

import numpy as np

from .field import Dim3D


class ConcentrationField(np.ndarray):
    """A numpy view of one field's lattice part, ``[x, y, z]`` (float32), with CompuCell3D's
    ``Field3D<float>`` accessors ``get(pt)``, ``set(pt, value)`` and ``getDim()``."""

    def get(self, pt):
        return float(self[int(pt.x), int(pt.y), int(pt.z)])

    def set(self, pt, value):
        self[int(pt.x), int(pt.y), int(pt.z)] = value

    def getDim(self):
        return Dim3D(*self.shape[:3])

    def __reduce__(self):                  # pickling/copying gives a plain array
        return np.asarray(self).copy().__reduce__()


def field_view(fields, name) -> ConcentrationField:
    """The engine's view of field ``name`` with CompuCell3D's accessors; one object per field and
    simulation, so ``self.field.FGF is self.field.FGF``."""
    cache = fields.__dict__.setdefault("_facades", {})
    v = cache.get(name)
    if v is None:
        v = cache[name] = fields.view(name).view(ConcentrationField)
    return v


class FieldFetcher:
    def __init__(self, session):
        self.__dict__["_session"] = session

    def __getattr__(self, item):
        if item.startswith("__"):
            raise AttributeError(item)
        session = self.__dict__["_session"]
        if item.lower() in ("cell_field", "cellfield"):
            return session.cell_field
        fields = session.sim.fields
        if item in fields:
            return field_view(fields, item)
        shared = session.sim.shared_fields          # created by a plugin (VectorFieldPolarization)
        if item in shared:
            return shared[item]
        from .extra_fields import lookup
        extra = lookup(item)                   # create_scalar_field_py & co.
        if extra is not None:
            return extra
        raise KeyError(f" The requested field {item} does not exist"
                       + (f" (fields: {', '.join(fields.names)})" if len(fields) else
                          " (the model declares no chemical field: add a DiffusionSolverFE steppable)"))

    def __setattr__(self, key, value):
        raise AttributeError(f"self.field.{key} cannot be replaced; write into it, e.g. self.field.{key}[:, :, :] = 0")

    def __dir__(self):
        from .extra_fields import names
        return list(self.__dict__["_session"].sim.fields.names) + names()


def concentration_field(session, name):
    """CompuCell3D's ``CompuCell.getConcentrationField``: the field's view, or None."""
    fields = session.sim.fields
    return field_view(fields, name) if name in fields else None
