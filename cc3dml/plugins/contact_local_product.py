"""<Plugin Name="ContactLocalProduct">: contact energy scaled by per-cell cadherin levels.

    <ContactSpecificity Type1= Type2=>K</ContactSpecificity>   symmetric; every type must appear
    <EnergyOffset>e</EnergyOffset>                             added to every pair (float32)
    <ContactFunctionType>Linear|Quadratic|Min</ContactFunctionType>   default Linear
    <UseMediumLocal/>                                          cell-Medium pairs: offset − c[1]
    <CustomFunction>                                           overrides the function type
        <Variable>J1</Variable><Variable>J2</Variable>          the cell's and the neighbour's c[0]
        <Expression>sin(J1*J2)</Expression>                     muParser syntax
    </CustomFunction>
    <NeighborOrder>/<Depth>, <WeightEnergyByDistance/>          as Contact

Pair energy (CompuCell3D ``ContactLocalProductPlugin``): cell-cell ``offset − g(c_a[0], c_b[0])
· K(τa, τb)`` with g = c·c' (linear), c²c'² (quadratic), min(c, c') or the custom expression;
cell-Medium ``offset − K(τa, Medium)``, or ``offset − c_a[1]`` with UseMediumLocal.

CompuCell3D's own choice rules are followed: UseMediumLocal counts only together with a
ContactFunctionType or a CustomFunction Expression (alone it is ignored: warned); an unknown
ContactFunctionType means Linear (warned); a CustomFunction needs two Variables (error), and
without an Expression it changes nothing (warned); a type listed in no ContactSpecificity is an
error (CompuCell3D: "You must list specificity coefficients between all cell types").
"""
from __future__ import annotations

from cpm.model.errors import did_you_mean
from cpm.model.spec import ContactLocalProductParams
from .base import ElementParser
from .contact import energy_table, neighborhood, require_celltype
from cpm.model.expr import LawError, compile_law

KNOWN = ("ContactSpecificity", "EnergyOffset", "ContactFunctionType", "UseMediumLocal", "CustomFunction",
         "NeighborOrder", "Depth", "WeightEnergyByDistance")
FUNCTIONS = ("linear", "quadratic", "min")


def _custom(el, ctx, params) -> bool:
    """Read <CustomFunction>; True when it sets the energy function (it has an Expression)."""
    cf = ctx.first(el, "CustomFunction")
    if cf is None:
        return False
    ctx.check_children(cf, ("Variable", "Expression"), "<CustomFunction>")
    names = [ctx.text(v).strip() for v in ctx.children(cf, "Variable")]
    if len(names) < 2:
        ctx.error(cf, "<CustomFunction> needs two <Variable> names (the cadherin levels of the cell and of "
                      f"its neighbour), got {len(names)}",
                  "e.g. <Variable>J1</Variable><Variable>J2</Variable>")
        return False
    if len(names) > 2:
        ctx.warn(ctx.children(cf, "Variable")[2], "only the first two <Variable> names are used, as in CompuCell3D")
    names = names[:2]
    if not all(names) or names[0] == names[1]:
        ctx.error(cf, f"<CustomFunction> Variable names must be two different names, got {names}",
                  "e.g. <Variable>J1</Variable><Variable>J2</Variable>")
        return False
    expr_el = ctx.first(cf, "Expression")
    if expr_el is None:
        ctx.warn(cf, "<CustomFunction> has no <Expression>: the energy function is not changed "
                     "(CompuCell3D ignores it too)", f"add e.g. <Expression>{names[0]}*{names[1]}</Expression>")
        return False
    text = ctx.text(expr_el).strip()
    try:
        compile_law(text, builtins=tuple(names), where="CustomFunction", example=f"{names[0]}*{names[1]}")
    except LawError as e:
        ctx.error(expr_el, f"CustomFunction: {e.message}", e.hint)
        return False
    params.expression = text
    params.variables = tuple(names)
    params.function = "custom"
    return True


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ContactLocalProduct plugin")
    require_celltype(el, ctx, "ContactLocalProduct")
    params = ContactLocalProductParams(specificity=energy_table(el, ctx, "ContactSpecificity",
                                                                "contact specificity"))
    listed = {a for a, _ in params.specificity}
    absent = [n for n, t in sorted(ctx.types.items(), key=lambda kv: kv[1]) if t not in listed]
    if absent and ctx.has_celltype_plugin:
        ctx.error(el, f"ContactLocalProduct lists no ContactSpecificity for cell type"
                      f"{'s' if len(absent) > 1 else ''} {', '.join(absent)}; CompuCell3D requires "
                      "specificity coefficients between all cell types",
                  "add <ContactSpecificity Type1=... Type2=...>K</ContactSpecificity> for every type "
                  "(Medium included)")
    off = ctx.first(el, "EnergyOffset")
    if off is not None:
        v = ctx.float_text(off, "ContactLocalProduct EnergyOffset")
        if v is not None:
            params.energy_offset = v
    medium_local = ctx.first(el, "UseMediumLocal") is not None
    chosen = False
    ft = ctx.first(el, "ContactFunctionType")
    if ft is not None:
        name = ctx.text(ft).strip().lower()
        if name not in FUNCTIONS:
            ctx.warn(ft, f"ContactFunctionType '{ctx.text(ft).strip()}' is not one of Linear, Quadratic, Min: "
                         "Linear is used, as in CompuCell3D", did_you_mean(name, FUNCTIONS, "function types"))
            name = "linear"
        params.function = name
        chosen = True
    if _custom(el, ctx, params):
        chosen = True
    if medium_local and not chosen:
        ctx.warn(ctx.first(el, "UseMediumLocal"), "<UseMediumLocal/> is ignored without a <ContactFunctionType> "
                                                  "or a <CustomFunction> Expression (as in CompuCell3D)",
                 "add <ContactFunctionType>Linear</ContactFunctionType> to use per-cell cell-Medium energies")
    params.medium_local = medium_local and chosen
    neighborhood(el, ctx, params, "ContactLocalProduct")
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    return params


PARSERS = [ElementParser(name="ContactLocalProduct", parse=parse,
                         summary="contact energy scaled by per-cell cadherin levels")]
