"""<Steppable Type="DiffusionSolverFE">: chemical fields and CompuCell3D's explicit solver.

    <DiffusionField [Name="F"]>                        one per field (Name wins over FieldName)
        <DiffusionData>
            <FieldName>F</FieldName>
            <DiffusionConstant>D</DiffusionConstant>    (or GlobalDiffusionConstant, which wins)
            <DecayConstant>k</DecayConstant>            (or GlobalDecayConstant, which wins)
            <DiffusionCoefficient CellType="T">D_T</DiffusionCoefficient>
            <DecayCoefficient CellType="T">k_T</DecayCoefficient>
            <InitialConcentrationExpression>x*y</InitialConcentrationExpression>   (muParser, x y z)
            <ConcentrationFileName>Simulation/F.txt</ConcentrationFileName>        (x y z value lines)
            <ConcentrationThresholds MinConcentration= MaxConcentration=/>
        </DiffusionData>
        <SecretionData>
            <Secretion Type="T">s</Secretion>
            <SecretionOnContact Type="T" SecreteOnContactWith="U">s</SecretionOnContact>
            <ConstantConcentration Type="T">c</ConstantConcentration>
            <Uptake Type="T" MaxUptake= RelativeUptakeRate=/>
        </SecretionData>
        <BoundaryConditions>
            <Plane Axis="X"><Periodic/></Plane>  |  <ConstantValue PlanePosition="Min" Value=/> ...
        </BoundaryConditions>
    </DiffusionField>

CompuCell3D's reading rules, kept: for a type listed twice the first entry wins (its maps
are filled with ``insert``); without ``<BoundaryConditions>`` each axis follows the Potts
boundary (Periodic, else a zero ConstantDerivative), but once the element is there an axis
it does not mention is Periodic (CompuCell3D's default plane); with two ConstantValue
planes on an axis its ConstantDerivative entries are ignored.  Elements CompuCell3D's
DiffusionSolverFE reads but never uses (DoNotDiffuseTo, DoNotDecayIn, DeltaT,
ExtraTimesPerMCS, CouplingTerm, AdditionalTerm, MichaelisMentenCoef) get a warning saying
so; features that would change the dynamics and are not implemented (UseBoxWatcher,
FluctuationCompensator, ReadFromFile) are reported as not implemented.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Optional

from cpm.model.errors import did_you_mean
from cpm.model.spec import (BC_DERIVATIVE, BC_PERIODIC, BC_VALUE, DiffusionFieldSpec, DiffusionSolverFESpec, Source)
from ..values import ValueProblem, parse_int
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser

NAME = "DiffusionSolverFE"
KNOWN = ("DiffusionField", "Serialize", "ReadFromFile", "FluctuationCompensator")
FIELD_KNOWN = ("DiffusionData", "SecretionData", "BoundaryConditions", "ReadFromFile")
DATA_KNOWN = ("FieldName", "DiffusionConstant", "GlobalDiffusionConstant", "DecayConstant", "GlobalDecayConstant",
              "DiffusionCoefficient", "DecayCoefficient", "DeltaX", "DeltaT", "ExtraTimesPerMCS", "UseBoxWatcher",
              "DoNotDiffuseTo", "DoNotDecayIn", "CouplingTerm", "ConcentrationThresholds", "ConcentrationFileName",
              "InitialConcentrationExpression", "AdditionalTerm", "CallUserFuncs", "CFunc", "FuncName",
              "FieldDependencies")
SECR_KNOWN = ("Secretion", "SecretionOnContact", "ConstantConcentration", "Uptake")
# elements CompuCell3D's DiffusionSolverFE (CPU) reads but never uses: (why, hint)
UNUSED = {
    "DoNotDiffuseTo": ("CompuCell3D's DiffusionSolverFE reads DoNotDiffuseTo but never uses it",
                       'give the type a zero coefficient: <DiffusionCoefficient CellType="...">0</DiffusionCoefficient>'),
    "DoNotDecayIn": ("CompuCell3D's DiffusionSolverFE reads DoNotDecayIn but never uses it",
                     'give the type a zero coefficient: <DecayCoefficient CellType="...">0</DecayCoefficient>'),
    "DeltaT": ("DeltaT has no effect in DiffusionSolverFE: its constants are per pixel and per MCS", None),
    "ExtraTimesPerMCS": ("ExtraTimesPerMCS has no effect in DiffusionSolverFE: it chooses the number of "
                         "sub-steps from the largest diffusion and decay constants", None),
    "CouplingTerm": ("CompuCell3D's DiffusionSolverFE (CPU) reads CouplingTerm but never applies it", None),
    "AdditionalTerm": ("CompuCell3D's DiffusionSolverFE (CPU) ignores AdditionalTerm",
                       'reaction terms need <Steppable Type="ReactionDiffusionSolverFE">'),
    "CallUserFuncs": ("CompuCell3D's DiffusionSolverFE (CPU) ignores user functions", None),
    "CFunc": ("CompuCell3D's DiffusionSolverFE (CPU) ignores user functions", None),
    "FuncName": ("CompuCell3D's DiffusionSolverFE (CPU) ignores user functions", None),
    "FieldDependencies": ("CompuCell3D's DiffusionSolverFE (CPU) ignores user functions", None),
}


@dataclass
class SolverDialect:
    """What one explicit solver of the DiffusionSolverFE family reads and uses (the parsing of
    ``<DiffusionField>`` is shared; ReactionDiffusionSolverFE passes its own)."""
    name: str = NAME
    known: tuple = KNOWN                      # the steppable's children
    unused: dict = field(default_factory=lambda: UNUSED)   # DiffusionData elements read, never used
    delta_x_note: str = ("DeltaX barely matters in CompuCell3D's DiffusionSolverFE: the constants are per "
                         "pixel and MCS; it only scales ConstantDerivative values on axes 1 or 2 pixels long")
    field_known: tuple = ()                   # extra <DiffusionField> children (KernelDiffusionSolver's)


DIFFUSION_SOLVER_FE = SolverDialect()
FLT_MIN = 1.1754943508222875e-38
FLT_MAX = 3.4028234663852886e+38
AXES = {"x": 0, "X": 0, "y": 1, "Y": 1, "z": 2, "Z": 2}

# PDE solvers whose fields a Chemotaxis plugin may name (DiffusionField/FieldName layout)
PDE_SOLVERS = ("DiffusionSolverFE", "FlexibleDiffusionSolverFE", "FastDiffusionSolver2DFE", "KernelDiffusionSolver",
               "ReactionDiffusionSolverFE", "FlexibleReactionDiffusionSolverFE", "SteadyStateDiffusionSolver",
               "SteadyStateDiffusionSolver2D", "DiffusionSolverFE_Implicit", "DiffusionSolverFE_OpenCL",
               "FlexibleDiffusionSolverADE", "AdvectionDiffusionSolverFE", "ReactionDiffusionSolverFVM",
               "ReactionDiffusionSolverFE_SavHog", "ReactionDiffusionSolverFE_OpenCL_Implicit")


def _text(el) -> str:
    return "" if el.text is None else el.text.strip()


def field_name_of(field_el) -> str:
    """The name CompuCell3D registers a <DiffusionField> under (Name attribute, else FieldName)."""
    name = field_el.get("Name")
    if name:
        return name
    data = next((c for c in field_el if getattr(c, "tag", None) == "DiffusionData"), None)
    if data is not None:
        fn = next((c for c in data if getattr(c, "tag", None) == "FieldName"), None)
        if fn is not None:
            return _text(fn)
    return ""


def declared_fields(root) -> dict[str, str]:
    """Every chemical field the model's PDE solver steppables declare: name -> solver type."""
    out: dict[str, str] = {}
    if root is None:
        return out
    for st in root:
        if getattr(st, "tag", None) != "Steppable" or st.get("Type") not in PDE_SOLVERS:
            continue
        for fe in st:
            if getattr(fe, "tag", None) == "DiffusionField":
                n = field_name_of(fe)
                if n and n not in out:
                    out[n] = st.get("Type")
    return out


