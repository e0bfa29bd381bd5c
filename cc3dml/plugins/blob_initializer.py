"""<Steppable Type="BlobInitializer">: square cells whose corners lie in a disc (§6.6); the legacy form's
<CellSortInit> and <Engulfment> (applied in that order after the blob, cpm/io/initializers.py)."""
from __future__ import annotations

from cpm.model.initializer_specs import Engulfment
from cpm.model.spec import BlobInitializerSpec, BlobRegion
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser
from .uniform_initializer import grid_params, point

LEGACY = ("Radius", "Width", "Gap", "CellSortInit", "Engulfment")


def parse_legacy(el, ctx):
    """The old form: top-level Radius/Width/Gap, one blob at the lattice centre, every cell type 1
    (CompuCell3D's default without <Types>), then <CellSortInit>yes</CellSortInit> types 1/2 at random."""
    engulfment = None
    if (eng_el := ctx.first(el, "Engulfment")) is not None:
        engulfment = parse_engulfment(eng_el, ctx)
        if engulfment is None:
            return None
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
    return BlobInitializerSpec(regions=[region], source=ctx.src(el), cell_sort_init=cell_sort, engulfment=engulfment)


def parse_engulfment(el, ctx):
    """<Engulfment BottomType= TopType= EngulfmentCutoff= EngulfmentCoordinate=/>: all four required
    (CompuCell3D reads each); a coordinate other than x/y/z (any case) leaves every cell type 1."""
    bottom = ctx.type_id(el, ctx.attr(el, "BottomType"), "BottomType cell type")
    top = ctx.type_id(el, ctx.attr(el, "TopType"), "TopType cell type")
    cutoff = ctx.int_attr(el, "EngulfmentCutoff", unsigned=True)
    coord = ctx.attr(el, "EngulfmentCoordinate")
    if None in (bottom, top, cutoff, coord):
        return None
    axis = {"x": 0, "y": 1, "z": 2}.get(coord.lower()) if len(coord) == 1 else None
    if axis is None:
        ctx.warn(el, f"EngulfmentCoordinate {coord!r} is not x, y or z: every cell gets type 1 (as CompuCell3D)")
    return Engulfment(bottom_type=bottom, top_type=top, cutoff=cutoff, axis=axis)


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
