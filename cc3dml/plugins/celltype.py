"""<Plugin Name="CellType">: the type table (cc3d-semantics §5.5, §5.6).

CompuCell3D rules: TypeName required; TypeId optional, a missing one gets the lowest id
not used by any explicit TypeId nor by an earlier type; duplicate names or ids are
errors; Medium must exist and have id 0; Freeze (presence only) marks a frozen type.
The result is a list of CellTypeSpec sorted by id; ``ctx.types`` is filled in.
"""
from __future__ import annotations

from cpm.model.spec import CellTypeSpec
from .base import ElementParser

MAX_TYPE_ID = 255       # CompuCell3D stores type ids in an unsigned char


def parse(el, ctx):
    ctx.has_celltype_plugin = True
    ctx.check_children(el, ["CellType"], "the CellType plugin")
    entries = ctx.children(el, "CellType")
    explicit: dict[int, object] = {}
    rows = []
    for e in entries:
        name = ctx.attr(e, "TypeName")
        tid = ctx.int_attr(e, "TypeId", required=False, unsigned=True, maximum=MAX_TYPE_ID)
        if e.get("TypeId") is not None and tid is None:
            tid = -1                         # bad value, already reported
        rows.append((e, name, tid))
        if tid is not None and tid >= 0:
            explicit.setdefault(tid, e)

    by_id: dict[int, tuple] = {}
    by_name: dict[str, tuple] = {}
    out: list[CellTypeSpec] = []
    for e, name, tid in rows:
        if tid is None:                      # lowest id free of explicit and earlier ones
            tid = 0
            while tid in explicit or tid in by_id:
                tid += 1
            if tid > MAX_TYPE_ID:
                ctx.error(e, f"no free type id left for '{name}' (ids go up to {MAX_TYPE_ID})")
                continue
        if tid < 0 or name is None:
            continue
        if tid in by_id:
            first = by_id[tid][0]
            ctx.error(e, f"type id {tid} is already used by '{by_id[tid][1]}' (line {first.sourceline})",
                      "give each CellType its own TypeId, or leave TypeId out")
            continue
        if name in by_name:
            first = by_name[name][0]
            ctx.error(e, f"cell type '{name}' is already defined (line {first.sourceline})")
            continue
        if not name.strip():
            ctx.error(e, "empty TypeName")
            continue
        frozen = "Freeze" in e.attrib
        if frozen and name == "Medium":
            ctx.warn(e, "Freeze on Medium has no effect (Medium is never a cell)")
            frozen = False
        if not name.isidentifier():
            ctx.warn(e, f"type name '{name}' is not a Python identifier: steppables cannot use "
                        f"it as self.{name.upper()}")
        by_id[tid] = (e, name)
        by_name[name] = (e, tid)
        out.append(CellTypeSpec(id=tid, name=name, frozen=frozen))

    medium = by_name.get("Medium")
    if medium is None:
        ctx.error(el, "Medium cell type is not defined",
                  'add <CellType TypeName="Medium" TypeId="0"/> (CompuCell3D requires it)')
    elif medium[1] != 0:
        ctx.error(medium[0], f"Medium must have type id 0, got {medium[1]}",
                  'write <CellType TypeName="Medium" TypeId="0"/>')
    out.sort(key=lambda t: t.id)
    ctx.types = {t.name: t.id for t in out}
    return out


PARSERS = [ElementParser(name="CellType", parse=parse, summary="cell type table")]
