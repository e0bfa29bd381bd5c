"""Running a ``.cc3d`` project's main Python script as CompuCell3D does.

CompuCell3D's ``sim_runner.run_cc3d_project`` reads the project, puts
``<project folder>/Simulation`` at the front of ``sys.path``, compiles the
PythonScript and ``exec``s it inside ``sim_runner`` (so ``__name__`` is
``cc3d.CompuCellSetup.sim_runner``, not ``"__main__"``, and the script sees
``sys``, ``traceback``, ``os.path``'s names, ``CompuCellSetup`` and ``CompuCell``
without importing them).  :func:`exec_project` does the same, with two kindnesses:
``__file__`` is the script's own path, and one namespace serves as globals and locals
(so functions defined in the script see its top-level names).

Steppable modules are imported the way CompuCell3D's RollbackImporter lets them be: a
relative import in the main script or in a top-level project module (``from
.XSteppables import X``) resolves against the project's Simulation folder.  Modules
imported from the project folder are dropped from ``sys.modules`` afterwards, so a
second run (CC3DCaller in a loop) imports them afresh.

``cpm run project.cc3d`` for projects whose script does more than call
``CompuCellSetup.run()`` is cpm/cli/run.py's ``run_python_project``, built on :func:`exec_project`.
"""
from __future__ import annotations

import builtins
import os
import os.path
import sys
import traceback
import types
from contextlib import contextmanager

from . import compucellsetup as setup

_OWN_DIRS = tuple(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), d) + os.sep
                  for d in ("steppables", "cpm", "cc3dml"))


# ----------------------------------------------------------------------------- imports
@contextmanager
def project_imports(project_folder, script_dir):
    sim_dir = os.path.join(project_folder, "Simulation")
    added = []
    for d in (sim_dir, script_dir):
        if d and d not in sys.path[:len(added) + 1]:
            sys.path.insert(len(added), d)
            added.append(d)
    before = set(sys.modules)
    real_import = builtins.__import__

    def cc3d_import(name, globals=None, locals=None, fromlist=(), level=0):
        if level > 0 and not (globals or {}).get("__package__"):
            # a relative import where Python has no package to resolve it against: the main script
            # or a top-level module of the project. CompuCell3D imports steppable modules absolutely.
            if name:
                return real_import(name, globals, locals, fromlist, 0)
            ns = types.SimpleNamespace()
            for n in fromlist or ():
                setattr(ns, n, real_import(n, globals, locals, (), 0))
            return ns
        return real_import(name, globals, locals, fromlist, level)

    builtins.__import__ = cc3d_import
    try:
        yield
    finally:
        builtins.__import__ = real_import
        for d in added:
            try:
                sys.path.remove(d)
            except ValueError:
                pass
        root = os.path.realpath(project_folder) + os.sep
        for name in set(sys.modules) - before:
            f = getattr(sys.modules.get(name), "__file__", None)
            if f and os.path.realpath(f).startswith(root):
                del sys.modules[name]


def script_namespace(script_path):
    import posixpath
    from . import compucell
    ns = {k: getattr(os.path, k) for k in getattr(os.path, "__all__", dir(posixpath)) if not k.startswith("_")}
    ns.update({
        "__name__": "cc3d.CompuCellSetup.sim_runner",
        "__file__": script_path,
        "__builtins__": builtins,
        "__doc__": None,
        "sys": sys,
        "traceback": traceback,
        "CompuCellSetup": setup,
        "CompuCell": compucell,
    })
    return ns


