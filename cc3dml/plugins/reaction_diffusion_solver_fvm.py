"""<Steppable Type="ReactionDiffusionSolverFVM">: CompuCell3D's finite-volume reaction-diffusion solver.

    <DeltaT unit="s|min|hr|day">1</DeltaT>   <DeltaX>1</DeltaX> [<DeltaY/> <DeltaZ/>]   <AutoTimeSubStep/>
    <DiffusionField Name="F">                                   (Name is required)
        <DiffusionData>
            <DiffusionConstant>D</DiffusionConstant>            one diffusion mode is required:
            <DiffusionCoefficient CellType="T">D_T</DiffusionCoefficient>
            <DiffusivityByType/> | <DiffusivityFieldInMedium/> | <DiffusivityFieldEverywhere/>
            <PermIntCoefficient Type1= Type2=>P</PermIntCoefficient>  <PermIntBias Type1= Type2=>b</PermIntBias>
            <SimplePermInt/>
            <InitialConcentrationExpression>x/50</InitialConcentrationExpression>
        </DiffusionData>
        <ReactionData>
            <ExpressionSymbol>u</ExpressionSymbol>
            <ExpressionMult>-1+u*v</ExpressionMult>            (times the field's own concentration)
            <ExpressionIndep>0.1</ExpressionIndep>
        </ReactionData>
        <SecretionData> Secretion, Uptake, SecretionOnContact, ConstantConcentration </SecretionData>
        <BoundaryConditions><Plane Axis="X"><ConstantValue PlanePosition="Min" Value="0"/> ...
    </DiffusionField>

CompuCell3D's reading rules, kept: the last diffusion mode named wins (constant, by type, field in
medium, field everywhere); a later DiffusionCoefficient / PermIntCoefficient for the same type(s)
wins (they are assignments); secretion data keep the first entry of a type (DiffSecrData);
every boundary is ConstantDerivative 0 unless given; the reaction expressions (muParser) see the
fields' symbols, x, y, z and t (seconds).  Elements CompuCell3D ignores (SimpleMassConservation,
FieldName) are accepted silently or with a warning.
"""
from __future__ import annotations

from cpm.model.fvm import (BC_FLUX, BC_NONE, BC_VALUE, MODE_BY_TYPE, MODE_CONSTANT, MODE_FIELD_EVERYWHERE,
                           MODE_FIELD_IN_MEDIUM, SYMBOL_SUFFIX, TIME_UNITS, FVMFieldSpec,
                           ReactionDiffusionSolverFVMSpec)
from ..values import ValueProblem, parse_int
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser
from .diffusion_solver_fe import _secretion_data

NAME = "ReactionDiffusionSolverFVM"
KNOWN = ("DeltaT", "DeltaX", "DeltaY", "DeltaZ", "AutoTimeSubStep", "DiffusionField", "FluctuationCompensator",
         "SimpleMassConservation")
FIELD_KNOWN = ("DiffusionData", "ReactionData", "SecretionData", "BoundaryConditions")
DATA_KNOWN = ("DiffusionConstant", "DiffusionCoefficient", "DiffusivityByType", "DiffusivityFieldInMedium",
              "DiffusivityFieldEverywhere", "PermIntCoefficient", "PermIntBias", "SimplePermInt",
              "InitialConcentrationExpression", "FieldName")
REACTION_KNOWN = ("ExpressionSymbol", "ExpressionMult", "ExpressionIndep")
AXES = {"X": 0, "Y": 1, "Z": 2}
BUILTINS = ("x", "y", "z", "t")


def _text(el) -> str:
    return "" if el is None or el.text is None else el.text.strip()


def _positive(ctx, el, label):
    v = ctx.float_text(el, label)
    if v is not None and not v > 0:
        ctx.error(el, f"{label} must be greater than zero, got {v:g}")
        return None
    return v


def _f32(v: float) -> float:
    import numpy as np
    return float(np.float32(v))


def _pair_table(ctx, data, tag, fs, both_ways):
    out = {}
    for e in ctx.children(data, tag):
        a, b = ctx.attr(e, "Type1"), ctx.attr(e, "Type2")
        ta, tb = ctx.type_id(e, a), ctx.type_id(e, b)
        v = ctx.float_text(e, f"{tag} {a}-{b} (field {fs.name})")
        if ta is None or tb is None or v is None:
            continue
        out[(ta, tb)] = v
        if both_ways:
            out[(tb, ta)] = v
    return out


