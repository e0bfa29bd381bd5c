"""<Steppable Type="SteadyStateDiffusionSolver"> (3D) and "SteadyStateDiffusionSolver2D".

    <DiffusionField [Name="F"]>
        [<ManageSecretionInPython/>]
        <DiffusionData> FieldName, DiffusionConstant (or Global...), DecayConstant, DeltaX, DeltaT,
                        InitialConcentrationExpression | ConcentrationFileName </DiffusionData>
        <SecretionData> <Secretion Type=>s</Secretion> <Uptake Type= MaxUptake= RelativeUptakeRate=
                        MichaelisMentenCoef=/> </SecretionData>
        <OxygenSecretion><Parameters CellType= bf= pblood= beta= n= Khem= alpha= Hb= delta=/></OxygenSecretion>  (3D)
        <BoundaryConditions><Plane Axis="X"><Periodic/> | <ConstantValue|ConstantDerivative PlanePosition= Value=/>
    </DiffusionField>

CompuCell3D's reading (the engine: cpm/pde/steady_state.py): a plane left out is Periodic; two
ConstantValue entries on an axis drop its ConstantDerivative ones; the 2D solver reads no Z
axis (a Z plane there overwrites the X planes, as in CompuCell3D: a warning says so); the
list of boundary conditions is indexed by field number (a warning when a field has none but a
later one has).  SecretionOnContact and ConstantConcentration make CompuCell3D call a null
function (it crashes): an error here.  The diffusion constant must be positive (CompuCell3D
divides by it).
"""
from __future__ import annotations

from cpm.model.steady_state import (DERIVATIVE, PERIODIC, VALUE, OxygenParameters, SteadyStateBC,
                                    SteadyStateDiffusionSolverSpec, SteadyStateFieldSpec)
from ..values import ValueProblem, parse_int
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser
from .diffusion_solver_fe import _expression, _read_file, field_name_of

KNOWN = ("DiffusionField", "Serialize", "ReadFromFile")
FIELD_KNOWN = ("DiffusionData", "SecretionData", "BoundaryConditions", "ManageSecretionInPython",
               "OxygenSecretion", "ReadFromFile")
OXYGEN = ("bf", "pblood", "beta", "n", "Khem", "alpha", "Hb", "delta")


def _num(ctx, data, tags, label):
    v = None
    for tag in tags:                          # a later tag of the list wins (Global... after the plain one)
        e = ctx.first(data, tag)
        if e is not None:
            x = ctx.float_text(e, label)
            v = x if x is not None else v
    return v


def _boundary(ctx, bc, two_d):
    kinds, values = [PERIODIC] * 6, [0.0] * 6
    for plane in ctx.children(bc, "Plane"):
        axis = plane.get("Axis")
        if axis is None:
            ctx.error(plane, "Boundary Condition specification Plane element is missing Axis attribute")
            continue
        index = {"x": 0, "X": 0, "y": 2, "Y": 2}.get(axis, 0)
        if not two_d and axis in ("z", "Z"):
            index = 4
        elif axis not in ("x", "X", "y", "Y"):
            ctx.warn(plane, f"Plane Axis={axis!r}: CompuCell3D's {'2D ' if two_d else ''}steady-state solver "
                            "reads it as the X axis", "remove the plane or write the X planes you mean")
        if ctx.first(plane, "Periodic", warn_repeats=False) is not None:
            kinds[index] = kinds[index + 1] = PERIODIC
            continue
        cvs, cds = ctx.children(plane, VALUE), ctx.children(plane, DERIVATIVE)
        for kind, els in ((VALUE, cvs), (DERIVATIVE, cds if len(cvs) <= 1 else [])):
            for e in els:
                pos = (e.get("PlanePosition") or "").lower()
                v = ctx.float_attr(e, "Value")
                if pos not in ("min", "max"):
                    ctx.error(e, "PlanePosition attribute has to be either max on min")
                    continue
                if v is not None:
                    j = index + (0 if pos == "min" else 1)
                    kinds[j], values[j] = kind, v
    return SteadyStateBC(tuple(kinds), tuple(values))


