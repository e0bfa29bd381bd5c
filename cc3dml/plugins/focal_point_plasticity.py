"""<Plugin Name="FocalPointPlasticity">, cc3d-semantics §4.5.

    <Local/>                                   per-link λ, L0 in the energy (else the XML table)
    <Parameters Type1= Type2=>                 one per unordered type pair (stored symmetric)
        <Lambda/> <ActivationEnergy/> <TargetDistance/> <MaxDistance/> (default 100000)
        <MaxNumberOfJunctions NeighborOrder=>n</MaxNumberOfJunctions>   default 0; NeighborOrder ignored
    <InternalParameters Type1= Type2=>         the same, for cells of one cluster (compartments)
    <NeighborOrder>k</NeighborOrder>           shell scanned for partners (default 1)
    <MaxTotalNumberOfLinks CellType=>m</...>   per-type total capacity override
    <InternalMaxTotalNumberOfLinks CellType=>m</...>
    <LinkConstituentLaw>                       custom law (muParser syntax in CompuCell3D)
        <Variable Name= Value=/>               constants usable in the expression
        <Expression>Lambda*(Length-TargetLength)^2</Expression>
    </LinkConstituentLaw>

A later entry for the same pair overrides an earlier one (CompuCell3D assigns the map
entry again).  The custom expression is checked here: :func:`compile_law` turns it into
a small postfix program (only arithmetic, ``^``, a fixed list of math functions,
numbers, ``_pi``/``_e``, the three built-in variables and the ``<Variable>`` constants),
which the engine evaluates in compiled code.  FocalPointPlasticity loads CenterOfMass.
"""
from __future__ import annotations

from typing import Optional

from cpm.model.expr import BUILTIN_VARS, LawError, compile_law

from cpm.model.spec import FocalPointPlasticityParams, FPPPairParams
from .base import ElementParser

KNOWN = ("Local", "Parameters", "InternalParameters", "NeighborOrder", "MaxTotalNumberOfLinks",
         "InternalMaxTotalNumberOfLinks", "LinkConstituentLaw")
PAIR_KNOWN = ("Lambda", "ActivationEnergy", "TargetDistance", "MaxDistance", "MaxNumberOfJunctions")
LAW_KNOWN = ("Variable", "Expression", "BuiltinVariable")

# ------------------------------------------------------------------ the XML
def _pair(el, ctx, tag: str, label: str) -> Optional[tuple[int, int, FPPPairParams]]:
    ctx.check_children(el, PAIR_KNOWN, f"<{tag}>")
    n1, n2 = ctx.attr(el, "Type1"), ctx.attr(el, "Type2")
    a = ctx.type_id(el, n1)
    b = ctx.type_id(el, n2)
    p = FPPPairParams()
    ok = a is not None and b is not None
    for child, attr, lab in (("Lambda", "lambda_", "Lambda"), ("ActivationEnergy", "activation_energy", "ActivationEnergy"),
                             ("TargetDistance", "target_distance", "TargetDistance"),
                             ("MaxDistance", "max_distance", "MaxDistance")):
        c = ctx.first(el, child)
        if c is None:
            continue
        v = ctx.float_text(c, f"{label} {n1}-{n2} {lab}")
        if v is None:
            ok = False
            continue
        setattr(p, attr, v)
    c = ctx.first(el, "MaxNumberOfJunctions")
    if c is not None:
        v = ctx.int_text(c, f"{label} {n1}-{n2} MaxNumberOfJunctions")
        if v is None:
            ok = False
        else:
            p.max_junctions = v
            if v < 0:
                ctx.warn(c, f"MaxNumberOfJunctions {v} is negative: no link between {n1} and {n2} can form")
    else:
        ctx.warn(el, f"{label} {n1}-{n2} has no <MaxNumberOfJunctions>: CompuCell3D's default is 0, "
                     f"so these cells never link", "add <MaxNumberOfJunctions>1</MaxNumberOfJunctions>")
    if a is not None and (a == 0 or b == 0):
        ctx.warn(el, f"{label} {n1}-{n2} involves Medium, which never forms links; the entry has no effect")
    if p.lambda_ < 0:
        ctx.warn(el, f"{label} {n1}-{n2} Lambda {p.lambda_:g} is negative: links then favour stretching")
    return (a, b, p) if ok else None


