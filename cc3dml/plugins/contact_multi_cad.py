"""<Plugin Name="ContactMultiCad">: type contact energy plus per-cell cadherin binding.

    <Energy Type1= Type2=>E</Energy>                         symmetric, unlisted pairs 0
    <SpecificityCadherin>                                    one or more sections
        <Specificity Cadherin1="NCad" Cadherin2="NCam">S</Specificity>   symmetric
    </SpecificityCadherin>
    <EnergyOffset>e</EnergyOffset>                           added to every pair (float32)
    <ContactFunctionType>Linear</ContactFunctionType>        the only function there is
    <NeighborOrder>/<Depth>, <WeightEnergyByDistance/>        as Contact

Pair energy (CompuCell3D ``ContactMultiCadPlugin::contactEnergyLinear``): cell-cell
``offset + E(τa, τb) − Σ_i Σ_j c_a[i] c_b[j] S[i][j]``, cell-Medium ``offset + E(τa, Medium)``.
Cadherin indices follow the sorted set of every name used in a Specificity (CompuCell3D's
``std::set<std::string>``), not the XML order; a later Specificity for a pair overrides an
earlier one.  Without any SpecificityCadherin CompuCell3D leaves its cadherin count
uninitialised; here it is 0 (warned).
"""
from __future__ import annotations

from cpm.model.spec import ContactMultiCadParams
from .base import ElementParser
from .contact import energy_table, neighborhood, require_celltype, warn_missing_pairs

KNOWN = ("Energy", "SpecificityCadherin", "EnergyOffset", "ContactFunctionType", "NeighborOrder", "Depth",
         "WeightEnergyByDistance")


def _specificity(el, ctx, params) -> None:
    sections = ctx.children(el, "SpecificityCadherin")
    if not sections:
        ctx.warn(el, "ContactMultiCad has no <SpecificityCadherin>: only the <Energy> table acts",
                 '<SpecificityCadherin><Specificity Cadherin1="..." Cadherin2="...">S</Specificity>'
                 '</SpecificityCadherin>')
        return
    entries = []
    for sec in sections:
        ctx.check_children(sec, ("Specificity",), "<SpecificityCadherin>")
        for s in ctx.children(sec, "Specificity"):
            a, b = ctx.attr(s, "Cadherin1"), ctx.attr(s, "Cadherin2")
            v = ctx.float_text(s, f"Specificity {a}-{b}")
            if a is None or b is None or v is None:
                continue
            if not a or not b:
                ctx.error(s, "a Specificity needs non-empty Cadherin1= and Cadherin2= names")
                continue
            entries.append((a, b, v, s))
    names = sorted({a for a, _, _, _ in entries} | {b for _, b, _, _ in entries})
    index = {n: i for i, n in enumerate(names)}
    spec: dict[tuple[int, int], float] = {}
    seen: dict[tuple[int, int], tuple[float, int]] = {}
    for a, b, v, s in entries:
        i, j = index[a], index[b]
        key = (min(i, j), max(i, j))
        if key in seen and seen[key][0] != v:
            ctx.warn(s, f"cadherin specificity {a}-{b} given again: {v:g} overrides {seen[key][0]:g} "
                        f"(line {seen[key][1]})")
        seen[key] = (v, s.sourceline)
        spec[(i, j)] = v
        spec[(j, i)] = v
    params.cadherins = names
    params.specificity = spec


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the ContactMultiCad plugin")
    require_celltype(el, ctx, "ContactMultiCad")
    params = ContactMultiCadParams(energies=energy_table(el, ctx, "Energy", "contact energy"))
    _specificity(el, ctx, params)
    off = ctx.first(el, "EnergyOffset")
    if off is not None:
        v = ctx.float_text(off, "ContactMultiCad EnergyOffset")
        if v is not None:
            params.energy_offset = v
    ft = ctx.first(el, "ContactFunctionType")
    if ft is not None and ctx.text(ft).strip().lower() != "linear":
        ctx.warn(ft, f"ContactFunctionType '{ctx.text(ft).strip()}' is ignored: ContactMultiCad has only Linear")
    neighborhood(el, ctx, params, "ContactMultiCad")
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    warn_missing_pairs(el, ctx, params, "ContactMultiCad")
    return params


PARSERS = [ElementParser(name="ContactMultiCad", parse=parse,
                         summary="type contact energy plus per-cell cadherin binding")]
