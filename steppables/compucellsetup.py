"""``cc3d.CompuCellSetup`` for this engine (installed under that name only while a
project runs; see :mod:`steppables.compat`).

A project's main script calls ``setSimulationXMLDescription(root)`` or
``register_specs(*specs)`` (optional when the project has an XMLScript: Python-built XML
wins), ``register_steppable(steppable=...)``
and ``run()``.  :func:`run` builds the engine ``Simulation`` from the model with the
run options (sampler, seed, CompuCell3D version, steps, output folder: from ``cpm
run`` / ``cpm exec`` / CC3DCaller), gives every steppable its ``core_init``, runs
``cpm.run.Runner`` (the schedule of cc3d-semantics §3) with XML steering after each
MCS, and writes the run folder (summary.json, cells.csv, field.png, return_object.json)
when there is an output folder — also when a steppable raised, with the error in
summary.json, before the exception goes on to the caller.

``persistent_globals`` is replaced by :func:`resetGlobals` (CC3DCaller does so before
each run), as in CompuCell3D.
"""
from __future__ import annotations

import os
import sys
import time
import traceback
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

# ----------------------------------------------------------------------------- options


@dataclass
class RunOptions:
    """How ``run()`` builds and runs the simulation (set by ``cpm run``, ``cpm exec``, CC3DCaller)."""
    sampler: str = "boundary"
    seed: Optional[int] = None
    cc3d_version: Optional[str] = None
    steps: Optional[int] = None
    out: Optional[str] = None              # write the run folder here (None: no run-folder outputs)
    progress: bool = False
    quiet: bool = True
    snapshot_every: int = 0                # frames (cpm/io/frames.py) every N MCS
    png_every: int = 0                     # PNGs of the cell field every N MCS
    warnings: bool = False                 # print the model's warnings even when quiet (cpm run does)


#: defaults for runs started from a script (``cpm exec`` sets them from its options)
DEFAULT_OPTIONS = RunOptions()


class SteppableRegistry:
    """CompuCell3D's registry: run-before-MCS steppables and the others, registration order."""

    def __init__(self):
        self.steppableList = []
        self.runBeforeMCSSteppableList = []
        self.steppableDict = {}

    def registerSteppable(self, _steppable):
        if getattr(_steppable, "runBeforeMCS", 0):
            self.runBeforeMCSSteppableList.append(_steppable)
        else:
            self.steppableList.append(_steppable)
        self.steppableDict.setdefault(type(_steppable).__name__, []).append(_steppable)

    def getSteppablesByClassName(self, _className):
        return self.steppableDict.get(_className, [])

    def allSteppables(self):
        yield from self.steppableList
        yield from self.runBeforeMCSSteppableList

    def ordered(self):
        """Call order: run-before-MCS steppables first (as CompuCell3D's start/finish)."""
        return self.runBeforeMCSSteppableList + self.steppableList

    def clean_after_simulation(self):
        self.steppableList = []
        self.runBeforeMCSSteppableList = []
        self.steppableDict = {}


class PersistentGlobals:
    def __init__(self):
        self.steppable_registry = SteppableRegistry()
        self.cc3d_xml_2_obj_converter = None    # the Python-built XML root (ElementCC3D or lxml element)
        self.simulator = None                   # SimulatorFacade while running
        self.simthread = None
        self.view_manager = None
        self.sim_type = None
        self.player_type = None
        self.simulation_initialized = False
        self.simulation_file_name = None
        self.user_stop_simulation_flag = False
        self._output_dir = None
        self.output_file_core_name = "Step"
        self.output_frequency = 0
        self.screenshot_output_frequency = 0
        self.restart_snapshot_frequency = 0
        self.restart_multiple_snapshots = 0
        self.xml_id_locator = None
        self.persistent_holder = {}
        self.steering_param_dict = OrderedDict()
        self.shared_steppable_vars = {}
        self.input_object = None
        self.return_object = None
        self.parameter_scan_iteration = None
        # None: the CompuCell3D version decides (sweep at MCS 0 before 4.7); True/False overrides
        self.execute_step_at_mcs_0 = None
        # cpm
        self.cpm_options = RunOptions(**vars(DEFAULT_OPTIONS))
        self.session = None
        self.result = None                      # cpm.run.RunResult
        self.summary = None                     # summary.json content
        self.error = None                       # (exception, where) when a steppable raised
        self.interrupted = None                 # cpm.interrupts.RunInterrupted when a signal stopped the run
        self.warned = set()
        self.run_called = False
        self.model_only = False                 # load_project_model: stop in run() with the model
        from .corespecs import CoreSpecsRegistry
        self.core_specs_registry = CoreSpecsRegistry()   # register_specs (cc3d.core.PyCoreSpecs)

    def set_output_dir(self, output_dir) -> None:
        self._output_dir = None if output_dir is None else str(output_dir)

    @property
    def output_directory(self):
        """The run's output folder; CompuCell3D's workspace default when none was given."""
        if self._output_dir is not None:
            return self._output_dir
        if self.simulation_file_name is None:
            return None
        ws = os.environ.get("CC3D_WORKSPACE") or str(Path.home() / "CC3DWorkspace")
        stamp = time.strftime("_%m_%d_%Y_%H_%M_%S")
        self._output_dir = os.path.join(ws, os.path.basename(self.simulation_file_name).replace(".", "_") + stamp)
        return self._output_dir

    @property
    def output_dir(self):
        return self._output_dir

    def create_output_dir(self):
        os.makedirs(self.output_directory, exist_ok=True)

    @property
    def workspace_dir(self):
        return os.environ.get("CC3D_WORKSPACE") or str(Path.home() / "CC3DWorkspace")


