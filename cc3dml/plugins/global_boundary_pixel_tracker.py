"""<Plugin Name="GlobalBoundaryPixelTracker">: the set of all boundary pixels that CompuCell3D's
BoundaryWalker algorithm draws from (cpm/model/plugins/global_boundary_pixel_tracker.py: why it
needs no state in cpm).

    <Plugin Name="GlobalBoundaryPixelTracker">
        <NeighborOrder>2</NeighborOrder>       or <Depth>1.5</Depth> (wins, as in CompuCell3D)
    </Plugin>
"""
from __future__ import annotations

from cpm.model.plugins.global_boundary_pixel_tracker import GlobalBoundaryPixelTrackerParams
from .base import ElementParser

NAME = "GlobalBoundaryPixelTracker"


def parse(el, ctx):
    ctx.check_children(el, ("Depth", "NeighborOrder"), "the GlobalBoundaryPixelTracker plugin")
    params = GlobalBoundaryPixelTrackerParams()
    depth_el = ctx.first(el, "Depth")
    order_el = ctx.first(el, "NeighborOrder")
    if depth_el is not None:
        d = ctx.float_text(depth_el, f"{NAME} Depth", positive=True)
        params.depth = d
        n = ctx.order_from_distance(depth_el, d, f"{NAME} Depth")
        if n is not None:
            params.neighbor_order = n
        if order_el is not None:
            ctx.warn(order_el, f"{NAME} NeighborOrder is ignored because Depth is given (CompuCell3D uses Depth)")
    elif order_el is not None:
        n = ctx.int_text(order_el, f"{NAME} NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n
    return params


PARSERS = [ElementParser(name=NAME, parse=parse,
                         summary="all boundary pixels (read by the BoundaryWalker algorithm only)")]
