"""<Plugin Name="ContactLocalFlex">: Contact's XML (CompuCell3D reads the same elements).

``<Energy Type1= Type2=>J</Energy>`` (the type table every new neighbour entry starts from),
``<NeighborOrder>``/``<Depth>`` and ``<WeightEnergyByDistance/>`` as Contact.  CompuCell3D loads
NeighborTracker with it (its per-neighbour entries follow NeighborTracker's neighbour sets).
"""
from __future__ import annotations

from cpm.model.spec import ContactParams
from .base import ElementParser
from .contact import KNOWN, energy_table, neighborhood, require_celltype, warn_missing_pairs

NAME = "ContactLocalFlex"


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ContactLocalFlex plugin")
    require_celltype(el, ctx, NAME)
    params = ContactParams(energies=energy_table(el, ctx, "Energy", "contact energy"))
    neighborhood(el, ctx, params, NAME)
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    warn_missing_pairs(el, ctx, params, NAME)
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, requires=("NeighborTracker",),
                         summary="contact energy per pair of neighbouring cells")]
