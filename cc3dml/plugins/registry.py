"""The parser registry: CompuCell3D element names -> :class:`ElementParser`.

The parser modules are the ones the plugin descriptors name (cpm/model/plugins/): each
defines ``PARSERS = [ElementParser(...)]``, one per descriptor that names it (checked here).
Adding a plugin adds a descriptor and a parser module; no table in this file changes.
Names of CompuCell3D plugins without a descriptor come from ``known.py`` ("not implemented
yet" instead of "unknown plugin").
"""
from __future__ import annotations

import importlib
from typing import Optional

from cpm.model import plugins as descriptors
from .base import PLUGIN, STEPPABLE, ElementParser
from .known import NOT_IMPLEMENTED_PLUGINS, NOT_IMPLEMENTED_STEPPABLES

_BY_KIND: Optional[dict[str, dict[str, ElementParser]]] = None
_CANONICAL: dict[str, ElementParser] = {}


def parser_modules() -> tuple[str, ...]:
    """The dotted parser modules the descriptors name, each once, in descriptor order."""
    return tuple(dict.fromkeys(d.parser for d in descriptors.descriptors()))


def _load() -> dict[str, dict[str, ElementParser]]:
    global _BY_KIND
    if _BY_KIND is None:
        table: dict[str, dict[str, ElementParser]] = {PLUGIN: {}, STEPPABLE: {}}
        for mod in parser_modules():
            m = importlib.import_module(mod)
            for p in m.PARSERS:
                d = descriptors.get(p.name, p.kind)
                if d is None or d.parser != mod:
                    raise RuntimeError(f"cc3dml registry: {mod} parses {p.kind} {p.name!r}, which no plugin "
                                       f"descriptor (cpm/model/plugins/) names with parser={mod!r}")
                for n in p.names:
                    if n in table[p.kind]:
                        raise RuntimeError(f"cc3dml registry: {p.kind} name {n!r} registered twice")
                    table[p.kind][n] = p
                if p.kind == PLUGIN:
                    _CANONICAL[p.name] = p
        missing = [d.name for d in descriptors.descriptors() if d.name not in table[d.kind]]
        if missing:
            raise RuntimeError(f"cc3dml registry: no parser for the descriptors {missing}")
        _BY_KIND = table
    return _BY_KIND


def register(parser: ElementParser, replace: bool = False) -> None:
    """Add a parser at run time (normally a plugin descriptor names its parser module)."""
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