persistent_globals = PersistentGlobals()
cc3dSimulationDataHandler = None


def resetGlobals() -> None:
    global persistent_globals
    persistent_globals = PersistentGlobals()


reset_globals = resetGlobals


class ModelCaptured(BaseException):
    """Raised by run() when only the model was asked for (load_project_model)."""

    def __init__(self, model):
        super().__init__("model captured")
        self.model = model


def current_session():
    s = persistent_globals.session
    if s is None:
        raise RuntimeError("no simulation is running: steppable engine handles are available after "
                           "CompuCellSetup.run() has set the simulation up (from start() on)")
    return s


def warn_once(key: str, message: str) -> None:
    pg = persistent_globals
    if key in pg.warned:
        return
    pg.warned.add(key)
    print(f"note: {message}", file=sys.stderr)


# ----------------------------------------------------------------------------- the script API
def setSimulationXMLDescription(_xmlTree) -> None:
    persistent_globals.cc3d_xml_2_obj_converter = _xmlTree


set_simulation_xml_description = setSimulationXMLDescription


def register_steppable(steppable=None, **kwargs):
    if steppable is None:
        steppable = kwargs.get("_steppable")
    if steppable is None:
        raise TypeError("register_steppable(steppable=...) needs a steppable")
    persistent_globals.steppable_registry.registerSteppable(_steppable=steppable)


registerSteppable = register_steppable


def getSteppableRegistry():
    return persistent_globals.steppable_registry


def stop_simulation():
    pg = persistent_globals
    pg.user_stop_simulation_flag = True
    if pg.session is not None and pg.session.runner is not None:
        pg.session.runner.stop_simulation()


stopSimulation = stop_simulation


def set_output_dir(output_dir: str, abs_path: bool = False) -> None:
    pg = persistent_globals
    if abs_path:
        pg.set_output_dir(output_dir)
    else:
        pg.set_output_dir(str(Path(pg.workspace_dir).joinpath(output_dir)))


def extract_type_names_and_ids() -> dict:
    s = persistent_globals.session
    return {} if s is None else dict(sorted(s.sim.type_names.items()))


def getCoreSimulationObjects():
    return None, None


def initializeSimulationObjects(*args, **kwds):
    pass


def mainLoop(*args, **kwds):
    run()


def register_specs(*specs):
    """Register ``cc3d.core.PyCoreSpecs`` specs: run() builds the model XML from them, in
    registration order (see :mod:`steppables.corespecs`)."""
    from .corespecs import _register
    _register(persistent_globals.core_specs_registry, specs)


def run_cc3d_project(cc3d_sim_fname):
    """Run a .cc3d project in this process, as CompuCell3D's sim_runner does."""
    from .project import exec_project
    exec_project(cc3d_sim_fname)


# ----------------------------------------------------------------------------- run()
def _load_model(pg, opts):
    from cc3dml.parse import load_model, parse_element, parse_xml_string
    xml = pg.cc3d_xml_2_obj_converter
    path = pg.simulation_file_name
    if path is not None and str(path).lower().endswith(".cc3d"):
        if xml is None:
            from cc3dml.project import load_project
            if load_project(path).xml_script is None:
                raise RuntimeError("No CC3D core specification available: the project has no XMLScript and its "
                                   "Python script did not call CompuCellSetup.setSimulationXMLDescription(root) "
                                   "or CompuCellSetup.register_specs(...) before CompuCellSetup.run()")
        return load_model(path, opts.cc3d_version, xml=xml)
    if xml is None:
        if path is not None and str(path).lower().endswith(".xml"):
            return load_model(path, opts.cc3d_version)
        raise RuntimeError("No CC3D core specification available: call "
                           "CompuCellSetup.setSimulationXMLDescription(root) or CompuCellSetup.register_specs(...) "
                           "before CompuCellSetup.run()")
    base = os.path.dirname(os.path.abspath(path)) if path else os.getcwd()
    if isinstance(xml, (str, bytes)):
        return parse_xml_string(xml, base, cc3d_version=opts.cc3d_version)
    return parse_element(xml, base, cc3d_version=opts.cc3d_version)


