"""The ``cc3d`` compatibility modules, installed in ``sys.modules`` only while a project
(or a ``cpm exec`` script) runs.

There is no top-level ``cc3d`` package in this repository, so nothing can shadow a real
CompuCell3D installation.  :func:`aliases` installs:

================================  ==============================================
``cc3d``                          package (``__version__``, the submodules)
``cc3d.CompuCellSetup``           :mod:`steppables.compucellsetup`
``cc3d.CompuCellSetup.CC3DCaller`` :mod:`steppables.caller`
``cc3d.CompuCellSetup.sim_runner`` :mod:`steppables.project`
``cc3d.core``                     package
``cc3d.core.PySteppables``        :mod:`steppables.pysteppables`
``cc3d.core.SteppablePy``         ``SteppablePy``
``cc3d.core.iterators``           :mod:`steppables.iterators`
``cc3d.core.XMLUtils``            ``ElementCC3D`` (:mod:`cc3dml.xmlutils`), ``dictionaryToMapStrStr``
``cc3d.core.XMLDomUtils``         :mod:`steppables.xmlsteer`
``cc3d.core.PyCoreSpecs``         :mod:`steppables.corespecs` (core specs built in Python)
``cc3d.core.CoreSpecsRegistry``   its registry and ``self.specs`` accessor
``cc3d.core.enums``               field-type constants
``cc3d.core.SteeringParam``       :mod:`steppables.steering_param` (``SteeringParam``, headless)
``cc3d.core.Validation``          package: ``PDESuiteTest``, ``sanity_checkers`` (:mod:`steppables.validation`)
``cc3d.cpp``                      package
``cc3d.cpp.CompuCell``            :mod:`steppables.compucell`
``cc3d.cpp.PlayerPython``         :mod:`steppables.player_python` (Player settings: no-ops, said once)
================================  ==============================================

Any other ``cc3d.*`` import raises ModuleNotFoundError saying it is not supported yet.
On exit every ``cc3d`` entry is removed and whatever was in ``sys.modules`` before is
put back.  The context manager nests (CC3DCaller inside ``cpm exec``).
"""
from __future__ import annotations

import importlib.abc
import sys
import threading
import types
from contextlib import contextmanager

CC3D_VERSION = "4.8.0"       # the CompuCell3D API level this layer follows (cc3d-semantics)

_lock = threading.RLock()
_depth = 0
_saved: dict = {}
_finder = None
_added_paths: list = []


def _is_cc3d(name: str) -> bool:
    return name == "cc3d" or name.startswith("cc3d.")


def _package(name, doc):
    m = types.ModuleType(name, doc)
    m.__path__ = []          # a package, so unknown submodules reach the finder below
    m.__package__ = name
    return m


