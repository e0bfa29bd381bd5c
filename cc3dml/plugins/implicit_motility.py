"""<Plugin Name="ImplicitMotility">: cells pushed along their bias vectors.

    <Plugin Name="ImplicitMotility">
        <MotilityEnergyParameters CellType="MotCell" LambdaMotility="20"/>   one row per type
    </Plugin>

Mode (CompuCell3D's rule): any <MotilityEnergyParameters> → by type (types not listed get
λ = 0; a type listed twice takes its last row, as CompuCell3D's map assignment); none → by
cell id (each cell's ``lambdaMotility``, set from Python).  ImplicitMotility loads CenterOfMass
in its init, and in its extraInit the BiasVectorSteppable unless the XML declares one (the
engine adds that steppable, cpm/bias_vector.py).
"""
from __future__ import annotations

from cpm.model.spec import ImplicitMotilityParams
from .base import ElementParser

NAME = "ImplicitMotility"
KNOWN = ("MotilityEnergyParameters",)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ImplicitMotility plugin")
    params = ImplicitMotilityParams()
    rows = ctx.children(el, "MotilityEnergyParameters")
    if not rows:
        params.mode = "by_cell"
        return params
    params.mode = "by_type"
    first_line: dict[int, object] = {}
    for r in rows:
        tname = ctx.attr(r, "CellType")
        tid = ctx.type_id(r, tname)
        lam = ctx.float_attr(r, "LambdaMotility")
        if tid is None or lam is None:
            continue
        if tid in first_line:
            ctx.warn(r, f"cell type {tname} is given twice in ImplicitMotility (first at line "
                        f"{first_line[tid]}): this row's LambdaMotility {lam:g} is used, as CompuCell3D does",
                     "give each cell type one <MotilityEnergyParameters> row")
        first_line[tid] = r.sourceline
        params.by_type[tid] = lam
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, requires=("CenterOfMass",),
                         summary="motility along per-cell bias vectors (loads BiasVectorSteppable)")]
