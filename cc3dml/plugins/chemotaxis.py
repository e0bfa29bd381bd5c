"""<Plugin Name="Chemotaxis">: energy from a chemical field's concentration at the two pixels.

    <Algorithm>Merks|Regular|Reciprocated</Algorithm>       optional, default Merks
    <ChemicalField Name="FGF" [Source="DiffusionSolverFE"]>  one per field (Source is ignored)
        <ChemotaxisByType Type="Amoeba" Lambda="3"
                          [SaturationCoef= | SaturationLinearCoef= | LogScaledCoef= | PowerCoef=]
                          [FormulaName="..."] [ChemotactTowards="Medium,B"]
                          [DisallowChemotaxisBetweenCompartments=""]/>
    </ChemicalField>

The formula is chosen as CompuCell3D's ``ChemotaxisPlugin::update`` does.  Without
``FormulaName``: SaturationCoef selects the saturation formula, SaturationLinearCoef the
linear-saturation one, PowerCoef ≠ 1 the power law, LogScaledCoef the COM log-scaled one
(later attributes in that order win; each sets the coefficient).  With ``FormulaName``
the named formula is used (an unknown name gives the simple one) with SaturationCoef or
SaturationLinearCoef as its coefficient; CompuCell3D exits when a saturation-type formula
gets neither, here that is an error.  A type listed twice in one field: the later entry
wins (CompuCell3D assigns its map entry again).  Chemotaxis loads CenterOfMass.

The field must be declared by a PDE solver steppable of the model (CompuCell3D throws "No
chemical field has been loaded!" otherwise); a field of a solver that is not implemented
yet makes this plugin not implemented too.
"""
from __future__ import annotations

from cpm.model.errors import did_you_mean
from cpm.model.spec import ChemicalFieldSpec, ChemotaxisByTypeSpec, ChemotaxisParams
from .base import ElementParser
from .diffusion_solver_fe import declared_fields

KNOWN = ("ChemicalField", "Algorithm")
ALGORITHMS = ("merks", "regular", "reciprocated")
FORMULAS = ("SimpleChemotaxisFormula", "SaturationChemotaxisFormula", "SaturationLinearChemotaxisFormula",
            "SaturationDifferenceChemotaxisFormula", "PowerChemotaxisFormula", "Log10DivisionFormula",
            "LogNatDivisionFormula", "Log10DifferenceFormula", "LogNatDifferenceFormula",
            "COMLogScaledChemotaxisFormula")
NEEDS_COEF = ("SaturationLinearChemotaxisFormula", "SaturationChemotaxisFormula",
              "SaturationDifferenceChemotaxisFormula", "COMLogScaledChemotaxisFormula")
BY_TYPE_ATTRS = ("Type", "Lambda", "SaturationCoef", "SaturationLinearCoef", "PowerCoef", "LogScaledCoef",
                 "FormulaName", "ChemotactTowards", "ChemotactAtInterfaceWith",
                 "DisallowChemotaxisBetweenCompartments")


