"""``.cc3d`` project files (cc3d-semantics §6.4).

Root ``<Simulation version="...">`` with ``XMLScript``, ``PythonScript``, ``Resource``
(Type, Module, Origin, Copy attributes) and ``PIFFile`` children; every path is relative
to the folder of the ``.cc3d`` file.  :func:`load_project` returns a
:class:`~cpm.model.spec.ProjectSpec`; a project without XMLScript is fine here (the Python
script may build the XML), ``cc3dml.parse.load_model`` then needs the XML from the caller.
"""
from __future__ import annotations

import os
import re
from typing import Optional

from .context import ParseContext, xpath_of
from cpm.model.errors import Diagnostics
from .filerefs import check_inside
from cpm.model.spec import ProjectSpec, ResourceSpec, Source
from .xmlsafe import entity_nodes, parse_bytes

KNOWN = ("XMLScript", "PythonScript", "Resource", "PIFFile", "ParameterScan", "SerializeSimulation",
         "RestartSimulation")
_VERSION = re.compile(r"^\d+(\.\d+){0,3}$")


def is_version(v: Optional[str]) -> bool:
    return bool(v) and bool(_VERSION.match(v.strip()))


def effective_version(override: Optional[str], project: Optional[ProjectSpec]) -> Optional[str]:
    """Explicit override, else the project's version attribute, else None (newest semantics)."""
    if override:
        return override.strip()
    if project is not None and project.version:
        return project.version.strip()
    return None


def case_insensitive_match(path: str) -> Optional[str]:
    """The one existing path equal to ``path`` but for letter case (component by component, from
    the deepest existing folder), or None when there is none or more than one.  CompuCell3D reads
    the .cc3d file's paths as written, so a project made on Windows or macOS may name
    ``Simulation/DIffusionSolverFE_3D.xml`` for ``Simulation/DiffusionSolverFE_3D.xml``."""
    head, parts = path, []
    while head and not os.path.exists(head):
        head, tail = os.path.split(head)
        if not tail:
            return None
        parts.append(tail)
    for part in reversed(parts):
        try:
            names = [n for n in os.listdir(head) if n.lower() == part.lower()]
        except OSError:
            return None
        if len(names) != 1:
            return None
        head = os.path.join(head, names[0])
    return head if parts else None


def read_project(path: str, diag: Diagnostics) -> Optional[ProjectSpec]:
    """Parse a .cc3d file, recording problems in ``diag``."""
    path = os.path.abspath(path)
    folder = os.path.dirname(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        diag.error_at(path, None, "", f"cannot read project file: {e.strerror or e}")
        return None
    root, errs = parse_bytes(data, path)
    if root is None:
        for e in errs:
            diag.errors.append(e)
        return None
    ctx = ParseContext(diag, path, folder)
    for n in entity_nodes(root):
        diag.error(Source(path, n.sourceline, ctx.xpath(n.getparent())),
                   f"XML entity reference &{n.name}; is not expanded (entities are not supported)")
    if root.tag != "Simulation":
        hint = "this looks like CC3DML: load it as a model (.xml)" if root.tag == "CompuCell3D" else None
        ctx.error(root, f"a .cc3d project must have the root element <Simulation>, found <{root.tag}>", hint)
        return None
    ctx.check_children(root, KNOWN, "the .cc3d project")

    def resolve(el) -> Optional[str]:
        text = ctx.text(el).strip()
        if not text:
            ctx.error(el, f"empty <{el.tag}>")
            return None
        path = os.path.normpath(os.path.join(folder, text))
        other = case_insensitive_match(path) if not os.path.exists(path) else None
        if other is not None:
            ctx.warn(el, f"<{el.tag}> names {text}, which does not exist; {os.path.relpath(other, folder)} differs "
                         f"only in letter case and is used, as CompuCell3D finds it on a case-insensitive file "
                         f"system (Windows, macOS; on Linux CompuCell3D cannot open it)",
                     f"write <{el.tag}>{os.path.relpath(other, folder)}</{el.tag}> so the project opens everywhere")
            return other
        return path

    spec = ProjectSpec(path=path, version=root.get("version"), folder=folder)
    if spec.version is not None and not is_version(spec.version):
        ctx.warn(root, f"version '{spec.version}' is not a version number like 4.8.0; it is ignored")
        spec.version = None
    x = ctx.first(root, "XMLScript")
    if x is not None:
        spec.xml_script = resolve(x)
        if spec.xml_script:
            check_inside(ctx, x, "XMLScript", spec.xml_script, folder)
            if not os.path.isfile(spec.xml_script):
                ctx.error(x, f"XMLScript not found: {spec.xml_script}")
    p = ctx.first(root, "PythonScript")
    if p is not None:
        spec.python_script = resolve(p)
        if spec.python_script:
            if not check_inside(ctx, p, "PythonScript", spec.python_script, folder):
                ctx.warn(p, "cpm validate does not run a project's Python unless asked (--exec); "
                            "cpm run would run this script from outside the project folder")
            if not os.path.isfile(spec.python_script):
                ctx.warn(p, f"PythonScript not found: {spec.python_script}")
    for r in ctx.children(root, "Resource"):
        rp = resolve(r)
        if rp is None:
            continue
        check_inside(ctx, r, "Resource", rp, folder)
        copy = (r.get("Copy") or "").strip().lower() not in ("no", "false", "0")
        spec.resources.append(rp)
        spec.resource_specs.append(ResourceSpec(rp, r.get("Type"), r.get("Module"), r.get("Origin"), copy))
        if not os.path.exists(rp):
            ctx.warn(r, f"Resource not found: {rp}")
    f = ctx.first(root, "PIFFile")
    if f is not None:
        spec.pif_file = resolve(f)
        if spec.pif_file:
            check_inside(ctx, f, "PIFFile", spec.pif_file, folder)
    for tag in ("SerializeSimulation", "RestartSimulation"):      # <ParameterScan>: steppables/param_scan.py
        e = ctx.first(root, tag)
        if e is not None:
            ctx.warn(e, f"<{tag}> is not supported and is ignored")
    if x is None and p is None:
        ctx.error(root, "the project names neither an XMLScript nor a PythonScript",
                  "add <XMLScript>Simulation/model.xml</XMLScript>")
    spec.warnings = list(diag.warnings)
    return spec


def load_project(path: str) -> ProjectSpec:
    """Read a ``.cc3d`` file; raises ModelErrors on problems (warnings on ``.warnings``)."""
    diag = Diagnostics()
    spec = read_project(path, diag)
    diag.raise_if_errors(source=os.path.abspath(path))
    assert spec is not None
    return spec


__all__ = ["load_project", "read_project", "effective_version", "is_version"]