def _first(ctx, el, tag):
    return ctx.first(el, tag) if el is not None else None


def _typed_table(ctx, parent, tag, label) -> dict[int, float]:
    """``<tag CellType="T">v</tag>`` rows; the first entry for a type wins (CompuCell3D inserts)."""
    out: dict[int, float] = {}
    lines: dict[int, int] = {}
    for e in ctx.children(parent, tag):
        name = ctx.attr(e, "CellType")
        t = ctx.type_id(e, name)
        v = ctx.float_text(e, f"{label} of {name}")
        if t is None or v is None:
            continue
        if t in out:
            ctx.warn(e, f"{label} of {name} is given again: CompuCell3D keeps the first value "
                        f"{out[t]:g} (line {lines[t]})")
            continue
        out[t] = v
        lines[t] = e.sourceline
    return out


def _resolve_path(ctx, name: str) -> str:
    base = ctx.base_dir or os.getcwd()
    return os.path.normpath(os.path.join(base, name))


def _read_file(ctx, el, fs: DiffusionFieldSpec) -> None:
    from ..filerefs import check_inside
    from cpm.model.concentration import MAX_PROBLEMS, ConcentrationFileError, read_concentration_file
    name = _text(el)
    if not name:
        ctx.error(el, "empty <ConcentrationFileName>", "give the file's path relative to the project folder")
        return
    path = _resolve_path(ctx, name)
    fs.concentration_file = path
    quote = check_inside(ctx, el, "concentration file", path)
    if not os.path.isfile(path):
        ctx.error(el, f"concentration file not found: {path}",
                  "ConcentrationFileName is relative to the project folder (the .cc3d file's folder)")
        return
    try:
        fs.initial_points = read_concentration_file(path, ctx.dim, quote=quote)
    except ConcentrationFileError as e:
        if e.binary:
            ctx.error(el, f"concentration file {path} is a binary file, not text",
                      "one site per line: integer x y z, then the concentration")
            return
        for ln, msg, hint in e.problems[:MAX_PROBLEMS]:
            ctx.diag.error_at(path, ln, f"ConcentrationFileName of field {fs.name}", msg, hint)
        if len(e.problems) > MAX_PROBLEMS:
            ctx.diag.error_at(path, None, "", f"... and {len(e.problems) - MAX_PROBLEMS} more bad lines")
    except OSError as e:
        ctx.error(el, f"cannot read concentration file {path}: {e.strerror or type(e).__name__}")


