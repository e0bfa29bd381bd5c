"""SBML, Antimony and CellML models per cell, per link and free-floating, through libRoadRunner
(CompuCell3D's ``SBMLSolverHelper`` API; the optional extra ``pip install -e ".[sbml]"``).

* :mod:`.helper` -- ``SBMLSolverHelper``, mixed into ``SteppableBasePy``: the ``add_*``,
  ``timestep_*``, ``get/set_sbml_*``, ``copy_sbml_simulators``, ``delete_*`` methods;
* :mod:`.rrpy` -- ``RoadRunnerPy`` (imported only when libRoadRunner is installed);
* :mod:`.fetchers` -- ``cell.sbml``, ``link.sbml``, ``self.sbml``;
* :mod:`.errors` -- messages naming the user's file:line.
"""
from .errors import SBMLError, SBMLExtraMissing, SBMLModelNotFound, SBMLNameError
from .fetchers import GlobalSBMLFetcher, LinkSBMLFetcher, SBMLFetcher, cell_fetcher
from .helper import SBMLSolverHelper, sbml_available

__all__ = ["SBMLError", "SBMLExtraMissing", "SBMLModelNotFound", "SBMLNameError", "GlobalSBMLFetcher",
           "LinkSBMLFetcher", "SBMLFetcher", "SBMLSolverHelper", "cell_fetcher", "sbml_available"]
