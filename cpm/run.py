"""The CompuCell3D run schedule (cc3d-semantics §3.2) around a ``Simulation``.

    start() of every steppable, in registration order
    for mcs in 0 .. Steps-1:
        break if a stop was requested (→ on_stop() instead of finish())
        run-before-MCS steppables due at mcs
        sweep, unless mcs == 0 under 4.7+ semantics (no copies at MCS 0)
        due steppables' step(mcs), in registration order
        steering: XML changes made through get_xml_element are applied
    finish() of every steppable (skipped after stop_simulation())

``<TestRun/>`` replaces the first sweep by a replay of the recorded trace;
``<TestOutputGenerate/>`` records every energy-evaluated attempt of the run.
Steppables are any objects with ``start/step/finish/on_stop``, ``frequency`` and
``runBeforeMCS`` (the ``steppables`` package provides CompuCell3D's base classes).
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Optional

from cpm.simulation import Simulation


class TraceMismatch(RuntimeError):
    pass


@dataclass
class RunResult:
    mcs: int = 0                       # MCS completed (steppable steps included)
    sweeps: int = 0
    stopped: bool = False
    seconds: float = 0.0               # wall time of the MCS loop, compilation excluded
    replay: object = None              # ReplayResult for TestRun scenes
    trace_path: Optional[str] = None


class Runner:
    def __init__(self, sim: Simulation, steppables=(), steps: Optional[int] = None,
                 progress: Optional[Callable[[int, int, float], None]] = None,
                 snapshot_every: int = 0, snapshot: Optional[Callable[[int], None]] = None):
        self.sim = sim
        self.steppables = list(steppables)
        self.steps = sim.model.potts.steps if steps is None else int(steps)
        self.progress = progress
        self.snapshot_every = snapshot_every
        self.snapshot = snapshot
        self.stop_requested = False
        self.steer_callbacks: list[Callable[[], None]] = []
        self.result = RunResult()

    # called by steppables
    def stop_simulation(self):
        self.stop_requested = True

    def set_max_mcs(self, n: int):
        self.steps = int(n)

    def _due(self, s, mcs):
        f = max(int(getattr(s, "frequency", 1) or 1), 1)
        return mcs % f == 0

    def run(self) -> RunResult:
        sim = self.sim
        potts = sim.model.potts
        res = self.result
        if potts.test_output_generate and sim.output_dir:
            os.makedirs(sim.output_dir, exist_ok=True)
            res.trace_path = os.path.join(sim.output_dir, "potts_data_output.csv")
            sim.start_trace(res.trace_path)
        replay_pending = bool(potts.test_run)
        before = [s for s in self.steppables if getattr(s, "runBeforeMCS", 0)]
        after = [s for s in self.steppables if not getattr(s, "runBeforeMCS", 0)]
        try:
            for s in self.steppables:
                s.start()
            t_loop = time.perf_counter()
            mcs = 0
            while mcs < self.steps:
                if self.stop_requested:
                    break
                sim.mcs = mcs
                for s in before:
                    if self._due(s, mcs):
                        s.mcs = mcs
                        s.step(mcs)
                if mcs != 0 or sim.semantics.sweep_at_mcs0:
                    if replay_pending:
                        res.replay = self._replay()
                        replay_pending = False
                    else:
                        sim.sweep()
                    res.sweeps += 1
                for s in after:
                    if self._due(s, mcs):
                        s.mcs = mcs
                        s.step(mcs)
                for cb in self.steer_callbacks:
                    cb()
                mcs += 1
                res.mcs = mcs
                if self.snapshot and self.snapshot_every and mcs % self.snapshot_every == 0:
                    self.snapshot(mcs)
                if self.progress:
                    self.progress(mcs, self.steps, time.perf_counter() - t_loop)
            res.seconds = time.perf_counter() - t_loop
            res.stopped = self.stop_requested
            if res.stopped:
                for s in self.steppables:
                    if hasattr(s, "on_stop"):
                        s.on_stop()
            else:
                for s in self.steppables:
                    s.finish()
        finally:
            sim.stop_trace()
        return res

    def _replay(self):
        from cpm.io.trace import read_trace, replay
        sim = self.sim
        path = sim.model.potts_trace_path if hasattr(sim.model, "potts_trace_path") else None
        if path is None:
            base = os.path.dirname(sim.model.project.path) if sim.model.project else \
                os.path.dirname(sim.model.source_file or ".")
            path = os.path.join(base, "potts_data_output.csv")
        if not os.path.exists(path):
            raise TraceMismatch(f"<TestRun/>: no recorded trace at {path}")
        t0 = time.perf_counter()
        r = replay(sim, read_trace(path), energy_tol=getattr(sim, "trace_tolerances", None))
        sim.sweep_seconds += time.perf_counter() - t0
        sim.stats.evaluated += r.checked
        return r
