"""<Plugin Name="ExternalPotential">, §4.4.

Mode (CompuCell3D's rule): no children, or only <Algorithm> → per cell (``lambdaVecX/Y/Z``);
else ``<ExternalPotentialParameters CellType x y z/>`` present → by type (only listed types
feel it); else ``<Lambda x y z/>`` → one global vector; anything else → per cell.
``<Algorithm>`` is PixelBased (default) or CenterOfMassBased, case-insensitive.
ExternalPotential loads CenterOfMass.
"""
from __future__ import annotations

from ..context import element_children
from cpm.model.spec import ExternalPotentialParams
from .base import ElementParser

KNOWN = ("Algorithm", "Lambda", "ExternalPotentialParameters")


def _vec(ctx, e):
    v = tuple(ctx.float_attr(e, a) for a in ("x", "y", "z"))
    return None if any(c is None for c in v) else v


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ExternalPotential plugin")
    params = ExternalPotentialParams()
    alg_el = ctx.first(el, "Algorithm")
    if alg_el is not None:
        a = ctx.text(alg_el).strip().lower()
        if a == "centerofmassbased":
            params.algorithm = "CenterOfMassBased"
        elif a != "pixelbased":
            ctx.warn(alg_el, f"unknown ExternalPotential Algorithm '{ctx.text(alg_el).strip()}': "
                             f"PixelBased is used, as CompuCell3D does",
                     "write PixelBased or CenterOfMassBased")
    children = element_children(el)
    rows = ctx.children(el, "ExternalPotentialParameters")
    lam_el = ctx.first(el, "Lambda")
    only_alg = all(c.tag == "Algorithm" for c in children)
    if not children or only_alg:
        params.mode = "by_cell"
    elif rows:
        params.mode = "by_type"
        for r in rows:
            tname = ctx.attr(r, "CellType")
            tid = ctx.type_id(r, tname)
            v = _vec(ctx, r)
            if tid is None or v is None:
                continue
            params.by_type[tid] = v
        if lam_el is not None:
            ctx.warn(lam_el, "<Lambda> is ignored because ExternalPotentialParameters is given "
                             "(CompuCell3D uses the per-type table)")
    elif lam_el is not None:
        params.mode = "global"
        v = _vec(ctx, lam_el)
        if v is not None:
            params.lambda_ = v
    else:
        params.mode = "by_cell"
    return params


PARSERS = [ElementParser(name="ExternalPotential", parse=parse, requires=("CenterOfMass",),
                         summary="directional (external) potential")]
