"""Multi-MCS kernel calls (``Simulation.sweeps``, used by the run loop between steppable calls)
give exactly the chain of one ``sweep()`` per MCS: same lattice, statistics, random state and
FPP link table (including the MCS each link records); the run loop calls every steppable that
acts at the MCS it is due."""
from __future__ import annotations

import numpy as np
import pytest

from cpm.energy import focal_point_plasticity as F
from cpm.run import Runner
from cpm.simulation import Simulation
from tests.energy.test_fpp_support import fpp_model, fpp_plugin, term_of
from tests.helpers import contact, fill_random_cells, volume

NOFLUX = ("NoFlux",) * 3


def _sim(sampler):
    model = fpp_model((24, 22, 1), NOFLUX, fpp_plugin(n=3, ea=-40.0, maxd=10.0),
                      extra=[volume(target=16.0, lam=2.0), contact()], temperature=5.0)
    sim = Simulation(model, sampler=sampler, seed=9)
    fill_random_cells(sim, n_cells=12, seed=3, block=4)
    sim.rebuild_boundary()
    return sim


def _state(sim):
    t = term_of(sim)
    live = t.li[:, F.L_ALIVE] != 0
    return (sim.lattice.field.copy(), sim.rng_state.copy(), sim.cells.ci.copy(), sim.cells.cf.copy(),
            t.li[live].copy(), t.lf[live].copy(), sim.stats.accepted, sim.stats.evaluated)


@pytest.mark.parametrize("sampler", ["boundary", "exact"])
def test_one_call_for_many_mcs_equals_one_call_per_mcs(sampler):
    a, b = _sim(sampler), _sim(sampler)
    for m in range(1, 41):
        a.mcs = m
        a.sweep()
    b.mcs = 1
    for n in (7, 13, 20):
        b.sweeps(n)
        b.mcs += 1
    b.mcs -= 1
    assert a.mcs == b.mcs == 40
    sa, sb = _state(a), _state(b)
    for x, y in zip(sa, sb):
        assert np.array_equal(x, y)
    mcs_of_links = sa[4][:, F.L_MCS]
    assert len(mcs_of_links) and len(set(mcs_of_links.tolist())) > 1     # links made at several MCS


class _Every:
    def __init__(self, f, log, name):
        self.frequency, self.runBeforeMCS, self.log, self.name = f, 0, log, name

    def start(self):
        pass

    def step(self, mcs):
        self.log.append((self.name, mcs, int(self.sim.mcs)))

    def finish(self):
        pass


def test_run_loop_calls_every_due_step_and_matches_a_per_mcs_run():
    log = []
    sims = [_sim("boundary"), _sim("boundary")]
    stps = [_Every(7, log, "seven"), _Every(5, log, "five")]
    for s in stps:
        s.sim = sims[0]
    Runner(sims[0], stps, steps=60).run()
    assert [e[:2] for e in log if e[0] == "seven"] == [("seven", m) for m in range(0, 60, 7)]
    assert [e[:2] for e in log if e[0] == "five"] == [("five", m) for m in range(0, 60, 5)]
    assert all(m == simm for _, m, simm in log)                 # sim.mcs is the step's MCS
    Runner.MAX_BATCH, saved = 1, Runner.MAX_BATCH                # one MCS per kernel call
    try:
        Runner(sims[1], [], steps=60).run()
    finally:
        Runner.MAX_BATCH = saved
    for x, y in zip(_state(sims[0]), _state(sims[1])):
        assert np.array_equal(x, y)


def test_snapshots_and_progress_land_on_their_mcs_with_batching():
    sim = _sim("boundary")
    snaps, prog = [], []
    r = Runner(sim, [], steps=57, snapshot_every=10, snapshot=snaps.append,
               progress=lambda m, n, t: prog.append(m))
    r.run()
    assert snaps == [10, 20, 30, 40, 50]
    assert prog[-1] == 57 and all(b > a for a, b in zip(prog, prog[1:]))
    assert r.result.sweeps == 56                     # 4.8 semantics: no sweep at MCS 0
