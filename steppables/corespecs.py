"""``cc3d.core.PyCoreSpecs`` for this engine: CompuCell3D's Python core specifications (4.3+).

A project's main script can describe the model with spec objects instead of CC3DML::

    from cc3d.core.PyCoreSpecs import PottsCore, CellTypePlugin, VolumePlugin, ContactPlugin
    CompuCellSetup.register_specs(PottsCore(dim_x=100, dim_y=100, steps=1000), CellTypePlugin("A", "B"), ...)
    CompuCellSetup.run()

Every spec produces the CC3DML element CompuCell3D's spec produces (``spec.xml``, an
``ElementCC3D``): same element and attribute names, values written with ``str()``, same
defaults and the same choice of what to leave out.  ``register_specs`` keeps the specs in
registration order (one per ``name``, as CompuCell3D's registry) and ``run()`` builds the
XML document from them, so the whole CC3DML front end applies: unknown cell types,
plugins this engine does not implement yet and bad values are reported as for a
hand-written ``.xml`` (naming the project's Python script).

Facts (class and parameter names, defaults, checks and their messages, the XML of each
spec, the positional-argument order of e.g. ``ContactPlugin(neighbor_order, depth,
weight_energy_by_distance, *params)``) follow CompuCell3D's ``cc3d/core/PyCoreSpecs.py``,
quirks included (``ConnectivityGlobalPlugin(*types)`` takes the first type name as
``fast``; a PDE boundary plane writes both its sides with the *max* side's kind).
Construction-time checks raise :class:`SpecValueError` whose message names the class,
the parameter, the value given and what is allowed; ``names`` lists the parameters.

``spec.steer()`` (steerable specs, from a steppable while the simulation runs) replaces
the spec's element in the running model's XML and applies it at once through the XML
steering of :mod:`steppables.xmlsteer`; what that cannot apply raises
NotImplementedError naming it.  ``self.specs.<name>`` in a steppable returns a
registered spec (``self.specs.volume``).  Not supported: ``from_xml`` / ``from_file``
(specs read back from CC3DML), pickling, ``core`` objects other than plugin handles.
"""
from __future__ import annotations

import itertools
import os
import sys
from typing import Any, Callable, Optional

from cc3dml.xmlutils import ElementCC3D

from .field import Point3D

CC3D_REVISION = "0"          # written as the root's Revision attribute (CompuCell3D writes its build revision)


# ============================================================================ errors
class SpecValueError(Exception):
    """A spec value that CompuCell3D rejects; ``names`` are the parameters concerned."""

    def __init__(self, *args, names: Optional[list] = None):
        super().__init__(*args)
        self.names = list(names or [])


class SpecValueCheckError(SpecValueError):
    """A value set through a spec property failed its check."""


class SpecValueReadOnlyError(SpecValueError):
    """A read-only spec property was set."""


class SpecImportError(Exception):
    """Reading specs from CC3DML failed."""


class SteerableError(Exception):
    """A spec could not be steered."""


class _Errors:
    """Collects SpecValueErrors (``with errs: ...`` per check) and raises them as one, as CompuCell3D does."""

    def __init__(self):
        self.errors: list[SpecValueError] = []

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None and issubclass(exc_type, SpecValueError):
            self.errors.append(exc)
            return True
        return False

    def raise_if_any(self):
        if not self.errors:
            return
        if len(self.errors) == 1:
            raise self.errors[0]
        msgs = list(dict.fromkeys(str(e) for e in self.errors))
        names = list(dict.fromkeys(n for e in self.errors for n in e.names))
        raise SpecValueError("\n".join(msgs), names=names)


def _fails(rule: Callable[[Any], bool], value) -> bool:
    try:
        return bool(rule(value))
    except TypeError:           # e.g. None < 1: a value of the wrong kind fails the check
        return True


class SpecProperty(property):
    """A property stored in ``spec_dict[name]``; setting it applies the class's ``check_dict`` rule."""

    def __init__(self, name: str, readonly: bool = False):
        def fget(obj):
            return obj.spec_dict[name]

        def fset(obj, value):
            if readonly:
                raise SpecValueReadOnlyError(f"{type(obj).__name__}.{name} is read-only", names=[name])
            obj._check(name, value, SpecValueCheckError)
            obj.spec_dict[name] = value

        super().__init__(fget, fset, doc=f"spec_dict[{name!r}]")


def _as_point3d(pt) -> Point3D:
    if isinstance(pt, Point3D):
        return Point3D(pt.x, pt.y, pt.z)
    return Point3D(*pt)


def _need(kind, items, what, owner):
    """CompuCell3D's 'Only X instances can be passed' check on variadic constructor arguments."""
    errs = _Errors()
    for it in items:
        with errs:
            if not isinstance(it, kind):
                raise SpecValueError(f"{owner}: only {kind.__name__} instances can be passed as {what}, got "
                                     f"{type(it).__name__} {it!r}", names=[kind.__name__])
    errs.raise_if_any()


# ============================================================================ bases
class _PyCoreSpecsBase:
    """Base of every core spec: ``spec_dict`` holds the parameters, ``xml`` builds the element."""

    name = ""                    # user-facing name (``self.specs.<name>``, the registry key)
    type = ""                    # "Plugin" | "Steppable" | ""
    registered_name = ""         # CompuCell3D's module name
    check_dict: dict = {}        # parameter -> (fails(value) -> bool, message)

    def __init__(self, *args, **kwargs):
        self.spec_dict: dict = {}
        self._el = None

    # -- checks ------------------------------------------------------------------------------
    def _check(self, key, value, err=SpecValueError):
        rule = type(self).check_dict.get(key)
        if rule is not None and _fails(rule[0], value):
            raise err(f"{type(self).__name__}: {key}={value!r}: {rule[1]}", names=[key])

    def check_inputs(self, **kwargs) -> None:
        """Apply ``check_dict`` to the given values; every failure is reported in one SpecValueError."""
        errs = _Errors()
        for k, v in kwargs.items():
            with errs:
                self._check(k, v)
        errs.raise_if_any()

    # -- XML ---------------------------------------------------------------------------------
    def generate_header(self) -> Optional[ElementCC3D]:
        if not self.name or not self.type:
            return None
        if self.type.lower() == "plugin":
            return ElementCC3D("Plugin", {"Name": self.registered_name})
        if self.type.lower() == "steppable":
            return ElementCC3D("Steppable", {"Type": self.registered_name})
        raise SpecValueError(f"Spec type {self.type} not recognized", names=["spec_type"])

    @property
    def xml(self) -> ElementCC3D:
        raise NotImplementedError

    # -- validation (CompuCell3D's validate(*specs); register_specs does not call it) ----------
    @property
    def depends_on(self) -> list:
        return [PottsCore, CellTypePlugin]

    def _type_names(self) -> list:
        """Cell type names this spec itself refers to (checked against the CellTypePlugin)."""
        return []

    def _parts(self) -> list:
        """Constituent specs validated with this one."""
        return []

    def _validate_more(self, *specs) -> None:
        """Checks of this spec alone beyond dependencies and cell type names."""

    def _walk(self):
        yield self
        for p in self._parts():
            yield from p._walk()

    def validate(self, *specs) -> None:
        """Check this spec (and its parameters) against the others: each dependency given once,
        cell types defined in the CellTypePlugin, fields defined by a solver, points on the lattice.
        Every problem is reported in one SpecValueError (register_specs does not call this)."""
        errs = _Errors()
        me = type(self).__name__
        parts = list(self._walk())
        for dep in dict.fromkeys(d for p in parts for d in p.depends_on):
            with errs:
                CoreSpecsValidator.validate_single_instance(*specs, cls_oi=dep, caller_name=me)
        names = list(dict.fromkeys(n for p in parts for n in p._type_names()))
        for s in specs:
            if names and isinstance(s, CellTypePlugin):
                with errs:
                    CoreSpecsValidator.validate_cell_type_names(names, s, owner=me)
        for p in parts:
            with errs:
                p._validate_more(*specs)
        errs.raise_if_any()

    # -- engine objects --------------------------------------------------------------------------
    @property
    def core(self):
        """The engine's plugin object when the running simulation loads it, else None."""
        if self.type != "Plugin":
            return None
        try:
            from .compucell import getPlugin
            return getPlugin(self.registered_name)
        except Exception:
            return None


class _PyCoreParamAccessor:
    """``spec.<accessor>[key]``: item access into one ``spec_dict`` entry."""

    def __init__(self, _specs_base: _PyCoreSpecsBase, key: str):
        self._specs_base = _specs_base
        self._key = key

    def __getitem__(self, item):
        return self._specs_base.spec_dict[self._key][item]

    def __setitem__(self, key, value):
        self._specs_base.spec_dict[self._key][key] = value


class _PyCoreXMLInterface(_PyCoreSpecsBase):
    """Specs with a module element of their own."""

    @classmethod
    def from_xml(cls, _xml):
        raise NotImplementedError(f"{cls.__name__}.from_xml (specs read back from CC3DML) is not supported yet by "
                                  f"cpm's CompuCell3D layer")

    @classmethod
    def from_xml_str(cls, _xml: str):
        return cls.from_xml(_xml)


class _PyCoreSteerableInterface(_PyCoreSpecsBase):
    def steer(self) -> None:
        """Apply this spec's current values to the running simulation (CompuCell3D's steerable update)."""
        _steer(self)


class _PyCorePluginSpecs(_PyCoreXMLInterface):
    type = "Plugin"

    def generate_header(self) -> ElementCC3D:
        return ElementCC3D("Plugin", {"Name": self.registered_name})

    def get_plugin(self):
        p = self.core
        if p is None:
            raise SpecValueError("Plugin unavailable")
        return p


class _PyCoreSteppableSpecs(_PyCoreXMLInterface):
    type = "Steppable"

    def generate_header(self) -> ElementCC3D:
        return ElementCC3D("Steppable", {"Type": self.registered_name})

    def get_steppable(self):
        raise SpecValueError("Steppable unavailable")


class _EmptyPlugin(_PyCorePluginSpecs):
    """A plugin element without children (trackers)."""

    @property
    def depends_on(self) -> list:
        return [PottsCore, CellTypePlugin]

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        return self._el


class _ByType(_PyCorePluginSpecs):
    """A plugin whose parameters are one spec per cell type (``spec[type]``), kept in ``spec_dict[_key]``."""

    _key = "params"
    _param_cls: type = None

    def __getitem__(self, item):
        if item not in self.cell_types:
            raise SpecValueError(f"Cell type {item} not specified")
        return self.spec_dict[self._key][item]

    @property
    def cell_types(self) -> list:
        return list(self.spec_dict[self._key])

    def param_append(self, _p) -> None:
        if _p.cell_type in self.cell_types:
            raise SpecValueError(f"Cell type {_p.cell_type} already specified")
        self.spec_dict[self._key][_p.cell_type] = _p

    def param_remove(self, _cell_type: str) -> None:
        if _cell_type not in self.cell_types:
            raise SpecValueError(f"Cell type {_cell_type} not specified")
        self.spec_dict[self._key].pop(_cell_type)

    def _parts(self):
        return list(self.spec_dict[self._key].values())

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for p in self.spec_dict[self._key].values():
            self._el.add_child(p.xml)
        return self._el


# ============================================================================ root, Metadata, Potts
class PyCoreSpecsRoot:
    """The ``<CompuCell3D>`` root element."""

    @property
    def xml(self) -> ElementCC3D:
        from .compat import CC3D_VERSION
        return ElementCC3D("CompuCell3D", {"Version": CC3D_VERSION, "Revision": CC3D_REVISION})

    @staticmethod
    def get_simulator():
        from . import compucellsetup
        return compucellsetup.persistent_globals.simulator


class Metadata(_PyCoreXMLInterface):
    name = "metadata"
    registered_name = "Metadata"
    check_dict = {
        "num_processors": (lambda x: x < 0, "Number of processors must be non-negative"),
        "debug_output_frequency": (lambda x: x < 0, "Debug output frequency must be non-negative"),
    }

    def __init__(self, num_processors: int = 1, debug_output_frequency: int = 0):
        super().__init__()
        self.check_inputs(num_processors=num_processors, debug_output_frequency=debug_output_frequency)
        self.spec_dict = {"num_processors": num_processors, "debug_output_frequency": debug_output_frequency}

    num_processors = SpecProperty("num_processors")
    debug_output_frequency = SpecProperty("debug_output_frequency")

    def generate_header(self):
        return ElementCC3D("Metadata")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        self._el.ElementCC3D("NumberOfProcessors", {}, str(self.num_processors))
        self._el.ElementCC3D("DebugOutputFrequency", {}, str(self.debug_output_frequency))
        return self._el


LATTICETYPECAR, LATTICETYPEHEX = "Cartesian", "Hexagonal"
LATTICETYPES = [LATTICETYPECAR, LATTICETYPEHEX]
POTTSBOUNDARYNOFLUX, POTTSBOUNDARYPERIODIC = "NoFlux", "Periodic"
BOUNDARYTYPESPOTTS = [POTTSBOUNDARYNOFLUX, POTTSBOUNDARYPERIODIC]
FLUCAMPFCNMIN, FLUCAMPFCNMAX, FLUCAMPFCNAVG = "Min", "Max", "ArithmeticAverage"
FLUCAMPFCNS = [FLUCAMPFCNMIN, FLUCAMPFCNMAX, FLUCAMPFCNAVG]

_BOUNDARY_RULE = (lambda x: x not in BOUNDARYTYPESPOTTS,
                  f"Invalid boundary specification. Valid boundaries are {BOUNDARYTYPESPOTTS}")


