"""``cpm validate MODEL``: parse and check a model without running it."""
from __future__ import annotations

import sys


def add_arguments(p):
    p.add_argument("model", help="CC3DML .xml file or CompuCell3D .cc3d project")
    p.add_argument("--cc3d-version", help="CompuCell3D semantics to check against")


def _load(path: str, cc3d_version):
    """The model as `cpm run` would build it: a project whose main script does more than call
    CompuCellSetup.run() (it may build the XML in Python) is exec'd up to that call, nothing runs."""
    import os
    from cpm import api
    if path.lower().endswith(".cc3d"):
        from cc3dml.project import load_project
        proj = load_project(path)
        if proj.python_script and os.path.isfile(proj.python_script) \
                and not api.script_only_runs(proj.python_script):
            from steppables.project import load_project_model
            return load_project_model(path, cc3d_version)
    return api.load_model(path, cc3d_version)


def main(args) -> int:
    from cc3dml.errors import ModelErrors
    from cpm import api
    try:
        model = _load(args.model, args.cc3d_version)
    except ModelErrors as e:
        print(e.render(), file=sys.stderr)
        return 1
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except Exception as e:          # the project's Python script raised (e.g. a bad PyCoreSpecs value)
        from steppables.project import user_traceback
        print(f"error: {args.model}: the project's Python script raised {type(e).__name__}", file=sys.stderr)
        print(user_traceback(e), file=sys.stderr, end="")
        return 1
    for w in model.warnings:
        print(f"warning: {w}", file=sys.stderr)
    p = model.potts
    print(f"{args.model}: OK — lattice {p.dim[0]}x{p.dim[1]}x{p.dim[2]}, {len(model.cell_types)} cell types, "
          f"plugins {', '.join(pl.name for pl in model.plugins) or '-'}, steps {p.steps}")
    return 0
