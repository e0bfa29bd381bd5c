"""Energy terms, one module per CompuCell3D plugin.

``TERMS`` maps a canonical plugin name to a factory ``f(plugin_spec, sim) -> term``;
a term object has ``kernel(sim) -> TermKernel``.  Plugins without energy (trackers,
CellType) are absent here and cost nothing.  Adding a term = one module + one line.
"""
from __future__ import annotations


def _volume(p, sim):
    from cpm.energy.volume import VolumeTerm
    return VolumeTerm(p.params, sim.n_types, column=p.xml_name or "Volume")


def _surface(p, sim):
    from cpm.energy.surface import SurfaceTerm
    return SurfaceTerm(p.params, sim.n_types, column=p.xml_name or "Surface")


def _contact(p, sim):
    from cpm.energy.contact import ContactTerm
    return ContactTerm(p.params, sim.n_types, column=p.xml_name or "Contact")


TERMS = {
    "Volume": _volume,
    "Surface": _surface,
    "Contact": _contact,
}


def make_term(plugin_spec, sim):
    f = TERMS.get(plugin_spec.name)
    return None if f is None else f(plugin_spec, sim)