class PottsCore(_PyCoreSteerableInterface, _PyCoreXMLInterface):
    name = "potts"
    registered_name = "Potts"
    check_dict = {
        "dim_x": (lambda x: x < 1, "Dimension must be positive"),
        "dim_y": (lambda x: x < 1, "Dimension must be positive"),
        "dim_z": (lambda x: x < 1, "Dimension must be positive"),
        "steps": (lambda x: x < 0, "Steps must be non-negative"),
        "anneal": (lambda x: x < 0, "Anneal steps must be non-negative"),
        "fluctuation_amplitude_function": (lambda x: x not in FLUCAMPFCNS,
                                           f"Invalid function. Valid functions are {FLUCAMPFCNS}"),
        "boundary_x": _BOUNDARY_RULE,
        "boundary_y": _BOUNDARY_RULE,
        "boundary_z": _BOUNDARY_RULE,
        "neighbor_order": (lambda x: x < 1, "Neighbor order must be positive"),
        "random_seed": (lambda x: x is not None and x < 0, "Invalid random seed. Must be non-negative"),
        "lattice_type": (lambda x: x not in LATTICETYPES, f"Invalid lattice type. Valid types are {LATTICETYPES}"),
    }

    def __init__(self, dim_x: int = 1, dim_y: int = 1, dim_z: int = 1, steps: int = 0, anneal: int = 0,
                 fluctuation_amplitude: float = 10.0, fluctuation_amplitude_function: str = FLUCAMPFCNMIN,
                 boundary_x: str = POTTSBOUNDARYNOFLUX, boundary_y: str = POTTSBOUNDARYNOFLUX,
                 boundary_z: str = POTTSBOUNDARYNOFLUX, neighbor_order: int = 1, random_seed: int = None,
                 lattice_type: str = LATTICETYPECAR, offset: float = 0):
        super().__init__()
        self.check_inputs(dim_x=dim_x, dim_y=dim_y, dim_z=dim_z, steps=steps, anneal=anneal,
                          fluctuation_amplitude_function=fluctuation_amplitude_function,
                          boundary_x=boundary_x, boundary_y=boundary_y, boundary_z=boundary_z,
                          neighbor_order=neighbor_order, random_seed=random_seed, lattice_type=lattice_type)
        self.spec_dict = {"dim_x": dim_x, "dim_y": dim_y, "dim_z": dim_z, "steps": steps, "anneal": anneal,
                          "fluctuation_amplitude": fluctuation_amplitude,
                          "fluctuation_amplitude_function": fluctuation_amplitude_function,
                          "boundary_x": boundary_x, "boundary_y": boundary_y, "boundary_z": boundary_z,
                          "neighbor_order": neighbor_order,
                          "debug_output_frequency": 0,      # legacy; Metadata is the standard place
                          "random_seed": random_seed, "lattice_type": lattice_type, "offset": offset,
                          "energy_function_calculator": None}

    dim_x = SpecProperty("dim_x")
    dim_y = SpecProperty("dim_y")
    dim_z = SpecProperty("dim_z")
    steps = SpecProperty("steps")
    anneal = SpecProperty("anneal")
    fluctuation_amplitude_function = SpecProperty("fluctuation_amplitude_function")
    boundary_x = SpecProperty("boundary_x")
    boundary_y = SpecProperty("boundary_y")
    boundary_z = SpecProperty("boundary_z")
    neighbor_order = SpecProperty("neighbor_order")
    random_seed = SpecProperty("random_seed")
    lattice_type = SpecProperty("lattice_type")
    offset = SpecProperty("offset")
    # note: as in CompuCell3D there is no ``fluctuation_amplitude`` property: use
    # fluctuation_amplitude_const / fluctuation_amplitude_type (setting the attribute does nothing)

    def generate_header(self):
        return ElementCC3D("Potts")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.ElementCC3D("Dimensions", {"x": str(self.dim_x), "y": str(self.dim_y), "z": str(self.dim_z)})
        el.ElementCC3D("Steps", {}, str(self.steps))
        if self.anneal > 0:
            el.ElementCC3D("Anneal", {}, str(self.anneal))
        fa = self.spec_dict["fluctuation_amplitude"]
        if isinstance(fa, dict):
            fa_el = el.ElementCC3D("FluctuationAmplitude")
            for t, v in fa.items():
                fa_el.ElementCC3D("FluctuationAmplitudeParameters", {"CellType": t, "FluctuationAmplitude": str(v)})
        else:
            el.ElementCC3D("Temperature", {}, str(fa))
        if self.fluctuation_amplitude_function != FLUCAMPFCNMIN:
            el.ElementCC3D("FluctuationAmplitudeFunctionName", {}, self.fluctuation_amplitude_function)
        for c in "xyz":
            b = getattr(self, f"boundary_{c}")
            if b != POTTSBOUNDARYNOFLUX:
                el.ElementCC3D(f"Boundary_{c}", {}, b)
        if self.neighbor_order > 1:
            el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        if self.spec_dict["debug_output_frequency"] > 0:
            el.ElementCC3D("DebugOutputFrequency", {}, str(self.spec_dict["debug_output_frequency"]))
        if self.random_seed is not None:
            el.ElementCC3D("RandomSeed", {}, str(self.random_seed))
        if self.lattice_type != LATTICETYPECAR:
            el.ElementCC3D("LatticeType", {}, self.lattice_type)
        if self.offset != 0:
            el.ElementCC3D("Offset", {}, str(self.offset))
        efc = self.spec_dict["energy_function_calculator"]
        if isinstance(efc, dict) and efc.get("type") == "Statistics":
            e = el.ElementCC3D("EnergyFunctionCalculator", {"Type": "Statistics"})
            out = efc["output_file_name"]
            e.ElementCC3D("OutputFileName", {"Frequency": str(out["frequency"])}, str(out["file_name"]))
            flips = efc["output_core_file_name_spin_flips"]
            if flips is not None:
                attrs = {"Frequency": str(flips["frequency"])}
                for key, attr in (("gather_results", "GatherResults"), ("output_accepted", "OutputAccepted"),
                                  ("output_rejected", "OutputRejected"), ("output_total", "OutputTotal")):
                    if flips[key]:
                        attrs[attr] = ""
                e.ElementCC3D("OutputCoreFileNameSpinFlips", attrs)
        return el

    @property
    def depends_on(self) -> list:
        return [CellTypePlugin]

    def _type_names(self):
        fa = self.spec_dict["fluctuation_amplitude"]
        return list(fa) if isinstance(fa, dict) else []

    def fluctuation_amplitude_const(self, _fa: float) -> None:
        """One fluctuation amplitude (Temperature) for every cell type."""
        self.spec_dict["fluctuation_amplitude"] = float(_fa)

    def fluctuation_amplitude_type(self, _type: str, _fa: float) -> None:
        """A fluctuation amplitude for one cell type (replaces a global one)."""
        if not isinstance(self.spec_dict["fluctuation_amplitude"], dict):
            self.spec_dict["fluctuation_amplitude"] = {}
        self.spec_dict["fluctuation_amplitude"][_type] = float(_fa)

    def energy_function_calculator_stat(self, output_filename: str, frequency: int, flip_frequency: int = None,
                                        gather_results: bool = False, output_accepted: bool = False,
                                        output_rejected: bool = False, output_total: bool = False) -> None:
        if frequency < 1:
            raise ValueError("Invalid frequency. Must be positive")
        if flip_frequency is not None and flip_frequency < 1:
            raise ValueError("Invalid flip frequency. Must be positive if specified")
        flips = None
        if flip_frequency is not None:
            flips = {"frequency": flip_frequency, "gather_results": gather_results,
                     "output_accepted": output_accepted, "output_rejected": output_rejected,
                     "output_total": output_total}
        self.spec_dict["energy_function_calculator"] = {
            "type": "Statistics", "output_file_name": {"frequency": frequency, "file_name": output_filename},
            "output_core_file_name_spin_flips": flips}

    @property
    def core(self):
        return self.get_potts()

    @staticmethod
    def get_potts():
        from . import compucellsetup
        sim = compucellsetup.persistent_globals.simulator
        if sim is None:
            raise SpecValueError("Potts unavailable")
        return sim.getPotts()


# ============================================================================ CellType
class CellTypePlugin(_PyCorePluginSpecs):
    """Cell types; ids are assigned in order (Medium is 0) unless given."""

    name = "cell_type"
    registered_name = "CellType"

    def __init__(self, *_cell_types):
        super().__init__()
        self.spec_dict = {"cell_types": [("Medium", 0, False)]}
        for ct in _cell_types:
            self.cell_type_append(ct)

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for type_name, type_id, frozen in self.spec_dict["cell_types"]:
            attrs = {"TypeName": type_name, "TypeId": str(type_id)}
            if frozen:
                attrs["Freeze"] = ""
            self._el.ElementCC3D("CellType", attrs)
        return self._el

    @property
    def depends_on(self) -> list:
        return [PottsCore, CellTypePlugin]

    @property
    def cell_types(self) -> list:
        return [x[0] for x in self.spec_dict["cell_types"]]

    @property
    def cell_type_ids(self) -> list:
        return [x[1] for x in self.spec_dict["cell_types"]]

    def is_frozen(self, _name: str) -> Optional[bool]:
        for n, _, frozen in self.spec_dict["cell_types"]:
            if n == _name:
                return frozen
        return None

    def cell_type_append(self, _name: str, type_id: int = None, frozen: bool = False) -> None:
        if not isinstance(_name, str):
            raise SpecValueError(f"CellTypePlugin: cell type names are strings, got {type(_name).__name__} "
                                 f"{_name!r}", names=["_name"])
        if _name in self.cell_types:
            if _name == "Medium":
                if type_id is not None and type_id != 0:
                    raise SpecValueError("Medium always had id 0")
                return
            raise SpecValueError(f"Type name {_name} already specified")
        if type_id is not None:
            if type_id in self.cell_type_ids:
                raise SpecValueError(f"Type id {type_id} already specified")
        else:
            type_id = max(self.cell_type_ids) + 1
        self.spec_dict["cell_types"].append((_name, type_id, frozen))

    def cell_type_remove(self, _name: str) -> None:
        if _name == "Medium":
            raise SpecValueError("Cannot remove the medium")
        self.spec_dict["cell_types"] = [x for x in self.spec_dict["cell_types"] if x[0] != _name]

    def _replace(self, i, **kw):
        n, tid, frozen = self.spec_dict["cell_types"][i]
        self.spec_dict["cell_types"][i] = (kw.get("name", n), kw.get("type_id", tid), kw.get("frozen", frozen))

    def cell_type_rename(self, old_name: str, new_name: str) -> None:
        if old_name not in self.cell_types:
            raise SpecValueError(f"Type name {old_name} not specified")
        if new_name in self.cell_types:
            raise SpecValueError(f"Type name {new_name} already specified")
        self._replace(self.cell_types.index(old_name), name=new_name)

    def type_id_relabel(self, old_id: int, new_id: int) -> None:
        if old_id not in self.cell_type_ids:
            raise SpecValueError(f"Type id {old_id} not specified")
        if new_id in self.cell_type_ids:
            raise SpecValueError(f"Type id {new_id} already specified")
        self._replace(self.cell_type_ids.index(old_id), type_id=new_id)

    def frozen_set(self, _type_name: str, freeze: bool) -> None:
        if _type_name not in self.cell_types:
            raise SpecValueError(f"Type name {_type_name} not specified")
        self._replace(self.cell_types.index(_type_name), frozen=freeze)


# ============================================================================ Volume, Surface
class VolumeEnergyParameter(_PyCoreSpecsBase):
    check_dict = {"target_volume": (lambda x: x < 0, "Target volume must be non-negative")}

    def __init__(self, _cell_type: str, target_volume: float, lambda_volume: float):
        super().__init__()
        self.check_inputs(target_volume=target_volume)
        self.spec_dict = {"cell_type": _cell_type, "target_volume": target_volume, "lambda_volume": lambda_volume}

    cell_type = SpecProperty("cell_type")
    target_volume = SpecProperty("target_volume")
    lambda_volume = SpecProperty("lambda_volume")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("VolumeEnergyParameters", {"CellType": self.cell_type,
                                                          "TargetVolume": str(self.target_volume),
                                                          "LambdaVolume": str(self.lambda_volume)})
        return self._el

    def _type_names(self):
        return [self.cell_type]


class VolumePlugin(_ByType):
    """Volume by cell type: ``spec[type].target_volume``.  (Not steerable, as in CompuCell3D.)"""

    name = "volume"
    registered_name = "Volume"

    def __init__(self, *_params):
        super().__init__()
        _need(VolumeEnergyParameter, _params, "parameters", "VolumePlugin")
        self.spec_dict = {"params": {p.cell_type: p for p in _params}}

    def param_new(self, _cell_type: str, target_volume: float, lambda_volume: float) -> VolumeEnergyParameter:
        p = VolumeEnergyParameter(_cell_type, target_volume=target_volume, lambda_volume=lambda_volume)
        self.param_append(p)
        return p


class SurfaceEnergyParameter(_PyCoreSpecsBase):
    check_dict = {"target_surface": (lambda x: x < 0, "Target surface must be non-negative")}

    def __init__(self, _cell_type: str, target_surface: float, lambda_surface: float):
        super().__init__()
        self.check_inputs(target_surface=target_surface)
        self.spec_dict = {"cell_type": _cell_type, "target_surface": target_surface,
                          "lambda_surface": lambda_surface}

    cell_type = SpecProperty("cell_type")
    target_surface = SpecProperty("target_surface")
    lambda_surface = SpecProperty("lambda_surface")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("SurfaceEnergyParameters", {"CellType": self.cell_type,
                                                           "TargetSurface": str(self.target_surface),
                                                           "LambdaSurface": str(self.lambda_surface)})
        return self._el

    def _type_names(self):
        return [self.cell_type]