def _expression(ctx, el, fs: DiffusionFieldSpec) -> None:
    from cpm.model.expr import LawError, compile_law
    text = _text(el)
    try:
        compile_law(text, builtins=("x", "y", "z"), where="InitialConcentrationExpression", example="x*y")
    except LawError as e:
        ctx.error(el, f"InitialConcentrationExpression of field {fs.name}: {e.message}", e.hint)
        return
    fs.initial_expression = text


def _diffusion_data(ctx, data, fs: DiffusionFieldSpec, dialect: SolverDialect = DIFFUSION_SOLVER_FE) -> None:
    ctx.check_children(data, DATA_KNOWN, "<DiffusionData>")
    for tag in ("DiffusionConstant", "GlobalDiffusionConstant"):
        e = ctx.first(data, tag)
        if e is not None:
            v = ctx.float_text(e, f"{tag} of field {fs.name}")
            if v is not None:
                fs.diffusion_constant = v
    for tag in ("DecayConstant", "GlobalDecayConstant"):
        e = ctx.first(data, tag)
        if e is not None:
            v = ctx.float_text(e, f"{tag} of field {fs.name}")
            if v is not None:
                fs.decay_constant = v
    fs.diffusion_by_type = _typed_table(ctx, data, "DiffusionCoefficient", f"DiffusionCoefficient (field {fs.name})")
    fs.decay_by_type = _typed_table(ctx, data, "DecayCoefficient", f"DecayCoefficient (field {fs.name})")
    for label, v in ([("DiffusionConstant", fs.diffusion_constant)] +
                     [(f"DiffusionCoefficient of type {t}", d) for t, d in fs.diffusion_by_type.items()]):
        if v < 0:
            ctx.warn(data, f"field {fs.name}: {label} is negative ({v:g}); the explicit scheme is then unstable")
    e = ctx.first(data, "DeltaX")
    if e is not None:
        v = ctx.float_text(e, f"DeltaX of field {fs.name}", positive=True)
        if v is not None:
            fs.delta_x = v
            if v != 1.0:
                ctx.warn(e, dialect.delta_x_note)
    for tag, (why, hint) in dialect.unused.items():
        e = ctx.first(data, tag, warn_repeats=False)
        if e is not None:
            ctx.warn(e, f"{why}: ignored, as in CompuCell3D", hint)
    e = ctx.first(data, "UseBoxWatcher")
    if e is not None:
        ctx.not_implemented(e, f"{dialect.name} UseBoxWatcher",
                            f"{dialect.name} UseBoxWatcher (solving only inside the cells' bounding box) "
                            "is not implemented yet", "remove <UseBoxWatcher/> to solve on the whole lattice")
    th = ctx.first(data, "ConcentrationThresholds") if "ConcentrationThresholds" not in dialect.unused else None
    if th is not None:
        lo, hi = FLT_MIN, FLT_MAX
        if th.get("MinConcentration") is not None:
            v = ctx.float_attr(th, "MinConcentration")
            if v is not None:
                if v <= FLT_MIN:
                    ctx.error(th, f"MinConcentration {v:g} is too small: CompuCell3D requires a value above the "
                                  f"smallest positive float ({FLT_MIN:.9g})",
                              "leave MinConcentration out to clamp at that tiny positive value, or give a larger one")
                lo = v
        if th.get("MaxConcentration") is not None:
            v = ctx.float_attr(th, "MaxConcentration")
            if v is not None:
                if v >= FLT_MAX:
                    ctx.error(th, f"MaxConcentration {v:g} is too large: CompuCell3D requires a value below the "
                                  f"largest float ({FLT_MAX:.9g})")
                hi = v
        if hi <= lo:
            ctx.error(th, f"MaxConcentration ({hi:g}) must be greater than MinConcentration ({lo:g})")
        fs.thresholds = (lo, hi)
        if th.get("MinConcentration") is None:
            ctx.warn(th, "ConcentrationThresholds without MinConcentration clamps every concentration to at "
                         f"least {FLT_MIN:.3g} (CompuCell3D's default minimum), so nothing reaches 0")
    ex = ctx.first(data, "InitialConcentrationExpression") \
        if "InitialConcentrationExpression" not in dialect.unused else None
    fn = ctx.first(data, "ConcentrationFileName")
    if ex is not None:
        _expression(ctx, ex, fs)
        if fn is not None:
            ctx.warn(fn, f"field {fs.name}: ConcentrationFileName is ignored because "
                         "InitialConcentrationExpression is given (CompuCell3D uses the expression)")
    elif fn is not None:
        _read_file(ctx, fn, fs)


