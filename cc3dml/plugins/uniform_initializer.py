"""<Steppable Type="UniformInitializer">: a grid of square cells in boxes (§6.6)."""
from __future__ import annotations

from cpm.model.spec import UniformInitializerSpec, UniformRegion
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser


def point(ctx, el, default=(0, 0, 0)):
    if el is None:
        return default
    vals = [ctx.int_attr(el, a, unsigned=True) for a in ("x", "y", "z")]
    if any(v is None for v in vals):
        return None
    return tuple(vals)


def grid_params(ctx, region):
    gap, width = 0, 1
    g = ctx.first(region, "Gap")
    if g is not None:
        gap = ctx.int_text(g, unsigned=True)
    w = ctx.first(region, "Width")
    if w is not None:
        width = ctx.int_text(w, unsigned=True, minimum=1)
    types = None
    t = ctx.first(region, "Types")
    if t is None:
        ctx.error(region, f"<Region> needs <Types>", "list cell type names, e.g. <Types>A,B</Types>")
    elif not ctx.text(t).strip():
        types = ()      # CompuCell3D's initCellType (Uniform and Blob): no names -> type 1, no draw
    else:
        types = ctx.type_list(t, ctx.text(t))
    return gap, width, types


def parse(el, ctx):
    ctx.check_children(el, ("Region",), "the UniformInitializer steppable")
    regions = []
    if not ctx.children(el, "Region"):
        ctx.warn(el, "UniformInitializer has no <Region>: it creates no cells")
    for r in ctx.children(el, "Region"):
        ctx.check_children(r, ("BoxMin", "BoxMax", "Gap", "Width", "Types"), "a UniformInitializer Region")
        bmin_el, bmax_el = ctx.first(r, "BoxMin"), ctx.first(r, "BoxMax")
        if bmax_el is None:
            ctx.warn(r, "Region without <BoxMax> creates no cells (BoxMax defaults to 0,0,0)")
        bmin, bmax = point(ctx, bmin_el), point(ctx, bmax_el)
        gap, width, types = grid_params(ctx, r)
        ok = bmin is not None and bmax is not None
        if ok and ctx.dim is not None and any(hi > n for hi, n in zip(bmax, ctx.dim)):
            ctx.error(bmax_el, f"BoxMax {bmax} does not fit into the lattice {ctx.dim} (BoxMax is exclusive, "
                               f"at most the dimensions)")
            ok = False
        if ok and any(lo > hi for lo, hi in zip(bmin, bmax)):
            ctx.error(bmin_el if bmin_el is not None else r, f"BoxMin {bmin} exceeds BoxMax {bmax}")
            ok = False
        if ok and gap is not None and width is not None and types is not None:
            regions.append(UniformRegion(box_min=bmin, box_max=bmax, gap=gap, width=width, types=types))
    return UniformInitializerSpec(regions=regions, source=ctx.src(el))


PARSERS = [ElementParser(name="UniformInitializer", kind=STEPPABLE, parse=parse, role=ROLE_INITIALIZER,
                         requires=("VolumeTracker",), summary="grid of square cells in boxes")]
