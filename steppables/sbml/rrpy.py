"""CompuCell3D's ``RoadRunnerPy``: a libRoadRunner ``RoadRunner`` with a step size and its own clock.

Imported only when libRoadRunner is installed (the ``sbml`` extra).  Everything numerical is
libRoadRunner's; this class only keeps CompuCell3D's bookkeeping (``path``, ``absPath``,
``modelString``, ``stepSize``, ``timeStart``, ``timeEnd``) and its ``timestep()``:

    timeEnd = timeStart + n * stepSize;  simulate(timeStart, timeEnd, steps=n);  timeStart = timeEnd

For n = 1 with the CVODE integrator (``variable_step_size`` off, as simulate() with a step
count forces) the same integration is asked of ``oneStep(timeStart, timeEnd - timeStart)``,
which restarts CVODE at timeStart and integrates to timeEnd exactly as simulate() does (bit for
bit: tests/steppables/test_sbml_solver.py) without simulate()'s Python-side option handling and
result matrix (about 6 µs instead of 33 µs for a two-species model).  Other integrators
(Gillespie, RK4, ...) always go through simulate().
"""
from __future__ import annotations

import roadrunner
from roadrunner import _roadrunner

from .errors import SBMLError, SBMLNameError, at_site, suggest

_RoadRunner = roadrunner.RoadRunner
_ONE_STEP = _roadrunner.RoadRunner_oneStep          # the C++ call behind RoadRunner.oneStep


class RoadRunnerPy(_RoadRunner):
    """One SBML simulator (per cell, per link or free-floating)."""

    def __init__(self, _path="", _modelString="", sbml=None):
        if sbml is None:
            _RoadRunner.__init__(self)
        else:
            _RoadRunner.__init__(self, sbml)
        d = self.__dict__        # plain writes: RoadRunner.__setattr__ is a Python function
        d["path"] = _path            # the model file as the user gave it (CompuCell3D keeps it for restarts)
        d["absPath"] = ""
        d["modelString"] = ""
        d["stepSize"] = 1.0
        d["_clock"] = [0.0, 1.0]     # [timeStart, timeEnd] in model time units
        d["cpm_label"] = "SBML model"
        d["_state"] = None
        self._refresh()

    # ------------------------------------------------------------------ CompuCell3D's attributes
    timeStart = property(lambda self: self._clock[0], lambda self, v: self._clock.__setitem__(0, float(v)))
    timeEnd = property(lambda self: self._clock[1], lambda self, v: self._clock.__setitem__(1, float(v)))

    def setStepSize(self, _stepSize):
        self.__dict__["stepSize"] = _stepSize

    def timestep(self, _numSteps=1, _stepSize=-1.0):
        """Advance by ``_numSteps`` steps of ``stepSize`` (or of ``_stepSize`` when it is positive)."""
        clock = self._clock
        start = clock[0]
        end = start + _numSteps * (_stepSize if _stepSize > 0.0 else self.stepSize)
        if _numSteps == 1 and self._one_step:
            _ONE_STEP(self, start, end - start, True)
        else:
            self.simulate(start, end, steps=_numSteps)
        clock[0] = clock[1] = end

    def loadSBML(self, _externalPath="", _modelString=""):
        """CompuCell3D's loader: a model string, else ``_externalPath`` (a file, or a folder that
        ``self.path`` is relative to), else ``self.path``.  Paths are checked by the caller
        (steppables.sbml.helper) so a missing file is reported at the user's line."""
        import os
        if _modelString:
            self.__dict__["modelString"] = _modelString
            self.load(_modelString)
            return
        if not _externalPath:
            target = self.path
        elif os.path.isdir(_externalPath):
            target = os.path.join(_externalPath, self.path)
        else:
            target = _externalPath
        if not os.path.isfile(target):
            raise SBMLError(at_site(f"SBML file {target!r} not found"))
        self.__dict__["absPath"] = os.path.abspath(target)
        self.load(self.absPath)

    # ------------------------------------------------------------------ libRoadRunner calls kept in sync
    def load(self, *args, **kwargs):
        _RoadRunner.load(self, *args, **kwargs)
        self.__dict__["_state"] = None
        self._refresh()

    def setIntegrator(self, *args, **kwargs):
        _RoadRunner.setIntegrator(self, *args, **kwargs)
        self._refresh()

    def setIntegratorSetting(self, *args, **kwargs):
        _RoadRunner.setIntegratorSetting(self, *args, **kwargs)
        self._refresh()

    def _refresh(self):
        """Whether timestep() may use oneStep: CVODE with variable_step_size off (see the module
        docstring).  Read here, not at every step (reading an integrator setting costs about as
        much as a small model's step); a setting written on the integrator object itself
        (``rr.getIntegrator().variable_step_size = True``) is seen after the next setIntegrator()."""
        ig = self.getIntegrator() if self.isModelLoaded() else None
        self.__dict__["_one_step"] = bool(ig is not None and ig.getName() == "cvode"
                                          and not ig.getValue("variable_step_size"))

    # ------------------------------------------------------------------ values, with clear errors
    def __getitem__(self, key):
        try:
            return _RoadRunner.__getitem__(self, key)
        except RuntimeError as e:
            raise name_error(self, key, e) from None

    def __setitem__(self, key, value):
        try:
            _RoadRunner.__setitem__(self, key, value)
        except RuntimeError as e:
            raise name_error(self, key, e) from None

    @property
    def state(self) -> "SBMLState":
        """``rr.model`` behind a view whose unknown names raise SBMLNameError at the user's line."""
        s = self._state
        if s is None:
            s = SBMLState(self)
            self.__dict__["_state"] = s
        return s

    def __repr__(self):
        return f"<RoadRunnerPy {self.cpm_label} step {self.stepSize} t {self._clock[0]}>"

    def __reduce__(self):
        raise TypeError("a RoadRunnerPy cannot be pickled in cpm (restart snapshots are not supported)")