def _secretion_data(ctx, sd, fs: DiffusionFieldSpec) -> None:
    ctx.check_children(sd, SECR_KNOWN, "<SecretionData>")

    def first_wins(table, key, e, label, value):
        if key in table:
            ctx.warn(e, f"{label} is given again: CompuCell3D keeps the first value")
            return
        table[key] = value

    for e in ctx.children(sd, "Secretion"):
        name = ctx.attr(e, "Type")
        t = ctx.type_id(e, name)
        v = ctx.float_text(e, f"Secretion of {name} (field {fs.name})")
        if t is not None and v is not None:
            first_wins(fs.secretion, t, e, f"Secretion of {name}", v)
    for e in ctx.children(sd, "SecretionOnContact"):
        name = ctx.attr(e, "Type")
        t = ctx.type_id(e, name)
        with_name = e.get("SecreteOnContactWith")
        if with_name is None:
            ctx.error(e, "<SecretionOnContact> needs the attribute SecreteOnContactWith=",
                      'name the one type whose contact triggers secretion, e.g. SecreteOnContactWith="Medium"')
            continue
        if "," in with_name:
            ctx.error(e, f"SecreteOnContactWith={with_name!r}: CompuCell3D takes one type name here",
                      "write one <SecretionOnContact> element per contact type")
            continue
        u = ctx.type_id(e, with_name.strip())
        v = ctx.float_text(e, f"SecretionOnContact of {name} (field {fs.name})")
        if t is not None and u is not None and v is not None:
            first_wins(fs.secretion_on_contact.setdefault(t, {}), u, e,
                       f"SecretionOnContact of {name} with {with_name}", v)
    for e in ctx.children(sd, "ConstantConcentration"):
        name = ctx.attr(e, "Type")
        t = ctx.type_id(e, name)
        v = ctx.float_text(e, f"ConstantConcentration of {name} (field {fs.name})")
        if t is not None and v is not None:
            first_wins(fs.constant_concentration, t, e, f"ConstantConcentration of {name}", v)
    for e in ctx.children(sd, "Uptake"):
        name = ctx.attr(e, "Type")
        t = ctx.type_id(e, name)
        mx = ctx.float_attr(e, "MaxUptake", required=False, default=0.0)
        rel = ctx.float_attr(e, "RelativeUptakeRate", required=False, default=0.0)
        if e.get("MichaelisMentenCoef") is not None:
            ctx.warn(e, "CompuCell3D's DiffusionSolverFE reads MichaelisMentenCoef but never uses it: ignored")
        if e.get("MaxUptake") is None and e.get("RelativeUptakeRate") is None:
            ctx.warn(e, f"Uptake of {name} gives neither MaxUptake nor RelativeUptakeRate: it takes nothing up")
        if t is not None and mx is not None and rel is not None:
            first_wins(fs.uptake, t, e, f"Uptake of {name}", (mx, rel))


