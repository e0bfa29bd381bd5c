"""One descriptor per CompuCell3D plugin or C++ steppable, registered once.

A descriptor module in this package (one per plugin family, named like its parser module)
declares ``PLUGINS = (Plugin(...), ...)``.  :func:`descriptors` reads every module of the
package, so adding a plugin edits no central table: a descriptor module here, a parser module
in ``cc3dml/plugins/``, an energy term module in ``cpm/energy/`` (and, only for a plugin with
CompuCell3D Python methods, a facade module in ``steppables/facades/``).

The model layer imports nothing above it, so a descriptor names the other layers' parts by
dotted path and each layer resolves its own part when it needs it:

    parser      module of ``cc3dml.plugins`` holding the ElementParser named ``name``
    term        module of ``cpm.energy`` with ``make_term(plugin_spec, sim) -> term or None``
    facade      ``"module:callable"`` in ``steppables``: ``callable(session, term)`` returns the
                object steppables see as ``self.<name>_plugin`` (term is None for trackers)
    specs       the PyCoreSpecs class name in ``steppables.corespecs`` (CompuCell3D's
                ``cc3d.core.PyCoreSpecs``) whose ``registered_name`` is ``name``
    attributes  the SteppableBasePy attributes holding the plugin's handle (default: CompuCell3D's
                rule, ``volume_tracker_plugin`` and ``volumeTrackerPlugin`` for VolumeTracker)

``tests/unit/test_plugin_descriptors.py`` checks every path resolves and agrees with its part.
"""
from __future__ import annotations

import importlib
import pkgutil
import re
from dataclasses import dataclass
from typing import Optional

PLUGIN = "Plugin"           # <Plugin Name=...>
STEPPABLE = "Steppable"     # <Steppable Type=...>


@dataclass(frozen=True)
class Plugin:
    name: str                               # CompuCell3D's canonical name (PluginSpec.name)
    parser: str                             # dotted module of the parser (front end)
    kind: str = PLUGIN
    term: Optional[str] = None              # dotted module with make_term (engine); None: no energy
    facade: Optional[str] = None            # "module:callable" (steppables); None: the term itself
    specs: Optional[str] = None             # PyCoreSpecs class name
    attributes: Optional[tuple[str, ...]] = None

    @property
    def handle_attributes(self) -> tuple[str, ...]:
        if self.attributes is not None:
            return self.attributes
        return default_attributes(self.name)


def default_attributes(name: str) -> tuple[str, ...]:
    """CompuCell3D's two spellings of a plugin handle: ``neighbor_tracker_plugin``,
    ``neighborTrackerPlugin`` for NeighborTracker (digits start a new word: Polarization23 ->
    ``polarization_23_plugin``)."""
    snake = re.sub(r"(?<=[a-z])(?=[A-Z0-9])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name).lower()
    return (f"{snake}_plugin", f"{name[0].lower()}{name[1:]}Plugin")


_ALL: Optional[tuple[Plugin, ...]] = None
_BY_NAME: dict[tuple[str, str], Plugin] = {}


def descriptors() -> tuple[Plugin, ...]:
    """Every descriptor, in module-name order then declaration order (stable across runs)."""
    global _ALL
    if _ALL is None:
        found = []
        for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
            mod = importlib.import_module(f"{__name__}.{info.name}")
            for d in getattr(mod, "PLUGINS", ()):
                key = (d.kind, d.name)
                if key in _BY_NAME:
                    raise RuntimeError(f"plugin descriptor {d.kind} {d.name!r} declared twice "
                                       f"(cpm/model/plugins/{info.name}.py and another module)")
                _BY_NAME[key] = d
                found.append(d)
        _ALL = tuple(found)
    return _ALL


def get(name: str, kind: str = PLUGIN) -> Optional[Plugin]:
    """The descriptor of canonical name ``name`` (None: no such plugin in this engine)."""
    descriptors()
    return _BY_NAME.get((kind, name))


def resolve(path: str):
    """The object a ``"module:attr"`` or ``"module"`` path names (imported on first use)."""
    mod, _, attr = path.partition(":")
    m = importlib.import_module(mod)
    return getattr(m, attr) if attr else m