def _table(el, ctx, tag: str, label: str) -> dict[tuple[int, int], FPPPairParams]:
    out: dict[tuple[int, int], FPPPairParams] = {}
    lines: dict[tuple[int, int], int] = {}
    for e in ctx.children(el, tag):
        r = _pair(e, ctx, tag, label)
        if r is None:
            continue
        a, b, p = r
        key = (min(a, b), max(a, b))
        if key in lines:
            ctx.warn(e, f"<{tag}> for {e.get('Type1')}-{e.get('Type2')} given again; this one overrides "
                        f"line {lines[key]}")
        lines[key] = e.sourceline
        out[(a, b)] = p
        out[(b, a)] = p
    return out


def _overrides(el, ctx, tag: str) -> dict[int, int]:
    out: dict[int, int] = {}
    for e in ctx.children(el, tag):
        t = ctx.type_id(e, ctx.attr(e, "CellType"))
        v = ctx.int_text(e, f"{tag} {e.get('CellType')}")
        if t is None or v is None:
            continue
        out[t] = v
    return out


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the FocalPointPlasticity plugin")
    if not ctx.has_celltype_plugin:
        ctx.error(el, "FocalPointPlasticity needs the CellType plugin",
                  'add <Plugin Name="CellType"> with the cell types')
    params = FocalPointPlasticityParams()
    params.local = ctx.first(el, "Local") is not None
    order_el = ctx.first(el, "NeighborOrder")
    if order_el is not None:
        n = ctx.int_text(order_el, "FocalPointPlasticity NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n
    params.pairs = _table(el, ctx, "Parameters", "FocalPointPlasticity Parameters")
    params.internal_pairs = _table(el, ctx, "InternalParameters", "FocalPointPlasticity InternalParameters")
    params.max_total_links = _overrides(el, ctx, "MaxTotalNumberOfLinks")
    params.internal_max_total_links = _overrides(el, ctx, "InternalMaxTotalNumberOfLinks")
    if not params.pairs and not params.internal_pairs:
        ctx.warn(el, "FocalPointPlasticity has no <Parameters>: no link can ever form",
                 "add <Parameters Type1=... Type2=...> entries")

    law = ctx.first(el, "LinkConstituentLaw")
    if law is not None:
        ctx.check_children(law, LAW_KNOWN, "<LinkConstituentLaw>")
        if ctx.children(law, "Formula"):
            ctx.error(law, "<Formula> is not accepted in LinkConstituentLaw",
                      "CompuCell3D asks to change the Formula tag to an Expression tag")
        for b in ctx.children(law, "BuiltinVariable"):
            ctx.not_implemented(b, "FocalPointPlasticity LinkConstituentLaw BuiltinVariable",
                                "<BuiltinVariable> is not supported in LinkConstituentLaw")
        variables: dict[str, float] = {}
        for v in ctx.children(law, "Variable"):
            name = ctx.attr(v, "Name")
            val = ctx.float_attr(v, "Value")
            if name is None or val is None:
                continue
            if name in BUILTIN_VARS:
                ctx.error(v, f"<Variable Name=\"{name}\"> redefines a built-in variable",
                          "Lambda, Length and TargetLength are set by the plugin; choose another name")
                continue
            variables[name] = val
        expr_el = ctx.first(law, "Expression")
        if expr_el is None:
            ctx.error(law, "<LinkConstituentLaw> needs an <Expression>",
                      "e.g. <Expression>Lambda*(Length-TargetLength)^2</Expression>")
        else:
            text = ctx.text(expr_el).strip()
            try:
                compile_law(text, variables)
            except LawError as e:
                ctx.error(expr_el, f"LinkConstituentLaw: {e.message}", e.hint)
            else:
                params.law_expression = text
                params.law_variables = variables
    return params


PARSERS = [ElementParser(name="FocalPointPlasticity", parse=parse, requires=("CenterOfMass",),
                         summary="focal point plasticity links between cells (§4.5)")]