def _parser(two_d):
    name = "SteadyStateDiffusionSolver2D" if two_d else "SteadyStateDiffusionSolver"

    def parse(el, ctx):
        ctx.check_children(el, KNOWN, f"the {name} steppable")
        freq = 1
        if el.get("Frequency") is not None:
            try:
                freq = max(parse_int(el.get("Frequency"), unsigned=True)[0], 1)
            except ValueProblem:
                freq = 1
        spec = SteadyStateDiffusionSolverSpec(type=name, frequency=freq, source=ctx.src(el), two_d=two_d)
        if two_d and ctx.dim is not None and ctx.dim[2] != 1:
            ctx.error(el, f"{name} needs a lattice with z = 1 (it solves on x and y)")
        for tag in ("Serialize", "ReadFromFile"):
            e = ctx.first(el, tag, warn_repeats=False)
            if e is not None:
                ctx.warn(e, f"<{tag}> is ignored: cpm does not read or write the solver's field files")
        without_bc = None
        for fe in ctx.children(el, "DiffusionField"):
            ctx.check_children(fe, FIELD_KNOWN, "<DiffusionField>")
            fname = field_name_of(fe)
            if not fname:
                ctx.error(fe, "<DiffusionField> has no name", "add <FieldName>FGF</FieldName> to its <DiffusionData>")
                continue
            fs = SteadyStateFieldSpec(name=fname, source=ctx.src(fe))
            fs.manage_in_python = ctx.first(fe, "ManageSecretionInPython", warn_repeats=False) is not None
            data = ctx.first(fe, "DiffusionData")
            if data is not None:
                d = _num(ctx, data, ("DiffusionConstant", "GlobalDiffusionConstant"), f"DiffusionConstant of {fname}")
                fs.diffusion_constant = d if d is not None else 0.0
                k = _num(ctx, data, ("DecayConstant", "GlobalDecayConstant"), f"DecayConstant of {fname}")
                fs.decay_constant = k if k is not None else 0.0
                for tag in ("DeltaX", "DeltaT"):
                    v = _num(ctx, data, (tag,), f"{tag} of {fname}")
                    if v is not None:
                        setattr(fs, "delta_x" if tag == "DeltaX" else "delta_t", v)
                ex, fn = ctx.first(data, "InitialConcentrationExpression"), ctx.first(data, "ConcentrationFileName")
                if ex is not None:
                    _expression(ctx, ex, fs)
                elif fn is not None:
                    _read_file(ctx, fn, fs)
            if not fs.diffusion_constant > 0:
                ctx.error(data if data is not None else fe,
                          f"field {fname}: {name} needs a positive DiffusionConstant (CompuCell3D divides by it)")
            sd = ctx.first(fe, "SecretionData")
            if sd is not None:
                ctx.check_children(sd, ("Secretion", "Uptake", "SecretionOnContact", "ConstantConcentration"),
                                   "<SecretionData>")
                for tag in ("SecretionOnContact", "ConstantConcentration"):
                    for e in ctx.children(sd, tag):
                        ctx.error(e, f"<{tag}> in {name}: CompuCell3D's solver has no such secretion and calls a "
                                     "null function (it crashes)", "remove it, or use <Secretion>")
                for e in ctx.children(sd, "Secretion"):
                    t = ctx.type_id(e, ctx.attr(e, "Type"))
                    v = ctx.float_text(e, f"Secretion of field {fname}")
                    fs.secretes = True
                    if t is not None and v is not None and t not in fs.secretion:
                        fs.secretion[t] = v
                for e in ctx.children(sd, "Uptake"):
                    t = ctx.type_id(e, ctx.attr(e, "Type"))
                    vals = [ctx.float_attr(e, a, required=False, default=0.0)
                            for a in ("MaxUptake", "RelativeUptakeRate", "MichaelisMentenCoef")]
                    fs.secretes = True
                    if t is not None and None not in vals and t not in fs.uptake:
                        fs.uptake[t] = tuple(vals)
            ox = ctx.first(fe, "OxygenSecretion")
            if ox is not None:
                if two_d:
                    ctx.warn(ox, "SteadyStateDiffusionSolver2D ignores <OxygenSecretion> (only the 3D solver reads it)")
                else:
                    for e in ctx.children(ox, "Parameters"):
                        t = ctx.type_id(e, ctx.attr(e, "CellType"))
                        p = OxygenParameters(**{a: (ctx.float_attr(e, a, required=False, default=0.0) or 0.0)
                                                for a in OXYGEN})
                        if t is not None and t not in fs.oxygen:
                            fs.oxygen[t] = p
            bc = ctx.first(fe, "BoundaryConditions")
            if bc is not None:
                spec.boundary.append(_boundary(ctx, bc, two_d))
                if without_bc is not None:
                    ctx.warn(bc, f"field {without_bc} has no <BoundaryConditions>, so CompuCell3D gives it these "
                                 f"(it indexes its list of boundary conditions by field number)")
                    without_bc = None
            elif without_bc is None:
                without_bc = fname
            spec.fields.append(fs)
        return spec

    return ElementParser(name=name, kind=STEPPABLE, parse=parse, role=ROLE_STEPPABLE, extra_requires=("CenterOfMass",),
                         summary=f"chemical fields: steady-state Helmholtz solve ({'2D' if two_d else '3D'})")


PARSERS = [_parser(False), _parser(True)]
