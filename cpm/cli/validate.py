"""``cpm validate MODEL``: check a model without running it, and without running its Python.

Exit status: 0 the model is valid (its memory estimate is printed); 1 it has problems (each
with file:line); 3 it could not be checked without running Python: the project builds its
XML in its Python script (``CompuCellSetup.register_specs`` / ``setSimulationXMLDescription``)
or has no XMLScript, and ``--exec`` was not given.

Without ``--exec`` nothing of the project is executed: the ``.cc3d`` file, its XMLScript,
the files these reference (PIF, concentration files) and the syntax of its Python files are
checked statically.  With ``--exec`` the main script runs up to ``CompuCellSetup.run()``
(nothing is simulated), as ``cpm run`` would run it, so XML built in Python is checked too.
"""
from __future__ import annotations

import ast
import os
import sys

NEEDS_EXEC = 3
XML_FROM_PYTHON = ("register_specs", "setSimulationXMLDescription", "set_simulation_xml_description")


def add_arguments(p):
    p.add_argument("model", help="CC3DML .xml file or CompuCell3D .cc3d project")
    p.add_argument("--cc3d-version", help="CompuCell3D semantics to check against")
    p.add_argument("--exec", action="store_true", dest="exec_python",
                   help="run the project's Python script up to CompuCellSetup.run() (nothing is simulated): "
                        "needed for projects whose XML is built in Python; without it no Python is run")


# ------------------------------------------------------------------------------ static Python checks
def _read_python(path: str):
    """(ast tree, None) or (None, one-line problem with file:line)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        return None, f"{path}: cannot read the Python script: {e.strerror or e}"
    try:
        return ast.parse(data, filename=path), None
    except SyntaxError as e:
        where = f"{path}:{e.lineno}" if e.lineno else path
        return None, f"{where}: the Python script has a syntax error: {e.msg}"
    except ValueError as e:                  # e.g. NUL bytes
        return None, f"{path}: the Python script is not readable Python source ({e})"


def xml_from_python(tree) -> tuple[int, str] | None:
    """(line, call name) of the first call that gives CompuCell3D the model XML from Python."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else None
            if name in XML_FROM_PYTHON:
                found.append((node.lineno, name))
    return min(found) if found else None


def _python_files(proj) -> list[str]:
    files = [proj.python_script] if proj.python_script else []
    for r in proj.resource_specs:
        if (r.type or "").lower() == "python" or r.path.lower().endswith(".py"):
            if r.path not in files:
                files.append(r.path)
    return [f for f in files if os.path.isfile(f)]


# ------------------------------------------------------------------------------ the command
def _print_model(path, model) -> None:
    from cpm.model.memory import estimate
    for w in model.warnings:
        print(f"warning: {w}", file=sys.stderr)
    p = model.potts
    print(f"{path}: OK — lattice {p.dim[0]}x{p.dim[1]}x{p.dim[2]}, {len(model.cell_types)} cell types, "
          f"plugins {', '.join(pl.name for pl in model.plugins) or '-'}, steps {p.steps}")
    print(f"memory: {estimate(model).describe()}")


def _exec_model(path, cc3d_version):
    """The model the project's script builds (exec'd up to CompuCellSetup.run(); nothing runs)."""
    from steppables.project import load_project_model
    return load_project_model(path, cc3d_version)


def main(args) -> int:
    from cpm.model.errors import ModelErrors
    from cpm import api
    path = args.model
    if not os.path.exists(path):             # the same words as `cpm run`
        print(f"error: {path}: no such file (give a CC3DML .xml file or a CompuCell3D .cc3d project)",
              file=sys.stderr)
        return 1
    if os.path.isdir(path):
        print(f"error: {path}: is a folder (give the .xml file or the .cc3d project file in it)", file=sys.stderr)
        return 1
    try:
        if not path.lower().endswith(".cc3d"):
            _print_model(path, api.load_model(path, args.cc3d_version))
            return 0
        from cc3dml.project import load_project
        proj = load_project(path)
        for w in proj.warnings:
            print(f"warning: {w}", file=sys.stderr)
        script = proj.python_script
        has_script = bool(script and os.path.isfile(script))
        if not has_script or (proj.xml_script is not None and api.script_only_runs(script)):
            model = api.load_model(path, args.cc3d_version)      # the XMLScript defines the model
            model.warnings = [w for w in model.warnings if w not in proj.warnings]
            _print_model(path, model)
            return 0
        if args.exec_python:
            try:
                model = _exec_model(path, args.cc3d_version)
            except ModelErrors:
                raise
            except Exception as e:   # the project's Python script raised (e.g. a bad PyCoreSpecs value)
                from steppables.project import user_traceback
                print(f"error: {path}: the project's Python script raised {type(e).__name__}", file=sys.stderr)
                print(user_traceback(e), file=sys.stderr, end="")
                return 1
            model.warnings = [w for w in model.warnings if w not in proj.warnings]
            _print_model(path, model)
            return 0
        return _static_project(path, proj, args.cc3d_version)
    except ModelErrors as e:
        for w in e.warnings:                 # e.g. a file reference outside the project folder
            print(f"warning: {w}", file=sys.stderr)
        print(e.render(), file=sys.stderr)
        return 1


def _static_project(path, proj, cc3d_version) -> int:
    """A project with a Python script, checked without running it."""
    from cpm import api
    problems = []
    trees = {}
    for f in _python_files(proj):
        tree, problem = _read_python(f)
        if problem:
            problems.append(problem)
        else:
            trees[f] = tree
    for p in problems:
        print(f"error: {p}", file=sys.stderr)
    script = proj.python_script
    builds = xml_from_python(trees[script]) if script in trees else None
    model = None
    if proj.xml_script is not None:
        model = api.load_model(path, cc3d_version)     # raises ModelErrors on its problems
        model.warnings = [w for w in model.warnings if w not in proj.warnings]
    if problems:
        return 1
    if builds is not None or model is None:
        where = (f"{script}:{builds[0]}: CompuCellSetup.{builds[1]}(...)" if builds is not None
                 else f"{script}: the project has no XMLScript")
        print(f"{path}: this project builds its XML in Python ({where}); its Python was not run, so that "
              f"XML is not checked: run `cpm validate --exec {path}` to check it (this runs the script up "
              f"to CompuCellSetup.run())", file=sys.stderr)
        if model is not None:
            print(f"(its XMLScript {proj.xml_script} was checked: no problems)", file=sys.stderr)
        return NEEDS_EXEC
    _print_model(path, model)
    print(f"note: the project's Python script {script} was not run (syntax checked only; its steppables "
          f"are not imported): `cpm validate --exec` runs it up to CompuCellSetup.run()", file=sys.stderr)
    return 0
