"""Passive trackers (no energy): CenterOfMass, VolumeTracker, SurfaceTracker,
NeighborTracker, PixelTracker, BoundaryPixelTracker, MomentOfInertia (§5)."""
from __future__ import annotations

from ..context import element_children
from ..spec import SurfaceTrackerParams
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


PARSERS = [
    ElementParser(name="VolumeTracker", parse=_no_params()),
    ElementParser(name="CenterOfMass", parse=_no_params(), requires=("VolumeTracker",)),
    ElementParser(name="SurfaceTracker", parse=parse_surface_tracker),
    ElementParser(name="NeighborTracker", parse=_no_params(("CheckLatticeSanityFrequency",))),
    ElementParser(name="PixelTracker", parse=_no_params(("TrackMedium", "FullInitAtStart"))),
    ElementParser(name="BoundaryPixelTracker", parse=_no_params(("Depth", "NeighborOrder"))),
    ElementParser(name="MomentOfInertia", parse=_no_params(), requires=("CenterOfMass",)),
]
