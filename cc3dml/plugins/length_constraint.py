"""<Plugin Name="LengthConstraint"> (alias LengthConstraintLocalFlex), §4.6.

``<LengthEnergyParameters CellType TargetLength LambdaLength [MinorTargetLength]/>`` per
type; a later row for the same type overrides an earlier one (CompuCell3D keeps a map).
Cells with a non-zero per-cell lambda (``setLengthConstraintData``) ignore the table.
LengthConstraint loads MomentOfInertia (which loads CenterOfMass and VolumeTracker).
"""
from __future__ import annotations

from cpm.model.spec import LengthConstraintParams
from .base import ElementParser

KNOWN = ("LengthEnergyParameters",)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, f"the {el.get('Name')} plugin")
    table: dict[int, tuple[float, float, float]] = {}
    lines: dict[int, int] = {}
    flat = ctx.dim is not None and any(d == 1 for d in ctx.dim)
    for p in ctx.children(el, "LengthEnergyParameters"):
        tname = ctx.attr(p, "CellType")
        tid = ctx.type_id(p, tname)
        target = ctx.float_attr(p, "TargetLength")
        lam = ctx.float_attr(p, "LambdaLength")
        minor = ctx.float_attr(p, "MinorTargetLength", required=False, default=0.0)
        if lam is not None and lam < 0:
            ctx.error(p, f"LambdaLength must be >= 0, got {lam:g}",
                      "a negative lambda rewards moving away from the target; use a value >= 0")
            lam = None
        if p.get("MinorTargetLength") is not None and flat:
            ctx.warn(p, "MinorTargetLength has no effect on a 2D lattice (CompuCell3D uses it only in 3D)")
        if tid is None or target is None or lam is None or minor is None:
            continue
        if tid in table:
            ctx.warn(p, f"LengthEnergyParameters for type {tname} given again; this one overrides "
                        f"line {lines[tid]}")
        table[tid] = (target, lam, minor)
        lines[tid] = p.sourceline
    return LengthConstraintParams(by_type=table)


PARSERS = [ElementParser(name="LengthConstraint", aliases=("LengthConstraintLocalFlex",), parse=parse,
                         requires=("MomentOfInertia",), summary="cell length (elongation) constraint")]
