"""<Plugin Name="PolarizationVector"> and <Plugin Name="CellOrientation">.

PolarizationVector only stores a float32 vector per cell (Python:
``polarizationVectorPlugin.setPolarizationVector(cell, x, y, z)``).  CellOrientation reads
``<LambdaCellOrientation>``, ``<LambdaFlex/>`` (per-cell λ from Python; also when the
element has no children at all, as in CompuCell3D) and ``<Algorithm>`` (PixelBased or
CenterOfMassBased).  CompuCell3D registers this plugin's ``changeEnergy``, which returns
0 whatever the parameters (its pixel- and COM-based functions are never called; every
CellOrientationEnergy value in its recorded traces is 0), so the term contributes exactly
0 here too, and the parser says so once.
"""
from __future__ import annotations

from ..context import element_children
from cpm.model.spec import CellOrientationParams
from .base import ElementParser

ALGORITHMS = {"pixelbased": "PixelBased", "centerofmassbased": "CenterOfMassBased"}


def parse_polarization_vector(el, ctx):
    ctx.check_children(el, (), "the PolarizationVector plugin")
    return None


def parse_cell_orientation(el, ctx):
    ctx.check_children(el, ("LambdaCellOrientation", "LambdaFlex", "Algorithm"), "the CellOrientation plugin")
    params = CellOrientationParams()
    if not element_children(el):
        params.lambda_flex = True
    else:
        lam = ctx.first(el, "LambdaCellOrientation")
        if lam is not None:
            v = ctx.float_text(lam, "LambdaCellOrientation")
            if v is not None:
                params.lambda_ = v
        params.lambda_flex = ctx.first(el, "LambdaFlex") is not None
        alg = ctx.first(el, "Algorithm")
        if alg is not None:
            name = ctx.text(alg).strip()
            if name.lower() not in ALGORITHMS:
                ctx.warn(alg, f"CellOrientation Algorithm {name!r} is not one CompuCell3D knows; "
                              "it uses PixelBased", "write PixelBased or CenterOfMassBased")
            params.algorithm = ALGORITHMS.get(name.lower(), "PixelBased")
    ctx.warn(el, "CellOrientation adds no energy: CompuCell3D's registered energy function for this "
                 "plugin returns 0 for every copy attempt, and cpm reproduces that",
             "for a polarity bias use ExternalPotential or a custom steppable")
    return params


PARSERS = [
    ElementParser(name="PolarizationVector", parse=parse_polarization_vector,
                  summary="per-cell polarization vector (storage for steppables)"),
    ElementParser(name="CellOrientation", parse=parse_cell_orientation,
                  requires=("PolarizationVector", "CenterOfMass"),
                  summary="cell-orientation energy (always 0, as in CompuCell3D)"),
]
