"""<Plugin Name="VectorFieldPolarization">: centre-of-mass motion along a vector field.

    <Plugin Name="VectorFieldPolarization">
        <Field Name="Fibers"/>                   optional: the field's name (default VectorFieldCpp)
        <PolarizationLambda>2.0</PolarizationLambda>   required (CompuCell3D: "You need to provide
    </Plugin>                                          PolarizationLambda for VectorFieldPolarization")

The plugin creates the field (and an int field "intNpyFieldCpp"); Python writes it through
``self.field.<Name>`` (cpm/energy/vector_field_polarization.py).
"""
from __future__ import annotations

from dataclasses import dataclass

from .base import ElementParser

NAME = "VectorFieldPolarization"
KNOWN = ("Field", "PolarizationLambda")


@dataclass
class VectorFieldPolarizationParams:
    polarization_lambda: float = 0.0
    field_name: str = "VectorFieldCpp"


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the VectorFieldPolarization plugin")
    params = VectorFieldPolarizationParams()
    f = ctx.first(el, "Field")
    if f is not None and f.get("Name") is not None:
        params.field_name = f.get("Name")
    e = ctx.first(el, "PolarizationLambda")
    if e is None:
        ctx.error(el, "VectorFieldPolarization needs <PolarizationLambda> (CompuCell3D: \"You need to provide "
                      "PolarizationLambda for VectorFieldPolarization\")",
                  "add e.g. <PolarizationLambda>2.0</PolarizationLambda>")
    elif (v := ctx.float_text(e)) is not None:
        params.polarization_lambda = v
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, summary="centre-of-mass motion along a vector field")]
