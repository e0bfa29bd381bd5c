"""<Plugin Name="Viscosity">: friction between neighbouring cells moving at different speeds.

    <Plugin Name="Viscosity">
        <LambdaViscosity>100000.0</LambdaViscosity>     required (CompuCell3D reads it unchecked)
    </Plugin>

The plugin loads CenterOfMass and NeighborTracker in its init.  Its energy is 0 before MCS 100
(CompuCell3D's own rule).
"""
from __future__ import annotations

from cpm.model.plugins.viscosity import ViscosityParams
from .base import ElementParser

NAME = "Viscosity"
KNOWN = ("LambdaViscosity",)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the Viscosity plugin")
    params = ViscosityParams()
    lam = ctx.first(el, "LambdaViscosity")
    if lam is None:
        ctx.error(el, "Viscosity needs <LambdaViscosity>", "add <LambdaViscosity>1000</LambdaViscosity>")
        return params
    v = ctx.float_text(lam, "LambdaViscosity")
    if v is not None:
        params.lambda_ = v
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, requires=("CenterOfMass", "NeighborTracker"),
                         summary="viscosity (velocity differences of touching cells), from MCS 100")]
