"""The SBML accessors CompuCell3D puts on cells, links and steppables.

* ``cell.sbml.<model>`` -> the model state (dict-like: ``cell.sbml.dp['S1'] = 2.0``),
  ``cell.sbml._rr_<model>`` -> the simulator (:class:`~steppables.sbml.rrpy.RoadRunnerPy`);
* ``link.sbml.<model>`` -> the link's simulator (CompuCell3D returns the RoadRunner there);
* ``self.sbml.<model>`` -> a free-floating model's state, ``self.sbml._rr_<model>`` its simulator.

The simulators themselves live where CompuCell3D keeps them: ``cell.dict['SBMLSolver']``,
``link.dict['__sbml__']`` and ``persistent_globals.free_floating_sbml_simulators``.
"""
from __future__ import annotations

from .errors import SBMLModelNotFound, at_site, suggest

CELL_KEY = "SBMLSolver"          # cell.dict[CELL_KEY][model name] -> RoadRunnerPy
LINK_KEY = "__sbml__"            # link.dict[LINK_KEY][model name] -> RoadRunnerPy (FocalPointPlasticityLinkBase.__sbml__)


def _split(item):
    return (item[4:], True) if item.startswith("_rr_") else (item, False)


class SBMLFetcher:
    """``cell.sbml``: the cell's models by name (assigning ``cell.sbml`` raises, as in CompuCell3D)."""

    __slots__ = ("cell_id", "_dict")

    def __init__(self, cell_id, cell_dict):
        object.__setattr__(self, "cell_id", cell_id)
        object.__setattr__(self, "_dict", cell_dict)

    def __getattr__(self, item):
        if item.startswith("__"):
            raise AttributeError(item)
        name, rr_flag = _split(item)
        solvers = self._dict.get(CELL_KEY)
        if not solvers:
            raise SBMLModelNotFound(at_site(f"Cell id={self.cell_id} has no SBML solvers (cell.sbml.{item}); "
                                            f"add one with self.add_sbml_to_cell / add_antimony_to_cell"))
        rr = solvers.get(name)
        if rr is None:
            raise SBMLModelNotFound(at_site(f"Could not find SBML solver with id={name} in cell id={self.cell_id}"
                                            f"{suggest(name, solvers)}; its models: {', '.join(solvers)}"))
        return rr if rr_flag else rr.state

    def __setattr__(self, name, value):
        raise AttributeError(f"cell.sbml.{name} = ... is illegal: SBML models are added with "
                             f"self.add_sbml_to_cell / add_antimony_to_cell")

    def __dir__(self):
        return list(self._dict.get(CELL_KEY) or ())

    def __repr__(self):
        return f"<SBMLFetcher cell id={self.cell_id} models={list(self._dict.get(CELL_KEY) or ())}>"


def cell_fetcher(cell) -> SBMLFetcher:
    return SBMLFetcher(cell.id, cell.dict)


class LinkSBMLFetcher:
    """``link.sbml``: the link's simulators by name."""

    __slots__ = ("_dict",)

    def __init__(self, link_dict):
        object.__setattr__(self, "_dict", link_dict)

    def __getattr__(self, item):
        if item.startswith("__"):
            raise AttributeError(item)
        solvers = self._dict.get(LINK_KEY)
        if not solvers:
            raise SBMLModelNotFound(at_site(f"Link has no SBML solvers (link.sbml.{item}); add one with "
                                            f"self.add_sbml_to_link / add_antimony_to_link"))
        name, _ = _split(item)
        rr = solvers.get(name)
        if rr is None:
            raise SBMLModelNotFound(at_site(f"Could not find SBML model with name {name}{suggest(name, solvers)}; "
                                            f"the link's models: {', '.join(solvers)}"))
        return rr

    def __setattr__(self, name, value):
        raise AttributeError("link.sbml is illegal to assign: SBML models are added with self.add_sbml_to_link")

    def __repr__(self):
        return f"<LinkSBMLFetcher models={list(self._dict.get(LINK_KEY) or ())}>"


class GlobalSBMLFetcher:
    """``self.sbml``: the free-floating models by name."""

    def __getattr__(self, item):
        if item.startswith("__"):
            raise AttributeError(item)
        from .helper import free_floating
        name, rr_flag = _split(item)
        sims = free_floating()
        rr = sims.get(name)
        if rr is None:
            raise SBMLModelNotFound(at_site(f'Could not find "free floating" SBML solver with id={name}'
                                            f"{suggest(name, sims)}"
                                            + (f"; the free-floating models: {', '.join(sims)}" if sims else
                                               " (there are none: add one with self.add_free_floating_sbml)")))
        return rr if rr_flag else rr.state

    def __repr__(self):
        from .helper import free_floating
        return f"<GlobalSBMLFetcher models={list(free_floating())}>"
