"""<Plugin Name="OrientedGrowth">: cells kept within a width of their elongation axis.

    <Plugin Name="OrientedGrowth">
        <Penalty>999</Penalty>      default 99999
        <Falloff>2</Falloff>        default 1
    </Plugin>

The axis, width and switch of each cell are set from Python (``self.orientedGrowthPlugin``).
CompuCell3D loads no other plugin for it; it reads the cells' xCOM/yCOM, which only the
CenterOfMass plugin keeps (the demo declares it).
"""
from __future__ import annotations

from dataclasses import dataclass

from .base import ElementParser

NAME = "OrientedGrowth"
KNOWN = ("Penalty", "Falloff")


@dataclass
class OrientedGrowthParams:
    penalty: float = 99999.0
    falloff: float = 1.0


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the OrientedGrowth plugin")
    params = OrientedGrowthParams()
    e = ctx.first(el, "Penalty")
    if e is not None and (v := ctx.float_text(e)) is not None:
        params.penalty = v
    e = ctx.first(el, "Falloff")
    if e is not None and (v := ctx.float_text(e)) is not None:
        params.falloff = v
    return params


PARSERS = [ElementParser(name=NAME, parse=parse, summary="penalty for pixels beyond a width from the elongation axis")]
