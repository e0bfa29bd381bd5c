"""Passive trackers (no energy): CenterOfMass, VolumeTracker, SurfaceTracker,
NeighborTracker, PixelTracker, BoundaryPixelTracker, MomentOfInertia (§5)."""
from __future__ import annotations

from ..context import element_children
from cpm.model.spec import BoundaryPixelTrackerParams, SurfaceTrackerParams
from .base import ElementParser


def _no_params(known=()):
    def parse(el, ctx):
        ctx.check_children(el, known, f"the {el.get('Name')} plugin")
        return None
    return parse


def parse_surface_tracker(el, ctx):
    ctx.check_children(el, ("NeighborOrder", "MaxNeighborOrder", "MaxNeighborDistance"),
                       "the SurfaceTracker plugin")
    params = SurfaceTrackerParams()
    # CompuCell3D's precedence: NeighborOrder, then MaxNeighborOrder, then MaxNeighborDistance
    for tag in ("NeighborOrder", "MaxNeighborOrder"):
        e = ctx.first(el, tag)
        if e is not None:
            n = ctx.int_text(e, f"SurfaceTracker {tag}", unsigned=True, minimum=1)
            if n is not None:
                params.neighbor_order = n
            break
    else:
        e = ctx.first(el, "MaxNeighborDistance")
        if e is not None:
            d = ctx.float_text(e, "SurfaceTracker MaxNeighborDistance", positive=True)
            n = ctx.order_from_distance(e, d, "SurfaceTracker MaxNeighborDistance")
            if n is not None:
                params.neighbor_order = n
    if "Surface" in ctx.declared and element_children(el):
        ctx.warn(el, "SurfaceTracker's parameters are ignored: Surface, declared earlier, already "
                     "loaded SurfaceTracker", "declare SurfaceTracker before Surface")
    return params


def parse_boundary_pixel_tracker(el, ctx):
    """NeighborOrder (default 1) or Depth (a distance; wins, as in CompuCell3D), and
    ``<ExtraBoundary NeighborOrder=.../>`` entries for extra boundary sets."""
    ctx.check_children(el, ("Depth", "NeighborOrder", "ExtraBoundary"), "the BoundaryPixelTracker plugin")
    params = BoundaryPixelTrackerParams()
    depth_el = ctx.first(el, "Depth")
    order_el = ctx.first(el, "NeighborOrder")
    if depth_el is not None:
        d = ctx.float_text(depth_el, "BoundaryPixelTracker Depth", positive=True)
        params.depth = d
        n = ctx.order_from_distance(depth_el, d, "BoundaryPixelTracker Depth")
        if n is not None:
            params.neighbor_order = n
        if order_el is not None:
            ctx.warn(order_el, "BoundaryPixelTracker NeighborOrder is ignored because Depth is given "
                               "(CompuCell3D uses Depth)")
    elif order_el is not None:
        n = ctx.int_text(order_el, "BoundaryPixelTracker NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n
    extra = []
    for e in ctx.children(el, "ExtraBoundary"):
        n = ctx.int_attr(e, "NeighborOrder", unsigned=True, minimum=1)
        if n is not None and n not in extra:
            extra.append(n)
    params.extra_orders = tuple(sorted(extra))
    return params


PARSERS = [
    ElementParser(name="VolumeTracker", parse=_no_params()),
    ElementParser(name="CenterOfMass", parse=_no_params(), requires=("VolumeTracker",)),
    ElementParser(name="SurfaceTracker", parse=parse_surface_tracker),
    ElementParser(name="NeighborTracker", parse=_no_params(("CheckLatticeSanityFrequency",))),
    ElementParser(name="PixelTracker", parse=_no_params(("TrackMedium", "FullInitAtStart"))),
    ElementParser(name="BoundaryPixelTracker", parse=parse_boundary_pixel_tracker),
    ElementParser(name="MomentOfInertia", parse=_no_params(), requires=("CenterOfMass",)),
]