def build_modules() -> dict:
    from cc3dml import xmlutils as _xu
    from . import base, caller, compucell, compucellsetup, corespecs, iterators, player_python, project, pysteppables
    from . import steering_param, validation, xmlsteer

    cc3d = _package("cc3d", "cpm's CompuCell3D compatibility layer (installed only while a project runs)")
    cc3d.__version__ = CC3D_VERSION
    cc3d.__cpm_compat__ = True
    core = _package("cc3d.core", "cpm: cc3d.core")
    cpp = _package("cc3d.cpp", "cpm: cc3d.cpp")

    xml_utils = types.ModuleType("cc3d.core.XMLUtils", "cpm: ElementCC3D and XML helpers")
    xml_utils.ElementCC3D = _xu.ElementCC3D
    xml_utils.dictionaryToMapStrStr = pysteppables.dictionaryToMapStrStr
    xml_utils.CC3DXMLListPy = list

    steppable_py = types.ModuleType("cc3d.core.SteppablePy", "cpm: SteppablePy")
    steppable_py.SteppablePy = base.SteppablePy

    enums = types.ModuleType("cc3d.core.enums", "cpm: field-type constants")
    for n in ("CELL_FIELD", "CON_FIELD", "SCALAR_FIELD", "SCALAR_FIELD_CELL_LEVEL", "VECTOR_FIELD",
              "VECTOR_FIELD_CELL_LEVEL", "SCALAR_FIELD_NPY", "VECTOR_FIELD_NPY", "CUSTOM_FIELD",
              "SHARED_SCALAR_NUMPY_FIELD", "SHARED_VECTOR_NUMPY_FIELD"):
        setattr(enums, n, getattr(pysteppables, n))

    specs_registry = types.ModuleType("cc3d.core.CoreSpecsRegistry", "cpm: the core specs registry")
    for n in ("CoreSpecsRegistry", "XML2ObjConverterAdapter", "CoreSpecsAccessor"):
        setattr(specs_registry, n, getattr(corespecs, n))

    validation_pkg = _package("cc3d.core.Validation", "cpm: the PDE solver test suite (steppables.validation)")
    suite = types.ModuleType("cc3d.core.Validation.PDESuiteTest", "cpm: PDESuiteTestSteppable (headless)")
    for n in ("PDESuiteTestSteppable", "analytic_lambda_factory_0", "analytic_lambda_factory_1",
              "lambda_analytic_factory_2"):
        setattr(suite, n, getattr(validation, n))
    checkers = types.ModuleType("cc3d.core.Validation.sanity_checkers", "cpm: identifier checks")
    checkers.validate_cc3d_entity_identifier = validation.validate_cc3d_entity_identifier
    validation_pkg.PDESuiteTest, validation_pkg.sanity_checkers = suite, checkers

    mods = {
        "cc3d": cc3d,
        "cc3d.CompuCellSetup": compucellsetup,
        "cc3d.CompuCellSetup.CC3DCaller": caller,
        "cc3d.CompuCellSetup.sim_runner": project,
        "cc3d.core": core,
        "cc3d.core.PySteppables": pysteppables,
        "cc3d.core.SteppablePy": steppable_py,
        "cc3d.core.iterators": iterators,
        "cc3d.core.XMLUtils": xml_utils,
        "cc3d.core.XMLDomUtils": xmlsteer,
        "cc3d.core.enums": enums,
        "cc3d.core.PyCoreSpecs": corespecs,
        "cc3d.core.CoreSpecsRegistry": specs_registry,
        "cc3d.core.SteeringParam": steering_param,
        "cc3d.core.Validation": validation_pkg,
        "cc3d.core.Validation.PDESuiteTest": suite,
        "cc3d.core.Validation.sanity_checkers": checkers,
        "cc3d.cpp": cpp,
        "cc3d.cpp.CompuCell": compucell,
        "cc3d.cpp.PlayerPython": player_python,
    }
    return mods


class _Refuse(importlib.abc.MetaPathFinder):
    """Answers every other ``cc3d.*`` import with a clear 'not supported yet'."""

    def __init__(self, provided):
        self.provided = sorted(provided)

    def find_spec(self, fullname, path=None, target=None):
        if _is_cc3d(fullname) and fullname not in sys.modules:
            raise ModuleNotFoundError(
                f"{fullname} is not supported yet by cpm's CompuCell3D compatibility layer "
                f"(it provides {', '.join(self.provided)})", name=fullname)
        return None


@contextmanager
def aliases():
    """Install the ``cc3d`` modules for the duration of the block (re-entrant)."""
    global _depth, _saved, _finder
    with _lock:
        if _depth == 0:
            _saved = {k: v for k, v in sys.modules.items() if _is_cc3d(k)}
            for k in _saved:
                del sys.modules[k]
            mods = build_modules()
            _install_paths(mods)
            sys.modules.update(mods)
            _finder = _Refuse(mods)
            sys.meta_path.insert(0, _finder)
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                for k in [k for k in sys.modules if _is_cc3d(k)]:
                    del sys.modules[k]
                sys.modules.update(_saved)
                _saved = {}
                if _finder in sys.meta_path:
                    sys.meta_path.remove(_finder)
                _finder = None
                _remove_paths()


def _install_paths(mods):
    """Parents get their children as attributes; real modules used as packages get a ``__path__``."""
    _added_paths.clear()
    for name, m in mods.items():
        if "." in name:
            parent_name, child = name.rsplit(".", 1)
            parent = mods[parent_name]
            if child not in parent.__dict__:
                setattr(parent, child, m)
                _added_paths.append((parent, child))
        if any(k.startswith(name + ".") for k in mods) and not hasattr(m, "__path__"):
            m.__path__ = []
            _added_paths.append((m, "__path__"))


def _remove_paths():
    for obj, attr in _added_paths:
        try:
            delattr(obj, attr)
        except AttributeError:
            pass
    _added_paths.clear()


def installed() -> bool:
    return _depth > 0
