"""<Plugin Name="ContactInternal"> and <Plugin Name="ContactCompartment"> (compartmental cells).

Cells with one clusterId are the compartments of one cell.  ContactInternal adds
``<Energy Type1= Type2=>`` between compartments of one cluster (Contact skips those
pairs).  ContactCompartment is both in one plugin: ``<Energy>`` between different
clusters or with Medium, ``<InternalEnergy>`` within a cluster.  Neighbourhood as
Contact (``<Depth>`` wins over ``<NeighborOrder>``, default 1).  CompuCell3D 4.x's
ContactCompartment never reads ``WeightEnergyByDistance`` (its weighted branch is
unreachable), so it is accepted with a warning and ignored.
"""
from __future__ import annotations

from cpm.model.spec import ContactCompartmentParams, ContactInternalParams
from .base import ElementParser
from .contact import energy_table, neighborhood, require_celltype, warn_missing_pairs

INTERNAL_KNOWN = ("Energy", "NeighborOrder", "Depth", "WeightEnergyByDistance")
COMPARTMENT_KNOWN = ("Energy", "InternalEnergy", "NeighborOrder", "Depth", "WeightEnergyByDistance")


def parse_internal(el, ctx):
    ctx.check_children(el, INTERNAL_KNOWN, "the ContactInternal plugin")
    require_celltype(el, ctx, "ContactInternal")
    params = ContactInternalParams(energies=energy_table(el, ctx, "Energy", "internal contact energy"))
    neighborhood(el, ctx, params, "ContactInternal")
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    return params


def parse_compartment(el, ctx):
    ctx.check_children(el, COMPARTMENT_KNOWN, "the ContactCompartment plugin")
    require_celltype(el, ctx, "ContactCompartment")
    params = ContactCompartmentParams(
        energies=energy_table(el, ctx, "Energy", "contact energy"),
        internal_energies=energy_table(el, ctx, "InternalEnergy", "internal contact energy"))
    neighborhood(el, ctx, params, "ContactCompartment")
    w = ctx.first(el, "WeightEnergyByDistance")
    if w is not None:
        ctx.warn(w, "ContactCompartment ignores WeightEnergyByDistance (CompuCell3D never reads it "
                    "for this plugin)", "use Contact with ContactInternal for distance weighting")
    warn_missing_pairs(el, ctx, params, "ContactCompartment")
    return params


PARSERS = [
    ElementParser(name="ContactInternal", parse=parse_internal,
                  summary="adhesion between compartments of one cluster"),
    ElementParser(name="ContactCompartment", parse=parse_compartment,
                  summary="adhesion between clusters and within a cluster (compartments)"),
]