class SurfacePlugin(_ByType, _PyCoreSteerableInterface):
    name = "surface"
    registered_name = "Surface"
    check_dict = {"neighbor_order": (lambda x: x is not None and x < 1, "Neighbor order must be positive"),
                  "scale_surface": (lambda x: x is not None and x < 0, "Surface scaling must be non-negative")}

    def __init__(self, neighbor_order: int = None, scale_surface: float = None, *_params):
        super().__init__()
        errs = _Errors()
        with errs:
            _need(SurfaceEnergyParameter, _params, "parameters", "SurfacePlugin")
        with errs:
            self.check_inputs(neighbor_order=neighbor_order, scale_surface=scale_surface)
        errs.raise_if_any()
        self.spec_dict = {"params": {p.cell_type: p for p in _params}, "neighbor_order": neighbor_order,
                          "scale_surface": scale_surface}

    neighbor_order = SpecProperty("neighbor_order")
    scale_surface = SpecProperty("scale_surface")

    @property
    def xml(self) -> ElementCC3D:
        el = super().xml
        if self.neighbor_order is not None:
            el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        if self.scale_surface is not None:
            el.ElementCC3D("ScaleSurface", {}, str(self.scale_surface))
        return el

    def param_new(self, cell_type: str, target_surface: float, lambda_surface: float) -> SurfaceEnergyParameter:
        p = SurfaceEnergyParameter(cell_type, target_surface=target_surface, lambda_surface=lambda_surface)
        self.param_append(p)
        return p


# ============================================================================ trackers
class NeighborTrackerPlugin(_EmptyPlugin):
    name = "neighbor_tracker"
    registered_name = "NeighborTracker"


class CenterOfMassPlugin(_EmptyPlugin):
    name = "center_of_mass"
    registered_name = "CenterOfMass"


class MomentOfInertiaPlugin(_EmptyPlugin):
    name = "moment_of_inertia"
    registered_name = "MomentOfInertia"


class ConnectivityPlugin(_EmptyPlugin):
    name = "connectivity"
    registered_name = "Connectivity"


class PixelTrackerPlugin(_PyCorePluginSpecs):
    name = "pixel_tracker"
    registered_name = "PixelTracker"

    def __init__(self, track_medium: bool = False):
        super().__init__()
        self.spec_dict = {"track_medium": track_medium}

    track_medium = SpecProperty("track_medium")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        if self.track_medium:
            self._el.ElementCC3D("TrackMedium")
        return self._el


class BoundaryPixelTrackerPlugin(_PyCorePluginSpecs):
    name = "boundary_pixel_tracker"
    registered_name = "BoundaryPixelTracker"
    check_dict = {"neighbor_order": (lambda x: x < 1, "Neighbor order must be positive")}

    def __init__(self, neighbor_order: int = 1):
        super().__init__()
        self.spec_dict = {"neighbor_order": neighbor_order}     # checked when set later, as in CompuCell3D

    neighbor_order = SpecProperty("neighbor_order")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        if self.neighbor_order > 1:
            self._el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        return self._el


class SurfaceTrackerPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """One of NeighborOrder, MaxNeighborOrder, MaxNeighborDistance (setting one clears the others)."""

    name = "surface_tracker"
    registered_name = "SurfaceTracker"
    _CHOICES = ("neighbor_order", "max_neighbor_order", "max_neighbor_distance")

    def __init__(self, neighbor_order: int = None, max_neighbor_order: int = None,
                 max_neighbor_distance: float = None):
        super().__init__()
        self.spec_dict = dict.fromkeys(self._CHOICES)
        self.max_neighbor_distance = max_neighbor_distance
        self.max_neighbor_order = max_neighbor_order
        self.neighbor_order = neighbor_order

    def _set(self, key, value, conv):
        if value is not None:
            value = conv(value)
            if value <= 0:
                raise ValueError("Value must be positive")
            for k in self._CHOICES:
                self.spec_dict[k] = None
        self.spec_dict[key] = value

    neighbor_order = property(lambda s: s.spec_dict["neighbor_order"],
                              lambda s, v: s._set("neighbor_order", v, int))
    max_neighbor_order = property(lambda s: s.spec_dict["max_neighbor_order"],
                                  lambda s, v: s._set("max_neighbor_order", v, int))
    max_neighbor_distance = property(lambda s: s.spec_dict["max_neighbor_distance"],
                                     lambda s, v: s._set("max_neighbor_distance", v, float))

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for key, tag in zip(self._CHOICES, ("NeighborOrder", "MaxNeighborOrder", "MaxNeighborDistance")):
            if self.spec_dict[key] is not None:
                self._el.ElementCC3D(tag, {}, str(self.spec_dict[key]))
                break
        return self._el


# ============================================================================ Contact family
class ContactEnergyParameter(_PyCoreSpecsBase):
    def __init__(self, type_1: str, type_2: str, energy: float):
        super().__init__()
        self.spec_dict = {"type_1": type_1, "type_2": type_2, "energy": energy}

    type_1 = SpecProperty("type_1")
    type_2 = SpecProperty("type_2")
    energy = SpecProperty("energy")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("Energy", {"Type1": self.type_1, "Type2": self.type_2}, str(self.energy))
        return self._el

    def _type_names(self):
        return [self.type_1, self.type_2]


class ContactPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """Contact energies: ``spec[type_1][type_2].energy`` (keyed as first given)."""

    name = "contact"
    registered_name = "Contact"
    check_dict = {"neighbor_order": (lambda x: x is not None and x < 1, "Neighbor order must be positive"),
                  "depth": (lambda x: x is not None and x < 1, "Depth must be positive")}

    def __init__(self, neighbor_order: Optional[int] = 1, depth: Optional[float] = None,
                 weight_energy_by_distance: bool = False, *_params):
        super().__init__()
        errs = _Errors()
        with errs:
            _need(ContactEnergyParameter, _params, "parameters", type(self).__name__)
        with errs:
            self.check_inputs(neighbor_order=neighbor_order, depth=depth)
        errs.raise_if_any()
        self.spec_dict = {"energies": {}, "neighbor_order": neighbor_order, "depth": depth,
                          "weight_energy_by_distance": weight_energy_by_distance}
        for p in _params:
            self.param_append(p)

    neighbor_order = SpecProperty("neighbor_order")
    depth = SpecProperty("depth")
    weight_energy_by_distance = SpecProperty("weight_energy_by_distance")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        for row in self.spec_dict["energies"].values():
            for p in row.values():
                el.add_child(p.xml)
        if self.weight_energy_by_distance:
            el.ElementCC3D("WeightEnergyByDistance")
        if self.depth is not None:
            el.ElementCC3D("Depth", {}, str(self.depth))
        elif self.neighbor_order is not None:
            el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        return el

    def __getitem__(self, item: str) -> dict:
        return self.spec_dict["energies"][item]

    def types_specified(self, _type_name: str) -> list:
        """The types that have an energy with ``_type_name``."""
        out = []
        for t1, row in self.spec_dict["energies"].items():
            for t2 in row:
                if t1 == _type_name:
                    out.append(t2)
                elif t2 == _type_name:
                    out.append(t1)
        return out

    def param_append(self, _p: ContactEnergyParameter) -> None:
        if _p.type_2 in self.types_specified(_p.type_1):
            raise SpecValueError(f"Contact parameter already specified for ({_p.type_1}, {_p.type_2})")
        self.spec_dict["energies"].setdefault(_p.type_1, {})[_p.type_2] = _p

    def param_remove(self, type_1: str, type_2: str) -> None:
        if type_2 not in self.types_specified(type_1):
            raise SpecValueError(f"Contact parameter not specified for ({type_1}, {type_2})")
        e = self.spec_dict["energies"]
        if type_1 in e and type_2 in e[type_1]:
            e[type_1].pop(type_2)
        else:
            e[type_2].pop(type_1)

    def param_new(self, type_1: str, type_2: str, energy: float) -> ContactEnergyParameter:
        p = ContactEnergyParameter(type_1=type_1, type_2=type_2, energy=energy)
        self.param_append(p)
        return p

    def _type_names(self):
        return [t for t1, row in self.spec_dict["energies"].items() for t in [t1, *row]]

    def _parts(self):
        return [p for row in self.spec_dict["energies"].values() for p in row.values()]


class ContactLocalFlexPlugin(ContactPlugin):
    name = "contact_local_flex"
    registered_name = "ContactLocalFlex"


class ContactInternalPlugin(ContactLocalFlexPlugin):
    """Contact between the compartments of one cell (cluster)."""

    name = "contact_internal"
    registered_name = "ContactInternal"


# ============================================================================ AdhesionFlex
class AdhesionFlexBindingFormula(_PyCoreSpecsBase):
    """``formula[m1][m2] = value``: the binding parameters of one formula."""

    def __init__(self, formula_name: str, formula: str):
        super().__init__()
        self.spec_dict = {"formula_name": formula_name, "formula": formula, "interactions": {}}

    formula_name = SpecProperty("formula_name")
    formula = SpecProperty("formula")

    def generate_header(self):
        return ElementCC3D("BindingFormula", {"Name": self.formula_name})

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.ElementCC3D("Formula", {}, self.formula)
        mat = el.ElementCC3D("Variables").ElementCC3D("AdhesionInteractionMatrix")
        for m1, row in self.spec_dict["interactions"].items():
            for m2, v in row.items():
                mat.ElementCC3D("BindingParameter", {"Molecule1": m1, "Molecule2": m2}, str(v))
        return el

    def __getitem__(self, item: str) -> dict:
        return self.spec_dict["interactions"].setdefault(item, {})

    def param_set(self, _mol1: str, _mol2: str, _val: float) -> None:
        self.spec_dict["interactions"].setdefault(_mol1, {})[_mol2] = _val

    def param_remove(self, _mol1: str, _mol2: str) -> None:
        inter = self.spec_dict["interactions"]
        if _mol1 not in inter or _mol2 not in inter[_mol1]:
            raise SpecValueError(f"Parameter not defined for types ({_mol1}, {_mol2})")
        inter[_mol1].pop(_mol2)


class AdhesionFlexMoleculeDensity(_PyCoreSpecsBase):
    check_dict = {"density": (lambda x: x < 0.0, "Molecule density must be non-negative")}

    def __init__(self, molecule: str, cell_type: str, density: float):
        super().__init__()
        self.spec_dict = {"molecule": molecule, "cell_type": cell_type, "density": density}

    molecule = SpecProperty("molecule")
    cell_type = SpecProperty("cell_type")
    density = SpecProperty("density")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("AdhesionMoleculeDensity", {"Molecule": self.molecule, "CellType": self.cell_type,
                                                           "Density": str(self.density)})
        return self._el

    def _type_names(self):
        return [self.cell_type]


class _AdhesionFlexMoleculeDensityAccessor:
    """``spec.density.cell_type[type][molecule]`` and ``spec.density.molecule[molecule][type]``."""

    def __init__(self, _plugin_spec):
        self._plugin_spec = _plugin_spec
        by_type: dict = {}
        for row in _plugin_spec.spec_dict["densities"].values():
            for d in row.values():
                by_type.setdefault(d.cell_type, {})[d.molecule] = d
        self.spec_dict = {"densities": by_type}

    @property
    def cell_type(self):
        return _PyCoreParamAccessor(self, "densities")

    @property
    def molecule(self):
        return _PyCoreParamAccessor(self._plugin_spec, "densities")


class AdhesionFlexPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    name = "adhesion_flex"
    registered_name = "AdhesionFlex"
    check_dict = {"neighbor_order": (lambda x: x < 1, "Neighbor order must be positive")}

    def __init__(self, neighbor_order: int = 1):
        super().__init__()
        self.check_inputs(neighbor_order=neighbor_order)
        self.spec_dict = {"neighbor_order": neighbor_order, "molecules": [], "densities": {},
                          "binding_formulas": {}}

    neighbor_order = SpecProperty("neighbor_order")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        for m in self.molecules:
            el.ElementCC3D("AdhesionMolecule", {"Molecule": m})
        for row in self.spec_dict["densities"].values():
            for d in row.values():
                el.add_child(d.xml)
        for f in self.spec_dict["binding_formulas"].values():
            el.add_child(f.xml)
        el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        return el

    @property
    def molecules(self) -> list:
        return list(self.spec_dict["molecules"])

    @property
    def formulas(self) -> list:
        return list(self.spec_dict["binding_formulas"])

    @property
    def formula(self):
        return _PyCoreParamAccessor(self, "binding_formulas")

    @property
    def density(self):
        return _AdhesionFlexMoleculeDensityAccessor(self)

    def molecule_append(self, _name: str) -> None:
        if _name in self.molecules:
            raise SpecValueError(f"Molecule with name {_name} already specified")
        self.spec_dict["molecules"].append(_name)

    def molecule_remove(self, _name: str) -> None:
        """Remove a molecule with its densities and binding parameters."""
        if _name not in self.molecules:
            raise SpecValueError(f"Molecule with name {_name} not specified")
        self.spec_dict["densities"].pop(_name, None)
        for f in self.spec_dict["binding_formulas"].values():
            inter = f.spec_dict["interactions"]
            inter.pop(_name, None)
            for row in inter.values():
                row.pop(_name, None)
        self.spec_dict["molecules"].remove(_name)

    def density_append(self, _dens: AdhesionFlexMoleculeDensity) -> None:
        if _dens.molecule not in self.molecules:
            self.molecule_append(_dens.molecule)
        self.spec_dict["densities"].setdefault(_dens.molecule, {})[_dens.cell_type] = _dens

    def density_remove(self, molecule: str, cell_type: str) -> None:
        if molecule not in self.molecules:
            raise SpecValueError(f"Molecule {molecule} not specified")
        if cell_type not in self.spec_dict["densities"].get(molecule, {}):
            raise SpecValueError(f"Molecule {molecule} density not specified for cell type {cell_type}")
        self.spec_dict["densities"][molecule].pop(cell_type)

    def density_new(self, molecule: str, cell_type: str, density: float) -> AdhesionFlexMoleculeDensity:
        p = AdhesionFlexMoleculeDensity(molecule=molecule, cell_type=cell_type, density=density)
        self.density_append(p)
        return p

    def formula_append(self, _formula: AdhesionFlexBindingFormula) -> None:
        if _formula.formula_name in self.formulas:
            raise SpecValueError(f"Formula with name {_formula.formula_name} already specified")
        self.spec_dict["binding_formulas"][_formula.formula_name] = _formula

    def formula_remove(self, _formula_name: str) -> None:
        if _formula_name not in self.formulas:
            raise SpecValueError(f"Formula with name {_formula_name} not specified")
        self.spec_dict["binding_formulas"].pop(_formula_name)

    def formula_new(self, formula_name: str = "Binary",
                    formula: str = "min(Molecule1,Molecule2)") -> AdhesionFlexBindingFormula:
        p = AdhesionFlexBindingFormula(formula_name=formula_name, formula=formula)
        self.formula_append(p)
        return p

    def _type_names(self):
        return [t for row in self.spec_dict["densities"].values() for t in row]

    def _parts(self):
        return [d for row in self.spec_dict["densities"].values() for d in row.values()]


