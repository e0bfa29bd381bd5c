"""CompuCell3D's Python steppable API over the cpm engine.

* :class:`SteppableBasePy`, :class:`RunBeforeMCSSteppableBasePy` (``steppables.base``);
  cells are live views of the engine's cell table (``steppables.cells``), the cell field
  writes through the engine's single write path (``steppables.field``).
* CompuCell3D compatibility: ``cc3d.CompuCellSetup``, ``cc3d.core.PySteppables``,
  ``cc3d.core.XMLUtils``, ``cc3d.cpp.CompuCell``, ``CC3DCaller`` ... are installed in
  ``sys.modules`` only while a project runs (:func:`steppables.compat.aliases`), so a
  CompuCell3D project runs unchanged with ``cpm run project.cc3d`` and a batch driver
  with ``cpm exec driver.py``.
* :func:`run_steppables`: run a ``Simulation`` with steppable objects from Python.
"""
from .base import (CellTypeFetcher, MitosisSteppableBase, RunBeforeMCSSteppableBasePy, SecretionBasePy,
                   SteppableBasePy, SteppablePy)
from .cells import CellG, NotSupportedYet
from .compat import aliases
from .field import Dim3D, Point3D

__all__ = ["SteppableBasePy", "RunBeforeMCSSteppableBasePy", "SecretionBasePy", "SteppablePy",
           "MitosisSteppableBase", "CellTypeFetcher", "CellG", "Dim3D", "Point3D", "NotSupportedYet", "aliases",
           "run_steppables", "CC3DCaller"]


def run_steppables(sim, steppables, steps=None, out=None, return_globals=False):
    """Run an engine ``Simulation`` with SteppableBasePy objects (library use, tests).

    Returns the ``cpm.run.RunResult`` (and the persistent globals when ``return_globals``).
    """
    from . import compucellsetup as setup
    from .session import Session
    from cpm.run import Runner
    setup.resetGlobals()
    pg = setup.persistent_globals
    for s in steppables:
        setup.register_steppable(steppable=s)
    session = Session(sim)
    pg.session = session
    pg.xml_id_locator = session.xml_id_locator
    pg.simulator = session.simulator
    pg.run_called = True
    ordered = pg.steppable_registry.ordered()
    for s in ordered:
        if hasattr(s, "core_init"):
            s.core_init()
    runner = Runner(sim, ordered, steps=steps)
    session.runner = runner
    runner.steer_callbacks.append(session.steering)
    from cpm import runs
    pg.result = runs.run(sim, out=out, runner=runner)
    return (pg.result, pg) if return_globals else pg.result


def __getattr__(name):
    if name == "CC3DCaller":
        from .caller import CC3DCaller
        return CC3DCaller
    raise AttributeError(name)
