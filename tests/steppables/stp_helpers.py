"""Shared helpers for the steppable tests: small scenes and a call recorder."""
from __future__ import annotations

import numpy as np

from cpm.simulation import Simulation
from steppables import RunBeforeMCSSteppableBasePy, SteppableBasePy
from tests.helpers import contact, fill_random_cells, make_model, surface, volume


def tracked_plugins():
    """Per-cell Volume, Surface, Contact with the CenterOfMass and MomentOfInertia trackers: the
    second of the two kernels these tests share (the first: small_sim's Volume + Contact)."""
    return dict(plugins=[volume(mode="by_cell"), surface(target=20, lam=0.5), contact()],
                implicit=("CenterOfMass", "MomentOfInertia"))


def small_sim(dims=(24, 24, 1), sampler="boundary", seed=1, n_cells=8, plugins=None, version=None, **kw):
    m = make_model(dims=dims, plugins=plugins if plugins is not None else [volume(), contact()], **kw)
    sim = Simulation(m, sampler=sampler, seed=seed, cc3d_version=version)
    fill_random_cells(sim, n_cells, seed=seed)
    return sim


def record_sweeps(sim, log):
    orig = sim.sweep

    def sweep():
        log.append(("sweep", sim.mcs))
        return orig()
    sim.sweep = sweep


class Recorder(SteppableBasePy):
    def __init__(self, name, log, frequency=1):
        SteppableBasePy.__init__(self, frequency=frequency)
        self.name, self.log = name, log

    def start(self):
        self.log.append(("start", self.name))

    def step(self, mcs):
        assert self.mcs == mcs
        self.log.append(("step", self.name, mcs))

    def finish(self):
        self.log.append(("finish", self.name))

    def on_stop(self):
        self.log.append(("on_stop", self.name))


class BeforeRecorder(RunBeforeMCSSteppableBasePy):
    def __init__(self, name, log, frequency=1):
        RunBeforeMCSSteppableBasePy.__init__(self, frequency=frequency)
        self.name, self.log = name, log

    start = Recorder.start
    finish = Recorder.finish
    on_stop = Recorder.on_stop

    def step(self, mcs):
        self.log.append(("step", self.name, mcs))
