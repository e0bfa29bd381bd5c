"""<Steppable Type="BlobInitializer">: square cells whose corners lie in a disc (§6.6)."""
from __future__ import annotations

from cpm.model.spec import BlobInitializerSpec, BlobRegion
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser
from .uniform_initializer import grid_params, point

LEGACY = ("Radius", "Width", "Gap", "CellSortInit", "Engulfment")


def parse_legacy(el, ctx):
    """The old form: top-level Radius/Width/Gap, one blob at the lattice centre, every cell type 1
    (CompuCell3D's default without <Types>), then <CellSortInit>yes</CellSortInit> types 1/2 at random."""
    if ctx.first(el, "Engulfment", warn_repeats=False) is not None:
        ctx.not_implemented(ctx.first(el, "Engulfment"), "BlobInitializer Engulfment",
                            "BlobInitializer <Engulfment> is not implemented yet", "set the types from a steppable")
    rad_el = ctx.first(el, "Radius")
    if rad_el is None:
        ctx.error(el, "the legacy BlobInitializer form needs <Radius>", "or use <Region> elements")
        return None
    radius = ctx.int_text(rad_el, "Radius", unsigned=True)
    if radius is not None and ctx.dim is not None and not (0 < radius and 2 * radius < ctx.dim[0] - 2):
        ctx.error(rad_el, f"Radius {radius} must be > 0 with 2*Radius < x dimension - 2 "
                          f"(= {ctx.dim[0] - 2})", "CompuCell3D rejects this radius")
        return None
    gap = width = None
    if (g := ctx.first(el, "Gap")) is not None:
        gap = ctx.int_text(g, "Gap", unsigned=True)
    if (w := ctx.first(el, "Width")) is not None:
        width = ctx.int_text(w, "Width", unsigned=True, minimum=1)
    if radius is None or ctx.dim is None:
        return None
    center = tuple(int(d) // 2 for d in ctx.dim)
    region = BlobRegion(center=center, radius=radius, gap=0 if gap is None else gap,
                        width=1 if width is None else width, types=())
    sort_el = ctx.first(el, "CellSortInit")
    cell_sort = sort_el is not None and ctx.text(sort_el).strip() in ("yes", "Yes")
    if 1 not in ctx.types.values() or (cell_sort and 2 not in ctx.types.values()):
        ctx.error(el, "the legacy BlobInitializer form makes cells of type 1" + (" and 2" if cell_sort else ""),
                  "define those type ids in the CellType plugin, or use <Region> with <Types>")
        return None
    return BlobInitializerSpec(regions=[region], source=ctx.src(el), cell_sort_init=cell_sort)


def parse(el, ctx):
    ctx.check_children(el, ("Region",), "the BlobInitializer steppable", ignored=LEGACY)
    legacy = [c for c in LEGACY if ctx.first(el, c, warn_repeats=False) is not None]
    if legacy and not ctx.children(el, "Region"):
        return parse_legacy(el, ctx)
    if legacy:
        ctx.warn(ctx.first(el, legacy[0]), "BlobInitializer: top-level " + ", ".join(legacy)
                 + " ignored because <Region> elements are given (as CompuCell3D)")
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