# ============================================================================ LengthConstraint, connectivity
class LengthEnergyParameters(_PyCoreSpecsBase):
    def __init__(self, _cell_type: str, target_length: float, lambda_length: float,
                 minor_target_length: float = None):
        super().__init__()
        self.spec_dict = {"cell_type": _cell_type, "target_length": target_length, "lambda_length": lambda_length,
                          "minor_target_length": minor_target_length}

    cell_type = SpecProperty("cell_type")
    target_length = SpecProperty("target_length")
    lambda_length = SpecProperty("lambda_length")
    minor_target_length = SpecProperty("minor_target_length")

    @property
    def xml(self) -> ElementCC3D:
        attrs = {"CellType": self.cell_type, "TargetLength": str(self.target_length),
                 "LambdaLength": str(self.lambda_length)}
        if self.minor_target_length is not None:
            attrs["MinorTargetLength"] = str(self.minor_target_length)
        self._el = ElementCC3D("LengthEnergyParameters", attrs)
        return self._el

    def _type_names(self):
        return [self.cell_type]


class LengthConstraintPlugin(_ByType, _PyCoreSteerableInterface):
    name = "length_constraint"
    registered_name = "LengthConstraint"
    _key = "param_specs"

    def __init__(self):
        super().__init__()
        self.spec_dict = {"param_specs": {}}

    def params_append(self, param_spec: LengthEnergyParameters) -> None:
        if param_spec.cell_type in self.cell_types:
            raise SpecValueError(f"Type name {param_spec.cell_type} already specified")
        self.spec_dict["param_specs"][param_spec.cell_type] = param_spec

    def params_remove(self, _cell_type: str) -> None:
        if _cell_type not in self.cell_types:
            raise SpecValueError(f"Type name {_cell_type} not specified")
        self.spec_dict["param_specs"].pop(_cell_type)

    def params_new(self, _cell_type: str, target_length: float, lambda_length: float,
                   minor_target_length: float = None) -> LengthEnergyParameters:
        p = LengthEnergyParameters(_cell_type, target_length=target_length, lambda_length=lambda_length,
                                   minor_target_length=minor_target_length)
        self.params_append(p)
        return p


class ConnectivityGlobalPlugin(_PyCorePluginSpecs):
    """``ConnectivityGlobalPlugin(fast=False, *cell_types)``: CompuCell3D's signature, so
    ``ConnectivityGlobalPlugin("A", "B")`` means fast="A" (truthy) and types ["B"]."""

    name = "connectivity_global"
    registered_name = "ConnectivityGlobal"

    def __init__(self, fast: bool = False, *_cell_types):
        super().__init__()
        errs = _Errors()
        for ct in _cell_types:
            with errs:
                if not isinstance(ct, str):
                    raise SpecValueError(f"ConnectivityGlobalPlugin: only cell type names as strings can be "
                                         f"passed, got {type(ct).__name__} {ct!r}", names=["_cell_types"])
        errs.raise_if_any()
        self.spec_dict = {"fast": fast, "cell_types": []}
        for ct in _cell_types:
            self.cell_type_append(ct)

    fast = SpecProperty("fast")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        if self.fast:
            self._el.ElementCC3D("FastAlgorithm")
        for ct in self.cell_types:
            self._el.ElementCC3D("ConnectivityOn", {"Type": ct})
        return self._el

    @property
    def cell_types(self) -> list:
        return list(self.spec_dict["cell_types"])

    def cell_type_append(self, _name: str) -> None:
        if _name in self.cell_types:
            raise SpecValueError(f"Type name {_name} already specified")
        self.spec_dict["cell_types"].append(_name)

    def cell_type_remove(self, _name: str) -> None:
        if _name not in self.cell_types:
            raise SpecValueError(f"Type name {_name} not specified")
        self.spec_dict["cell_types"].remove(_name)

    def _type_names(self):
        return self.cell_types


# ============================================================================ ExternalPotential
class ExternalPotentialParameter(_PyCoreSpecsBase):
    def __init__(self, _cell_type: str, x: float = 0.0, y: float = 0.0, z: float = 0.0):
        super().__init__()
        self.spec_dict = {"cell_type": _cell_type, "x": x, "y": y, "z": z}

    cell_type = SpecProperty("cell_type")
    x = SpecProperty("x")
    y = SpecProperty("y")
    z = SpecProperty("z")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("ExternalPotentialParameters",
                               {"CellType": self.cell_type, "x": self.x, "y": self.y, "z": self.z})
        return self._el

    def _type_names(self):
        return [self.cell_type]


class ExternalPotentialPlugin(_ByType, _PyCoreSteerableInterface):
    """Global ``<Lambda x y z>`` (written when any component is given; the others are 0.0),
    ``com_based`` (Algorithm CenterOfMassBased) and per-type parameters (``spec.cell_type[type]``)."""

    name = "external_potential"
    registered_name = "ExternalPotential"
    _key = "param_specs"

    def __init__(self, lambda_x: float = None, lambda_y: float = None, lambda_z: float = None,
                 com_based: bool = False):
        super().__init__()
        self.spec_dict = {"lambda_x": lambda_x, "lambda_y": lambda_y, "lambda_z": lambda_z,
                          "com_based": com_based, "param_specs": {}}

    com_based = SpecProperty("com_based")
    lambda_x = SpecProperty("lambda_x")
    lambda_y = SpecProperty("lambda_y")
    lambda_z = SpecProperty("lambda_z")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        lam = (self.lambda_x, self.lambda_y, self.lambda_z)
        if any(v is not None for v in lam):
            el.ElementCC3D("Lambda", {c: str(0.0 if v is None else v) for c, v in zip("xyz", lam)})
        if self.com_based:
            el.ElementCC3D("Algorithm", {}, "CenterOfMassBased")
        for p in self.spec_dict["param_specs"].values():
            el.add_child(p.xml)
        return el

    @property
    def cell_type(self):
        return _PyCoreParamAccessor(self, "param_specs")

    def __getitem__(self, item):            # CompuCell3D has no item access here
        raise TypeError("ExternalPotentialPlugin: use spec.cell_type[name]")

    def param_append(self, param_spec: ExternalPotentialParameter = None) -> None:
        if param_spec.cell_type in self.cell_types:
            raise SpecValueError(f"Type name {param_spec.cell_type} already specified")
        self.spec_dict["param_specs"][param_spec.cell_type] = param_spec

    def param_remove(self, _cell_type: str) -> None:
        if _cell_type not in self.cell_types:
            raise SpecValueError(f"Type name {_cell_type} not specified")
        self.spec_dict["param_specs"].pop(_cell_type)

    def param_new(self, _cell_type: str = None, x: float = 0.0, y: float = 0.0,
                  z: float = 0.0) -> ExternalPotentialParameter:
        p = ExternalPotentialParameter(_cell_type, x=x, y=y, z=z)
        self.param_append(p)
        return p


# ============================================================================ FocalPointPlasticity
class LinkConstituentLaw(_PyCoreSpecsBase):
    """``law.variable["LambdaExtra"] = 1.0``; ``law.formula`` uses Lambda, Length, TargetLength."""

    def __init__(self, formula: str):
        super().__init__()
        self.spec_dict = {"formula": formula, "variables": {}}

    formula = SpecProperty("formula")

    @property
    def xml(self) -> ElementCC3D:
        el = ElementCC3D("LinkConstituentLaw")
        el.ElementCC3D("Formula", {}, self.formula)
        for n, v in self.spec_dict["variables"].items():
            el.ElementCC3D("Variable", {"Name": n, "Value": str(v)})
        self._el = el
        return el

    @property
    def variable(self):
        return _PyCoreParamAccessor(self, "variables")


class FocalPointPlasticityParameters(_PyCoreSpecsBase):
    check_dict = {
        "target_distance": (lambda x: x < 0, "Target distance must be non-negative"),
        "max_distance": (lambda x: x < 0, "Maximum distance must be non-negative"),
        "max_junctions": (lambda x: x < 1, "Maximum number of junctions must be positive"),
        "neighbor_order": (lambda x: x < 1, "Neighbor order must be positive"),
    }

    def __init__(self, _type1: str, _type2: str, lambda_fpp: float, activation_energy: float,
                 target_distance: float, max_distance: float, max_junctions: int = 1, neighbor_order: int = 1,
                 internal: bool = False, law: LinkConstituentLaw = None):
        super().__init__()
        self.check_inputs(target_distance=target_distance, max_distance=max_distance,
                          max_junctions=max_junctions, neighbor_order=neighbor_order)
        self.spec_dict = {"type1": _type1, "type2": _type2, "lambda_fpp": lambda_fpp,
                          "activation_energy": activation_energy, "target_distance": target_distance,
                          "max_distance": max_distance, "max_junctions": max_junctions,
                          "neighbor_order": neighbor_order, "internal": internal, "law": law}

    type1 = SpecProperty("type1")
    type2 = SpecProperty("type2")
    lambda_fpp = SpecProperty("lambda_fpp")
    activation_energy = SpecProperty("activation_energy")
    target_distance = SpecProperty("target_distance")
    max_distance = SpecProperty("max_distance")
    max_junctions = SpecProperty("max_junctions")
    neighbor_order = SpecProperty("neighbor_order")
    internal = SpecProperty("internal")
    law = SpecProperty("law")

    @property
    def xml(self) -> ElementCC3D:
        el = ElementCC3D("InternalParameters" if self.internal else "Parameters",
                         {"Type1": self.type1, "Type2": self.type2})
        el.ElementCC3D("Lambda", {}, str(self.lambda_fpp))
        el.ElementCC3D("ActivationEnergy", {}, str(self.activation_energy))
        el.ElementCC3D("TargetDistance", {}, str(self.target_distance))
        el.ElementCC3D("MaxDistance", {}, str(self.max_distance))
        el.ElementCC3D("MaxNumberOfJunctions", {"NeighborOrder": str(self.neighbor_order)}, str(self.max_junctions))
        if self.law is not None:
            el.add_child(self.law.xml)
        self._el = el
        return el

    def _type_names(self):
        return [self.type1, self.type2]


class FocalPointPlasticityPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """Links by type pair: ``spec.link[type1][type2]``."""

    name = "focal_point_plasticity"
    registered_name = "FocalPointPlasticity"
    check_dict = {"neighbor_order": (lambda x: x < 1, "Neighbor order must be positive")}

    def __init__(self, neighbor_order: int = 1, *_params):
        super().__init__()
        _need(FocalPointPlasticityParameters, _params, "parameters", "FocalPointPlasticityPlugin")
        self.spec_dict = {"neighbor_order": neighbor_order, "param_specs": {}}
        for p in _params:
            self.params_append(p)

    neighbor_order = SpecProperty("neighbor_order")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.ElementCC3D("NeighborOrder", {}, str(self.neighbor_order))
        for p in self._parts():
            el.add_child(p.xml)
        return el

    @property
    def links(self):
        for p in self._parts():
            yield p.type1, p.type2

    @property
    def link(self):
        return _PyCoreParamAccessor(self, "param_specs")

    def params_append(self, _ps: FocalPointPlasticityParameters) -> None:
        ps = self.spec_dict["param_specs"]
        if _ps.type2 in ps.get(_ps.type1, {}):
            raise SpecValueError(f"Parameter already specified for types ({_ps.type1}, {_ps.type2})")
        ps.setdefault(_ps.type1, {})[_ps.type2] = _ps

    def params_remove(self, type_1: str, type_2: str) -> None:
        ps = self.spec_dict["param_specs"]
        if type_2 not in ps.get(type_1, {}):
            raise SpecValueError(f"Parameter not specified for types ({type_1}, {type_2})")
        ps[type_1].pop(type_2)

    def params_new(self, _type1: str, _type2: str, lambda_fpp: float, activation_energy: float,
                   target_distance: float, max_distance: float, max_junctions: int = 1, neighbor_order: int = 1,
                   internal: bool = False, law: LinkConstituentLaw = None) -> FocalPointPlasticityParameters:
        p = FocalPointPlasticityParameters(_type1, _type2, lambda_fpp=lambda_fpp,
                                           activation_energy=activation_energy, target_distance=target_distance,
                                           max_distance=max_distance, max_junctions=max_junctions,
                                           neighbor_order=neighbor_order, internal=internal, law=law)
        self.params_append(p)
        return p

    def _parts(self):
        return [p for row in self.spec_dict["param_specs"].values() for p in row.values()]

    def _type_names(self):
        return [t for p in self._parts() for t in (p.type1, p.type2)]


