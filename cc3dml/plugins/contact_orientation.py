"""<Plugin Name="ContactOrientation">: contact energy by the angle between a cell's orientation
vector and the contact direction (cpm/energy/contact_orientation.py).

    <Plugin Name="ContactOrientation">
        <NeighborOrder>2</NeighborOrder>                      or <Depth>; default 1
        <AngularTerm>                                         optional: f(Alpha, Theta)
            <Variable Name="a" Value="0.5"/>                  default Alpha*abs(cos(Theta))
            <Expression>Alpha*abs(cos(Theta))</Expression>
        </AngularTerm>
    </Plugin>

Orientation vectors and α are per cell, set from Python (``self.contactOrientationPlugin``).
CompuCell3D's update returns before reading ``<Energy>`` rows: they are ignored (said once).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from cpm.model.expr import LawError, compile_law
from .base import ElementParser
from .contact import neighborhood

NAME = "ContactOrientation"
KNOWN = ("NeighborOrder", "Depth", "AngularTerm", "Energy")
VARIABLES = ("Alpha", "Theta")


@dataclass
class ContactOrientationParams:
    neighbor_order: int = 1
    depth: Optional[float] = None
    angular_expression: Optional[str] = None
    angular_variables: dict[str, float] = field(default_factory=dict)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ContactOrientation plugin")
    params = ContactOrientationParams()
    neighborhood(el, ctx, params, NAME)
    rows = ctx.children(el, "Energy")
    if rows:
        ctx.warn(rows[0], "ContactOrientation's <Energy> rows are ignored: CompuCell3D's plugin never reads them "
                          "(only the angular terms enter its energy)", "declare a Contact plugin for contact energies")
    ang = ctx.first(el, "AngularTerm")
    if ang is None:
        return params
    ctx.check_children(ang, ("Variable", "Expression", "BuiltinVariable"), "<AngularTerm>")
    for b in ctx.children(ang, "BuiltinVariable"):
        ctx.not_implemented(b, "ContactOrientation AngularTerm BuiltinVariable",
                            "<BuiltinVariable> is not supported in AngularTerm", "write Alpha and Theta")
    variables: dict[str, float] = {}
    for v in ctx.children(ang, "Variable"):
        name = ctx.attr(v, "Name")
        val = ctx.float_attr(v, "Value")
        if name is None or val is None:
            continue
        if name in VARIABLES:
            ctx.error(v, f'<Variable Name="{name}"> redefines a built-in variable',
                      "Alpha and Theta are set by the plugin; choose another name")
            continue
        variables[name] = val
    expr_el = ctx.first(ang, "Expression")
    if expr_el is None:
        ctx.error(ang, "<AngularTerm> needs an <Expression>", "e.g. <Expression>Alpha*abs(cos(Theta))</Expression>")
        return params
    text = ctx.text(expr_el).strip()
    try:
        compile_law(text, variables, builtins=VARIABLES, where="AngularTerm", example="Alpha*abs(cos(Theta))")
    except LawError as e:
        ctx.error(expr_el, f"AngularTerm: {e.message}", e.hint)
        return params
    params.angular_expression = text
    params.angular_variables = variables
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, summary="contact energy by orientation vs contact direction")]
