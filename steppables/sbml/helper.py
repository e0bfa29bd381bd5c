"""``SBMLSolverHelper``: CompuCell3D 4.8's SBML / Antimony / CellML steppable API over libRoadRunner.

Names, arguments and defaults are CompuCell3D's (``cc3d/core/SBMLSolverHelper.py``); the
simulators are libRoadRunner ``RoadRunner`` objects (:class:`~steppables.sbml.rrpy.RoadRunnerPy`)
and Antimony/CellML text is translated by libAntimony: nothing numerical is done here.

Where things live (as in CompuCell3D):

* a cell's models: ``cell.dict['SBMLSolver'][name]`` -- copied to the child by
  ``clone_attributes`` / ``clone_parent_2_child`` (``copy_sbml_simulators``), released when
  the cell dies (at the next ``timestep_sbml``, which never steps a dead cell's models);
* a link's models: ``link.dict['__sbml__'][name]`` (FocalPointPlasticity links);
* free-floating models, the global integrator options and the Gillespie seed:
  ``persistent_globals`` (one set per run).

Model files are resolved as CompuCell3D's ``normalize_path``: the path as given (absolute, or
relative to the working directory) if that file exists, else relative to the project folder
(the folder of the ``.cc3d`` file, so ``'Simulation/model.sbml'``).

Differences from CompuCell3D, on purpose:

* integrator options ``{'relative': ..., 'absolute': ..., 'steps': ..., 'stiff': ...}`` are
  applied (as ``relative_tolerance``, ``absolute_tolerance``, ``maximum_num_steps``, ``stiff``).
  CompuCell3D 4.8 tries ``setattr(integrator, 'relative', v)`` first, which with current
  libRoadRunner only sets a Python attribute on a temporary object, so there the tolerances
  stay at libRoadRunner's defaults;
* an unknown option name is an error (with the integrator's settings listed); a global option
  the integrator lacks (``relative`` on Gillespie) is skipped with a note;
* Gillespie seeds that the user did not fix come from a generator seeded with the run's seed
  (CompuCell3D: Python's unseeded ``random``), so a run is reproducible; the copy made on
  division is seeded the same way (CompuCell3D leaves it at libRoadRunner's clock seed);
* an initial condition naming nothing in the model is ignored as CompuCell3D does for cells,
  but said once on stderr; bad files, bad model text and unknown names raise errors that
  name the user's file:line (steppables/sbml/errors.py).
"""
from __future__ import annotations

import os
import random
from typing import Union

from .errors import (SBMLError, SBMLExtraMissing, SBMLModelNotFound, SBMLNameError, at_site, missing_extra,
                     suggest)
from .fetchers import CELL_KEY, LINK_KEY

#: CompuCell3D's old option names -> libRoadRunner integrator settings
OPTION_NAMES = {"relative": "relative_tolerance", "absolute": "absolute_tolerance", "steps": "maximum_num_steps"}
MAX_SEED = int(2e9)


# ============================================================================ availability
def _need(method: str, antimony: bool = False):
    """The rrpy module; SBMLExtraMissing naming the extra when libRoadRunner (or Antimony) is missing."""
    try:
        import roadrunner  # noqa: F401
    except ImportError:
        raise missing_extra(method, "libroadrunner") from None
    if antimony:
        try:
            import antimony as _a  # noqa: F401
        except ImportError:
            raise missing_extra(method, "antimony") from None
    from . import rrpy
    return rrpy


def sbml_available() -> bool:
    try:
        _need("sbml", antimony=True)
        return True
    except SBMLExtraMissing:
        return False


# ============================================================================ per-run state
def _pg():
    from .. import compucellsetup
    return compucellsetup.persistent_globals


def free_floating() -> dict:
    """``persistent_globals.free_floating_sbml_simulators`` (name -> RoadRunnerPy)."""
    return _pg().__dict__.setdefault("free_floating_sbml_simulators", {})


class _RunState:
    """Per-session bookkeeping: the ids of cells holding models (what timestep_sbml visits) and
    the generator of Gillespie seeds (seeded with the run's seed)."""

    def __init__(self, session):
        self.cell_ids: dict[int, None] = {}      # insertion-ordered set
        seed = getattr(session.sim, "seed", None) if session is not None else None
        self.seed_rng = random.Random(None if seed is None else f"cpm-sbml-gillespie-{int(seed)}")


def _run_state(session) -> _RunState:
    st = session.__dict__.get("sbml_state")
    if st is None:
        st = session.__dict__["sbml_state"] = _RunState(session)
    return st


def _cell_solvers(cell, create=False):
    d = cell.dict
    s = d.get(CELL_KEY)
    if s is None and create:
        s = d[CELL_KEY] = {}
    return s


def _link_solvers(link, create=False):
    d = link.dict
    s = d.get(LINK_KEY)
    if s is None and create:
        s = d[LINK_KEY] = {}
    return s


