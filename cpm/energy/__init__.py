"""Energy terms, one module per CompuCell3D plugin.

A plugin's descriptor (cpm/model/plugins/) names its term module; the module defines
``make_term(plugin_spec, sim)`` and its :class:`cpm.energy.term.Term` subclass (name, kernel,
declared hooks).  Plugins without energy (trackers, CellType) have no term module and cost
nothing.  Adding a term = its module + ``term=`` in its descriptor; no table here.
"""
from __future__ import annotations

from cpm.model import plugins


def make_term(plugin_spec, sim):
    """The energy term of ``plugin_spec`` in ``sim``, or None for a plugin without energy."""
    d = plugins.get(plugin_spec.name)
    if d is None or d.term is None:
        return None
    return plugins.resolve(d.term).make_term(plugin_spec, sim)


def term_names() -> frozenset:
    """Canonical names of the plugins that have an energy term in this engine."""
    return frozenset(d.name for d in plugins.descriptors() if d.term)
