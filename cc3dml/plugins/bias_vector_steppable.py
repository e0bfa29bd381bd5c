"""<Steppable Type="BiasVectorSteppable">: how the cells' bias vectors change every MCS.

    <Steppable Type="BiasVectorSteppable" [Frequency="1"]>
        <BiasChange Type="persistent">                         white | persistent | manual | custom
            <BiasChangeParameters CellType="Cell" Alpha="0.5"/>  persistent only, one per type
        </BiasChange>
    </Steppable>

CompuCell3D's rules: no <BiasChange> → white; Type is compared lower-cased (``::tolower``, no
trimming) and anything else is an error; "manual" and "custom" are placeholders that update as
white; <BiasChangeParameters> is read inside <BiasChange> only, and only for persistent
(types not listed get Alpha 0).  ImplicitMotility loads this steppable with no XML (white)
when the model does not declare it.
"""
from __future__ import annotations

from cpm.model.spec import BiasVectorSteppableSpec
from ..values import ValueProblem, parse_int
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser

NAME = "BiasVectorSteppable"
BIAS_TYPES = ("white", "persistent", "manual", "custom")
TYPE_HINT = ('write Type="white" (a new random unit vector every MCS), "persistent" (with '
             '<BiasChangeParameters CellType="..." Alpha="0.5"/> rows inside <BiasChange>), '
             '"manual" or "custom"')


def parse(el, ctx):
    ctx.check_children(el, ("BiasChange",), "the BiasVectorSteppable steppable", ignored=("BiasChangeParameters",))
    freq = 1
    if el.get("Frequency") is not None:
        try:
            freq = max(parse_int(el.get("Frequency"), unsigned=True)[0], 1)
        except ValueProblem:
            freq = 1                          # reported by the steppable loop
    spec = BiasVectorSteppableSpec(type=NAME, frequency=freq, source=ctx.src(el))
    for stray in ctx.children(el, "BiasChangeParameters"):
        ctx.warn(stray, "<BiasChangeParameters> directly under the steppable is ignored: CompuCell3D reads "
                        "it inside <BiasChange>",
                 '<BiasChange Type="persistent"><BiasChangeParameters CellType="..." Alpha="..."/></BiasChange>')
    bc = ctx.first(el, "BiasChange")
    if bc is None:
        return spec
    ctx.check_children(bc, ("BiasChangeParameters",), "<BiasChange>")
    raw = ctx.attr(bc, "Type")
    if raw is None:
        return spec
    kind = raw.lower()
    if kind not in BIAS_TYPES:
        ctx.error(bc, f"BiasChange Type: '{raw}' is not a bias change type (CompuCell3D: \"Invalid bias change "
                      f"type in BiasChange\")", TYPE_HINT)
        return spec
    spec.bias_type = kind
    rows = ctx.children(bc, "BiasChangeParameters")
    if kind in ("manual", "custom"):
        ctx.warn(bc, f'BiasChange Type="{raw}" is a placeholder in CompuCell3D: the bias vectors are replaced '
                     f'by white noise (a new random unit vector per cell) every MCS',
                 "to set them yourself, write cell.biasVecX/Y/Z in a Python steppable's step() "
                 "(it runs after this steppable, before the next sweep)")
    if kind != "persistent":
        for r in rows:
            ctx.warn(r, f'<BiasChangeParameters> is ignored with BiasChange Type="{raw}" (only "persistent" '
                        f'reads it)')
        return spec
    if not rows:
        ctx.warn(bc, 'BiasChange Type="persistent" without <BiasChangeParameters>: every type has Alpha 0, '
                     'i.e. white noise', 'add <BiasChangeParameters CellType="..." Alpha="0.5"/> inside <BiasChange>')
    for r in rows:
        tname = ctx.attr(r, "CellType")
        tid = ctx.type_id(r, tname)
        alpha = ctx.float_attr(r, "Alpha")
        if tid is None or alpha is None:
            continue
        if not 0.0 <= alpha <= 1.0:
            ctx.warn(r, f"BiasChangeParameters Alpha {alpha:g} is outside [0, 1]: b(t+1) = Alpha*b(t) + "
                        f"(1-Alpha)*noise then does not stay bounded by 1",
                     "Alpha is the persistence: 0 = white noise, 1 = the vector never changes")
        spec.alpha[tid] = alpha
    return spec


PARSERS = [ElementParser(name=NAME, kind=STEPPABLE, parse=parse, role=ROLE_STEPPABLE,
                         summary="bias vectors for ImplicitMotility: white or persistent noise")]
