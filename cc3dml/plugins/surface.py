"""<Plugin Name="Surface"> (aliases SurfaceFlex, SurfaceLocalFlex, SurfaceEnergy), §4.2.

Same mode rule as Volume; plus ScaleSurface and a NeighborOrder child that sets
SurfaceTracker's order only when SurfaceTracker is not loaded before Surface.
"""
from __future__ import annotations

from cpm.model.spec import SurfaceParams
from .base import ElementParser
from .volume import parse_target_lambda

KNOWN = ("TargetSurface", "LambdaSurface", "SurfaceEnergyParameters", "SurfaceEnergyExpression",
         "ScaleSurface", "NeighborOrder")


def parse(el, ctx):
    ctx.check_children(el, KNOWN, f"the {el.get('Name')} plugin")
    scale = 1.0
    s_el = ctx.first(el, "ScaleSurface")
    if s_el is not None:
        v = ctx.float_text(s_el, minimum=0.0)
        scale = v if v is not None else 1.0
    order = None
    n_el = ctx.first(el, "NeighborOrder")
    if n_el is not None:
        order = ctx.int_text(n_el, "Surface NeighborOrder", unsigned=True, minimum=1)
        if "SurfaceTracker" in ctx.declared:
            ctx.warn(n_el, "Surface's NeighborOrder is ignored because SurfaceTracker is declared "
                           "before Surface (CompuCell3D keeps the tracker's own order)",
                     "set MaxNeighborOrder in the SurfaceTracker plugin instead")
    return parse_target_lambda(el, ctx, quantity="Surface", params_tag="SurfaceEnergyParameters",
                               expression_tag="SurfaceEnergyExpression", cls=SurfaceParams,
                               scale=scale, neighbor_order=order)


PARSERS = [ElementParser(name="Surface", aliases=("SurfaceFlex", "SurfaceLocalFlex", "SurfaceEnergy"),
                         parse=parse, requires=("SurfaceTracker",), summary="surface constraint")]