def _boundary_conditions(ctx, bc, fs: DiffusionFieldSpec, potts_periodic, solver: str = NAME) -> None:
    ctx.check_children(bc, ("Plane",), "<BoundaryConditions>")
    kinds = [BC_PERIODIC] * 6
    values = [0.0] * 6
    seen = set()
    for plane in ctx.children(bc, "Plane"):
        ctx.check_children(plane, ("Periodic", "ConstantValue", "ConstantDerivative"), "<Plane>")
        axis_name = ctx.attr(plane, "Axis")
        if axis_name is None:
            continue
        if axis_name not in AXES:
            ctx.error(plane, f"Plane Axis={axis_name!r} is not an axis", "write Axis=\"X\", \"Y\" or \"Z\"")
            continue
        a = AXES[axis_name]
        seen.add(a)
        i = 2 * a
        if ctx.first(plane, "Periodic", warn_repeats=False) is not None:
            kinds[i] = kinds[i + 1] = BC_PERIODIC
            continue
        cvs = ctx.children(plane, "ConstantValue")
        cds = ctx.children(plane, "ConstantDerivative")
        groups = [(BC_VALUE, cvs)]
        if len(cvs) <= 1:
            groups.append((BC_DERIVATIVE, cds))
        elif cds:
            ctx.warn(cds[0], "ConstantDerivative is ignored on an axis with two ConstantValue planes, "
                             "as in CompuCell3D")
        for kind, els in groups:
            for e in els:
                pos = ctx.attr(e, "PlanePosition")
                v = ctx.float_attr(e, "Value")
                if pos is None or v is None:
                    continue
                p = pos.lower()
                if p not in ("min", "max"):
                    ctx.error(e, f"PlanePosition={pos!r} must be Min or Max", 'write PlanePosition="Min" or "Max"')
                    continue
                j = i + (0 if p == "min" else 1)
                kinds[j] = kind
                values[j] = v
        if not cvs and not cds:
            ctx.warn(plane, f"Plane Axis={axis_name!r} gives no condition: it stays Periodic (CompuCell3D's default)")
    for a in range(3):
        if a not in seen and ctx.dim is not None and ctx.dim[a] > 1 and not potts_periodic[a]:
            ctx.warn(bc, f"field {fs.name}: <BoundaryConditions> does not mention axis {'XYZ'[a]}, so "
                         f"CompuCell3D's {solver} makes it Periodic (not the Potts NoFlux boundary)",
                     f'add <Plane Axis="{"XYZ"[a]}"><ConstantDerivative PlanePosition="Min" Value="0"/>'
                     f'<ConstantDerivative PlanePosition="Max" Value="0"/></Plane> for no flux')
    fs.bc_kinds = tuple(kinds)
    fs.bc_values = tuple(values)


