"""``cc3d.cpp.CompuCell`` for this engine: plugin accessors, ``Point3D``/``Dim3D``, Medium.

``get<Name>Plugin()`` returns the same object as the steppable handle
(``self.<name>Plugin``) for the running simulation, or None when the plugin is not
loaded, for every plugin of the alias table (:data:`steppables.plugins.PLUGIN_ATTRIBUTES`).
Other members of CompuCell3D's SWIG module raise NotImplementedError naming them.
"""
from __future__ import annotations

import sys

from .cells import CellG, NotSupportedYet
from .field import Dim3D, Point3D
from .plugins import PLUGIN_ATTRIBUTES

LOG_TRACE, LOG_DEBUG, LOG_INFORMATION, LOG_WARNING, LOG_ERROR, LOG_CRITICAL = range(6)


def _session():
    from . import compucellsetup
    return compucellsetup.current_session()


def getPlugin(name):
    from .plugins import plugin_object
    return plugin_object(_session(), str(name))


def _accessor(name):
    def get():
        return getPlugin(name)
    get.__name__ = f"get{name}Plugin"
    get.__doc__ = f"The {name} plugin of the running simulation, or None when it is not loaded."
    return get


for _name in PLUGIN_ATTRIBUTES:
    globals()[f"get{_name}Plugin"] = _accessor(_name)
getLengthConstraintLocalFlexPlugin = _accessor("LengthConstraint")
del _name


def getMediumCell():
    """Medium is not a cell: None, as in CompuCell3D."""
    return None


def areCellsDifferent(cell1, cell2):
    from .cells import cell_id_of
    return cell_id_of(cell1) != cell_id_of(cell2)


def getConcentrationFieldNames(sim=None):
    """Names of the chemical fields (sorted, as CompuCell3D's map)."""
    return sorted(_session().sim.fields.names)


def getConcentrationField(sim, name):
    """The chemical field ``name`` as a numpy float32 view [x, y, z] (None if there is none)."""
    from .chemfields import concentration_field
    return concentration_field(_session(), str(name))


class Coordinates3DDouble:
    __slots__ = ("x", "y", "z")

    def __init__(self, x=0.0, y=0.0, z=0.0):
        self.x, self.y, self.z = float(x), float(y), float(z)

    def __repr__(self):
        return f"Coordinates3DDouble({self.x}, {self.y}, {self.z})"


class _Logger:
    def log(self, level, message):
        if level >= LOG_WARNING:
            print(message, file=sys.stderr)

    def enableConsoleLogging(self, *a):
        pass

    def enableFileLogging(self, *a):
        pass

    def disableFileLogging(self, *a):
        pass


class CC3DLogger:
    _instance = _Logger()

    @classmethod
    def get(cls):
        return cls._instance


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    raise NotSupportedYet(f"cc3d.cpp.CompuCell.{name} is not supported yet by cpm's CompuCell3D layer")
