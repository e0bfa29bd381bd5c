"""<Plugin Name="AdhesionFlex">: contact energy from per-cell adhesion-molecule densities.

    <AdhesionMolecule Molecule="NCad"/>                      one per molecule; index = XML order
    <AdhesionMoleculeDensity CellType= Molecule= Density=/>  a type's initial density (float32)
    <BindingFormula Name=...>
        <Formula>min(Molecule1,Molecule2)</Formula>          muParser syntax, variables Molecule1, Molecule2
        <Variables><AdhesionInteractionMatrix>
            <BindingParameter Molecule1= Molecule2=>-1.0</BindingParameter>   symmetric, once per pair
        </AdhesionInteractionMatrix></Variables>
    </BindingFormula>
    <NeighborOrder>/<Depth>, <WeightEnergyByDistance/>        as Contact

Pair energy (CompuCell3D ``AdhesionFlexPlugin::adhesionFlexEnergyCustom``):
``J(a, b) = −Σ_i Σ_j F(d_a[i], d_b[j]) · B[i][j]`` with ``a`` the non-Medium cell, densities of
Medium from its own vector.  CompuCell3D's checks are errors here: a molecule declared twice, a
density or binding parameter naming an undeclared molecule, a binding parameter given twice
for one (unordered) pair, a missing BindingFormula / Formula / AdhesionInteractionMatrix
(CompuCell3D dereferences them unchecked).  The formula is compiled by the safe expression
compiler shared with FocalPointPlasticity's LinkConstituentLaw (no Python evaluation).
"""
from __future__ import annotations

from cpm.model.spec import AdhesionFlexParams
from .base import ElementParser
from .contact import neighborhood, require_celltype
from cpm.model.expr import LawError, compile_law

KNOWN = ("AdhesionMolecule", "AdhesionMoleculeDensity", "BindingFormula", "NeighborOrder", "Depth",
         "WeightEnergyByDistance")
VARIABLES = ("Molecule1", "Molecule2")
EXAMPLE = "min(Molecule1,Molecule2)"


def _molecules(el, ctx) -> tuple[list[str], dict[str, int]]:
    names: list[str] = []
    index: dict[str, int] = {}
    for m in ctx.children(el, "AdhesionMolecule"):
        name = ctx.attr(m, "Molecule")
        if name is None:
            continue
        if name in index:
            ctx.error(m, f"adhesion molecule '{name}' is declared twice",
                      "declare each <AdhesionMolecule Molecule=.../> once (CompuCell3D stops here too)")
            continue
        index[name] = len(names)
        names.append(name)
    if not names:
        ctx.warn(el, "AdhesionFlex declares no <AdhesionMolecule>: its energy is 0 everywhere",
                 'add <AdhesionMolecule Molecule="..."/> elements')
    return names, index


def _molecule_index(e, ctx, index, attr: str, where: str):
    name = ctx.attr(e, attr)
    if name is None:
        return None
    if name not in index:
        from cpm.model.errors import did_you_mean
        ctx.error(e, f"{where}: molecule '{name}' was not declared in an <AdhesionMolecule> element",
                  did_you_mean(name, index, "molecules") or f'add <AdhesionMolecule Molecule="{name}"/>')
        return None
    return index[name]


def _densities(el, ctx, names, index) -> dict[int, list[float]]:
    table: dict[int, list[float]] = {}
    seen: dict[tuple[int, int], int] = {}
    for d in ctx.children(el, "AdhesionMoleculeDensity"):
        t = ctx.type_id(d, ctx.attr(d, "CellType"))
        m = _molecule_index(d, ctx, index, "Molecule", "AdhesionMoleculeDensity")
        v = ctx.float_attr(d, "Density")
        if t is None or m is None or v is None:
            continue
        if (t, m) in seen:
            ctx.warn(d, f"density of {names[m]} for type {d.get('CellType')} given again: this one is used "
                        f"(line {seen[(t, m)]} is overridden)")
        seen[(t, m)] = d.sourceline
        table.setdefault(t, [0.0] * len(names))[m] = v
    return table


def _binding(el, ctx, names, index) -> tuple[str, dict[tuple[int, int], float]] | None:
    bf = ctx.first(el, "BindingFormula")
    if bf is None:
        ctx.error(el, "AdhesionFlex needs a <BindingFormula>",
                  f"add <BindingFormula><Formula>{EXAMPLE}</Formula><Variables><AdhesionInteractionMatrix>"
                  "<BindingParameter Molecule1=... Molecule2=...>J</BindingParameter>...")
        return None
    ctx.check_children(bf, ("Formula", "Variables"), "<BindingFormula>")
    formula = None
    f_el = ctx.first(bf, "Formula")
    if f_el is None:
        ctx.error(bf, "<BindingFormula> needs a <Formula>", f"e.g. <Formula>{EXAMPLE}</Formula>")
    else:
        text = ctx.text(f_el).strip()
        try:
            compile_law(text, builtins=VARIABLES, where="BindingFormula", example=EXAMPLE)
        except LawError as e:
            ctx.error(f_el, f"BindingFormula: {e.message}", e.hint)
        else:
            formula = text
    binding: dict[tuple[int, int], float] = {}
    var_el = ctx.first(bf, "Variables")
    matrix = None if var_el is None else ctx.first(var_el, "AdhesionInteractionMatrix")
    if matrix is None:
        ctx.error(bf if var_el is None else var_el,
                  "<BindingFormula> needs <Variables><AdhesionInteractionMatrix>",
                  "list the binding parameters as <BindingParameter Molecule1=... Molecule2=...>J</BindingParameter> "
                  "inside <Variables><AdhesionInteractionMatrix>")
        return None
    ctx.check_children(var_el, ("AdhesionInteractionMatrix",), "<Variables>")
    ctx.check_children(matrix, ("BindingParameter",), "<AdhesionInteractionMatrix>")
    lines: dict[tuple[int, int], int] = {}
    for b in ctx.children(matrix, "BindingParameter"):
        i = _molecule_index(b, ctx, index, "Molecule1", "BindingParameter")
        j = _molecule_index(b, ctx, index, "Molecule2", "BindingParameter")
        v = ctx.float_text(b, f"BindingParameter {b.get('Molecule1')}-{b.get('Molecule2')}")
        if i is None or j is None or v is None:
            continue
        key = (min(i, j), max(i, j))
        if key in lines:
            ctx.error(b, f"BindingParameter for {names[i]} {names[j]} is already set (line {lines[key]})",
                      "give each unordered molecule pair once (CompuCell3D stops here too)")
            continue
        lines[key] = b.sourceline
        binding[(i, j)] = v
        binding[(j, i)] = v
    if formula is None:
        return None
    return formula, binding


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the AdhesionFlex plugin")
    require_celltype(el, ctx, "AdhesionFlex")
    names, index = _molecules(el, ctx)
    params = AdhesionFlexParams(molecules=names, densities=_densities(el, ctx, names, index))
    fb = _binding(el, ctx, names, index)
    if fb is not None:
        params.formula, params.binding = fb
    neighborhood(el, ctx, params, "AdhesionFlex")
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    return params


PARSERS = [ElementParser(name="AdhesionFlex", parse=parse,
                         summary="adhesion from per-cell molecule densities and a binding formula")]
