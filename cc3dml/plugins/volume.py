"""<Plugin Name="Volume"> (aliases VolumeFlex, VolumeLocalFlex, VolumeEnergy), §4.1.

Mode (chosen once, as CompuCell3D does): ``by_type`` when any VolumeEnergyParameters
is present, else ``global`` when TargetVolume is present, else ``by_cell``.
"""
from __future__ import annotations

from cpm.model.spec import VolumeParams
from .base import ElementParser

KNOWN = ("TargetVolume", "LambdaVolume", "VolumeEnergyParameters", "VolumeEnergyExpression")
LAMBDA_HINT = "a negative lambda rewards moving away from the target; use a value >= 0"


def parse_energy_expression(el, ctx, quantity: str, tag: str):
    """(expression, variables) of <VolumeEnergyExpression>/<SurfaceEnergyExpression>: an
    <Expression> over Lambda<Q>, <Q> and <Q[0]>target, with <Variable Name Value/> constants
    (CompuCell3D's ExpressionEvaluatorDepot::update); (None, {}) after an error."""
    from cpm.model.expr import LawError, compile_law
    names = (f"Lambda{quantity}", quantity, f"{quantity[0]}target")
    ctx.check_children(el, ("Expression", "Variable", "BuiltinVariable"), f"<{tag}>")
    for b in ctx.children(el, "BuiltinVariable"):
        ctx.not_implemented(b, f"{tag} BuiltinVariable", f"<BuiltinVariable> is not supported in {tag}",
                            "write " + ", ".join(names))
    variables: dict[str, float] = {}
    for v in ctx.children(el, "Variable"):
        vname, val = ctx.attr(v, "Name"), ctx.float_attr(v, "Value")
        if vname is None or val is None:
            continue
        if vname in names:
            ctx.error(v, f'<Variable Name="{vname}"> redefines a built-in variable',
                      ", ".join(names) + " are set by the plugin; choose another name")
            continue
        variables[vname] = val
    expr_el = ctx.first(el, "Expression")
    if expr_el is None:
        ctx.error(el, f"<{tag}> needs an <Expression>",
                  f"e.g. <Expression>{names[0]}*({names[1]}-{names[2]})^2</Expression>")
        return None, {}
    text = ctx.text(expr_el).strip()
    try:
        compile_law(text, variables, builtins=names, where=tag, example=f"{names[0]}*({names[1]}-{names[2]})^2")
    except LawError as e:
        ctx.error(expr_el, f"{tag}: {e.message}", e.hint)
        return None, {}
    return text, variables


def parse_target_lambda(el, ctx, *, quantity: str, params_tag: str, expression_tag: str, cls, **extra):
    """Shared by Volume and Surface (same rules with different element names)."""
    target_tag, lambda_tag = f"Target{quantity}", f"Lambda{quantity}"
    per_type = ctx.children(el, params_tag)
    target_el = ctx.first(el, target_tag)
    lambda_el = ctx.first(el, lambda_tag)
    expr_el = ctx.first(el, expression_tag)
    name = el.get("Name")
    expression, variables = None, {}
    if expr_el is not None:
        expression, variables = parse_energy_expression(expr_el, ctx, quantity, expression_tag)
    extra["expression_variables"] = variables

    if per_type:
        if target_el is not None or lambda_el is not None:
            ctx.warn(target_el if target_el is not None else lambda_el,
                     f"<{target_tag}>/<{lambda_tag}> are ignored because {params_tag} is given "
                     f"(CompuCell3D uses the per-type table)")
        table: dict[int, tuple[float, float]] = {}
        lines: dict[int, int] = {}
        for p in per_type:
            tid = ctx.type_id(p, ctx.attr(p, "CellType"))
            target = ctx.float_attr(p, target_tag)
            lam = ctx.float_attr(p, lambda_tag)
            if lam is not None and lam < 0:
                ctx.error(p, f"{lambda_tag} must be >= 0, got {lam:g}", LAMBDA_HINT)
                lam = None
            if tid is None or target is None or lam is None:
                continue
            if tid in table:
                ctx.warn(p, f"{params_tag} for type {p.get('CellType')} given again; this one "
                            f"overrides line {lines[tid]}")
            table[tid] = (abs(target), lam)
            lines[tid] = p.sourceline
        return cls(mode="by_type", by_type=table, expression=expression, **extra)

    if target_el is not None:
        target = ctx.float_text(target_el)
        lam = None
        if lambda_el is None:
            ctx.error(target_el, f"<{target_tag}> needs <{lambda_tag}> beside it",
                      f"add <{lambda_tag}>value</{lambda_tag}> to the {name} plugin")
        else:
            lam = ctx.float_text(lambda_el)
            if lam is not None and lam < 0:
                ctx.error(lambda_el, f"{lambda_tag} must be >= 0, got {lam:g}", LAMBDA_HINT)
        return cls(mode="global", target=target if target is not None else 0.0,
                   lambda_=lam if lam is not None and lam >= 0 else 0.0, expression=expression, **extra)

    if lambda_el is not None:
        ctx.warn(lambda_el, f"<{lambda_tag}> without <{target_tag}> is ignored: {name} uses per-cell "
                            f"parameters (cell.target{quantity}, cell.lambda{quantity})",
                 f"add <{target_tag}> for one global value")
    return cls(mode="by_cell", expression=expression, **extra)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, f"the {el.get('Name')} plugin")
    return parse_target_lambda(el, ctx, quantity="Volume", params_tag="VolumeEnergyParameters",
                               expression_tag="VolumeEnergyExpression", cls=VolumeParams)


PARSERS = [ElementParser(name="Volume", aliases=("VolumeFlex", "VolumeLocalFlex", "VolumeEnergy"),
                         parse=parse, requires=("VolumeTracker",), summary="volume constraint")]
