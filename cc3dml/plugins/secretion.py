"""<Plugin Name="Secretion">: accepted only without <Field> children (then it has no
effect on the dynamics, §5.5); per-field secretion is not implemented yet."""
from __future__ import annotations

from cpm.model.spec import SecretionParams
from .base import ElementParser


def parse(el, ctx):
    ctx.check_children(el, ("Field", "DisablePixelTracker", "DisableBoundaryPixelTracker"),
                       "the Secretion plugin")
    fields = ctx.children(el, "Field")
    if fields:
        ctx.not_implemented(fields[0], "Secretion",
                            "Secretion with <Field> children is not implemented yet")
    else:
        ctx.warn(el, "Secretion declares no fields: it has no effect")
    return SecretionParams(
        disable_pixel_tracker=ctx.first(el, "DisablePixelTracker") is not None,
        disable_boundary_pixel_tracker=ctx.first(el, "DisableBoundaryPixelTracker") is not None,
    )


def deps(params):
    extra = []
    if params is None or not params.disable_pixel_tracker:
        extra.append("PixelTracker")
    if params is None or not params.disable_boundary_pixel_tracker:
        extra.append("BoundaryPixelTracker")
    return ("CenterOfMass",), tuple(extra)


PARSERS = [ElementParser(name="Secretion", parse=parse, deps=deps, requires=("CenterOfMass",),
                         summary="per-cell secretion hooks (no fields)")]
