"""<Plugin Name="OrientedContact">: Contact with CompuCell3D's orientation terms.

    <Plugin Name="OrientedContact">
        <Energy Type1="A" Type2="B">J</Energy>     symmetric, later entries win, unlisted pairs 0
        <NeighborOrder>2</NeighborOrder>           or <Depth>; default 1
        <Alpha>1.0</Alpha>                         optional (default 1)
    </Plugin>

The orientation terms read each cell's centre of mass and inertia tensor.  CompuCell3D's
OrientedContact does not load CenterOfMass or MomentOfInertia itself: without them it reads
zero sums.  This engine always tracks both for this term (the values CompuCell3D has when the
XML declares them, as every CompuCell3D demo of the plugin does).
"""
from __future__ import annotations

from cpm.model.plugins.oriented_contact import OrientedContactParams
from .base import ElementParser
from .contact import energy_table, neighborhood, require_celltype, warn_missing_pairs

NAME = "OrientedContact"
KNOWN = ("Energy", "NeighborOrder", "Depth", "Alpha")


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the OrientedContact plugin")
    require_celltype(el, ctx, NAME)
    params = OrientedContactParams(energies=energy_table(el, ctx, "Energy", "oriented contact energy"))
    neighborhood(el, ctx, params, NAME)
    a = ctx.first(el, "Alpha")
    if a is not None:
        v = ctx.float_text(a, "OrientedContact Alpha")
        if v is not None:
            params.alpha = v
    warn_missing_pairs(el, ctx, params, NAME)
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, summary="contact energy with cell-orientation terms")]
