"""The parser registry: CompuCell3D element names -> :class:`ElementParser`.

To add a plugin: write ``cc3dml/plugins/<name>.py`` with ``PARSERS = [ElementParser(...)]``,
add the module name to :data:`MODULES`, and delete the name from ``known.py``.
"""
from __future__ import annotations

import importlib
from typing import Optional

from .base import PLUGIN, STEPPABLE, ElementParser
from .known import NOT_IMPLEMENTED_PLUGINS, NOT_IMPLEMENTED_STEPPABLES

MODULES: tuple[str, ...] = (
    "celltype",
    "volume",
    "surface",
    "contact",
    "contact_compartment",
    "polarization",
    "trackers",
    "secretion",
    "pif_initializer",
    "uniform_initializer",
    "blob_initializer",
    "length_constraint",
    "connectivity",
    "external_potential",
    "focal_point_plasticity",
    "diffusion_solver_fe",
    "reaction_diffusion_solver_fe",
    "chemotaxis",
    "adhesion_flex",
    "contact_local_product",
    "contact_multi_cad",
    "contact_local_flex",
    "implicit_motility",
    "bias_vector_steppable",
)

_BY_KIND: Optional[dict[str, dict[str, ElementParser]]] = None
_CANONICAL: dict[str, ElementParser] = {}


def _load() -> dict[str, dict[str, ElementParser]]:
    global _BY_KIND
    if _BY_KIND is None:
        table: dict[str, dict[str, ElementParser]] = {PLUGIN: {}, STEPPABLE: {}}
        for mod in MODULES:
            m = importlib.import_module(f"{__package__}.{mod}")
            for p in m.PARSERS:
                for n in p.names:
                    if n in table[p.kind]:
                        raise RuntimeError(f"cc3dml registry: {p.kind} name {n!r} registered twice")
                    table[p.kind][n] = p
                if p.kind == PLUGIN:
                    _CANONICAL[p.name] = p
        _BY_KIND = table
    return _BY_KIND


def register(parser: ElementParser, replace: bool = False) -> None:
    """Add a parser at run time (normally parsers are listed in MODULES)."""
    table = _load()[parser.kind]
    for n in parser.names:
        if n in table and not replace:
            raise ValueError(f"{parser.kind} {n!r} already has a parser")
    for n in parser.names:
        table[n] = parser
    if parser.kind == PLUGIN:
        _CANONICAL[parser.name] = parser


def lookup(kind: str, name: str) -> Optional[ElementParser]:
    """The parser for ``<Plugin Name=name>`` (kind "Plugin") or ``<Steppable Type=name>``."""
    return _load()[kind].get(name)


def plugin_by_canonical(name: str) -> Optional[ElementParser]:
    _load()
    return _CANONICAL.get(name)


def implemented(kind: str) -> list[str]:
    return list(_load()[kind])


def not_implemented(kind: str) -> dict[str, str]:
    """Known CompuCell3D names without a parser (name -> feature reported)."""
    table = NOT_IMPLEMENTED_PLUGINS if kind == PLUGIN else NOT_IMPLEMENTED_STEPPABLES
    have = _load()[kind]
    return {k: v for k, v in table.items() if k not in have}


def all_known(kind: str) -> list[str]:
    """Every name CompuCell3D knows for this kind (implemented or not)."""
    return implemented(kind) + [n for n in not_implemented(kind) if n not in _load()[kind]]
