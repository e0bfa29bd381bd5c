"""One facade per engine term (steppables/facades/): the steppable handle, CompuCell.get<Name>Plugin()
and steppables.facades.of(term) are one object, whichever asks first; the facade cache does not
keep a finished simulation alive, and a facade outliving its simulation says so."""
import gc
import weakref

import pytest

from steppables import facades
from steppables.facades import of, plugin_of
from tests.energy.test_molecule_contact_api import _sim
from tests.energy.test_molecule_contact_delta import adhesion


def test_engine_side_and_steppable_handles_are_one_object():
    from steppables import SteppableBasePy, run_steppables
    from steppables.compat import aliases
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    api = of(sim.terms[0])
    assert of(sim.terms[0]) is api and plugin_of(sim, "AdhesionFlex") is api
    assert plugin_of(sim, "Volume") is None                   # no such term in this model
    seen = {}

    class Probe(SteppableBasePy):
        def start(self):
            from cc3d.cpp import CompuCell
            seen["same"] = self.adhesionFlexPlugin is api and CompuCell.getAdhesionFlexPlugin() is api

    with aliases():
        run_steppables(sim, [Probe(frequency=1)], steps=1)
    assert seen["same"]


def test_the_cache_frees_a_finished_run_and_a_dead_facade_raises():
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    api = of(sim.terms[0])
    api.set_cell_resolver(lambda cid: cid)
    term = weakref.ref(sim.terms[0])
    n = len(facades._FACADES)
    del sim
    gc.collect()
    # the cache held the term only weakly (it is gone) and dropped its entry; other tests' dead
    # terms in this process may be collected by the same gc.collect(), so at least one entry went
    assert term() is None and len(facades._FACADES) <= n - 1
    with pytest.raises(ReferenceError, match="no longer exists"):
        api.getAdhesionMoleculeNameVec()
