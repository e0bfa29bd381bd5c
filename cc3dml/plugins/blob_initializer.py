"""<Steppable Type="BlobInitializer">: square cells whose corners lie in a disc (§6.6)."""
from __future__ import annotations

from ..spec import BlobInitializerSpec, BlobRegion
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser
from .uniform_initializer import grid_params, point

LEGACY = ("Radius", "Width", "Gap", "CellSortInit", "Engulfment")


def parse(el, ctx):
    ctx.check_children(el, ("Region",), "the BlobInitializer steppable", ignored=LEGACY)
    legacy = [c for c in LEGACY if ctx.first(el, c, warn_repeats=False) is not None]
    if legacy:
        ctx.not_implemented(ctx.first(el, legacy[0]), "BlobInitializer legacy form",
                            "the legacy BlobInitializer form (top-level " + ", ".join(legacy)
                            + ") is not implemented yet", "use <Region> elements")
    regions = []
    for r in ctx.children(el, "Region"):
        ctx.check_children(r, ("Center", "Radius", "Gap", "Width", "Types"), "a BlobInitializer Region")
        c_el = ctx.first(r, "Center")
        center = None
        if c_el is None:
            ctx.error(r, "<Region> needs <Center x= y= z=/>")
        else:
            center = point(ctx, c_el)
        rad_el = ctx.first(r, "Radius")
        radius = None
        if rad_el is None:
            ctx.error(r, "<Region> needs <Radius>")
        else:
            radius = ctx.int_text(rad_el, "Radius", unsigned=True)
            if radius is not None and ctx.dim is not None and not (0 < radius and 2 * radius < ctx.dim[0] - 2):
                ctx.error(rad_el, f"Radius {radius} must be > 0 with 2*Radius < x dimension - 2 "
                                  f"(= {ctx.dim[0] - 2})", "CompuCell3D rejects this radius")
                radius = None
        gap, width, types = grid_params(ctx, r)
        if None not in (center, radius, gap, width, types):
            regions.append(BlobRegion(center=center, radius=radius, gap=gap, width=width, types=types))
    return BlobInitializerSpec(regions=regions, source=ctx.src(el))


PARSERS = [ElementParser(name="BlobInitializer", kind=STEPPABLE, parse=parse, role=ROLE_INITIALIZER,
                         requires=("VolumeTracker",), summary="disc of square cells")]