def _by_type(e, ctx, field_name):
    for a in e.attrib:
        if a not in BY_TYPE_ATTRS:
            ctx.warn(e, f"unknown attribute {a}= of <ChemotaxisByType> is ignored",
                     did_you_mean(a, BY_TYPE_ATTRS, "attributes"))
    name = ctx.attr(e, "Type")
    t = ctx.type_id(e, name)
    if t is None:
        return None
    cd = ChemotaxisByTypeSpec(type_id=t)

    def num(attr):
        return ctx.float_attr(e, attr, required=False) if e.get(attr) is not None else None

    lam = num("Lambda")
    if lam is not None:
        cd.lambda_ = lam
    sat, lin, power, logc = num("SaturationCoef"), num("SaturationLinearCoef"), num("PowerCoef"), num("LogScaledCoef")
    formula = e.get("FormulaName")
    if formula is not None:
        cd.formula = formula
        if formula not in FORMULAS:
            ctx.warn(e, f"FormulaName {formula!r} is not one of CompuCell3D's chemotaxis formulas: the simple "
                        f"formula λ(c_source − c_target) is used, as in CompuCell3D",
                     did_you_mean(formula, FORMULAS, "formulas"))
        if sat is not None:
            cd.saturation = sat
        elif lin is not None:
            cd.saturation = lin
        elif formula in NEEDS_COEF:
            ctx.error(e, f"FormulaName {formula} needs a coefficient (CompuCell3D exits here)",
                      "add SaturationCoef=... (or SaturationLinearCoef=...)")
        if power is not None:
            cd.power = power
            if power == 1.0:
                cd.formula = "none"           # CompuCell3D's "none": the simple formula
        if logc is not None:
            ctx.warn(e, "LogScaledCoef is ignored when FormulaName is given, as in CompuCell3D",
                     "give the coefficient as SaturationCoef=...")
    else:
        if sat is not None:
            cd.saturation, cd.formula = sat, "SaturationChemotaxisFormula"
        if lin is not None:
            cd.saturation, cd.formula = lin, "SaturationLinearChemotaxisFormula"
        if power is not None:
            cd.power = power
            if power != 1.0:
                cd.formula = "PowerChemotaxisFormula"
        if logc is not None:
            cd.saturation, cd.formula = logc, "COMLogScaledChemotaxisFormula"
    if e.get("DisallowChemotaxisBetweenCompartments") is not None:
        cd.allow_between_compartments = False
    towards = e.get("ChemotactTowards")
    if towards is None:
        towards = e.get("ChemotactAtInterfaceWith")
    if towards is not None and towards.strip():
        ids = ctx.type_list(e, towards)
        if ids is not None:
            cd.towards = ids
    if t == 0:
        ctx.warn(e, f"ChemotaxisByType Type=\"{name}\" has no effect: Medium never chemotaxes")
    return cd


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the Chemotaxis plugin")
    params = ChemotaxisParams()
    alg = ctx.first(el, "Algorithm")
    if alg is not None:
        a = ctx.text(alg).strip().lower()
        if a not in ALGORITHMS:
            ctx.error(alg, f"unknown chemotaxis Algorithm {ctx.text(alg).strip()!r}",
                      "write Merks (the default), Regular or Reciprocated")
        else:
            params.algorithm = a
    fields = declared_fields(el.getparent())
    cfs = ctx.children(el, "ChemicalField")
    if not cfs:
        ctx.error(el, "the Chemotaxis plugin has no <ChemicalField> (CompuCell3D: \"You forgot to define the body "
                      "of chemotaxis plugin\")",
                  '<ChemicalField Name="FGF"><ChemotaxisByType Type="A" Lambda="10"/></ChemicalField>')
    for cf in cfs:
        ctx.check_children(cf, ("ChemotaxisByType",), "<ChemicalField>")
        name = ctx.attr(cf, "Name")
        if name is None:
            continue
        solver = fields.get(name)
        if solver is None:
            ctx.error(cf, f"Chemotaxis: no chemical field named '{name}' (CompuCell3D: \"No chemical field has been "
                          f"loaded!\")",
                      did_you_mean(name, fields, "fields") if fields else
                      'declare it in a PDE solver, e.g. <Steppable Type="DiffusionSolverFE"><DiffusionField '
                      f'Name="{name}">...')
            continue
        spec = ChemicalFieldSpec(name=name, source=ctx.src(cf))
        for e in ctx.children(cf, "ChemotaxisByType"):
            cd = _by_type(e, ctx, name)
            if cd is None:
                continue
            if cd.type_id in spec.by_type:
                ctx.warn(e, f"ChemotaxisByType for type {e.get('Type')} in field {name} is given again: the later "
                            "entry is used, as in CompuCell3D")
            spec.by_type[cd.type_id] = cd
        from .known import NOT_IMPLEMENTED_STEPPABLES
        if solver in NOT_IMPLEMENTED_STEPPABLES:
            ctx.not_implemented(cf, solver, f"Chemotaxis on field {name}: its solver {solver} is not implemented yet")
            continue
        params.fields.append(spec)
    return params


PARSERS = [ElementParser(name="Chemotaxis", parse=parse, requires=("CenterOfMass",),
                         summary="chemotaxis energy on chemical fields")]