# ============================================================================ the helper
class SBMLSolverHelper:
    """Mixed into SteppableBasePy (as in CompuCell3D)."""

    option_name_dict = OPTION_NAMES

    # ------------------------------------------------------------------ Gillespie seeds
    def set_gillespie_integrator_seed(self, seed):
        if seed > self.get_gillespie_integrator_max_seed():
            raise ValueError(f"Seed is greater than max allowed value for the seed : "
                             f"{self.get_gillespie_integrator_max_seed()}")
        _pg().gillespie_integrator_seed = seed
        # a seed set in __init__ may precede the globals a library run resets (steppables.run_steppables)
        self.__dict__["_sbml_early_seed"] = seed

    def get_gillespie_integrator_seed(self) -> Union[int, None]:
        pg = _pg()
        seed = getattr(pg, "gillespie_integrator_seed", None)
        if seed is None:
            for s in pg.steppable_registry.ordered():
                seed = s.__dict__.get("_sbml_early_seed")
                if seed is not None:
                    pg.gillespie_integrator_seed = seed
                    break
        return seed

    def get_gillespie_integrator_max_seed(self) -> int:
        return getattr(_pg(), "gillespie_integrator_max_seed", MAX_SEED)

    def set_integrator_seed(self, integrator_name: str, rr) -> None:
        """Gillespie only: the fixed seed when set, else a draw from the run's seed generator."""
        if integrator_name.lower().strip() != "gillespie":
            return
        seed = self.get_gillespie_integrator_seed()
        if seed is None:
            seed = self._sbml_run().seed_rng.randint(0, int(self.get_gillespie_integrator_max_seed()))
        rr.getIntegrator().setValue("seed", int(seed))

    # ------------------------------------------------------------------ options
    def get_sbml_global_options(self):
        _need("get_sbml_global_options")
        return getattr(_pg(), "global_sbml_simulator_options", None)

    def set_sbml_global_options(self, options: dict) -> None:
        _need("set_sbml_global_options")
        _pg().global_sbml_simulator_options = options

    def _apply_options(self, rr, options, method):
        """Per-call options win; without them the global options apply (CompuCell3D's rule)."""
        explicit = bool(options)
        opts = options if explicit else (self.get_sbml_global_options() or {})
        if not opts:
            return
        ig = rr.getIntegrator()
        settings = set(ig.getSettings())
        for name, value in opts.items():
            key = name if name in settings else OPTION_NAMES.get(name, name)
            if key not in settings:
                if explicit:
                    raise SBMLError(at_site(
                        f"{method}: options: {name!r} is not a setting of the {ig.getName()} integrator"
                        f"{suggest(name, list(settings) + list(OPTION_NAMES))}; its settings: "
                        f"{', '.join(sorted(settings))} (CompuCell3D's names relative, absolute, steps "
                        f"mean relative_tolerance, absolute_tolerance, maximum_num_steps)")) from None
                from .. import compucellsetup
                compucellsetup.warn_once(f"sbml-global-option-{ig.getName()}-{name}",
                                         f"global SBML option {name!r} is not a setting of the {ig.getName()} "
                                         f"integrator: not applied to its models")
                continue
            try:
                setattr(ig, key, value)
            except (RuntimeError, TypeError, ValueError) as e:
                raise SBMLError(at_site(f"{method}: options: {key} = {value!r} refused by libRoadRunner: "
                                        f"{e}")) from None
        rr._refresh()

    # ------------------------------------------------------------------ paths and translation
    def normalize_path(self, path: str) -> str:
        """``path`` if that file exists, else the project folder joined with it (CompuCell3D's rule)."""
        _need("normalize_path")
        if os.path.isfile(path):
            return path
        base = self._sbml_base_path()
        if base:
            return os.path.abspath(os.path.join(base, path))
        return path

    def _sbml_base_path(self):
        pg = _pg()
        sim = pg.simulator
        base = sim.getBasePath() if sim is not None else None
        if not base and pg.simulation_file_name:
            base = os.path.dirname(os.path.abspath(pg.simulation_file_name))
        return base or ""

    def _model_file(self, model_file, method, kind="SBML"):
        path = self.normalize_path(model_file)
        if not os.path.isfile(path):
            base = self._sbml_base_path()
            where = f"the working directory and the project folder {base}" if base else "the working directory"
            raise SBMLError(at_site(f"{method}: {kind} file {model_file!r} not found (looked in {where}; "
                                    f"project files are usually given as 'Simulation/<file>')")) from None
        return path

    def translate_to_sbml_string(self, model_file: str = "", model_string: str = "", _method=None):
        """(SBML text, main module name) of an Antimony (or CellML) file or string, through libAntimony."""
        method = _method or "translate_to_sbml_string"
        _need(method, antimony=True)
        import antimony
        antimony.clearPreviousLoads()
        if model_file == "":
            if not model_string:
                raise SBMLError(at_site(f"{method}: give model_file or model_string")) from None
            source = "the Antimony model string"
            res = antimony.loadString(model_string)
        else:
            path = self._model_file(model_file, method, "Antimony")
            source = f"Antimony file {model_file!r}"
            res = antimony.loadFile(path)
        if res == -1:
            raise SBMLError(at_site(f"{method}: {source} is malformed: {antimony.getLastError().strip()}")) from None
        main = antimony.getMainModuleName()
        sbml = antimony.getSBMLString(main) if main else ""
        if not sbml:
            raise SBMLError(at_site(f"{method}: {source} gave no SBML model: "
                                    f"{(antimony.getLastError() or 'no main module').strip()}")) from None
        return sbml, main

    # ------------------------------------------------------------------ building one simulator
    def _new_simulator(self, method, model_file, model_string, name, step_size, initial_conditions, options,
                       current_state_sbml, integrator, owner, strict_initial=False):
        rrpy = _need(method)
        if current_state_sbml is None:
            if model_string == "":
                if not model_file:
                    raise SBMLError(at_site(f"{method}: give model_file (an SBML file) or model_string")) from None
                path = self._model_file(model_file, method)
                source = f"SBML file {model_file!r}"
            else:
                path = ""
                source = "the SBML model string"
            try:
                rr = rrpy.RoadRunnerPy(_path=model_file, _modelString=model_string)
                rr.__dict__["stepSize"] = step_size
                rr.loadSBML(_externalPath=path, _modelString=model_string)
            except RuntimeError as e:
                hint = ""
                if model_string and not model_string.lstrip().startswith("<"):
                    hint = " (it is not XML: an Antimony model goes to the add_antimony_* methods)"
                raise SBMLError(at_site(f"{method}: {source} is not a valid SBML model{hint}: "
                                        f"{_first_lines(e)}")) from None
            if integrator is not None:
                try:
                    rr.setIntegrator(integrator)
                except RuntimeError as e:
                    raise SBMLError(at_site(f"{method}: integrator={integrator!r}: {e}")) from None
                self.set_integrator_seed(integrator_name=integrator, rr=rr)
        else:
            try:
                rr = rrpy.RoadRunnerPy(sbml=current_state_sbml)
            except RuntimeError as e:
                raise SBMLError(at_site(f"{method}: current_state_sbml is not a valid SBML model: "
                                        f"{_first_lines(e)}")) from None
            d = rr.__dict__
            d["stepSize"] = step_size
            d["path"] = model_file
            d["modelString"] = model_string
            if model_file and os.path.isfile(self.normalize_path(model_file)):
                d["absPath"] = os.path.abspath(self.normalize_path(model_file))
        rr.__dict__["cpm_label"] = f"SBML model {name!r} of {owner}"
        for key, value in (initial_conditions or {}).items():
            try:
                rr.model[key] = value
            except RuntimeError as e:
                if strict_initial:
                    raise rrpy.name_error(rr, key, e) from None
                from .. import compucellsetup
                compucellsetup.warn_once(f"sbml-ic-{name}-{key}",
                                         f"{at_site(method)}: initial condition {key!r} could not be set in "
                                         f"model {name!r} ({e}): ignored, as CompuCell3D does")
        rr.selections = []          # no result columns are recorded by the steps
        self._apply_options(rr, options, method)
        return rr

    def _sbml_run(self):
        session = self._session if getattr(self, "_session", None) is not None else _pg().session
        if session is None:
            return _RunState(None)
        return _run_state(session)

    # ------------------------------------------------------------------ cells
    def add_sbml_to_cell(self, model_file: str = "", model_string: str = "", model_name: str = "", cell=None,
                         step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                         integrator: str = None) -> None:
        self._add_to_cell("add_sbml_to_cell", model_file, model_string, model_name, cell, step_size,
                          initial_conditions, options, current_state_sbml, integrator)

    def _add_to_cell(self, method, model_file, model_string, model_name, cell, step_size, initial_conditions,
                     options, current_state_sbml, integrator):
        _need(method)
        if cell is None:
            raise SBMLError(at_site(f"{method}: cell is None (Medium cannot hold an SBML model)")) from None
        name = _model_name(model_name, model_file, method)
        rr = self._new_simulator(method, model_file, model_string, name, step_size, initial_conditions, options,
                                 current_state_sbml, integrator, f"cell {cell.id}")
        _cell_solvers(cell, create=True)[name] = rr
        self._sbml_run().cell_ids[cell.id] = None

    def add_antimony_to_cell(self, model_file: str = "", model_string: str = "", model_name: str = "", cell=None,
                             step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                             integrator: str = None) -> None:
        sbml, main = self.translate_to_sbml_string(model_file, model_string, _method="add_antimony_to_cell")
        self._add_to_cell("add_antimony_to_cell", "", sbml, model_name or main, cell, step_size,
                          initial_conditions, options, current_state_sbml, integrator)

    def add_cellml_to_cell(self, model_file: str = "", model_string: str = "", model_name: str = "", cell=None,
                           step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                           integrator: str = None) -> None:
        self.add_antimony_to_cell(model_file=model_file, model_string=model_string, model_name=model_name,
                                  cell=cell, step_size=step_size, initial_conditions=initial_conditions,
                                  options=options, current_state_sbml=current_state_sbml, integrator=integrator)

    def _cells_of_types(self, cell_types):
        return list(self.cell_list_by_type(*(cell_types or [])))

    def add_sbml_to_cell_types(self, model_file: str = "", model_string: str = "", model_name: str = "",
                               cell_types=None, step_size: float = 1.0, initial_conditions=None, options=None,
                               integrator: str = None) -> None:
        _need("add_sbml_to_cell_types")
        for cell in self._cells_of_types(cell_types):
            self._add_to_cell("add_sbml_to_cell_types", model_file, model_string, model_name, cell, step_size,
                              initial_conditions, options, None, integrator)

    def add_antimony_to_cell_types(self, model_file: str = "", model_string: str = "", model_name: str = "",
                                   cell_types=None, step_size: float = 1.0, initial_conditions=None, options=None,
                                   integrator: str = None) -> None:
        sbml, main = self.translate_to_sbml_string(model_file, model_string, _method="add_antimony_to_cell_types")
        for cell in self._cells_of_types(cell_types):
            self._add_to_cell("add_antimony_to_cell_types", "", sbml, model_name or main, cell, step_size,
                              initial_conditions, options, None, integrator)

    def add_cellml_to_cell_types(self, model_file: str = "", model_string: str = "", model_name: str = "",
                                 cell_types=None, step_size: float = 1.0, initial_conditions=None, options=None,
                                 integrator: str = None) -> None:
        self.add_antimony_to_cell_types(model_file=model_file, model_string=model_string, model_name=model_name,
                                        cell_types=cell_types, step_size=step_size,
                                        initial_conditions=initial_conditions, options=options, integrator=integrator)

    def _cells_of_ids(self, cell_ids):
        cells = (self.fetch_cell_by_id(i) for i in (cell_ids or []))
        return [c for c in cells if c is not None]

    def add_sbml_to_cell_ids(self, model_file: str = "", model_string: str = "", model_name: str = "",
                             cell_ids=None, step_size: float = 1.0, initial_conditions=None, options=None,
                             integrator: str = None) -> None:
        _need("add_sbml_to_cell_ids")
        for cell in self._cells_of_ids(cell_ids):
            self._add_to_cell("add_sbml_to_cell_ids", model_file, model_string, model_name, cell, step_size,
                              initial_conditions, options, None, integrator)

    def add_antimony_to_cell_ids(self, model_file: str = "", model_string: str = "", model_name: str = "",
                                 cell_ids=None, step_size: float = 1.0, initial_conditions=None, options=None,
                                 integrator: str = None) -> None:
        sbml, main = self.translate_to_sbml_string(model_file, model_string, _method="add_antimony_to_cell_ids")
        for cell in self._cells_of_ids(cell_ids):
            self._add_to_cell("add_antimony_to_cell_ids", "", sbml, model_name or main, cell, step_size,
                              initial_conditions, options, None, integrator)

    def add_cellml_to_cell_ids(self, model_file: str = "", model_string: str = "", model_name: str = "",
                               cell_ids=None, step_size: float = 1.0, initial_conditions=None, options=None,
                               integrator: str = None) -> None:
        self.add_antimony_to_cell_ids(model_file=model_file, model_string=model_string, model_name=model_name,
                                      cell_ids=cell_ids, step_size=step_size, initial_conditions=initial_conditions,
                                      options=options, integrator=integrator)

    # ------------------------------------------------------------------ links (FocalPointPlasticity)
    def add_sbml_to_link(self, link, model_file: str = "", model_string: str = "", model_name: str = "",
                         step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                         integrator: str = None) -> None:
        self._add_to_link("add_sbml_to_link", link, model_file, model_string, model_name, step_size,
                          initial_conditions, options, current_state_sbml, integrator)

    def _add_to_link(self, method, link, model_file, model_string, model_name, step_size, initial_conditions,
                     options, current_state_sbml, integrator):
        _need(method)
        if link is None:
            raise SBMLError(at_site(f"{method}: link is None")) from None
        name = _model_name(model_name, model_file, method)
        rr = self._new_simulator(method, model_file, model_string, name, step_size, initial_conditions, options,
                                 current_state_sbml, integrator, "a link")
        _link_solvers(link, create=True)[name] = rr

    def add_antimony_to_link(self, link, model_file: str = "", model_string: str = "", model_name: str = "",
                             step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                             integrator: str = None) -> None:
        sbml, main = self.translate_to_sbml_string(model_file, model_string, _method="add_antimony_to_link")
        self._add_to_link("add_antimony_to_link", link, "", sbml, model_name or main, step_size,
                          initial_conditions, options, current_state_sbml, integrator)

    def add_cellml_to_link(self, link, model_file: str = "", model_string: str = "", model_name: str = "",
                           step_size: float = 1.0, initial_conditions=None, options=None, current_state_sbml=None,
                           integrator: str = None) -> None:
        self.add_antimony_to_link(link=link, model_file=model_file, model_string=model_string,
                                  model_name=model_name, step_size=step_size, initial_conditions=initial_conditions,
                                  options=options, current_state_sbml=current_state_sbml, integrator=integrator)

    # ------------------------------------------------------------------ free-floating models
    def add_free_floating_sbml(self, model_file: str = "", model_string: str = "", model_name: str = "",
                               step_size: float = 1.0, initial_conditions=None, options=None,
                               integrator: str = None):
        method = "add_free_floating_sbml"
        _need(method)
        name = _model_name(model_name, model_file, method)
        rr = self._new_simulator(method, model_file, model_string, name, step_size, initial_conditions, options,
                                 None, integrator, "the simulation (free-floating)", strict_initial=True)
        free_floating()[name] = rr

    def add_free_floating_antimony(self, model_file: str = "", model_string: str = "", model_name: str = "",
                                   step_size: float = 1.0, initial_conditions=None, options=None,
                                   integrator: str = None):
        sbml, main = self.translate_to_sbml_string(model_file, model_string, _method="add_free_floating_antimony")
        method = "add_free_floating_antimony"
        name = model_name or main
        rr = self._new_simulator(method, "", sbml, name, step_size, initial_conditions, options, None, integrator,
                                 "the simulation (free-floating)", strict_initial=True)
        rr.__dict__["path"] = model_file
        free_floating()[name] = rr

    def add_free_floating_cellml(self, model_file: str = "", model_string: str = "", model_name: str = "",
                                 step_size: float = 1.0, initial_conditions=None, options=None,
                                 integrator: str = None):
        self.add_free_floating_antimony(model_file=model_file, model_string=model_string, model_name=model_name,
                                        step_size=step_size, initial_conditions=initial_conditions, options=options,
                                        integrator=integrator)

    # ------------------------------------------------------------------ deleting
    def delete_sbml_from_cell_ids(self, model_name: str, cell_ids=None) -> None:
        _need("delete_sbml_from_cell_ids")
        for cell in self._cells_of_ids(cell_ids):
            self.delete_sbml_from_cell(model_name, cell)

    def delete_sbml_from_cell_types(self, model_name: str, cell_types=None) -> None:
        _need("delete_sbml_from_cell_types")
        for cell in self._cells_of_types(cell_types):
            self.delete_sbml_from_cell(model_name, cell)

    def delete_sbml_from_cell(self, model_name: str = "", cell=None) -> None:
        _need("delete_sbml_from_cell")
        if cell is None:
            return
        solvers = _cell_solvers(cell)
        if solvers is not None:
            solvers.pop(model_name, None)

    def delete_sbml_from_link(self, model_name: str, link) -> None:
        _need("delete_sbml_from_link")
        solvers = _link_solvers(link)
        if solvers is not None:
            solvers.pop(model_name, None)

    def delete_free_floating_sbml(self, model_name: str) -> None:
        _need("delete_free_floating_sbml")
        free_floating().pop(model_name, None)

    # ------------------------------------------------------------------ stepping
    def timestep_cell_sbml(self):
        """Advance every model of every live cell by its step size (ascending cell id first added)."""
        _need("timestep_cell_sbml")
        session = self._need_session("timestep_cell_sbml")
        state = _run_state(session)
        ids = state.cell_ids
        if not ids:
            return
        from cpm.cells import ALIVE
        dicts = session.inventory._dicts          # id -> cell.dict (the inventory's own store)
        alive = session.sim.cells.ci[:, ALIVE]
        drop = None
        rr = None
        try:
            for cid in ids:
                d = dicts.get(cid)
                solvers = d.get(CELL_KEY) if d is not None else None
                if not solvers or not alive[cid]:
                    drop = drop or []
                    drop.append(cid)
                    continue
                for rr in solvers.values():
                    rr.timestep()
        except (RuntimeError, ValueError) as e:
            raise SBMLError(at_site(f"timestep_sbml: {getattr(rr, 'cpm_label', 'an SBML model')}: "
                                    f"libRoadRunner failed: {_first_lines(e)}")) from None
        if drop:
            for cid in drop:
                del ids[cid]
                d = dicts.get(cid)
                if d is not None and not alive[cid]:
                    d.pop(CELL_KEY, None)         # a dead cell's simulators are released

    def timestep_link_sbml(self):
        _need("timestep_link_sbml")
        plugin = getattr(self, "focal_point_plasticity_plugin", None)
        if not plugin:
            return
        rr = None
        live = set()
        try:
            for lst in (self.get_focal_point_plasticity_link_list(),
                        self.get_focal_point_plasticity_internal_link_list(),
                        self.get_focal_point_plasticity_anchor_list()):
                for link in lst:
                    live.add(link.dict_key)
                    solvers = link.dict.get(LINK_KEY)
                    if solvers:
                        for rr in solvers.values():
                            rr.timestep()
        except (RuntimeError, ValueError) as e:
            raise SBMLError(at_site(f"timestep_sbml: {getattr(rr, 'cpm_label', 'an SBML model')}: "
                                    f"libRoadRunner failed: {_first_lines(e)}")) from None
        store = getattr(plugin, "link_dicts", None)
        if store:
            for key in [k for k in store if k not in live]:
                del store[key]                    # a deleted link's dict and simulators are released

    def timestep_free_floating_sbml(self):
        _need("timestep_free_floating_sbml")
        rr = None
        try:
            for rr in free_floating().values():
                rr.timestep()
        except (RuntimeError, ValueError) as e:
            raise SBMLError(at_site(f"timestep_sbml: {getattr(rr, 'cpm_label', 'an SBML model')}: "
                                    f"libRoadRunner failed: {_first_lines(e)}")) from None

    def timestep_sbml(self):
        """Every model of every cell, link and the free-floating ones, each by its own step size."""
        self.timestep_cell_sbml()
        self.timestep_link_sbml()
        self.timestep_free_floating_sbml()

    # ------------------------------------------------------------------ step sizes
    def set_step_size_for_cell(self, model_name: str = "", cell=None, step_size: float = 1.0):
        _need("set_step_size_for_cell")
        rr = (_cell_solvers(cell) or {}).get(model_name) if cell is not None else None
        if rr is not None:
            rr.stepSize = step_size

    def set_step_size_for_link(self, model_name: str, link, step_size: float):
        _need("set_step_size_for_link")
        rr = (_link_solvers(link) or {}).get(model_name)
        if rr is not None:
            rr.stepSize = step_size

    def set_step_size_for_cell_ids(self, model_name: str = "", cell_ids=None, step_size: float = 1.0) -> None:
        for cell in self._cells_of_ids(cell_ids):
            self.set_step_size_for_cell(model_name=model_name, cell=cell, step_size=step_size)

    def set_step_size_for_cell_types(self, model_name: str = "", cell_types=None, step_size=1.0) -> None:
        for cell in self._cells_of_types(cell_types):
            self.set_step_size_for_cell(model_name=model_name, cell=cell, step_size=step_size)

    def set_step_size_for_free_floating_sbml(self, model_name: str = "", step_size: float = 1.0) -> None:
        _need("set_step_size_for_free_floating_sbml")
        rr = free_floating().get(model_name)
        if rr is not None:
            rr.stepSize = step_size

    # ------------------------------------------------------------------ reading and writing
    @classmethod
    def get_sbml_simulator(cls, model_name: str, cell=None, link=None):
        """The RoadRunnerPy, or None (CompuCell3D's contract)."""
        _need("get_sbml_simulator")
        if not cell and not link:
            return free_floating().get(model_name)
        if cell:
            return (_cell_solvers(cell) or {}).get(model_name)
        return (_link_solvers(link) or {}).get(model_name)

    def _simulator_or_error(self, method, model_name, cell, link):
        rr = self.get_sbml_simulator(model_name, cell, link)
        if rr is None:
            if cell:
                names = list(_cell_solvers(cell) or ())
                owner = f"attached to cell.id={cell.id}"
            elif link:
                names = list(_link_solvers(link) or ())
                owner = "attached to the link"
            else:
                names = list(free_floating())
                owner = "in the list of free floating SBML models"
            # RuntimeError as CompuCell3D raises here (and a LookupError)
            raise SBMLNameError(at_site(f"{method}: Could not find model {model_name} {owner}"
                                            f"{suggest(model_name, names)}; there: {', '.join(names) or 'none'}"))
        return rr

    def get_sbml_state(self, model_name: str, cell=None, link=None):
        """The model state (dict-like ``rr.model``)."""
        return self._simulator_or_error("get_sbml_state", model_name, cell, link).state

    def get_sbml_state_as_python_dict(self, model_name: str, cell=None, link=None):
        return self.get_sbml_state(model_name=model_name, cell=cell, link=link)

    def set_sbml_state(self, model_name: str, cell=None, link=None, state=None) -> bool:
        """Write ``state``'s values; names the model cannot set are skipped (CompuCell3D's rule)."""
        rr = self.get_sbml_simulator(model_name=model_name, cell=cell, link=link)
        if not rr:
            return False
        for name, value in (state or {}).items():
            try:
                rr.model[name] = value
            except RuntimeError:
                pass
        return True

    def get_sbml_value(self, model_name: str, value_name: str, cell=None, link=None) -> float:
        return self._simulator_or_error("get_sbml_value", model_name, cell, link)[value_name]

    def set_sbml_value(self, model_name: str, value_name: str, value: float = 0.0, cell=None, link=None) -> bool:
        rr = self.get_sbml_simulator(model_name=model_name, cell=cell, link=link)
        if not rr:
            return False
        rr.state[value_name] = value
        return True

    # ------------------------------------------------------------------ copies (division)
    def copy_sbml_simulators(self, from_cell, to_cell, sbml_names=None, options=None):
        """Each (or each named) model of ``from_cell`` onto ``to_cell``, with its current values:
        CompuCell3D's copy (the current SBML reloaded, the step size and integrator kept; time
        restarts at 0)."""
        _need("copy_sbml_simulators")
        src = _cell_solvers(from_cell) if from_cell is not None else None
        if not src:
            return
        for name in (sbml_names or list(src)):
            rr_from = src.get(name)
            if rr_from is None:
                raise SBMLModelNotFound(at_site(f"copy_sbml_simulators: cell {from_cell.id} has no model "
                                                f"{name!r}{suggest(name, src)}"))
            self._add_to_cell("copy_sbml_simulators", rr_from.path, rr_from.modelString, name, to_cell,
                              rr_from.stepSize, None, options, rr_from.getCurrentSBML(), None)
            self._copy_integrator(rr_from, _cell_solvers(to_cell)[name])

    def _copy_integrator(self, rr_from, rr_to):
        # the SBML text carries values to 16 digits: put the exact doubles back (what can be set)
        src, dst = rr_from.model, rr_to.model
        for key in list(src.getFloatingSpeciesIds()) + list(src.getGlobalParameterIds()):
            try:
                dst[key] = src[key]
            except RuntimeError:
                pass                               # e.g. a parameter an assignment rule defines
        ig_name = rr_from.getIntegrator().getName()
        rr_to.setIntegrator(ig_name)
        self.set_integrator_seed(ig_name, rr_to)

    def clone_sbml_simulators(self, from_obj, to_obj, sbml_names=None) -> None:
        """As copy_sbml_simulators, for cells and FocalPointPlasticity links alike."""
        _need("clone_sbml_simulators")
        from ..cells import CellG

        def solvers(obj, create=False):
            if isinstance(obj, CellG):
                return _cell_solvers(obj, create)
            if hasattr(obj, "dict") and hasattr(obj, "getObj0"):
                return _link_solvers(obj, create)
            raise TypeError(f"clone_sbml_simulators: {type(obj).__name__} is not a cell or a link")

        src = solvers(from_obj)
        solvers(to_obj)
        if not src:
            return
        for name in (sbml_names or list(src)):
            rr_from = src[name]
            if isinstance(to_obj, CellG):
                self._add_to_cell("clone_sbml_simulators", rr_from.path, rr_from.modelString, name, to_obj,
                                  rr_from.stepSize, None, None, rr_from.getCurrentSBML(), None)
            else:
                self._add_to_link("clone_sbml_simulators", to_obj, rr_from.path, rr_from.modelString, name,
                                  rr_from.stepSize, None, None, rr_from.getCurrentSBML(), None)
            self._copy_integrator(rr_from, solvers(to_obj)[name])

    # ------------------------------------------------------------------ CompuCell3D's legacy names
    def addSBMLToCell(self, _modelFile="", _modelName="", _cell=None, _stepSize=1.0, _initialConditions={},
                      _coreModelName="", _modelPathNormalized="", _options=None, _currentStateSBML=None):
        return self.add_sbml_to_cell(model_file=_modelFile, model_name=_modelName, cell=_cell, step_size=_stepSize,
                                     initial_conditions=_initialConditions, options=_options,
                                     current_state_sbml=_currentStateSBML)

    def addSBMLToCellTypes(self, _modelFile="", _modelName="", _types=[], _stepSize=1.0, _initialConditions={},
                           _options={}):
        return self.add_sbml_to_cell_types(model_file=_modelFile, model_name=_modelName, cell_types=_types,
                                           step_size=_stepSize, initial_conditions=_initialConditions,
                                           options=_options)

    def addSBMLToCellIds(self, _modelFile, _modelName="", _ids=[], _stepSize=1.0, _initialConditions={},
                         _options={}):
        return self.add_sbml_to_cell_ids(model_file=_modelFile, model_name=_modelName, cell_ids=_ids,
                                         step_size=_stepSize, initial_conditions=_initialConditions,
                                         options=_options)

    def addFreeFloatingSBML(self, _modelFile, _modelName, _stepSize=1.0, _initialConditions={}, _options={}):
        return self.add_free_floating_sbml(model_file=_modelFile, model_name=_modelName, step_size=_stepSize,
                                           initial_conditions=_initialConditions, options=_options)

    def deleteSBMLFromCellIds(self, _modelName, _ids=[]):
        return self.delete_sbml_from_cell_ids(model_name=_modelName, cell_ids=_ids)

    def deleteSBMLFromCellTypes(self, _modelName, _types=[]):
        return self.delete_sbml_from_cell_types(model_name=_modelName, cell_types=_types)

    def deleteSBMLFromCell(self, _modelName="", _cell=None):
        return self.delete_sbml_from_cell(model_name=_modelName, cell=_cell)

    def deleteFreeFloatingSBML(self, _modelName):
        return self.delete_free_floating_sbml(model_name=_modelName)

    def timestepCellSBML(self):
        return self.timestep_cell_sbml()

    def timestepFreeFloatingSBML(self):
        return self.timestep_free_floating_sbml()

    def timestepSBML(self):
        return self.timestep_sbml()

    def setStepSizeForCell(self, _modelName="", _cell=None, _stepSize=1.0):
        return self.set_step_size_for_cell(model_name=_modelName, cell=_cell, step_size=_stepSize)

    def setStepSizeForCellIds(self, _modelName="", _ids=[], _stepSize=1.0):
        return self.set_step_size_for_cell_ids(model_name=_modelName, cell_ids=_ids, step_size=_stepSize)

    def setStepSizeForCellTypes(self, _modelName="", _types=[], _stepSize=1.0):
        return self.set_step_size_for_cell_types(model_name=_modelName, cell_types=_types, step_size=_stepSize)

    def setStepSizeForFreeFloatingSBML(self, _modelName="", _stepSize=1.0):
        return self.set_step_size_for_free_floating_sbml(model_name=_modelName, step_size=_stepSize)

    def getSBMLSimulator(self, _modelName, _cell=None):
        return self.get_sbml_simulator(model_name=_modelName, cell=_cell)

    def getSBMLState(self, _modelName, _cell=None):
        return self.get_sbml_state(model_name=_modelName, cell=_cell)

    def getSBMLStateAsPythonDict(self, _modelName, _cell=None):
        return self.get_sbml_state_as_python_dict(model_name=_modelName, cell=_cell)

    def setSBMLState(self, _modelName, _cell=None, _state={}):
        return self.set_sbml_state(model_name=_modelName, cell=_cell, state=_state)

    def getSBMLValue(self, _modelName, _valueName="", _cell=None):
        return self.get_sbml_value(model_name=_modelName, value_name=_valueName, cell=_cell)

    def setSBMLValue(self, _modelName, _valueName="", _value=0.0, _cell=None):
        return self.set_sbml_value(model_name=_modelName, value_name=_valueName, value=_value, cell=_cell)

    def copySBMLs(self, _fromCell, _toCell, _sbmlNames=[], _options=None):
        return self.copy_sbml_simulators(from_cell=_fromCell, to_cell=_toCell, sbml_names=_sbmlNames,
                                         options=_options)

    def normalizePath(self, _path):
        return self.normalize_path(path=_path)

    def getSBMLGlobalOptions(self):
        return self.get_sbml_global_options()

    def setSBMLGlobalOptions(self, _options):
        return self.set_sbml_global_options(_options)