class SBMLState:
    """The dict-like model state CompuCell3D hands out (``cell.sbml.dp``, ``self.sbml.m``,
    ``get_sbml_state``): libRoadRunner's ExecutableModel, indexed by species / parameter /
    compartment id; every other attribute is the model's own."""

    __slots__ = ("_model", "_rr")

    def __init__(self, rr: RoadRunnerPy):
        self._rr = rr
        self._model = rr.model

    def __getitem__(self, key):
        try:
            return self._model[key]
        except RuntimeError as e:
            raise name_error(self._rr, key, e) from None

    def __setitem__(self, key, value):
        try:
            self._model[key] = value
        except RuntimeError as e:
            raise name_error(self._rr, key, e) from None

    def __contains__(self, key):
        return key in self._model.keys()

    def __iter__(self):
        return iter(self._model.keys())

    def __len__(self):
        return len(self._model.keys())

    def __getattr__(self, name):
        return getattr(self._model, name)

    def __repr__(self):
        m = self._model
        return "{" + ", ".join(f"{k!r}: {m[k]!r}" for k in list(m.getFloatingSpeciesIds())
                               + list(m.getBoundarySpeciesIds()) + list(m.getGlobalParameterIds())) + "}"


def name_error(rr: RoadRunnerPy, key, exc: Exception) -> Exception:
    """The error for ``model[key]`` that libRoadRunner refused with ``exc``."""
    m = rr.model
    if isinstance(key, str) and key in m.keys():          # the name exists: e.g. a reaction rate written
        return SBMLError(at_site(f"{rr.cpm_label}: {key!r}: {exc}"))
    groups = [("floating species", m.getFloatingSpeciesIds()), ("boundary species", m.getBoundarySpeciesIds()),
              ("parameters", m.getGlobalParameterIds()), ("compartments", m.getCompartmentIds())]
    known = [n for _, ids in groups for n in ids]
    listing = "; ".join(f"{g}: {', '.join(ids)}" for g, ids in groups if len(ids))
    return SBMLNameError(at_site(f"{rr.cpm_label} has no species or parameter {key!r}{suggest(key, known)}; "
                                 f"it has {listing or 'no named values'}"))
