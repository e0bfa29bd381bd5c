"""<Plugin Name="Contact">, §4.3.

``<Energy Type1= Type2=>J</Energy>`` sets J symmetrically, a later entry overriding an
earlier one; pairs not listed cost 0 (recorded in ``missing_pairs`` with one warning).
The neighbourhood comes from ``<Depth>`` (a distance; it wins, as in CompuCell3D) or
``<NeighborOrder>`` (default 1).
"""
from __future__ import annotations

from cpm.model.spec import ContactParams
from .base import ElementParser

KNOWN = ("Energy", "NeighborOrder", "Depth", "WeightEnergyByDistance")


def energy_table(el, ctx, tag: str, label: str) -> dict[tuple[int, int], float]:
    """``<tag Type1= Type2=>J</tag>`` children as a symmetric table (later entries win, with a warning)."""
    energies: dict[tuple[int, int], float] = {}
    seen: dict[tuple[int, int], tuple[float, int]] = {}
    for e in ctx.children(el, tag):
        n1, n2 = ctx.attr(e, "Type1"), ctx.attr(e, "Type2")
        a = ctx.type_id(e, n1)
        b = ctx.type_id(e, n2)
        j = ctx.float_text(e, f"{label[:1].upper()}{label[1:]} {n1}-{n2}")
        if a is None or b is None or j is None:
            continue
        key = (min(a, b), max(a, b))
        if key in seen and seen[key][0] != j:
            ctx.warn(e, f"{label} {n1}-{n2} given again: {j:g} overrides {seen[key][0]:g} "
                        f"(line {seen[key][1]})")
        seen[key] = (j, e.sourceline)
        energies[(a, b)] = j
        energies[(b, a)] = j
    return energies


def neighborhood(el, ctx, params, plugin: str) -> None:
    """Set ``params.neighbor_order``/``depth`` from <Depth> (wins, as in CompuCell3D) or <NeighborOrder>."""
    depth_el = ctx.first(el, "Depth")
    order_el = ctx.first(el, "NeighborOrder")
    if depth_el is not None:
        d = ctx.float_text(depth_el, f"{plugin} Depth", positive=True)
        params.depth = d
        n = ctx.order_from_distance(depth_el, d, f"{plugin} Depth")
        if n is not None:
            params.neighbor_order = n
        if order_el is not None:
            ctx.warn(order_el, f"{plugin} NeighborOrder is ignored because Depth is given "
                               "(CompuCell3D uses Depth)")
    elif order_el is not None:
        n = ctx.int_text(order_el, f"{plugin} NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n


def warn_missing_pairs(el, ctx, params, plugin: str) -> None:
    """Record the unlisted type pairs (they cost 0) and say so once."""
    energies = params.energies
    ids = sorted(ctx.types.values())
    names = {v: k for k, v in ctx.types.items()}
    missing = [(a, b) for i, a in enumerate(ids) for b in ids[i:]
               if not (a == 0 and b == 0) and (a, b) not in energies]
    params.missing_pairs = missing
    if missing and ctx.has_celltype_plugin:
        listed = ", ".join(f"{names[a]}-{names[b]}" for a, b in missing)
        ctx.warn(el, f"{plugin} gives no energy for {len(missing)} type pair"
                     f"{'s' if len(missing) != 1 else ''}: {listed}; they cost 0",
                 "add <Energy Type1=... Type2=...>0</Energy> to make this explicit")


def require_celltype(el, ctx, plugin: str) -> None:
    if not ctx.has_celltype_plugin:
        ctx.error(el, f"{plugin} needs the CellType plugin",
                  'add <Plugin Name="CellType"> with the cell types')


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the Contact plugin")
    require_celltype(el, ctx, "Contact")
    params = ContactParams(energies=energy_table(el, ctx, "Energy", "contact energy"))
    neighborhood(el, ctx, params, "Contact")
    params.weight_by_distance = ctx.first(el, "WeightEnergyByDistance") is not None
    warn_missing_pairs(el, ctx, params, "Contact")
    return params


PARSERS = [ElementParser(name="Contact", parse=parse, summary="adhesion (contact) energy")]