def _user_facing(fn):
    """Re-raise this layer's errors with the traceback cut at the public method, so what the user
    sees below their own line is one frame of cpm's (the message itself names their file:line)."""
    import functools

    @functools.wraps(fn)
    def method(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (SBMLError, SBMLModelNotFound, SBMLExtraMissing) as e:
            raise e.with_traceback(None) from None
    return method


for _name, _fn in list(vars(SBMLSolverHelper).items()):
    if not _name.startswith("_") and callable(_fn) and not isinstance(_fn, (classmethod, staticmethod)):
        setattr(SBMLSolverHelper, _name, _user_facing(_fn))
del _name, _fn


def _model_name(model_name, model_file, method):
    name = model_name or (os.path.splitext(os.path.basename(model_file))[0] if model_file else "")
    if not name:
        raise SBMLError(at_site(f"{method}: model_name is needed (it is the name the model is read by: "
                                f"cell.sbml.<model_name>)")) from None
    if not isinstance(name, str):
        raise SBMLError(at_site(f"{method}: model_name must be a string, got {name!r}")) from None
    return name


def _first_lines(e, n=4) -> str:
    lines = [ln.strip() for ln in str(e).strip().splitlines() if ln.strip()]
    text = " / ".join(lines[:n])
    return text + (" ..." if len(lines) > n else "")
