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


def _contact_internal(p, sim):
    from cpm.energy.contact_internal import ContactInternalTerm
    return ContactInternalTerm(p.params, sim.n_types)


def _contact_compartment(p, sim):
    from cpm.energy.contact_compartment import ContactCompartmentTerm
    return ContactCompartmentTerm(p.params, sim.n_types)


def _cell_orientation(p, sim):
    from cpm.energy.cell_orientation import CellOrientationTerm
    return CellOrientationTerm(p.params)


def _adhesion_flex(p, sim):
    from cpm.energy.adhesion_flex import AdhesionFlexTerm
    return AdhesionFlexTerm(p.params, sim, column=p.xml_name or "AdhesionFlex")


def _contact_local_product(p, sim):
    from cpm.energy.contact_local_product import ContactLocalProductTerm
    return ContactLocalProductTerm(p.params, sim, column=p.xml_name or "ContactLocalProduct")


def _contact_multi_cad(p, sim):
    from cpm.energy.contact_multi_cad import ContactMultiCadTerm
    return ContactMultiCadTerm(p.params, sim, column=p.xml_name or "ContactMultiCad")


def _contact_local_flex(p, sim):
    from cpm.energy.contact_local_flex import ContactLocalFlexTerm
    return ContactLocalFlexTerm(p.params, sim, column=p.xml_name or "ContactLocalFlex")


def _length_constraint(p, sim):
    from cpm.energy.length_constraint import NAME, LengthConstraintTerm
    column = p.xml_name if p.xml_name == "LengthConstraintLocalFlex" else NAME
    return LengthConstraintTerm(p.params, sim.n_types, sim.lattice.dims,
                                float32=sim.semantics.length_constraint_float32, column=column, sim=sim)


def _connectivity(p, sim):
    from cpm.energy.connectivity import ConnectivityTerm
    return ConnectivityTerm(p.params, sim.lattice.dims, sim.semantics.connectivity_fixed_penalty,
                            penalty=getattr(p.params, "override", None))


def _connectivity_global(p, sim):
    from cpm.energy.connectivity_global import ConnectivityGlobalTerm
    return ConnectivityGlobalTerm(p.params, sim.n_types, sim.lattice.dims, sim.lattice.n_sites)


def _external_potential(p, sim):
    from cpm.energy.external_potential import ExternalPotentialTerm
    return ExternalPotentialTerm(p.params, sim.n_types, sim.lattice.dims, sim.lattice.periodic_arr)


def _implicit_motility(p, sim):
    from cpm.energy.implicit_motility import ImplicitMotilityTerm
    return ImplicitMotilityTerm(p.params, sim.n_types)


def _chemotaxis(p, sim):
    from cpm.energy.chemotaxis import ChemotaxisTerm
    return ChemotaxisTerm(p.params, sim)


def _focal_point_plasticity(p, sim):
    from cpm.energy.focal_point_plasticity import FocalPointPlasticityTerm
    return FocalPointPlasticityTerm(p.params, sim, column=p.xml_name or "FocalPointPlasticity")


TERMS = {
    "Volume": _volume,
    "Surface": _surface,
    "Contact": _contact,
    "ContactInternal": _contact_internal,
    "ContactCompartment": _contact_compartment,
    "CellOrientation": _cell_orientation,
    "FocalPointPlasticity": _focal_point_plasticity,
    "LengthConstraint": _length_constraint,
    "Connectivity": _connectivity,
    "ConnectivityGlobal": _connectivity_global,
    "ExternalPotential": _external_potential,
    "ImplicitMotility": _implicit_motility,
    "Chemotaxis": _chemotaxis,
    "AdhesionFlex": _adhesion_flex,
    "ContactLocalProduct": _contact_local_product,
    "ContactMultiCad": _contact_multi_cad,
    "ContactLocalFlex": _contact_local_flex,
}


def make_term(plugin_spec, sim):
    f = TERMS.get(plugin_spec.name)
    return None if f is None else f(plugin_spec, sim)
