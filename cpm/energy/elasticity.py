"""Elasticity (CompuCell3D ``plugins/Elasticity``, also ``ElasticityEnergy``) and its
ElasticityTracker: springs between the centres of mass of neighbouring cells,
E = Σ_links λ (L − L0)² over the tracker's neighbour pairs.

The pair lists, their initial scan and the ΔE loop are shared with Plasticity:
cpm/energy/pair_links.py (CompuCell3D's arithmetic and quirks are described there).

Parameters (CompuCell3D's ``update``): with ``<Local/>`` each list entry's own λ, L0 and
maxLength (set from Python: ``ElasticityTrackerData``, ``addNewElasticLink``), otherwise
``<LambdaElasticity>`` (double), ``<TargetLengthElasticity>`` and ``<MaxElasticityLength>``
(float32; default 1e11) for every pair.  The tracker's ``<IncludeType>`` names the types whose
touching cells the initial scan links; ``<ManualInitialization/>`` skips the scan.

One term owns the lists: the Elasticity term when Elasticity is declared (ElasticityTracker
then has no term of its own), else an ElasticityTracker term without energy (``in_sum`` False:
no ΔE, no CSV column), so Python can still read and edit the lists.  CompuCell3D's Python
objects over them: steppables/facades/elasticity.py.

No generic-kernel slot: models with Elasticity run on their specialised kernel only.
"""
from __future__ import annotations

from cpm.energy.pair_links import PairLinks, links_delta, track
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot

NAME = "Elasticity"
TRACKER = "ElasticityTracker"


@hot
def delta(idx, x, y, z, new, old, S, P):
    return links_delta(idx, x, y, z, new, old, S, P)


@hot
def after(idx, x, y, z, new, old, S, P):
    track(idx, x, y, z, new, old, S, P)


class _LinksTerm(Term):
    """The term owning the lists (Elasticity, or the ElasticityTracker alone)."""
    hooks = frozenset({"before_sweep", "resize"})
    energy = True

    def __init__(self, sim, tracker_params, params):
        if getattr(sim, "hexagonal", False):
            raise NotImplementedError("Elasticity / ElasticityTracker on the hexagonal lattice is not implemented yet")
        self.sim = sim
        inc = tracker_params.include_types if tracker_params is not None else ()
        manual = bool(tracker_params.manual) if tracker_params is not None else False
        self.links = PairLinks(sim, inc, manual=manual, local=bool(params.local), local_max=True,
                               lambda_=params.lambda_, target=params.target, max_length=params.max_length)
        self.links.on_repack = self._push
        self.params = params
        self._tk = None

    def _push(self):
        if self._tk is not None:
            self._tk.params = self.links.P
            self.sim.refresh_params()

    def kernel(self, sim) -> TermKernel:
        self._tk = TermKernel(NAME if self.energy else TRACKER, __name__, "delta", self.links.P, after="after",
                              trackers=frozenset({"com"}), total=self.total if self.energy else None, owner=self,
                              in_sum=self.energy)
        return self._tk

    def resize(self, sim):
        return self.links.resize(sim)

    def before_sweep(self, sim):
        self.links.before_sweep(sim)

    def total(self, sim) -> float:
        return self.links.total(sim)


class ElasticityTerm(_LinksTerm):
    name = NAME
    hooks = frozenset({"before_sweep", "resize"})


class ElasticityTrackerTerm(_LinksTerm):
    """The lists without the energy (ElasticityTracker declared without Elasticity)."""
    name = TRACKER
    hooks = frozenset({"before_sweep", "resize"})
    energy = False


def _tracker_params(sim):
    p = sim.model.plugin(TRACKER)
    return None if p is None else p.params


def make_term(p, sim):
    from cpm.model.plugins.elasticity import ElasticityParams
    if p.name == NAME:
        return ElasticityTerm(sim, _tracker_params(sim), p.params)
    if sim.model.plugin(NAME) is not None:
        return None                      # the Elasticity term keeps the lists
    return ElasticityTrackerTerm(sim, p.params, ElasticityParams())


GENERIC_SLOTS = ()      # specialised kernel only (no generic-kernel slot: docs/engine-internals.md)
