"""<Plugin Name="Curvature">: junctions within a cluster and the bending energy of the chain they make.

    <InternalParameters Type1= Type2=>       one per unordered type pair (twice: CompuCell3D refuses)
        <Lambda>λ</Lambda>                   bending energy λ · 2 sin(angle) / |chord| (default 0)
        <ActivationEnergy>E</ActivationEnergy>   energy of the copy that makes a junction (default 0)
    <InternalTypeSpecificParameters>
        <Parameters TypeName= MaxNumberOfJunctions= NeighborOrder=/>   defaults 100 and 1
    </InternalTypeSpecificParameters>

CompuCell3D requires as many type-specific entries as there are distinct types in the
InternalParameters (it throws otherwise).  The plugin loads CenterOfMass.
"""
from __future__ import annotations

from cpm.model.plugins.curvature import CurvaturePairParams, CurvatureParams, CurvatureTypeParams
from .base import ElementParser

NAME = "Curvature"
KNOWN = ("InternalParameters", "InternalTypeSpecificParameters")


def _pair(e, ctx, params: CurvatureParams, types_seen: set) -> None:
    ctx.check_children(e, ("Lambda", "ActivationEnergy"), "<InternalParameters>")
    n1, n2 = ctx.attr(e, "Type1"), ctx.attr(e, "Type2")
    a, b = ctx.type_id(e, n1), ctx.type_id(e, n2)
    if a is None or b is None:
        return
    if (a, b) in params.internal:
        ctx.error(e, f"Curvature InternalParameters for {n1} {n2} are given twice (CompuCell3D refuses: "
                     "'already set')", "keep one <InternalParameters> per type pair")
        return
    p = CurvaturePairParams()
    for tag, attr in (("Lambda", "lambda_"), ("ActivationEnergy", "activation_energy")):
        c = ctx.first(e, tag)
        if c is not None:
            v = ctx.float_text(c, f"Curvature {n1}-{n2} {tag}")
            if v is not None:
                setattr(p, attr, v)
    params.internal[(a, b)] = p
    params.internal[(b, a)] = p
    types_seen.update((a, b))


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the Curvature plugin")
    params = CurvatureParams()
    seen: set = set()
    for e in ctx.children(el, "InternalParameters"):
        _pair(e, ctx, params, seen)
    ts = ctx.first(el, "InternalTypeSpecificParameters")
    if ts is not None:
        ctx.check_children(ts, ("Parameters",), "<InternalTypeSpecificParameters>")
        for e in ctx.children(ts, "Parameters"):
            t = ctx.type_id(e, ctx.attr(e, "TypeName"))
            if t is None:
                continue
            tp = CurvatureTypeParams()
            mj = ctx.int_attr(e, "MaxNumberOfJunctions", required=False, default=None)
            if mj is not None:
                tp.max_junctions = int(mj)
            no = ctx.int_attr(e, "NeighborOrder", required=False, default=None)
            if no is not None:
                if int(no) < 1:
                    ctx.error(e, f"Curvature NeighborOrder must be >= 1, got {no}", 'NeighborOrder="1"')
                else:
                    tp.neighbor_order = int(no)
            params.types[t] = tp
    if len(params.types) != len(seen):
        ctx.error(el, f"Curvature: {len(params.types)} type(s) in <InternalTypeSpecificParameters> but {len(seen)} "
                      "in <InternalParameters> (CompuCell3D requires the same number)",
                  "give one <Parameters TypeName=.../> for each type named in <InternalParameters>")
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, requires=("CenterOfMass",),
                         summary="junctions within a cluster and the bending energy of their chain")]