def _diffusion_data(ctx, data, fs):
    ctx.check_children(data, DATA_KNOWN, "<DiffusionData> (ReactionDiffusionSolverFVM)")
    defined = False
    e = ctx.first(data, "DiffusionConstant")
    if e is not None:
        v = ctx.float_text(e, f"DiffusionConstant of field {fs.name}")
        if v is not None:
            fs.diffusion_constant = v
        defined = True
    if ctx.first(data, "DiffusivityByType", warn_repeats=False) is not None:
        fs.mode = MODE_BY_TYPE
    for tag, mode in (("DiffusivityFieldInMedium", MODE_FIELD_IN_MEDIUM),
                      ("DiffusivityFieldEverywhere", MODE_FIELD_EVERYWHERE)):
        e = ctx.first(data, tag, warn_repeats=False)
        if e is not None:
            if defined:
                ctx.warn(e, f"field {fs.name}: <{tag}> overrides the diffusion mode given before it, as in "
                            "CompuCell3D")
            defined = True
            fs.mode = mode
    if not defined:
        ctx.error(data, f"field {fs.name}: no diffusion mode (CompuCell3D stops: 'A diffusion mode must be "
                        "defined in DiffusionData')",
                  "give <DiffusionConstant>, <DiffusivityFieldInMedium/> or <DiffusivityFieldEverywhere/>")
    for e in ctx.children(data, "DiffusionCoefficient"):
        name = ctx.attr(e, "CellType")
        t = ctx.type_id(e, name)
        v = ctx.float_text(e, f"DiffusionCoefficient of {name} (field {fs.name})")
        if t is not None and v is not None:
            fs.diffusion_by_type[t] = v          # an assignment: a later one wins
    fs.permeation = _pair_table(ctx, data, "PermIntCoefficient", fs, True)
    fs.permeation_bias = _pair_table(ctx, data, "PermIntBias", fs, False)
    fs.simple_permeable = ctx.first(data, "SimplePermInt", warn_repeats=False) is not None
    e = ctx.first(data, "InitialConcentrationExpression")
    if e is not None:
        from cpm.model.expr import LawError, compile_vars
        try:
            compile_vars(_text(e), ("x", "y", "z"), where="InitialConcentrationExpression", example="x/50")
            fs.initial_expression = _text(e)
        except LawError as err:
            ctx.error(e, f"InitialConcentrationExpression of field {fs.name}: {err.message}", err.hint)


def _reaction_data(ctx, rd, fs):
    ctx.check_children(rd, REACTION_KNOWN, "<ReactionData>")
    e = ctx.first(rd, "ExpressionSymbol")
    if e is not None and _text(e):
        fs.symbol = _text(e)
    mult = [_text(e) for e in ctx.children(rd, "ExpressionMult")]
    indep = [_text(e) for e in ctx.children(rd, "ExpressionIndep")]
    fs.multiplier = "+".join(mult) if mult and "+".join(mult) else "0.0"
    fs.independent = "+".join(indep) if indep and "+".join(indep) else "0.0"
    return rd


def _boundary_conditions(ctx, bc, fs, dims, periodic):
    ctx.check_children(bc, ("Plane",), "<BoundaryConditions>")
    kinds, values = list(fs.bc_kinds), list(fs.bc_values)
    for plane in ctx.children(bc, "Plane"):
        axis = ctx.attr(plane, "Axis")
        if axis is None:
            continue
        if axis not in AXES or (AXES[axis] == 2 and dims is not None and dims[2] == 1):
            ctx.error(plane, f"Plane Axis={axis!r}: ReactionDiffusionSolverFVM has no such boundary here "
                             "(CompuCell3D stops: 'Unknown surface name')",
                      'write Axis="X" or "Y" (and "Z" in 3D), upper case')
            continue
        a = AXES[axis]
        for e in [c for c in plane if isinstance(c.tag, str)]:
            if e.tag not in (BC_VALUE, BC_FLUX):
                ctx.error(e, f"unknown boundary condition type <{e.tag}> (CompuCell3D stops here)",
                          "valid inputs are ConstantValue and ConstantDerivative")
                continue
            if periodic[a]:
                ctx.error(e, "Cannot specify a boundary condition for a periodic boundary (CompuCell3D stops here)")
                continue
            pos = ctx.attr(e, "PlanePosition")
            v = ctx.float_attr(e, "Value")
            if pos is None or v is None:
                continue
            if pos not in ("Min", "Max"):
                ctx.error(e, f"PlanePosition={pos!r}: CompuCell3D knows only Min and Max (case-sensitive)",
                          'write PlanePosition="Min" or "Max"')
                continue
            j = 2 * a + (0 if pos == "Min" else 1)
            kinds[j], values[j] = e.tag, _f32(v)
    fs.bc_kinds, fs.bc_values = tuple(kinds), tuple(values)