# ============================================================================ Curvature
class CurvatureInternalParameters(_PyCoreSpecsBase):
    def __init__(self, _type1: str, _type2: str, _lambda_curve: float, _activation_energy: float):
        super().__init__()
        self.spec_dict = {"type1": _type1, "type2": _type2, "lambda_curve": _lambda_curve,
                          "activation_energy": _activation_energy}

    type1 = SpecProperty("type1")
    type2 = SpecProperty("type2")
    lambda_curve = SpecProperty("lambda_curve")
    activation_energy = SpecProperty("activation_energy")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = ElementCC3D("InternalParameters", {"Type1": self.type1, "Type2": self.type2})
        el.ElementCC3D("Lambda", {}, str(self.lambda_curve))
        el.ElementCC3D("ActivationEnergy", {}, str(self.activation_energy))
        return el

    def _type_names(self):
        return [self.type1, self.type2]


class CurvatureInternalTypeParameters(_PyCoreSpecsBase):
    check_dict = {"max_junctions": (lambda x: x < 1, "Maximum number of junctions must be positive"),
                  "neighbor_order": (lambda x: x < 1, "Neighbor order must be positive")}

    def __init__(self, _cell_type: str, _max_junctions: int, _neighbor_order: int):
        super().__init__()
        self.check_inputs(max_junctions=_max_junctions, neighbor_order=_neighbor_order)
        self.spec_dict = {"cell_type": _cell_type, "max_junctions": _max_junctions,
                          "neighbor_order": _neighbor_order}

    cell_type = SpecProperty("cell_type")
    max_junctions = SpecProperty("max_junctions")
    neighbor_order = SpecProperty("neighbor_order")

    @property
    def xml(self) -> ElementCC3D:
        self._el = ElementCC3D("Parameters", {"TypeName": self.cell_type, "MaxNumberOfJunctions": self.max_junctions,
                                              "NeighborOrder": self.neighbor_order})
        return self._el

    def _type_names(self):
        return [self.cell_type]


class CurvaturePlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """Curvature (not implemented by this engine: its element is reported as such)."""

    name = "curvature"
    registered_name = "Curvature"

    def __init__(self):
        super().__init__()
        self.spec_dict = {"param_specs": {}, "type_spec": {}}

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        for row in self.spec_dict["param_specs"].values():
            for p in row.values():
                el.add_child(p.xml)
        if self.spec_dict["type_spec"]:
            t_el = el.ElementCC3D("InternalTypeSpecificParameters")
            for p in self.spec_dict["type_spec"].values():
                t_el.add_child(p.xml)
        return el

    @property
    def internal_param(self):
        return _PyCoreParamAccessor(self, "param_specs")

    @property
    def type_param(self):
        return _PyCoreParamAccessor(self, "type_spec")

    @property
    def internal_params(self):
        for row in self.spec_dict["param_specs"].values():
            for p in row.values():
                yield p.type1, p.type2

    @property
    def type_params(self):
        for p in self.spec_dict["type_spec"].values():
            yield p.cell_type

    def params_internal_append(self, _ps: CurvatureInternalParameters) -> None:
        ps = self.spec_dict["param_specs"]
        if _ps.type2 in ps.get(_ps.type1, {}):
            raise SpecValueError(f"Parameter already specified for types ({_ps.type1}, {_ps.type2})")
        ps.setdefault(_ps.type1, {})[_ps.type2] = _ps

    def params_internal_remove(self, _type1: str, _type2: str) -> None:
        ps = self.spec_dict["param_specs"]
        if _type2 not in ps.get(_type1, {}):
            raise SpecValueError(f"Parameter not specified for types ({_type1}, {_type2})")
        ps[_type1].pop(_type2)

    def params_internal_new(self, _type1: str, _type2: str, _lambda_curve: float,
                            _activation_energy: float) -> CurvatureInternalParameters:
        p = CurvatureInternalParameters(_type1, _type2, _lambda_curve, _activation_energy)
        self.params_internal_append(p)
        return p

    def params_type_append(self, _ps: CurvatureInternalTypeParameters) -> None:
        if _ps.cell_type in self.spec_dict["type_spec"]:
            raise SpecValueError(f"Parameter already specified for type {_ps.cell_type}")
        self.spec_dict["type_spec"][_ps.cell_type] = _ps

    def params_type_remove(self, _cell_type: str) -> None:
        if _cell_type not in self.spec_dict["type_spec"]:
            raise SpecValueError(f"Parameter not specified for type {_cell_type}")
        self.spec_dict["type_spec"].pop(_cell_type)

    def params_type_new(self, _cell_type: str, _max_junctions: int,
                        _neighbor_order: int) -> CurvatureInternalTypeParameters:
        p = CurvatureInternalTypeParameters(_cell_type, _max_junctions, _neighbor_order)
        self.params_type_append(p)
        return p

    def _parts(self):
        return ([p for row in self.spec_dict["param_specs"].values() for p in row.values()]
                + list(self.spec_dict["type_spec"].values()))


# ============================================================================ secretion, chemotaxis
class SecretionParameters(_PyCoreSpecsBase):
    """One secretion entry: Secretion, ConstantConcentration (``constant``) or SecretionOnContact
    (``contact_type``); setting one of the last two clears the other."""

    def __init__(self, _cell_type: str, _val: float, constant: bool = False, contact_type: str = None):
        super().__init__()
        if constant and contact_type is not None:
            raise SpecValueError("SecretionOnContact and ConstantConcentration cannot both be employed",
                                 names=["constant", "contact_type"])
        self.spec_dict = {"cell_type": _cell_type, "value": _val, "constant": constant, "contact_type": contact_type}

    cell_type = SpecProperty("cell_type")
    value = SpecProperty("value")

    @property
    def contact_type(self) -> Optional[str]:
        return self.spec_dict["contact_type"]

    @contact_type.setter
    def contact_type(self, _name: Optional[str]) -> None:
        if _name is not None:
            self.spec_dict["constant"] = False
        self.spec_dict["contact_type"] = _name

    @property
    def constant(self) -> bool:
        return self.spec_dict["constant"]

    @constant.setter
    def constant(self, _val: bool) -> None:
        if _val:
            self.spec_dict["contact_type"] = None
        self.spec_dict["constant"] = _val

    @property
    def xml(self) -> ElementCC3D:
        attrs = {"Type": self.cell_type}
        if self.contact_type is not None:
            tag = "SecretionOnContact"
            attrs["SecreteOnContactWith"] = self.contact_type
        elif self.constant:
            tag = "ConstantConcentration"
        else:
            tag = "Secretion"
        self._el = ElementCC3D(tag, attrs, str(self.value))
        return self._el

    @property
    def depends_on(self) -> list:
        return [CellTypePlugin]

    def _type_names(self):
        return [self.cell_type] + ([self.contact_type] if self.contact_type is not None else [])


class _SecretionList(_PyCoreSpecsBase):
    """A list of SecretionParameters in ``spec_dict["param_specs"]`` (params_append/remove/new)."""

    def params_append(self, _ps: SecretionParameters) -> None:
        if _ps.contact_type is None:
            for x in self.spec_dict["param_specs"]:
                if x.contact_type is None and x.cell_type == _ps.cell_type:
                    raise SpecValueError(f"Duplicate specification for cell type {_ps.cell_type}")
        self.spec_dict["param_specs"].append(_ps)

    def params_remove(self, _cell_type: str, contact_type: str = None) -> None:
        for ps in self.spec_dict["param_specs"]:
            if ps.cell_type == _cell_type and ps.contact_type == contact_type:
                self.spec_dict["param_specs"].remove(ps)
                return
        raise SpecValueError("SecretionParameters not specified")

    def params_new(self, _cell_type: str, _val: float, constant: bool = False,
                   contact_type: str = None) -> SecretionParameters:
        ps = SecretionParameters(_cell_type, _val, constant=constant, contact_type=contact_type)
        self.params_append(ps)
        return ps

    def _parts(self):
        return list(self.spec_dict["param_specs"])


class SecretionField(_SecretionList):
    """The secretion of one field in the Secretion plugin (``frequency`` > 1: ExtraTimesPerMC)."""

    check_dict = {"frequency": (lambda x: x < 1, "Frequency must be positive")}

    def __init__(self, field_name: str, frequency: int = 1, *_param_specs):
        super().__init__()
        _need(SecretionParameters, _param_specs, "parameters", "SecretionField")
        self.spec_dict = {"field_name": field_name, "frequency": frequency, "param_specs": []}
        for ps in _param_specs:
            self.params_append(ps)

    field_name = SpecProperty("field_name")
    frequency = SpecProperty("frequency")
    params = SpecProperty("param_specs")

    @property
    def xml(self) -> ElementCC3D:
        attrs = {"Name": self.field_name}
        if self.frequency > 1:
            attrs["ExtraTimesPerMC"] = str(self.frequency)
        self._el = ElementCC3D("Field", attrs)
        for ps in self.spec_dict["param_specs"]:
            self._el.add_child(ps.xml)
        return self._el

    def _validate_more(self, *specs):
        CoreSpecsValidator.validate_field_name_unique(*specs, field_name=self.field_name)


class SecretionPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """Secretion by field: ``spec.fields[name]`` (a SecretionField)."""

    name = "secretion"
    registered_name = "Secretion"

    def __init__(self, pixel_tracker: bool = True, boundary_pixel_tracker: bool = True, *_field_spec):
        super().__init__()
        _need(SecretionField, _field_spec, "fields", "SecretionPlugin")
        self.spec_dict = {"pixel_tracker": pixel_tracker, "boundary_pixel_tracker": boundary_pixel_tracker,
                          "field_specs": {}}
        for f in _field_spec:
            self.field_append(f)

    pixel_tracker = SpecProperty("pixel_tracker")
    boundary_pixel_tracker = SpecProperty("boundary_pixel_tracker")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        if not self.pixel_tracker:
            el.ElementCC3D("DisablePixelTracker")
        if not self.boundary_pixel_tracker:
            el.ElementCC3D("DisableBoundaryPixelTracker")
        for f in self.spec_dict["field_specs"].values():
            el.add_child(f.xml)
        return el

    @property
    def depends_on(self) -> list:
        deps = [PottsCore, CellTypePlugin]
        if self.pixel_tracker:
            deps.append(PixelTrackerPlugin)
        if self.boundary_pixel_tracker:
            deps.append(BoundaryPixelTrackerPlugin)
        return deps

    def _validate_more(self, *specs):
        errs = _Errors()
        for s in specs:
            with errs:
                if isinstance(s, PixelTrackerPlugin) and not self.pixel_tracker:
                    raise SpecValueError("Could not validated disabled PixelTracker Plugin")
                if isinstance(s, BoundaryPixelTrackerPlugin) and not self.boundary_pixel_tracker:
                    raise SpecValueError("Could not validated disabled BoundaryPixelTracker Plugin")
        with errs:
            CoreSpecsValidator.validate_field_names(*specs, field_names=self.field_names)
        errs.raise_if_any()

    def _parts(self):
        return list(self.spec_dict["field_specs"].values())

    @property
    def fields(self):
        return _PyCoreParamAccessor(self, "field_specs")

    @property
    def field_names(self) -> list:
        return list(self.spec_dict["field_specs"])

    def field_append(self, _fs: SecretionField) -> None:
        if _fs.field_name in self.field_names:
            raise SpecValueError(f"Field specs for field {_fs.field_name} already specified")
        self.spec_dict["field_specs"][_fs.field_name] = _fs

    def field_remove(self, _field_name: str) -> None:
        if _field_name not in self.field_names:
            raise SpecValueError(f"Field specs for field {_field_name} not specified")
        self.spec_dict["field_specs"].pop(_field_name)

    def field_new(self, field_name: str, frequency: int = 1, *_param_specs) -> SecretionField:
        fs = SecretionField(field_name, frequency, *_param_specs)
        self.field_append(fs)
        return fs


class ChemotaxisTypeParameters(_PyCoreSpecsBase):
    check_dict = {
        "cell_type": (lambda x: not isinstance(x, str), "Cell type name must be a string"),
        "lambda_chemo": (lambda x: not isinstance(x, float), "Chemotaxis lambda must be a float"),
        "sat_cf": (lambda x: x is not None and not isinstance(x, float), "Chemotaxis saturation must be a float"),
        "linear_sat_cf": (lambda x: x is not None and not isinstance(x, float),
                          "Chemotaxis linear saturation must be a float"),
        "towards": (lambda x: x is not None and not isinstance(x, str), "Towards cell type name must be a string"),
    }

    def __init__(self, _cell_type: str, lambda_chemo: float = 0.0, sat_cf: float = None,
                 linear_sat_cf: float = None, towards: str = None):
        super().__init__()
        self.spec_dict = {"cell_type": _cell_type, "lambda_chemo": lambda_chemo, "sat_cf": sat_cf,
                          "linear_sat_cf": linear_sat_cf, "towards": towards}

    cell_type = SpecProperty("cell_type")
    lambda_chemo = SpecProperty("lambda_chemo")
    sat_cf = SpecProperty("sat_cf")
    linear_sat_cf = SpecProperty("linear_sat_cf")
    towards = SpecProperty("towards")

    @property
    def xml(self) -> ElementCC3D:
        attrs = {"Type": self.cell_type, "Lambda": str(self.lambda_chemo)}
        if self.sat_cf is not None:
            attrs["SaturationCoef"] = str(self.sat_cf)
        elif self.linear_sat_cf is not None:
            attrs["SaturationLinearCoef"] = str(self.linear_sat_cf)
        if self.towards is not None:
            attrs["ChemotactTowards"] = self.towards
        self._el = ElementCC3D("ChemotaxisByType", attrs)
        return self._el

    def _type_names(self):
        return [self.cell_type]


