"""<Steppable Type="RandomFieldInitializer"> and <Steppable Type="RandomBlobInitializer"> (CompuCell3D 4.8's
RandomInitializers, cpm/io/field_builder.py).  Lower-case element names as CompuCell3D reads them."""
from __future__ import annotations

from cpm.model.initializer_specs import (FieldBuilderParams, RandomBlobInitializerSpec, RandomFieldInitializerSpec,
                                         type_pool)
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser
from .uniform_initializer import point

COMMON = ("offset", "types", "order", "growsteps", "bias", "borderType", "showStats")


def _builder(el, ctx, n_label):
    """The FieldBuilder parameters, or None after reporting problems."""
    ok = True
    dim = ctx.dim
    off = (0, 0, 0)
    if (o := ctx.first(el, "offset")) is not None:
        off = point(ctx, o)
        ok = off is not None
    box_min, box_max = None, None
    if ok and dim is not None:
        box_min, box_max = off, tuple(int(d) - v for d, v in zip(dim, off))
        if any(hi <= lo for lo, hi in zip(box_min, box_max)):
            ctx.error(o, f"offset {off} leaves no box inside the lattice {tuple(dim)} (the box is "
                         f"[offset, dimension - offset) on each axis)", "use offset 0 on a flat axis (z in 2D)")
            ok = False
    order = 1
    if (e := ctx.first(el, "order")) is not None:
        order = ctx.int_text(e, "order")
        ok = ok and order is not None
    types = None
    if (t := ctx.first(el, "types")) is None:
        ctx.error(el, "the initializer needs <types> (CompuCell3D reads past an empty type list)",
                  "e.g. <types>A,B</types>")
    else:
        types = ctx.type_list(t, ctx.text(t))
    growsteps = 0
    if (g := ctx.first(el, "growsteps")) is not None:
        growsteps = ctx.int_text(g, "growsteps", unsigned=True)
        ok = ok and growsteps is not None
    bias = None
    if (b := ctx.first(el, "bias")) is not None and types is not None:
        parts = [v.strip() for v in ctx.text(b).split(",") if v.strip()]
        try:
            vals = tuple(float(v) for v in parts)
        except ValueError:
            ctx.error(b, f"<bias> must list numbers separated by commas, got {ctx.text(b)!r}")
            vals, ok = None, False
        if vals is not None and len(vals) != len(types):
            ctx.warn(b, f"<bias> has {len(vals)} values for {len(types)} types: ignored (as CompuCell3D), "
                        f"the {n_label} are shared equally")
        elif vals is not None:
            bias = vals
    border = None
    if (bt := ctx.first(el, "borderType")) is not None:
        border = ctx.type_id(bt, ctx.text(bt).strip(), "borderType cell type")
        ok = ok and border is not None
    if not ok or types is None or box_min is None:
        return None
    return FieldBuilderParams(box_min=box_min, box_max=box_max, order=order, types=types, bias=bias,
                              growsteps=growsteps, border_type=border)


def _count(el, ctx, tag):
    e = ctx.first(el, tag)
    if e is None:
        ctx.error(el, f"the initializer needs <{tag}> (CompuCell3D leaves it uninitialised)")
        return None
    return ctx.int_text(e, tag, unsigned=True)


def _pool_ok(el, ctx, p, n) -> bool:
    try:
        type_pool(n, p.types, p.bias)
    except ValueError as e:
        ctx.error(ctx.first(el, "bias"), f"<bias>: {e}", "give shares summing to 1 or counts summing to the cells")
        return False
    return True


def parse_field(el, ctx):
    ctx.check_children(el, COMMON + ("ncells",), "the RandomFieldInitializer steppable")
    p = _builder(el, ctx, "cells")
    ncells = _count(el, ctx, "ncells")
    if p is None or ncells is None or not _pool_ok(el, ctx, p, ncells):
        return None
    return RandomFieldInitializerSpec(builder=p, ncells=ncells, source=ctx.src(el))


def parse_blob(el, ctx):
    ctx.check_children(el, COMMON + ("ndiv", "initBlobSize", "blobPos"), "the RandomBlobInitializer steppable")
    p = _builder(el, ctx, "2**ndiv cells")
    ndiv = _count(el, ctx, "ndiv")
    if ndiv is not None and ndiv > 20:
        ctx.error(ctx.first(el, "ndiv"), f"ndiv {ndiv} would make 2**{ndiv} cells", "at most 20")
        ndiv = None
    size = (0, 0, 0)
    if (s := ctx.first(el, "initBlobSize")) is not None:
        size = point(ctx, s)
    dim = ctx.dim
    pos = None if dim is None else tuple(int(d) // 2 for d in dim)
    bp = ctx.first(el, "blobPos")
    if bp is not None:
        pos = point(ctx, bp)
    if None in (p, ndiv, size, pos) or not _pool_ok(el, ctx, p, 2 ** ndiv):
        return None
    if any(not 0 <= c < d for c, d in zip(pos, dim)):
        ctx.error(bp if bp is not None else el, f"blobPos {pos} lies outside the lattice {tuple(dim)}")
        return None
    if size[0] * size[1] * size[2] > 1:
        corner = tuple(c - s // 2 if c > s // 2 else 0 for c, s in zip(pos, size))
        if any(c + s > d for c, s, d in zip(corner, size, dim)):
            ctx.error(s, f"the blob of initBlobSize {size} around blobPos {pos} leaves the lattice {tuple(dim)}",
                      "CompuCell3D stops with 'set() point out of range'")
            return None
    return RandomBlobInitializerSpec(builder=p, ndiv=ndiv, blob_size=size, blob_pos=pos, source=ctx.src(el))


PARSERS = [
    ElementParser(name="RandomFieldInitializer", kind=STEPPABLE, parse=parse_field, role=ROLE_INITIALIZER,
                  summary="random seeds grown by Eden steps"),
    ElementParser(name="RandomBlobInitializer", kind=STEPPABLE, parse=parse_blob, role=ROLE_INITIALIZER,
                  extra_requires=("VolumeTracker", "CenterOfMass", "PixelTracker"),
                  summary="one blob grown by Eden steps, then divided ndiv times"),
]
