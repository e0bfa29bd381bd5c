"""<Steppable Type="TubeInitializer"> and <Steppable Type="PolygonInitializer"> (CompuCell3D 4.8,
cpm/io/shape_initializers.py)."""
from __future__ import annotations

from cpm.model.initializer_specs import PolygonInitializerSpec, PolygonRegion, TubeInitializerSpec, TubeRegion
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser
from .uniform_initializer import point


def _uint(ctx, region, tag, default, minimum=None):
    e = ctx.first(region, tag)
    return default if e is None else ctx.int_text(e, tag, unsigned=True, minimum=minimum)


def _types(ctx, region, what):
    t = ctx.first(region, "Types")
    if t is None:
        ctx.error(region, f"a {what} <Region> needs <Types>", "list cell type names, e.g. <Types>A,B</Types>")
        return None
    return ctx.type_list(t, ctx.text(t))


def _regions(el, ctx, what):
    regions = ctx.children(el, "Region")
    if not regions:
        ctx.warn(el, f"{what} has no <Region>: it creates no cells")
    return regions


def parse_tube(el, ctx):
    ctx.check_children(el, ("Region",), "the TubeInitializer steppable")
    out = []
    for r in _regions(el, ctx, "TubeInitializer"):
        ctx.check_children(r, ("Gap", "Width", "NumSlices", "CellShape", "Types", "InnerRadius", "OuterRadius",
                               "Extrude"), "a TubeInitializer Region")
        gap, width = _uint(ctx, r, "Gap", 0), _uint(ctx, r, "Width", 1, minimum=1)
        slices = _uint(ctx, r, "NumSlices", 8)
        inner, outer = _uint(ctx, r, "InnerRadius", 0), _uint(ctx, r, "OuterRadius", 0)
        shape = ctx.first(r, "CellShape")
        cube = shape is not None and ctx.text(shape).strip().lower() == "cube"
        types = _types(ctx, r, "TubeInitializer")
        ends = None
        ex = ctx.first(r, "Extrude")
        if ex is None:
            ctx.error(r, "a TubeInitializer <Region> needs <Extrude> with <From x= y= z=/> and <To x= y= z=/>")
        elif ctx.first(ex, "From") is None or ctx.first(ex, "To") is None:
            ctx.error(ex, "<Extrude> needs two elements: <From x= y= z=/> and <To x= y= z=/>")
        else:
            ends = point(ctx, ctx.first(ex, "From")), point(ctx, ctx.first(ex, "To"))
            if None not in ends and ends[0] == ends[1]:
                ctx.error(ex, f"<Extrude> From and To are the same point {ends[0]}: the tube has no axis")
                ends = None
        if None not in (outer, inner) and outer <= inner:
            ctx.warn(r, f"OuterRadius {outer} <= InnerRadius {inner}: this region creates no cells")
        if None in (gap, width, slices, inner, outer, types, ends) or None in ends:
            continue
        out.append(TubeRegion(from_point=ends[0], to_point=ends[1], inner_radius=inner, outer_radius=outer,
                              gap=gap, width=width, num_slices=slices if slices >= 1 else 8, cube=cube, types=types))
    return TubeInitializerSpec(regions=out, source=ctx.src(el))


def _edges(ctx, r):
    edges = []
    for group in ctx.children(r, "EdgeList"):
        for e in ctx.children(group, "Edge"):
            f, t = ctx.first(e, "From"), ctx.first(e, "To")
            if f is None or t is None:
                ctx.error(e, "<Edge> needs <From x= y=/> and <To x= y=/>")
                return None
            xy = [ctx.float_attr(p, a) for p in (f, t) for a in ("x", "y")]
            if None in xy:
                return None
            edges.append(tuple(xy))
    if len(edges) < 3:
        ctx.error(r, f"a PolygonInitializer <Region> needs at least 3 edges (<EdgeList><Edge>...), got {len(edges)}")
        return None
    return tuple(edges)


def parse_polygon(el, ctx):
    ctx.check_children(el, ("Region",), "the PolygonInitializer steppable")
    out = []
    for r in _regions(el, ctx, "PolygonInitializer"):
        ctx.check_children(r, ("Gap", "Width", "Types", "EdgeList", "Extrude"), "a PolygonInitializer Region",
                           ignored=("ExtrusionDepth",))
        if ctx.first(r, "ExtrusionDepth") is not None:
            ctx.warn(ctx.first(r, "ExtrusionDepth"), "<ExtrusionDepth> is ignored (as CompuCell3D)",
                     'the z range is <Extrude zMin=".." zMax=".."/>')
        gap, width = _uint(ctx, r, "Gap", 0), _uint(ctx, r, "Width", 1, minimum=1)
        types = _types(ctx, r, "PolygonInitializer")
        edges = _edges(ctx, r)
        if None in (gap, width, types, edges):
            continue
        z_min, z_max = 0, width
        ex = ctx.first(r, "Extrude")
        if ex is not None and ctx.dim is not None and ctx.dim[2] > 1:
            z_min, z_max = ctx.int_attr(ex, "zMin", unsigned=True), ctx.int_attr(ex, "zMax", unsigned=True)
            if z_min is None or z_max is None:
                continue
            if z_max <= z_min:
                ctx.warn(ex, f"Extrude zMax {z_max} <= zMin {z_min}: swapped (as CompuCell3D)")
                z_min, z_max = z_max, z_min
            if z_max - z_min < width:
                ctx.warn(ex, f"Extrude spans less than one cell width ({width}): zMax set to {z_min + width} "
                             "(as CompuCell3D)")
                z_max = z_min + width
        if z_max // (gap + width) <= z_min // (gap + width):
            ctx.warn(r, f"the z layers {z_min}//{gap + width} .. {z_max}//{gap + width} are empty: this region "
                        "creates no cells (CompuCell3D's rule; in 2D it happens whenever Gap > 0)")
        out.append(PolygonRegion(edges=edges, z_min=z_min, z_max=z_max, gap=gap, width=width, types=types))
    return PolygonInitializerSpec(regions=out, source=ctx.src(el))


PARSERS = [
    ElementParser(name="TubeInitializer", kind=STEPPABLE, parse=parse_tube, role=ROLE_INITIALIZER,
                  requires=("VolumeTracker",), summary="cells in a tube around an axis"),
    ElementParser(name="PolygonInitializer", kind=STEPPABLE, parse=parse_polygon, role=ROLE_INITIALIZER,
                  requires=("VolumeTracker",), summary="square cells inside a polygon, extruded in z"),
]