class ChemotaxisParameters(_PyCoreSpecsBase):
    """The chemotaxis on one field (``params[type]``)."""

    check_dict = {"field_name": (lambda x: not isinstance(x, str), "Field name must be a string"),
                  "solver_name": (lambda x: not isinstance(x, str), "Solver name must be a string")}

    def __init__(self, field_name: str, solver_name: str, *_type_specs):
        super().__init__()
        _need(ChemotaxisTypeParameters, _type_specs, "chemotaxis type data", "ChemotaxisParameters")
        self.spec_dict = {"field_name": field_name, "solver_name": solver_name,
                          "type_specs": {ts.cell_type: ts for ts in _type_specs}}

    field_name = SpecProperty("field_name")
    solver_name = SpecProperty("solver_name")

    def generate_header(self):
        attrs = {"Name": self.field_name}
        if self.solver_name:
            attrs["Source"] = self.solver_name
        return ElementCC3D("ChemicalField", attrs)

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for ts in self.spec_dict["type_specs"].values():
            self._el.add_child(ts.xml)
        return self._el

    def __getitem__(self, item):
        if item not in self.spec_dict["type_specs"]:
            raise SpecValueError(f"Type name {item} not specified")
        return self.spec_dict["type_specs"][item]

    @property
    def cell_types(self) -> list:
        return list(self.spec_dict["type_specs"])

    def params_append(self, type_spec: ChemotaxisTypeParameters) -> None:
        if type_spec.cell_type in self.cell_types:
            raise SpecValueError(f"Type name {type_spec.cell_type} already specified")
        self.spec_dict["type_specs"][type_spec.cell_type] = type_spec

    def params_remove(self, _cell_type: str) -> None:
        if _cell_type not in self.cell_types:
            raise SpecValueError(f"Type name {_cell_type} not specified")
        self.spec_dict["type_specs"].pop(_cell_type)

    def params_new(self, _cell_type: str, lambda_chemo: float = 0.0, sat_cf: float = None,
                   linear_sat_cf: float = None, towards: str = None) -> ChemotaxisTypeParameters:
        p = ChemotaxisTypeParameters(_cell_type, lambda_chemo=lambda_chemo, sat_cf=sat_cf,
                                     linear_sat_cf=linear_sat_cf, towards=towards)
        self.params_append(p)
        return p

    def _type_names(self):
        return self.cell_types

    def _parts(self):
        return list(self.spec_dict["type_specs"].values())

    def _validate_more(self, *specs):
        CoreSpecsValidator.validate_field_name_unique(*specs, field_name=self.field_name)


class ChemotaxisPlugin(_PyCorePluginSpecs, _PyCoreSteerableInterface):
    """Chemotaxis by field: ``spec[field][type].lambda_chemo``."""

    name = "chemotaxis"
    registered_name = "Chemotaxis"

    def __init__(self, *_field_specs):
        super().__init__()
        _need(ChemotaxisParameters, _field_specs, "fields", "ChemotaxisPlugin")
        self.spec_dict = {"field_specs": {fs.field_name: fs for fs in _field_specs}}

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for fs in self.spec_dict["field_specs"].values():
            self._el.add_child(fs.xml)
        return self._el

    @property
    def fields(self) -> list:
        return [fs.field_name for fs in self.spec_dict["field_specs"].values()]

    def __getitem__(self, item) -> ChemotaxisParameters:
        if item not in self.fields:
            raise SpecValueError(f"Field name {item} not specified")
        return self.spec_dict["field_specs"][item]

    def param_append(self, _field_specs: ChemotaxisParameters) -> None:
        if _field_specs.field_name in self.fields:
            raise SpecValueError(f"Field name {_field_specs.field_name} already specified")
        self.spec_dict["field_specs"][_field_specs.field_name] = _field_specs

    def param_remove(self, _field_name: str) -> None:
        if _field_name not in self.fields:
            raise SpecValueError(f"Field name {_field_name} not specified")
        self.spec_dict["field_specs"].pop(_field_name)

    def param_new(self, field_name: str, solver_name: str, *_type_specs) -> ChemotaxisParameters:
        p = ChemotaxisParameters(field_name, solver_name, *_type_specs)
        self.param_append(p)
        return p

    def _parts(self):
        return list(self.spec_dict["field_specs"].values())

    def _validate_more(self, *specs):
        CoreSpecsValidator.validate_field_names(*specs, field_names=self.fields)


# ============================================================================ initializers, steppables
class BlobInitializerRegion(_PyCoreSpecsBase):
    check_dict = {
        "gap": (lambda x: x < 0, "Gap must be greater non-negative"),
        "width": (lambda x: x < 1, "Width must be positive"),
        "radius": (lambda x: x < 1, "Radius must be positive"),
        "center": (lambda x: x.x < 0 or x.y < 0 or x.z < 0, "Coordinates are non-negative"),
    }

    def __init__(self, gap: int = 0, width: int = 0, radius: int = 0, center=(0, 0, 0), cell_types: list = None):
        super().__init__()
        self.spec_dict = {"gap": gap, "width": width, "radius": radius, "center": _as_point3d(center),
                          "cell_types": list(cell_types) if cell_types is not None else []}

    gap = SpecProperty("gap")
    width = SpecProperty("width")
    radius = SpecProperty("radius")
    center = SpecProperty("center")

    def generate_header(self):
        return ElementCC3D("Region")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.ElementCC3D("Gap", {}, str(self.gap))
        el.ElementCC3D("Width", {}, str(self.width))
        el.ElementCC3D("Radius", {}, str(self.radius))
        c = self.center
        el.ElementCC3D("Center", {"x": str(c.x), "y": str(c.y), "z": str(c.z)})
        el.ElementCC3D("Types", {}, ",".join(self.spec_dict["cell_types"]))
        return el

    def _type_names(self):
        return self.spec_dict["cell_types"]

    def _validate_more(self, *specs):
        errs = _Errors()
        for s in specs:
            if isinstance(s, PottsCore):
                for c, o in itertools.product("xyz", (-self.radius, self.radius)):
                    if getattr(s, f"dim_{c}") == 1:     # a flat axis (CompuCell3D checks it too, so 2D blobs fail)
                        continue
                    pt = _as_point3d(self.center)
                    setattr(pt, c, getattr(pt, c) + o)
                    with errs:
                        CoreSpecsValidator.validate_point(pt, s)
        errs.raise_if_any()


class _Regions(_PyCoreSteppableSpecs):
    _region_cls: type = None

    def __init__(self, *_regions):
        super().__init__()
        _need(self._region_cls, _regions, "regions", type(self).__name__)
        self.spec_dict = {"regions": list(_regions)}

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for r in self.spec_dict["regions"]:
            self._el.add_child(r.xml)
        return self._el

    def region_append(self, _reg) -> None:
        self.spec_dict["regions"].append(_reg)

    def region_pop(self, _idx: int) -> None:
        self.spec_dict["regions"].pop(_idx)

    def _parts(self):
        return list(self.spec_dict["regions"])


class BlobInitializer(_Regions):
    name = "blob_initializer"
    registered_name = "BlobInitializer"
    _region_cls = BlobInitializerRegion

    def region_new(self, gap: int = 0, width: int = 0, radius: int = 0, center=(0, 0, 0),
                   cell_types: list = None) -> BlobInitializerRegion:
        r = BlobInitializerRegion(gap=gap, width=width, radius=radius, center=center, cell_types=cell_types)
        self.region_append(r)
        return r


class UniformInitializerRegion(_PyCoreSpecsBase):
    check_dict = {"gap": (lambda x: x < 0, "Gap must be greater non-negative"),
                  "width": (lambda x: x < 1, "Width must be positive")}

    def __init__(self, pt_min, pt_max, gap: int = 0, width: int = 0, cell_types: list = None):
        super().__init__()
        self.spec_dict = {"pt_min": _as_point3d(pt_min), "pt_max": _as_point3d(pt_max), "gap": gap, "width": width,
                          "cell_types": list(cell_types) if cell_types is not None else []}

    pt_min = SpecProperty("pt_min")
    pt_max = SpecProperty("pt_max")
    gap = SpecProperty("gap")
    width = SpecProperty("width")

    def generate_header(self):
        return ElementCC3D("Region")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.ElementCC3D("BoxMin", {c: str(getattr(self.pt_min, c)) for c in "xyz"})
        el.ElementCC3D("BoxMax", {c: str(getattr(self.pt_max, c)) for c in "xyz"})
        el.ElementCC3D("Gap", {}, str(self.gap))
        el.ElementCC3D("Width", {}, str(self.width))
        el.ElementCC3D("Types", {}, ",".join(self.spec_dict["cell_types"]))
        return el

    def _type_names(self):
        return self.spec_dict["cell_types"]

    def _validate_more(self, *specs):
        errs = _Errors()
        for s in specs:
            if isinstance(s, PottsCore):
                for pt in (self.pt_min, self.pt_max):
                    with errs:
                        CoreSpecsValidator.validate_point(pt, s)
        errs.raise_if_any()


class UniformInitializer(_Regions):
    name = "uniform_initializer"
    registered_name = "UniformInitializer"
    _region_cls = UniformInitializerRegion

    def region_new(self, pt_min, pt_max, gap: int = 0, width: int = 0,
                   cell_types: list = None) -> UniformInitializerRegion:
        r = UniformInitializerRegion(pt_min=pt_min, pt_max=pt_max, gap=gap, width=width, cell_types=cell_types)
        self.region_append(r)
        return r


class PIFInitializer(_PyCoreSteppableSpecs):
    name = "pif_initiazer"               # sic: CompuCell3D's name (self.specs.pif_initiazer)
    registered_name = "PIFInitializer"
    check_dict = {"pif_name": (lambda x: len(x) == 0, "PIF needs a name")}

    def __init__(self, pif_name: str):
        super().__init__()
        self.check_inputs(pif_name=pif_name)
        self.spec_dict = {"pif_name": pif_name}

    pif_name = SpecProperty("pif_name")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        self._el.ElementCC3D("PIFName", {}, self.pif_name)
        return self._el

    def _validate_more(self, *specs):
        if not os.path.isfile(self.pif_name):
            raise SpecValueError(f"PIFInitializer: could not validate pif file existence: {self.pif_name}",
                                 names=["pif_name"])


class BoxWatcherSteppable(_PyCoreSteppableSpecs):
    name = "box_watcher"
    registered_name = "BoxWatcher"

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        return self._el


class PIFDumperSteppable(_PyCoreSteppableSpecs):
    name = "pif_dumper"
    registered_name = "PIFDumper"
    check_dict = {"pif_name": (lambda x: len(x) == 0, "PIF needs a name"),
                  "frequency": (lambda x: x < 1, "Frequency must be positive")}

    def __init__(self, pif_name: str, frequency: int = 1):
        super().__init__()
        self.check_inputs(pif_name=pif_name, frequency=frequency)
        self.spec_dict = {"pif_name": pif_name, "frequency": frequency}

    pif_name = SpecProperty("pif_name")
    frequency = SpecProperty("frequency")

    @property
    def xml(self) -> ElementCC3D:            # CompuCell3D writes no Frequency
        self._el = self.generate_header()
        self._el.ElementCC3D("PIFName", {}, self.pif_name)
        return self._el


# ============================================================================ PDE solvers
PDEBOUNDARYVALUE, PDEBOUNDARYFLUX, PDEBOUNDARYPERIODIC = "Value", "Flux", "Periodic"
BOUNDARYTYPESPDE = [PDEBOUNDARYVALUE, PDEBOUNDARYFLUX, PDEBOUNDARYPERIODIC]
_BC_TAGS = {PDEBOUNDARYVALUE: "ConstantValue", PDEBOUNDARYFLUX: "ConstantDerivative",
            PDEBOUNDARYPERIODIC: "Periodic"}


def _bc_type_property(axis, side):
    other = "max" if side == "min" else "min"
    key, other_key = f"{axis}_{side}_type", f"{axis}_{other}_type"

    def fget(self):
        return self.spec_dict[key]

    def fset(self, val):
        self._check(key, val, SpecValueCheckError)
        if type(self).check_dict.get(key) is None and val not in BOUNDARYTYPESPDE:
            raise SpecValueError(f"{type(self).__name__}: {key}={val!r}: Valid boundary types are "
                                 f"{BOUNDARYTYPESPDE}", names=[key])
        if PDEBOUNDARYPERIODIC in (val, self.spec_dict[other_key]):     # periodic goes with both sides
            self.spec_dict[other_key] = val
        self.spec_dict[key] = val

    return property(fget, fset)