def exec_project(cc3d_path):
    """Exec the project's main script (persistent globals already set up by the caller)."""
    from cc3dml.project import load_project
    from .param_scan import rendered_project
    path = os.path.abspath(os.fspath(cc3d_path))
    if not os.path.exists(path):
        raise FileNotFoundError(f"project file not found: {path}")
    rendered = rendered_project(path)        # a ParameterScan template: a rendered copy (first parameter set)
    pg = setup.persistent_globals
    if rendered != path:
        pg.parameter_scan_iteration = 0      # the scan's first (and here only) iteration
    path = rendered
    project = load_project(path)
    pg.simulation_file_name = path
    script = project.python_script
    if script is None:
        # an XML-only project: run it as CompuCell3D's default script would
        setup.run()
        return project
    with open(script) as f:
        source = f.read()
    code = compile(source, script, "exec")
    # CompuCell3D's launcher exports its Python module folder; old scripts append it to sys.path
    os.environ.setdefault("PYTHON_MODULE_PATH", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with project_imports(project.folder, os.path.dirname(script)):
        exec(code, script_namespace(script))
    return project


# ----------------------------------------------------------------------------- error reports
def user_traceback(e) -> str:
    """The traceback without this package's own frames (unless every frame is ours; all
    frames under ``cpm --debug``)."""
    if getattr(sys.modules.get("cpm.cli"), "DEBUG", False):
        return "".join(traceback.format_exception(type(e), e, e.__traceback__))
    frames = traceback.extract_tb(e.__traceback__)
    user = [f for f in frames if not os.path.abspath(f.filename).startswith(_OWN_DIRS)]
    lines = ["Traceback (most recent call last):\n"]
    lines += traceback.format_list(user or frames)
    lines += traceback.format_exception_only(type(e), e)
    return "".join(lines)


def report_error(e, pg, stream=None) -> None:
    stream = stream or sys.stderr
    where = pg.error[1] if pg.error is not None and pg.error[0] is e else None
    mcs = pg.result.mcs if pg.result is not None else None
    if where:
        print(f"error: {where} raised {type(e).__name__} (after {mcs} completed MCS)", file=stream)
    else:
        print(f"error: the project's Python script raised {type(e).__name__}", file=stream)
    print(user_traceback(e), file=stream, end="")


def run_project_in_process(path, out=None, sampler="boundary", seed=None, steps=None, cc3d_version=None,
                           sim_input=None, snapshot_every=0):
    """Library entry (``cpm.api.run_project``): run a project with its Python steppables.

    Returns ``{"result": return_object, "summary": summary.json content or None,
    "mcs": MCS completed}``; raises what the project raised (after writing the run folder
    when ``out`` is given).
    """
    from .compat import aliases
    from .returns import write_return_object
    with aliases():
        setup.resetGlobals()
        pg = setup.persistent_globals
        pg.cpm_options = setup.RunOptions(sampler=sampler, seed=seed, cc3d_version=cc3d_version, steps=steps,
                                          out=None if out is None else str(out), snapshot_every=snapshot_every)
        pg.set_output_dir(out)
        pg.input_object = sim_input
        exec_project(path)
        if not pg.run_called:
            raise RuntimeError(f"{path}: the project's Python script never called CompuCellSetup.run()")
        if out is not None:
            write_return_object(pg.return_object, os.path.join(str(out), "return_object.json"))
        summary = pg.summary
        if summary is None and pg.session is not None:
            from cpm.io.outputs import summary_dict
            summary = summary_dict(pg.session.sim, pg.result)
        return {"result": pg.return_object, "summary": summary,
                "mcs": pg.result.mcs if pg.result is not None else 0}


def load_project_model(path, cc3d_version=None):
    """The ModelSpec a project's main script builds (its Python XML, or the XMLScript),
    without running anything: the script is exec'd up to ``CompuCellSetup.run()``.
    For ``cpm validate`` of projects whose XML comes from Python."""
    from .compat import aliases
    saved = setup.persistent_globals
    with aliases():
        setup.resetGlobals()
        pg = setup.persistent_globals
        pg.model_only = True
        pg.cpm_options.cc3d_version = cc3d_version
        try:
            exec_project(path)
        except setup.ModelCaptured as c:
            return c.model
        finally:
            setup.persistent_globals = saved
    raise RuntimeError(f"{path}: the project's Python script never called CompuCellSetup.run()")
