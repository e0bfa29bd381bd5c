"""<Steppable Type="PIFInitializer"><PIFName>path</PIFName>: cells from a PIF file.

The path is resolved against the project folder (the .cc3d file's folder, or the XML
file's folder for a bare .xml, and for a bare XML in a project's ``Simulation`` folder the
project folder above it when the file is not beside the XML; ``base_dir`` for Python-built XML).  The file is read
here and every box checked (0 <= low <= high < dim on each axis, type name defined),
so the engine gets validated boxes.
"""
from __future__ import annotations

import os

from cpm.model.excerpt import Excerpt
from cpm.model.pif import PifError, read_pif

from cpm.model.errors import did_you_mean
from ..filerefs import check_inside
from cpm.model.spec import PIFInitializerSpec
from .base import ROLE_INITIALIZER, STEPPABLE, ElementParser

MAX_BOX_ERRORS = 20


def resolve(name: str, base_dir) -> str:
    base = base_dir or os.getcwd()
    return os.path.normpath(os.path.join(base, name))


def project_fallback(name: str, base_dir):
    """For a bare XML inside a CompuCell3D project's ``Simulation`` folder: ``name`` against the
    project folder above it (projects write their paths as ``Simulation/...`` relative to the .cc3d
    file's folder), else None."""
    if not base_dir or os.path.basename(os.path.normpath(os.path.abspath(base_dir))) != "Simulation":
        return None
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(base_dir)), name))


def parse(el, ctx):
    ctx.check_children(el, ("PIFName",), "the PIFInitializer steppable")
    name_el = ctx.first(el, "PIFName")
    if name_el is None:
        ctx.error(el, "PIFInitializer needs <PIFName>", "add <PIFName>Simulation/cells.piff</PIFName>")
        return None
    name = ctx.text(name_el).strip()
    if not name:
        ctx.error(name_el, "empty <PIFName>")
        return None
    if os.path.isabs(name):
        ctx.warn(name_el, "absolute PIFName: CompuCell3D joins PIFName to the project folder and "
                          "would not find it", "use a path relative to the project folder")
    path = resolve(name, ctx.base_dir)
    src = ctx.src(el)
    folder = ctx.base_dir
    alt = project_fallback(name, ctx.base_dir)
    if not os.path.isfile(path) and alt is not None and os.path.isfile(alt):
        path, folder = alt, os.path.dirname(os.path.abspath(ctx.base_dir))    # the project folder
    quote = check_inside(ctx, name_el, "PIF file", path, folder=folder)
    if not os.path.isfile(path):
        ctx.error(name_el, f"PIF file not found: {path}",
                  None if alt is None else f"not at {alt} in the project folder above Simulation/ either")
        return PIFInitializerSpec(path=path, source=src)
    try:
        boxes = read_pif(path, quote=quote)
    except PifError as e:
        if e.binary:
            ctx.error(name_el, f"PIF file {path} is a binary file, not text",
                      "a PIF file has lines 'cellId typeName xLow xHigh yLow yHigh zLow zHigh'")
            return PIFInitializerSpec(path=path, source=src)
        for ln, msg in e.problems[:MAX_BOX_ERRORS]:
            ctx.diag.error_at(path, ln, "PIF", msg)
        if len(e.problems) > MAX_BOX_ERRORS:
            ctx.diag.error_at(path, None, "PIF", f"... and {len(e.problems) - MAX_BOX_ERRORS} more malformed lines")
        return PIFInitializerSpec(path=path, source=src)
    except OSError as e:
        ctx.error(name_el, f"cannot read PIF file {path}: {e.strerror or type(e).__name__}")
        return PIFInitializerSpec(path=path, source=src)

    problems = 0
    excerpt = Excerpt(quote)
    dim = ctx.dim
    for b in boxes:
        msgs = []
        if b.cell_id < 0:
            msgs.append((f"negative cell id {b.cell_id}", None))
        if b.cluster_id is not None and b.cluster_id < 0:
            msgs.append((f"negative cluster id {b.cluster_id}", None))
        if dim is not None:
            for axis, lo, hi, n in (("x", b.x0, b.x1, dim[0]), ("y", b.y0, b.y1, dim[1]),
                                    ("z", b.z0, b.z1, dim[2])):
                if lo > hi:
                    msgs.append((f"box {axis} range {lo}..{hi} is empty (low > high)",
                                 "write the low coordinate first"))
                elif lo < 0 or hi >= n:
                    msgs.append((f"box {axis} range {lo}..{hi} lies outside the lattice "
                                 f"({axis} must be in 0..{n - 1})", None))
        if ctx.has_celltype_plugin or ctx.types:
            if b.type_name not in ctx.types:
                # the name is the file's content: quoted once (cpm.model.excerpt), then by line only
                q = excerpt(b.type_name)
                msgs.append((f"unknown cell type {q}" if q else "unknown cell type",
                             did_you_mean(b.type_name, ctx.types, "cell types") if q else None))
        for msg, hint in msgs:
            problems += 1
            if problems <= MAX_BOX_ERRORS:
                ctx.diag.error_at(path, b.line, f"cell {b.cell_id}", msg, hint)
    if problems > MAX_BOX_ERRORS:
        ctx.diag.error_at(path, None, "PIF", f"... and {problems - MAX_BOX_ERRORS} more bad boxes")
    return PIFInitializerSpec(path=path, source=src, boxes=boxes)


PARSERS = [ElementParser(name="PIFInitializer", kind=STEPPABLE, parse=parse, role=ROLE_INITIALIZER,
                         requires=("VolumeTracker",), summary="cells from a PIF file")]