def run():
    """Set the simulation up and run it (CompuCell3D's ``CompuCellSetup.run``)."""
    from cpm import runs
    from cpm.run import Runner
    from .session import Session

    pg = persistent_globals
    if pg.run_called:
        raise RuntimeError("CompuCellSetup.run() was already called for this simulation")
    pg.run_called = True
    opts = pg.cpm_options
    model = _load_model(pg, opts)
    if pg.model_only:
        raise ModelCaptured(model)
    for w in getattr(model, "warnings", []) or []:
        if opts.warnings or not opts.quiet:
            print(f"warning: {w}", file=sys.stderr)
    out = opts.out
    if out:                                # before anything is computed (cpm.io.outputs)
        from cpm.io.outputs import check_writable_folder
        check_writable_folder(out)
    sampler = opts.sampler
    if getattr(model.potts, "energy_function_calculator", "") == "Statistics" and sampler != "exact":
        warn_once("energy_statistics", "EnergyFunctionCalculator Statistics records CompuCell3D's per-attempt "
                                       "energies: running on the exact sampler (CompuCell3D's attempt stream)")
        sampler = "exact"
    sim = runs.simulation(model, sampler=sampler, seed=opts.seed, cc3d_version=opts.cc3d_version,
                         output_dir=out or pg.output_dir)
    session = Session(sim)
    pg.session = session
    pg.xml_id_locator = session.xml_id_locator
    pg.simulator = session.simulator
    pg.simulation_initialized = True
    registry = pg.steppable_registry
    steppables = registry.ordered()
    runner = Runner(sim, steppables, steps=opts.steps)
    session.runner = runner
    t0 = time.perf_counter()
    stage = None
    try:
        for s in steppables:
            if hasattr(s, "core_init"):
                stage = f"{type(s).__name__}.core_init()"
                s.core_init()
        stage = None
        if pg.execute_step_at_mcs_0 is not None:
            runner.sweep_at_mcs0 = bool(pg.execute_step_at_mcs_0)
        if pg.user_stop_simulation_flag:
            runner.stop_simulation()
        runner.steer_callbacks.append(session.steering)
        progress = runs.ProgressBar() if opts.progress and not opts.quiet else None
        pg.result = runs.run(sim, out=out, progress=progress, snapshot_every=opts.snapshot_every, runner=runner,
                            png_every=opts.png_every)
    except KeyboardInterrupt as e:         # SIGINT/SIGTERM (cpm.interrupts): keep the run folder
        from cpm.interrupts import RunInterrupted
        pg.interrupted = e if isinstance(e, RunInterrupted) else RunInterrupted()
        pg.result = getattr(e, "result", None) or runner.result
        if out:
            write_run_folder(pg, out, time.perf_counter() - t0)
        raise
    except BaseException as e:
        pg.result = runner.result
        pg.error = (e, stage or _where(runner) or "the simulation (engine or steering)")
        if out:
            write_run_folder(pg, out, time.perf_counter() - t0)
        raise
    if out:
        write_run_folder(pg, out, time.perf_counter() - t0)


def _where(runner):
    cur = runner.current
    if cur is None:
        return None
    s, method, mcs = cur
    return f"{type(s).__name__}.{method}({mcs})" if method == "step" else f"{type(s).__name__}.{method}()"


def error_fields(pg) -> dict:
    if pg.error is None:
        return {}
    e, where = pg.error
    tb = "".join(traceback.format_exception(type(e), e, e.__traceback__))
    return {"error": f"{type(e).__name__}: {e}", "error_in": where, "error_traceback": tb}


def write_run_folder(pg, out, wall=None):
    """summary.json (with the error, if any), cells.csv, field.png and return_object.json."""
    from cpm import runs
    from .returns import write_return_object
    session = pg.session
    extra = {"steppables": [type(s).__name__ for s in pg.steppable_registry.ordered()]}
    if pg.simulation_file_name:
        extra["project"] = str(pg.simulation_file_name)
    extra.update(error_fields(pg))
    if pg.interrupted is not None:
        extra.update({"interrupted": True, "signal": pg.interrupted.name})
    pg.summary = runs.write_outputs(session.sim, pg.result, out, extra)
    write_return_object(pg.return_object, os.path.join(out, "return_object.json"))
    return pg.summary
