"""<Plugin Name="ConvergentExtension">: cells pulled into line with their neighbours' orientation.

    <Plugin Name="ConvergentExtension">
        <Alpha Type="Condensing">0.99</Alpha>      one per type; types not listed take no part
        <NeighborOrder>2</NeighborOrder>           or <Depth>; default 1
    </Plugin>

A type given twice keeps its first <Alpha> (CompuCell3D inserts into a map).  The plugin
loads MomentOfInertia (which loads CenterOfMass) in its init.
"""
from __future__ import annotations

from cpm.model.plugins.convergent_extension import ConvergentExtensionParams
from .base import ElementParser
from .contact import neighborhood, require_celltype

NAME = "ConvergentExtension"
KNOWN = ("Alpha", "NeighborOrder", "Depth")


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ConvergentExtension plugin")
    require_celltype(el, ctx, NAME)
    params = ConvergentExtensionParams()
    first: dict[str, int] = {}
    for a in ctx.children(el, "Alpha"):
        name = ctx.attr(a, "Type")
        tid = ctx.type_id(a, name)
        v = ctx.float_text(a, f"ConvergentExtension Alpha {name}")
        if tid is None or v is None:
            continue
        if name in first:
            ctx.warn(a, f"Alpha of type {name} is given again: the first one (line {first[name]}) is used, "
                        "as in CompuCell3D")
            continue
        first[name] = a.sourceline
        params.alpha[tid] = v
    neighborhood(el, ctx, params, NAME)
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, requires=("MomentOfInertia",),
                         summary="convergent extension (orientation alignment of neighbouring cells)")]
