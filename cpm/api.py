"""Library entry points: load a model, build a simulation, run it with outputs.

    sim = cpm.api.simulation("model.cc3d", sampler="exact", seed=1)
    result = cpm.api.run(sim, steps=100, out="out/")
    res = cpm.api.run_project("project.cc3d", out="out/p")   # a project with Python steppables
"""
from __future__ import annotations

import ast
import os
from typing import Optional

from cpm import runs
from cpm.runs import ProgressBar, run, write_outputs  # noqa: F401  (the library API)
from cpm.simulation import Simulation


def load_model(path, cc3d_version: Optional[str] = None):
    from cc3dml.parse import load_model as _load
    return _load(path, cc3d_version=cc3d_version)


def simulation(model_or_path, sampler: str = "boundary", seed: Optional[int] = None,
               cc3d_version: Optional[str] = None, output_dir: Optional[str] = None,
               initialize: bool = True) -> Simulation:
    """The simulation of a model file (.xml, .cc3d) or spec: see cpm.runs.simulation."""
    model = model_or_path
    if isinstance(model_or_path, (str, os.PathLike)):
        model = load_model(model_or_path, cc3d_version)
    return runs.simulation(model, sampler=sampler, seed=seed, cc3d_version=cc3d_version, output_dir=output_dir,
                           initialize=initialize)


def script_only_runs(script_path: str) -> bool:
    """True when a project's main script does nothing but import and call CompuCellSetup.run()
    (as the conformance scenes' scripts do), so the XML alone defines the run."""
    try:
        tree = ast.parse(open(script_path).read())
    except (OSError, SyntaxError):
        return False
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            continue   # docstring
        if (isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)
                and isinstance(node.value.func, ast.Attribute) and node.value.func.attr == "run"):
            continue
        return False
    return True


def run_project(path, out=None, sampler: str = "boundary", seed: Optional[int] = None, steps: Optional[int] = None,
                cc3d_version: Optional[str] = None, sim_input=None, snapshot_every: int = 0) -> dict:
    """Run a ``.cc3d`` project with its Python steppables, as ``cpm run`` does, in this process.

    Returns ``{"result": return_object, "summary": ..., "mcs": ...}`` (see ``steppables``).
    """
    from steppables.project import run_project_in_process
    return run_project_in_process(path, out=out, sampler=sampler, seed=seed, steps=steps,
                                  cc3d_version=cc3d_version, sim_input=sim_input, snapshot_every=snapshot_every)
