"""CompuCell3D ParameterScan projects run as one simulation: the first parameter set.

A ``.cc3d`` with ``<ParameterScan>Simulation/ParameterScanSpecs.json</ParameterScan>`` is a template:
its ``*.py`` and ``*xml`` files (the whole project folder, recursively) hold ``{{NAME}}`` macros, and
CompuCell3D's param scan (cc3d.core.param_scan) copies the project and renders the files with
jinja2 once per combination of the JSON's ``parameter_list`` (each entry ``values`` or ``code``, the
latter evaluated with ``np`` and ``math``), the first combination being every parameter's first value.

Here the project is copied to a fresh folder and rendered with that first combination, and the copy
runs; the scan itself (every combination, its status file) is CompuCell3D's driver's job and is
not reproduced.  Only ``{{ NAME }}`` macros are rendered (the demos' use); any other jinja2
syntax (``{%``, filters, expressions) is refused with its file:line rather than half-rendered.
"""
from __future__ import annotations

import atexit
import json
import math
import os
import re
import shutil
import sys
import tempfile

import numpy as np

MACRO = re.compile(r"\{\{\s*([A-Za-z_]\w*)\s*\}\}")
OTHER = re.compile(r"\{%|\{\{|\{#")


class ParameterScanError(ValueError):
    """A parameter scan file or template this module cannot render (message names file:line)."""


def scan_file(cc3d_path: str):
    """The ParameterScan JSON named by the project, or None."""
    from cc3dml.xmlsafe import parse_bytes
    with open(cc3d_path, "rb") as f:
        root, _ = parse_bytes(f.read(), cc3d_path)
    if root is None:
        return None
    el = root.find("ParameterScan")
    if el is None or not (el.text or "").strip():
        return None
    return os.path.normpath(os.path.join(os.path.dirname(cc3d_path), el.text.strip()))


def first_parameters(json_path: str) -> dict:
    """{name: first value} of the scan's parameter_list, as CompuCell3D's create_param_scan_status reads it."""
    try:
        with open(json_path) as f:
            doc = json.load(f)
        plist = doc["parameter_list"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ParameterScanError(f"{json_path}: cannot read the parameter scan's parameter_list ({e})") from None
    out = {}
    for name, entry in plist.items():
        values = list(entry.get("values", []))
        if entry.get("code"):
            try:
                got = eval(entry["code"], {"np": np, "math": math})   # the project's own code, as CompuCell3D
            except Exception as e:
                raise ParameterScanError(f"{json_path}: parameter {name}: its code {entry['code']!r} raised "
                                         f"{type(e).__name__}: {e}") from None
            values = got.tolist() if isinstance(got, np.ndarray) else list(got)
        if not values:
            raise ParameterScanError(f"{json_path}: parameter {name} has no values")
        out[name] = values[0]
    return out


def render(text: str, params: dict, where: str) -> str:
    def sub(m):
        if m.group(1) not in params:
            line = text.count("\n", 0, m.start()) + 1
            raise ParameterScanError(f"{where}:{line}: {{{{{m.group(1)}}}}} is not a parameter of the scan "
                                     f"(parameters: {', '.join(params)})")
        return str(params[m.group(1)])
    out = MACRO.sub(sub, text)
    if (m := OTHER.search(out)) is not None:
        line = out.count("\n", 0, m.start()) + 1
        raise ParameterScanError(f"{where}:{line}: jinja2 syntax other than {{{{ NAME }}}} is not rendered by cpm")
    return out


def rendered_project(cc3d_path: str, note: bool = True) -> str:
    """The path of the .cc3d to run: ``cc3d_path`` itself, or for a ParameterScan project a rendered
    copy (first parameter set) in a new temporary folder (removed at exit); ``note``: say so on stderr."""
    scan = scan_file(cc3d_path)
    if scan is None:
        return cc3d_path
    params = first_parameters(scan)
    src = os.path.dirname(os.path.abspath(cc3d_path))
    tmp = tempfile.mkdtemp(prefix="cpm_pscan_")
    atexit.register(shutil.rmtree, tmp, True)
    dest = os.path.join(tmp, os.path.basename(src))
    shutil.copytree(src, dest)
    for folder, _, files in os.walk(dest):
        for name in files:
            if not (name.endswith(".py") or name.endswith("xml")):
                continue
            p = os.path.join(folder, name)
            with open(p) as f:
                text = f.read()
            if "{{" in text or "{%" in text:
                rel = os.path.join(src, os.path.relpath(p, dest))
                with open(p, "w") as f:
                    f.write(render(text, params, rel))
    if note:
        shown = ", ".join(f"{k}={v!r}" for k, v in params.items())
        print(f"note: ParameterScan project: running its first parameter set ({shown}); CompuCell3D's "
              f"param scan runs every combination", file=sys.stderr)
    return os.path.join(dest, os.path.basename(cc3d_path))