def _potts_text(el, axis):
    root = el.getparent()
    potts = next((c for c in root if getattr(c, "tag", None) == "Potts"), None) if root is not None else None
    b = next((c for c in potts if getattr(c, "tag", None) == f"Boundary_{axis}"), None) if potts is not None else None
    return _text(b)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, f"the {NAME} steppable")
    freq = 1
    if el.get("Frequency") is not None:
        try:
            freq = max(parse_int(el.get("Frequency"), unsigned=True)[0], 1)
        except ValueProblem:
            freq = 1
    spec = ReactionDiffusionSolverFVMSpec(type=NAME, frequency=freq, source=ctx.src(el))
    dims = ctx.dim
    if dims is not None and (dims[2] == 1) != (min(dims) == 1):
        ctx.error(el, f"{NAME} on a {dims[0]}x{dims[1]}x{dims[2]} lattice: CompuCell3D's solver handles 2D lattices "
                      "only in the xy plane (z = 1)", "make the lattice x by y by 1")
    e = ctx.first(el, "DeltaT")
    if e is not None:
        v = _positive(ctx, e, "DeltaT")
        unit = e.get("unit")
        if unit is not None and unit not in TIME_UNITS:
            ctx.error(e, f"Unrecognized time unit: {unit}", f"write unit= one of {', '.join(TIME_UNITS)}")
            unit = None
        if v is not None:
            spec.unit = unit or "s"
            spec.delta_t = _f32(v) * _f32(TIME_UNITS[spec.unit])
    three_d = dims is not None and dims[2] > 1
    dx, dy, dz = 1.0, 1.0, 1.0
    e = ctx.first(el, "DeltaX")
    if e is not None:                    # CompuCell3D reads DeltaY and DeltaZ only after a DeltaX
        dx = _positive(ctx, e, "DeltaX") or 1.0
        ey, ez = ctx.first(el, "DeltaY"), ctx.first(el, "DeltaZ")
        dy = (_positive(ctx, ey, "DeltaY") or 1.0) if ey is not None else dx
        dz = (_positive(ctx, ez, "DeltaZ") or 1.0) if ez is not None else (dx if three_d else 1.0)
    else:
        for tag in ("DeltaY", "DeltaZ"):
            e = ctx.first(el, tag, warn_repeats=False)
            if e is not None:
                ctx.warn(e, f"<{tag}> without <DeltaX> is ignored, as in CompuCell3D (lengths stay 1)")
    spec.lengths = (_f32(dx), _f32(dy), _f32(dz))
    spec.auto_substep = ctx.first(el, "AutoTimeSubStep", warn_repeats=False) is not None
    spec.periodic = tuple(_potts_text(el, a) == "periodic" for a in "xyz")
    fc = ctx.first(el, "FluctuationCompensator", warn_repeats=False)
    if fc is not None:
        spec.fluctuation_compensator = True
    names, elements = {}, {}
    for fe in ctx.children(el, "DiffusionField"):
        ctx.check_children(fe, FIELD_KNOWN, "<DiffusionField> (ReactionDiffusionSolverFVM)")
        name = fe.get("Name")
        if not name:
            ctx.error(fe, "Each diffusion field must be given a name with the DiffusionField attribute Name",
                      '<DiffusionField Name="C1">')
            continue
        if name in names:
            ctx.error(fe, f"field {name} is declared twice (first at line {names[name]}): each FVM diffusion field "
                          "must have a unique name")
            continue
        names[name] = fe.sourceline
        fs = FVMFieldSpec(name=name, source=ctx.src(fe), symbol=name + SYMBOL_SUFFIX,
                          bc_kinds=tuple(BC_NONE if spec.periodic[i // 2] else BC_FLUX for i in range(6)))
        data = ctx.first(fe, "DiffusionData")
        if data is None:
            ctx.error(fe, f"field {name}: a DiffusionData element must be defined per FVM diffusion field")
        else:
            _diffusion_data(ctx, data, fs)
        rd = ctx.first(fe, "ReactionData")
        if rd is not None:
            _reaction_data(ctx, rd, fs)
        sd = ctx.first(fe, "SecretionData")
        if sd is not None:
            _secretion_data(ctx, sd, fs)
            only_uptake = sorted(set(fs.uptake) - set(fs.secretion))
            if only_uptake:
                ctx.warn(sd, f"field {name}: Uptake of a type without <Secretion> has no effect in CompuCell3D's "
                             "ReactionDiffusionSolverFVM (it takes up only where it also secretes)",
                         'add <Secretion Type="...">0</Secretion> for that type')
        bc = ctx.first(fe, "BoundaryConditions")
        if bc is not None:
            _boundary_conditions(ctx, bc, fs, dims, spec.periodic)
        spec.diffusion_fields.append(fs)
        elements[name] = fe
    _check_reactions(ctx, spec, elements)
    return spec


def _check_reactions(ctx, spec, elements):
    from cpm.model.expr import LawError, compile_vars
    symbols = [f.symbol for f in spec.diffusion_fields]
    for f in spec.diffusion_fields:
        if f.symbol in BUILTINS or symbols.count(f.symbol) > 1:
            ctx.error(elements.get(f.name), f"field {f.name}: reaction symbol {f.symbol!r} clashes with another "
                                            "symbol or with x, y, z, t", "give <ExpressionSymbol> another name")
    names = BUILTINS + tuple(symbols)
    for f in spec.diffusion_fields:
        for label, text in (("ExpressionMult", f.multiplier), ("ExpressionIndep", f.independent)):
            try:
                compile_vars(text, names, where=label, example=f"-0.1*{f.symbol}")
            except LawError as err:
                ctx.error(elements.get(f.name), f"{label} of field {f.name}: {err.message}", err.hint)


PARSERS = [ElementParser(name=NAME, kind=STEPPABLE, parse=parse, role=ROLE_STEPPABLE,
                         requires=("PixelTracker", "NeighborTracker"),     # its init() loads them
                         summary="chemical fields: finite-volume reaction-diffusion (muParser reactions, "
                                 "permeable cell interfaces)")]