def _potts_periodic(el):
    """Which Potts axes DiffusionSolverFE takes as periodic: it compares ``Boundary_x`` ...
    lower-cased with "periodic" (the Potts itself is case-sensitive)."""
    root = el.getparent()
    potts = next((c for c in root if getattr(c, "tag", None) == "Potts"), None) if root is not None else None
    out = []
    for axis in "xyz":
        b = next((c for c in potts if getattr(c, "tag", None) == f"Boundary_{axis}"), None) \
            if potts is not None else None
        out.append(b is not None and _text(b).lower() == "periodic")
    return tuple(out)


def parse(el, ctx):
    return parse_solver(el, ctx, DIFFUSION_SOLVER_FE, DiffusionSolverFESpec)[0]


def parse_solver(el, ctx, dialect: SolverDialect, spec_cls):
    """The steppable ``el`` of ``dialect``'s solver: (spec, [(<DiffusionField> element, field spec)])."""
    NAME = dialect.name
    ctx.check_children(el, dialect.known, f"the {NAME} steppable")
    freq = 1
    if el.get("Frequency") is not None:
        try:
            freq = max(parse_int(el.get("Frequency"), unsigned=True)[0], 1)
        except ValueProblem:
            freq = 1                          # reported by the steppable loop
    spec = spec_cls(type=NAME, frequency=freq, source=ctx.src(el))
    pairs = []
    for tag, feature in (("FluctuationCompensator", f"{NAME} FluctuationCompensator"),
                         ("ReadFromFile", f"{NAME} ReadFromFile")):
        e = ctx.first(el, tag, warn_repeats=False)
        if e is not None:
            ctx.not_implemented(e, feature, f"{feature} is not implemented yet")
    ser = ctx.first(el, "Serialize", warn_repeats=False)
    if ser is not None:
        ctx.warn(ser, "<Serialize> is ignored: cpm does not write the solver's field files",
                 "write fields from a steppable (self.field.<name> is a numpy array)")
    potts_periodic = _potts_periodic(el)
    names: dict[str, int] = {}
    fields = ctx.children(el, "DiffusionField")
    if not fields:
        ctx.warn(el, f"{NAME} declares no <DiffusionField>: it has no effect")
    for fe in fields:
        ctx.check_children(fe, FIELD_KNOWN + dialect.field_known, "<DiffusionField>")
        name = field_name_of(fe)
        if not name:
            ctx.error(fe, "<DiffusionField> has no name", 'add <FieldName>FGF</FieldName> to its <DiffusionData> '
                                                          '(or Name="FGF" to <DiffusionField>)')
            continue
        if name in names:
            ctx.error(fe, f"field {name} is declared twice (first at line {names[name]})",
                      "give each <DiffusionField> its own name")
            continue
        names[name] = fe.sourceline
        fs = DiffusionFieldSpec(name=name, source=ctx.src(fe))
        fs.bc_kinds = tuple(BC_PERIODIC if potts_periodic[i // 2] else BC_DERIVATIVE for i in range(6))
        data = ctx.first(fe, "DiffusionData")
        if data is not None:
            _diffusion_data(ctx, data, fs, dialect)
        else:
            ctx.warn(fe, f"field {name} has no <DiffusionData>: it neither diffuses nor decays")
        sd = ctx.first(fe, "SecretionData")
        if sd is not None:
            _secretion_data(ctx, sd, fs)
        rf = ctx.first(fe, "ReadFromFile", warn_repeats=False)
        if rf is not None:
            ctx.not_implemented(rf, f"{NAME} ReadFromFile", f"{NAME} ReadFromFile is not implemented yet")
        bc = ctx.first(fe, "BoundaryConditions")
        if bc is not None:
            _boundary_conditions(ctx, bc, fs, potts_periodic, NAME)
        spec.fields.append(fs)
        pairs.append((fe, fs))
    return spec, pairs


PARSERS = [ElementParser(name=NAME, kind=STEPPABLE, parse=parse, role=ROLE_STEPPABLE,
                         summary="chemical fields: forward-Euler diffusion, decay and secretion")]