class PDEBoundaryConditions(_PyCoreSpecsBase):
    """Boundary conditions of a field: ``{x,y,z}_{min,max}_type`` ("Value", "Flux", "Periodic")
    and ``..._val``.  Periodic applies to both sides of an axis."""

    def __init__(self, x_min_type: str = PDEBOUNDARYVALUE, x_min_val: float = 0.0,
                 x_max_type: str = PDEBOUNDARYVALUE, x_max_val: float = 0.0,
                 y_min_type: str = PDEBOUNDARYVALUE, y_min_val: float = 0.0,
                 y_max_type: str = PDEBOUNDARYVALUE, y_max_val: float = 0.0,
                 z_min_type: str = PDEBOUNDARYVALUE, z_min_val: float = 0.0,
                 z_max_type: str = PDEBOUNDARYVALUE, z_max_val: float = 0.0):
        super().__init__()
        types = dict(x_min_type=x_min_type, x_max_type=x_max_type, y_min_type=y_min_type, y_max_type=y_max_type,
                     z_min_type=z_min_type, z_max_type=z_max_type)
        self.check_inputs(**types)
        errs = _Errors()
        for k, v in types.items():
            with errs:
                if v not in BOUNDARYTYPESPDE:
                    raise SpecValueError(f"{type(self).__name__}: {k}={v!r}: Valid boundary types are "
                                         f"{BOUNDARYTYPESPDE}", names=[k])
        errs.raise_if_any()
        self.spec_dict = {**types, "x_min_val": x_min_val, "x_max_val": x_max_val, "y_min_val": y_min_val,
                          "y_max_val": y_max_val, "z_min_val": z_min_val, "z_max_val": z_max_val}

    x_min_val = SpecProperty("x_min_val")
    x_max_val = SpecProperty("x_max_val")
    y_min_val = SpecProperty("y_min_val")
    y_max_val = SpecProperty("y_max_val")
    z_min_val = SpecProperty("z_min_val")
    z_max_val = SpecProperty("z_max_val")
    x_min_type = _bc_type_property("x", "min")
    x_max_type = _bc_type_property("x", "max")
    y_min_type = _bc_type_property("y", "min")
    y_max_type = _bc_type_property("y", "max")
    z_min_type = _bc_type_property("z", "min")
    z_max_type = _bc_type_property("z", "max")

    def generate_header(self):
        return ElementCC3D("BoundaryConditions")

    def _xml_plane(self, axis: str) -> ElementCC3D:
        a = axis.lower()
        el = ElementCC3D("Plane", {"Axis": axis})
        # CompuCell3D writes both sides with the max side's kind (its _xml_plane uses b_types[1] twice)
        tag = _BC_TAGS[self.spec_dict[f"{a}_max_type"]]
        for side in ("min", "max"):
            attrs = {"PlanePosition": side.capitalize()}
            if self.spec_dict[f"{a}_{side}_type"] != PDEBOUNDARYPERIODIC:
                attrs["Value"] = self.spec_dict[f"{a}_{side}_val"]
            el.ElementCC3D(tag, attrs)
        return el

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for axis in "XYZ":
            self._el.add_child(self._xml_plane(axis))
        return self._el

    @property
    def depends_on(self) -> list:
        return [PottsCore]

    def _validate_more(self, *specs):
        errs = _Errors()
        for s in specs:
            if not isinstance(s, PottsCore):
                continue
            for c in "xyz":
                with errs:
                    lo, hi = self.spec_dict[f"{c}_min_type"], self.spec_dict[f"{c}_max_type"]
                    if getattr(s, f"boundary_{c}") == POTTSBOUNDARYNOFLUX:
                        if lo == PDEBOUNDARYPERIODIC or hi == PDEBOUNDARYPERIODIC:
                            raise SpecValueError(f"{c} boundary: a periodic field boundary needs Potts "
                                                 f"boundary_{c}='Periodic'", names=[f"{c}_min_type"])
                    elif lo != PDEBOUNDARYPERIODIC:
                        raise SpecValueError(f"Periodic-{c} boundary could not be validated: Potts boundary_{c} "
                                             f"is Periodic, the field's {c} boundary is {lo}",
                                             names=[f"{c}_min_type"])
        errs.raise_if_any()


class _PDEDiffusionDataSpecs(_PyCoreSpecsBase):
    """``<DiffusionData>``; which children a solver writes is its ``_writes``."""

    _solver: Any = None              # the solver class (set below)
    _writes = ("diff_types", "decay_types", "init_expression", "init_filename")
    check_dict = {"diff_global": (lambda x: x < 0, "Diffusion coefficient must be non-negative"),
                  "decay_global": (lambda x: x < 0, "Decay coefficient must be non-negative"),
                  "diff_const": (lambda x: x < 0, "Diffusion coefficient must be non-negative"),
                  "decay_const": (lambda x: x < 0, "Decay coefficient must be non-negative")}

    def __init__(self, field_name: str):
        super().__init__()
        self.spec_dict = {"field_name": field_name, "diff_global": 0.0, "decay_global": 0.0, "diff_types": {},
                          "decay_types": {}, "additional_term": "", "init_expression": "", "init_filename": ""}

    field_name = SpecProperty("field_name")
    diff_global = SpecProperty("diff_global")
    decay_global = SpecProperty("decay_global")
    additional_term = SpecProperty("additional_term")
    init_expression = SpecProperty("init_expression")
    init_filename = SpecProperty("init_filename")

    @property
    def diff_types(self):
        return _PyCoreParamAccessor(self, "diff_types")

    @property
    def decay_types(self):
        return _PyCoreParamAccessor(self, "decay_types")

    def generate_header(self):
        return ElementCC3D("DiffusionData")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        w = self._writes
        el.ElementCC3D("FieldName", {}, self.field_name)
        el.ElementCC3D("GlobalDiffusionConstant", {}, str(self.diff_global))
        el.ElementCC3D("GlobalDecayConstant", {}, str(self.decay_global))
        if "diff_types" in w:
            for t, v in self.spec_dict["diff_types"].items():
                el.ElementCC3D("DiffusionCoefficient", {"CellType": t}, str(v))
        if "decay_types" in w:
            for t, v in self.spec_dict["decay_types"].items():
                el.ElementCC3D("DecayCoefficient", {"CellType": t}, str(v))
        if "init_expression" in w and self.init_expression:
            el.ElementCC3D("InitialConcentrationExpression", {}, self.init_expression)
        if "init_filename" in w and self.init_filename:
            el.ElementCC3D("ConcentrationFileName", {}, self.init_filename)
        if "additional_term" in w and self.additional_term:
            el.ElementCC3D("AdditionalTerm", {}, self.additional_term)
        return el

    @property
    def depends_on(self) -> list:
        return [PottsCore, CellTypePlugin, self._solver]

    def _type_names(self):
        return list(self.spec_dict["diff_types"]) + list(self.spec_dict["decay_types"])

    def _validate_more(self, *specs):
        CoreSpecsValidator.validate_field_name_unique(*specs, field_name=self.field_name)


class _PDESecretionDataSpecs(_SecretionList):
    """``<SecretionData>``."""

    _solver: Any = None

    def __init__(self, *_param_specs):
        super().__init__()
        _need(SecretionParameters, _param_specs, "parameters", type(self).__name__)
        self.spec_dict = {"param_specs": []}
        for ps in _param_specs:
            self.params_append(ps)

    def generate_header(self):
        return ElementCC3D("SecretionData")

    @property
    def xml(self) -> ElementCC3D:
        self._el = self.generate_header()
        for ps in self.spec_dict["param_specs"]:
            self._el.add_child(ps.xml)
        return self._el

    @property
    def depends_on(self) -> list:
        return [PottsCore, CellTypePlugin, self._solver]


class _PDESolverFieldSpecs(_PyCoreSpecsBase):
    """``<DiffusionField Name=>``: ``diff_data``, secretion (``secretion_data_new``), ``bcs``."""

    _solver: Any = None
    _secretion_kinds = ("constant", "contact_type")      # the optional secretion kinds the solver supports

    def __init__(self, field_name: str, diff_data=None, secr_data=None):
        super().__init__()
        self.spec_dict = {"field_name": field_name, "diff_data": diff_data(field_name=field_name),
                          "secr_data": secr_data(), "bc_specs": PDEBoundaryConditions()}

    field_name = SpecProperty("field_name")
    diff_data = SpecProperty("diff_data")
    bcs = SpecProperty("bc_specs")

    def generate_header(self):
        return ElementCC3D("DiffusionField", {"Name": self.field_name})

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.add_child(self.spec_dict["diff_data"].xml)
        el.add_child(self.spec_dict["secr_data"].xml)
        el.add_child(self.spec_dict["bc_specs"].xml)
        return el

    @property
    def depends_on(self) -> list:
        return [self._solver]

    def _parts(self):
        return [self.spec_dict["diff_data"], self.spec_dict["secr_data"], self.spec_dict["bc_specs"]]

    def _validate_more(self, *specs):
        CoreSpecsValidator.validate_field_name_unique(*specs, field_name=self.field_name)

    def secretion_data_new(self, _cell_type: str, _val: float, **kwargs) -> SecretionParameters:
        solver = self._solver.__name__ if self._solver is not None else type(self).__name__
        for k, what in (("contact_type", "contact-based secretion"), ("constant", "constant concentrations")):
            if k in kwargs and k not in self._secretion_kinds:
                raise SpecValueError(f"{solver} does not support {what}", names=[k])
        return self.spec_dict["secr_data"].params_new(_cell_type, _val, constant=kwargs.get("constant", False),
                                                      contact_type=kwargs.get("contact_type"))

    def secretion_data_remove(self, _cell_type: str, **kwargs) -> None:
        self.spec_dict["secr_data"].params_remove(_cell_type, contact_type=kwargs.get("contact_type"))


class _PDESolverSpecs(_PyCoreSteppableSpecs, _PyCoreSteerableInterface):
    """A PDE solver: ``field_new(name)`` returns the field spec; ``fields[name]``, ``field_names``."""

    _field_spec: Any = _PDESolverFieldSpecs
    _diff_data: Any = _PDEDiffusionDataSpecs
    _secr_data: Any = _PDESecretionDataSpecs

    def __init__(self):
        super().__init__()
        self.spec_dict = {"fluc_comp": False, "fields": {}}

    @property
    def depends_on(self) -> list:
        return [PottsCore]

    @property
    def fields(self):
        return _PyCoreParamAccessor(self, "fields")

    @property
    def field_names(self) -> list:
        return list(self.spec_dict["fields"])

    def field_new(self, _field_name: str):
        if _field_name in self.field_names:
            raise SpecValueError(f"Field with name {_field_name} already specified")
        f = self._field_spec(field_name=_field_name, diff_data=self._diff_data, secr_data=self._secr_data)
        self.spec_dict["fields"][_field_name] = f
        return f

    def field_remove(self, _field_name: str) -> None:
        if _field_name not in self.field_names:
            raise SpecValueError(f"Field with name {_field_name} not specified")
        self.spec_dict["fields"].pop(_field_name)

    def _parts(self):
        return list(self.spec_dict["fields"].values())

    def _validate_more(self, *specs):
        errs = _Errors()
        for f in self.field_names:
            with errs:
                CoreSpecsValidator.validate_field_name_unique(*specs, field_name=f)
        errs.raise_if_any()

    def _xml_fields(self, el):
        for f in self.spec_dict["fields"].values():
            el.add_child(f.xml)


def _solver_family(solver_name, data_writes, secretion_kinds, field_base=_PDESolverFieldSpecs):
    """The DiffusionData, SecretionData and DiffusionField spec classes of one solver."""
    dd = type(f"{solver_name}DiffusionData", (_PDEDiffusionDataSpecs,), {"_writes": data_writes})
    sd = type(f"{solver_name}SecretionData", (_PDESecretionDataSpecs,), {})

    def init(self, field_name, diff_data=dd, secr_data=sd):
        field_base.__init__(self, field_name, diff_data=diff_data, secr_data=secr_data)
    fs = type(f"{solver_name}Field", (field_base,), {"_secretion_kinds": secretion_kinds, "__init__": init})
    for c in (dd, sd, fs):
        c.__module__ = __name__
        c.__qualname__ = c.__name__
    return dd, sd, fs


DiffusionSolverFEDiffusionData, DiffusionSolverFESecretionData, DiffusionSolverFEField = _solver_family(
    "DiffusionSolverFE", ("diff_types", "decay_types", "init_expression", "init_filename"),
    ("constant", "contact_type"))


class DiffusionSolverFE(_PDESolverSpecs):
    name = "diffusion_solver_fe"
    _field_spec = DiffusionSolverFEField
    _diff_data = DiffusionSolverFEDiffusionData
    _secr_data = DiffusionSolverFESecretionData

    def __init__(self):
        super().__init__()
        self.spec_dict["gpu"] = False

    fluc_comp = SpecProperty("fluc_comp")
    gpu = SpecProperty("gpu")

    @property
    def registered_name(self) -> str:
        return "DiffusionSolverFE_OpenCL" if self.spec_dict.get("gpu") else "DiffusionSolverFE"

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        if self.fluc_comp:
            el.ElementCC3D("FluctuationCompensator")
        self._xml_fields(el)
        return el


ReactionDiffusionSolverFEDiffusionData, ReactionDiffusionSolverFESecretionData, ReactionDiffusionSolverFEField = \
    _solver_family("ReactionDiffusionSolverFE", ("diff_types", "decay_types", "init_filename", "additional_term"),
                   ("contact_type",))


class ReactionDiffusionSolverFE(_PDESolverSpecs):
    name = "reaction_diffusion_solver_fe"
    registered_name = "ReactionDiffusionSolverFE"
    _field_spec = ReactionDiffusionSolverFEField
    _diff_data = ReactionDiffusionSolverFEDiffusionData
    _secr_data = ReactionDiffusionSolverFESecretionData

    def __init__(self):
        super().__init__()
        self.spec_dict["autoscale"] = False

    fluc_comp = SpecProperty("fluc_comp")
    autoscale = SpecProperty("autoscale")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        if self.fluc_comp:
            el.ElementCC3D("FluctuationCompensator")
        if self.autoscale:
            el.ElementCC3D("AutoscaleDiffusion")
        self._xml_fields(el)
        return el


class _SteadyStateField(_PDESolverFieldSpecs):
    def __init__(self, field_name, diff_data=None, secr_data=None):
        super().__init__(field_name, diff_data=diff_data, secr_data=secr_data)
        self.spec_dict["pymanage"] = False

    pymanage = SpecProperty("pymanage")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        el.add_child(self.spec_dict["diff_data"].xml)
        if self.pymanage:
            el.ElementCC3D("ManageSecretionInPython")
        else:
            el.add_child(self.spec_dict["secr_data"].xml)
        el.add_child(self.spec_dict["bc_specs"].xml)
        return el


