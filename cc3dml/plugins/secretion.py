"""<Plugin Name="Secretion">: per-field secretion inside the sweep, and the FieldSecretor of
steppables (``self.get_field_secretor``).

    <Field Name="F" [ExtraTimesPerMC="e"]>    F: a field of a PDE solver of the model
        <Secretion Type="T">s</Secretion>     as DiffusionSolverFE's SecretionData, the
        <SecretionOnContact .../> <ConstantConcentration .../> <Uptake .../>   constants as written
    </Field>

Each field secretes 1 + e times per MCS at evenly spaced copy attempts (cpm/pde/fixed.py).
Without <Field> children the plugin only serves the FieldSecretor."""
from __future__ import annotations

from cpm.model.spec import SecretionParams
from .base import ElementParser


def parse(el, ctx):
    ctx.check_children(el, ("Field", "DisablePixelTracker", "DisableBoundaryPixelTracker"),
                       "the Secretion plugin")
    if not ctx.children(el, "Field"):
        ctx.warn(el, "Secretion declares no <Field>: it secretes only through steppables' get_field_secretor")
    return SecretionParams(
        disable_pixel_tracker=ctx.first(el, "DisablePixelTracker") is not None,
        disable_boundary_pixel_tracker=ctx.first(el, "DisableBoundaryPixelTracker") is not None,
        fields=_fields(el, ctx),
    )


def _fields(el, ctx) -> tuple:
    from cpm.model.pde_specs import SecretionFieldSpec
    from cpm.model.spec import DiffusionFieldSpec
    from .diffusion_solver_fe import _secretion_data, declared_fields
    declared = declared_fields(el.getparent())
    out = []
    for fe in ctx.children(el, "Field"):
        name = ctx.attr(fe, "Name")
        if name is None:
            continue
        if name not in declared:
            ctx.error(fe, f"Secretion: field {name!r} is not declared by any PDE solver of the model "
                          "(CompuCell3D crashes on it)",
                      f"declared fields: {', '.join(declared) or 'none'}")
            continue
        extra = ctx.int_attr(fe, "ExtraTimesPerMC", required=False, default=0, unsigned=True)
        fs = DiffusionFieldSpec(name=name, source=ctx.src(fe))
        _secretion_data(ctx, fe, fs)
        out.append(SecretionFieldSpec(data=fs, times_per_mcs=1 + (extra or 0)))
    return tuple(out)


def deps(params):
    extra = []
    if params is None or not params.disable_pixel_tracker:
        extra.append("PixelTracker")
    if params is None or not params.disable_boundary_pixel_tracker:
        extra.append("BoundaryPixelTracker")
    return ("CenterOfMass",), tuple(extra)


PARSERS = [ElementParser(name="Secretion", parse=parse, deps=deps, requires=("CenterOfMass",),
                         summary="per-field secretion inside the sweep; FieldSecretor for steppables")]