SteadyStateDiffusionSolverDiffusionData, SteadyStateDiffusionSolverSecretionData, SteadyStateDiffusionSolverField = \
    _solver_family("SteadyStateDiffusionSolver", ("init_expression", "init_filename"), (), _SteadyStateField)


class SteadyStateDiffusionSolver(_PDESolverSpecs):
    """SteadyStateDiffusionSolver2D, or SteadyStateDiffusionSolver with ``three_d``."""

    name = "steady_state_diffusion_solver"
    _field_spec = SteadyStateDiffusionSolverField
    _diff_data = SteadyStateDiffusionSolverDiffusionData
    _secr_data = SteadyStateDiffusionSolverSecretionData

    def __init__(self):
        super().__init__()
        self.spec_dict["three_d"] = False

    three_d = SpecProperty("three_d")

    @property
    def registered_name(self) -> str:
        return "SteadyStateDiffusionSolver" if self.spec_dict.get("three_d") else "SteadyStateDiffusionSolver2D"

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        self._xml_fields(el)
        return el


_KERNEL_BC_RULE = (lambda x: x != PDEBOUNDARYPERIODIC,
                   "KernelDiffusionSolver only supports periodic boundary conditions")


class KernelDiffusionSolverBoundaryConditions(PDEBoundaryConditions):
    """Periodic only (read-only kinds); the values are None."""

    check_dict = {f"{a}_{s}_type": _KERNEL_BC_RULE for a in "xyz" for s in ("min", "max")}

    def __init__(self):
        p = PDEBOUNDARYPERIODIC
        super().__init__(x_min_type=p, x_max_type=p, y_min_type=p, y_max_type=p, z_min_type=p, z_max_type=p)
        for a in "xyz":
            for s in ("min", "max"):
                self.spec_dict[f"{a}_{s}_val"] = None

    x_min_type = SpecProperty("x_min_type", readonly=True)
    x_max_type = SpecProperty("x_max_type", readonly=True)
    y_min_type = SpecProperty("y_min_type", readonly=True)
    y_max_type = SpecProperty("y_max_type", readonly=True)
    z_min_type = SpecProperty("z_min_type", readonly=True)
    z_max_type = SpecProperty("z_max_type", readonly=True)


class _KernelField(_PDESolverFieldSpecs):
    check_dict = {"kernel": (lambda x: x < 1, "Kernal must be positive"),
                  "cgfactor": (lambda x: x < 1, "Coarse grain factor must be positive")}

    def __init__(self, field_name, diff_data=None, secr_data=None):
        super().__init__(field_name, diff_data=diff_data, secr_data=secr_data)
        self.spec_dict.update(bc_specs=KernelDiffusionSolverBoundaryConditions(), kernel=1, cgfactor=1)

    kernel = SpecProperty("kernel")
    cgfactor = SpecProperty("cgfactor")

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        if self.kernel > 1:
            el.ElementCC3D("Kernel", {}, str(self.kernel))
        if self.cgfactor > 1:
            el.ElementCC3D("CoarseGrainFactor", {}, str(self.cgfactor))
        el.add_child(self.spec_dict["diff_data"].xml)
        el.add_child(self.spec_dict["secr_data"].xml)
        return el


KernelDiffusionSolverDiffusionData, KernelDiffusionSolverSecretionData, KernelDiffusionSolverField = \
    _solver_family("KernelDiffusionSolver", ("init_expression", "init_filename"), ("constant", "contact_type"),
                   _KernelField)


class KernelDiffusionSolver(_PDESolverSpecs):
    name = "kernel_diffusion_solver"
    registered_name = "KernelDiffusionSolver"
    _field_spec = KernelDiffusionSolverField
    _diff_data = KernelDiffusionSolverDiffusionData
    _secr_data = KernelDiffusionSolverSecretionData

    def __init__(self):
        super().__init__()
        self.steer = None             # not steerable (CompuCell3D sets steer to None)

    @property
    def xml(self) -> ElementCC3D:
        el = self._el = self.generate_header()
        self._xml_fields(el)
        return el


for _solver, _classes in ((DiffusionSolverFE, (DiffusionSolverFEDiffusionData, DiffusionSolverFESecretionData,
                                               DiffusionSolverFEField)),
                          (ReactionDiffusionSolverFE, (ReactionDiffusionSolverFEDiffusionData,
                                                       ReactionDiffusionSolverFESecretionData,
                                                       ReactionDiffusionSolverFEField)),
                          (SteadyStateDiffusionSolver, (SteadyStateDiffusionSolverDiffusionData,
                                                        SteadyStateDiffusionSolverSecretionData,
                                                        SteadyStateDiffusionSolverField)),
                          (KernelDiffusionSolver, (KernelDiffusionSolverDiffusionData,
                                                   KernelDiffusionSolverSecretionData, KernelDiffusionSolverField))):
    for _c in _classes:
        _c._solver = _solver
del _solver, _classes, _c


# ============================================================================ lists, validator, build_xml
PLUGINS = [AdhesionFlexPlugin, BoundaryPixelTrackerPlugin, CellTypePlugin, CenterOfMassPlugin, ChemotaxisPlugin,
           ConnectivityGlobalPlugin, ConnectivityPlugin, ContactPlugin, CurvaturePlugin, ExternalPotentialPlugin,
           FocalPointPlasticityPlugin, LengthConstraintPlugin, MomentOfInertiaPlugin, NeighborTrackerPlugin,
           PixelTrackerPlugin, SecretionPlugin, SurfacePlugin, VolumePlugin]
STEPPABLES = [BoxWatcherSteppable, PIFDumperSteppable]
INITIALIZERS = [BlobInitializer, PIFInitializer, UniformInitializer]
PDESOLVERS = [DiffusionSolverFE, KernelDiffusionSolver, ReactionDiffusionSolverFE, SteadyStateDiffusionSolver]


def _spec_label(cls) -> str:
    rn = cls.__dict__.get("registered_name")
    return rn if isinstance(rn, str) and rn else cls.__name__


class CoreSpecsValidator:
    """The checks behind ``spec.validate(*specs)``."""

    @classmethod
    def validate_cell_type_names(cls, type_names, cell_type_spec: CellTypePlugin, owner: str = None) -> None:
        missing = list(dict.fromkeys(n for n in type_names if n not in cell_type_spec.cell_types))
        if missing:
            who = f"{owner}: " if owner else ""
            raise SpecValueError(f"{who}cell type(s) {missing} are not defined in the CellTypePlugin (it defines "
                                 f"{cell_type_spec.cell_types})", names=missing)

    @classmethod
    def validate_field_names(cls, *specs, field_names) -> None:
        solved = {f for s in specs if isinstance(s, _PDESolverSpecs) for f in s.field_names}
        missing = [f for f in field_names if f not in solved]
        if missing:
            raise SpecValueError(f"field(s) {missing} are not defined by any PDE solver spec", names=missing)

    @classmethod
    def validate_field_name_unique(cls, *specs, field_name: str) -> None:
        solvers = [s.registered_name for s in specs if isinstance(s, _PDESolverSpecs) and field_name in s.field_names]
        if not solvers:
            raise SpecValueError(f"field {field_name!r} is not defined by any PDE solver spec", names=[field_name])
        if len(solvers) > 1:
            raise SpecValueError(f"field {field_name!r} is defined by more than one solver: {solvers}",
                                 names=[field_name])

    @classmethod
    def validate_point(cls, pt, potts_spec: PottsCore) -> None:
        pt = _as_point3d(pt)
        errs = _Errors()
        for c in "xyz":
            with errs:
                v, n = getattr(pt, c), getattr(potts_spec, f"dim_{c}")
                if v < 0:
                    raise SpecValueError(f"point {tuple(pt)}: {c} = {v} is below 0", names=[f"{c}-min"])
                if v > n:
                    raise SpecValueError(f"point {tuple(pt)}: {c} = {v} is beyond the lattice (dim_{c} = {n})",
                                         names=[f"{c}-max"])
        errs.raise_if_any()

    @classmethod
    def validate_single_instance(cls, *specs, cls_oi: type, caller_name: str = None) -> None:
        n = sum(isinstance(s, cls_oi) for s in specs)
        if n != 1:
            msg = f"Could not validate single instance of {_spec_label(cls_oi)} (found {n})"
            if caller_name:
                msg += f" ({caller_name})"
            raise SpecValueError(msg, names=["depends_on", _spec_label(cls_oi)])


def build_xml(*specs) -> ElementCC3D:
    """The whole CC3DML document of these specs, in the order given."""
    el = PyCoreSpecsRoot().xml
    for s in specs:
        el.add_child(s.xml)
    return el


def from_xml(_xml):
    raise NotImplementedError("PyCoreSpecs.from_xml (specs read back from CC3DML) is not supported yet by cpm's "
                              "CompuCell3D layer")


def from_file(_fn: str):
    raise NotImplementedError("PyCoreSpecs.from_file (specs read back from a .cc3d/.xml file) is not supported yet "
                              "by cpm's CompuCell3D layer")


# ============================================================================ the registry (cc3d.core.CoreSpecsRegistry)
class CoreSpecsRegistry:
    """The specs of one run, by ``name`` in registration order (one of each)."""

    MASTERELEMENT = PyCoreSpecsRoot

    def __init__(self):
        self.core_specs: dict = {}
        self._injected = False

    def inject(self) -> None:
        """Make the registry the run's core specification (once; CompuCell3D's inject)."""
        if self._injected:
            return
        from . import compucellsetup
        compucellsetup.persistent_globals.cc3d_xml_2_obj_converter = XML2ObjConverterAdapter(self)
        self._injected = True

    def register_spec(self, _spec) -> None:
        if not isinstance(_spec, _PyCoreSpecsBase):
            raise TypeError(f"register_specs: {_spec!r} is not a core specs instance (cc3d.core.PyCoreSpecs)")
        if _spec.name in self.core_specs:
            raise ValueError(f"register_specs: a {type(self.core_specs[_spec.name]).__name__} spec (name "
                             f"{_spec.name!r}) is already registered; CompuCell3D takes one spec of each kind")
        self.core_specs[_spec.name] = _spec

    @property
    def xml(self) -> ElementCC3D:
        """The document; each spec remembers the element it contributed (for steer())."""
        el = self.MASTERELEMENT().xml
        for spec in self.core_specs.values():
            child = spec.xml
            el.add_child(child)
            spec._cpm_node = child.CC3DXMLElement
            line = getattr(spec, "_cpm_line", None)
            if line is not None:            # errors about this element point at its register_specs call
                for e in child.CC3DXMLElement.iter():
                    e.sourceline = line
        return el


class XML2ObjConverterAdapter:
    """``persistent_globals.cc3d_xml_2_obj_converter`` for registered specs: the XML is built
    from the specs when first asked for (at ``CompuCellSetup.run()``)."""

    def __init__(self, _registry: CoreSpecsRegistry):
        self._registry = _registry
        self._xml_tree = None

    @property
    def xmlTree(self) -> ElementCC3D:
        if self._xml_tree is None:
            self._xml_tree = self._registry.xml
        return self._xml_tree

    @property
    def root(self):
        return self.xmlTree.CC3DXMLElement

    CC3DXMLElement = root          # what cc3dml.parse.parse_element reads


class CoreSpecsAccessor:
    """``self.specs`` in a steppable: the registered specs as attributes by name (None when absent)."""

    @property
    def registry(self) -> CoreSpecsRegistry:
        from . import compucellsetup
        return compucellsetup.persistent_globals.core_specs_registry

    @property
    def spec_names(self) -> list:
        return list(self.registry.core_specs)

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        reg = self.registry
        if not reg._injected:
            return None
        return reg.core_specs.get(name)

    def __setattr__(self, name, value):
        if name in self.spec_names:
            raise AttributeError(f"Setting attribute with name {name} is illegal.")
        super().__setattr__(name, value)


def _script_line() -> Optional[int]:
    """The line of the project's main script (exec'd as cc3d.CompuCellSetup.sim_runner) now running."""
    f = sys._getframe(1)
    while f is not None:
        if f.f_globals.get("__name__") == "cc3d.CompuCellSetup.sim_runner":
            return f.f_lineno
        f = f.f_back
    return None


def _register(registry: CoreSpecsRegistry, specs, line: Optional[int] = None) -> None:
    """``CompuCellSetup.register_specs(*specs)`` (lists and tuples of specs are accepted too)."""
    if line is None:
        line = _script_line()
    for s in specs:
        if isinstance(s, (list, tuple)):
            _register(registry, s, line)
            continue
        if not isinstance(s, _PyCoreSpecsBase):
            raise TypeError(f"register_specs: {s!r} is not a core specs instance (cc3d.core.PyCoreSpecs)")
        registry.register_spec(s)
        s._cpm_line = line
    registry.inject()


# ============================================================================ steering
def _steer(spec) -> None:
    from lxml import etree
    from . import compucellsetup
    what = type(spec).__name__
    session = compucellsetup.persistent_globals.session
    if session is None:
        raise SteerableError(f"{what}.steer(): no simulation is running (steer from a steppable once "
                             f"CompuCellSetup.run() has started the simulation)")
    root = session.sim.model.xml_root
    node = getattr(spec, "_cpm_node", None)
    if root is None or node is None or node.getroottree().getroot() is not root:
        raise SteerableError(f"{what}.steer(): this spec is not part of the running simulation (register it with "
                             f"CompuCellSetup.register_specs before CompuCellSetup.run())")
    new = spec.xml.CC3DXMLElement
    if etree.tostring(new, with_tail=False) == etree.tostring(node, with_tail=False):
        return
    parent = node.getparent()
    new.tail = node.tail
    parent.replace(node, new)
    spec._cpm_node = new
    try:
        session.steering.apply_modules([new])
    except BaseException:
        parent.replace(new, node)
        spec._cpm_node = node
        raise

