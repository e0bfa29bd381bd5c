"""The CompuCell3D run schedule (cc3d-semantics §3.2) around a ``Simulation``.

    start() of every steppable: the run-before-MCS ones first, then the others, each
        group in registration order (CompuCell3D's SteppableRegistry), each followed by
        its add_steering_panel() if it has one
    for mcs in 0 .. Steps-1 (Steps re-read every MCS: set_max_mcs and steering change it):
        break if a stop was requested (→ on_stop() instead of finish())
        run-before-MCS steppables due at mcs (not mcs % frequency)
        sweep, unless mcs == 0 under 4.7+ semantics (no copies at MCS 0), then the C++
            steppables due (PDE solvers; ``Simulation.sweep`` runs them, as Simulator::step)
        due steppables' step(mcs), in registration order (steppable.mcs set first)
        steering: XML changes made through get_xml_element are applied
    finish() of every steppable, same order as start (on_stop() instead when the loop broke
        on a stop; one asked for during the last MCS is never seen, so finish() runs)

MCS in which nothing Python-side happens (no steppable step due — a step that is the base
class's no-op does not count —, no snapshot, trace or replay) run as one kernel call
(``Simulation.sweeps``, at most ``MAX_BATCH`` MCS): the same chain, without the per-MCS
Python and dispatch cost.

``frequency`` is used as CompuCell3D uses it (``not mcs % frequency``): any non-zero
number; 0 or a non-number is rejected when the run starts.  While a steppable method
runs, ``Runner.current`` is ``(steppable, method name, mcs)``, so an exception can be
reported with where it happened.

``<TestRun/>`` replaces the first sweep by a replay of the recorded trace;
``<TestOutputGenerate/>`` records every energy-evaluated attempt of the run.
Steppables are any objects with ``start/step/finish/on_stop``, ``frequency`` and
``runBeforeMCS`` (the ``steppables`` package provides CompuCell3D's base classes).
"""
from __future__ import annotations

import os
import signal
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, Optional

from cpm import interrupts
from cpm.simulation import Simulation


@dataclass
class RunResult:
    mcs: int = 0                       # MCS completed (steppable steps included)
    sweeps: int = 0
    stopped: bool = False
    seconds: float = 0.0               # wall time of the MCS loop, compilation excluded
    replay: object = None              # ReplayResult for TestRun scenes
    replay_skipped: Optional[str] = None   # TestRun scene whose run had no sweep to replay: why
    trace_path: Optional[str] = None
    interrupted: Optional[str] = None  # signal name ("SIGINT", "SIGTERM") when a signal stopped the run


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
        self.sweep_at_mcs0 = sim.semantics.sweep_at_mcs0   # CompuCell3D's execute_step_at_mcs_0
        self.current = None                                # (steppable, method, mcs) while one runs

    # called by steppables
    def stop_simulation(self):
        self.stop_requested = True

    def set_max_mcs(self, n: int):
        self.steps = int(n)

    @staticmethod
    def _check_frequency(s):
        f = getattr(s, "frequency", 1)
        ok = isinstance(f, (int, float)) and not isinstance(f, bool) and f == f and f != 0
        if not ok:
            raise ValueError(f"steppable {type(s).__name__}: frequency must be a non-zero number "
                             f"(step runs when mcs % frequency == 0), got {f!r}")

    @staticmethod
    def _due(s, mcs):
        return not mcs % getattr(s, "frequency", 1)

    # at most this many MCS per kernel call, so progress and Python-side timing stay fine-grained
    MAX_BATCH = 100

    @staticmethod
    def _acts(s) -> bool:
        """False for a steppable whose step() is the base class's no-op (skipping it is invisible)."""
        return not getattr(getattr(s, "step", None), "__cpm_noop__", False)

    def _quiet(self, mcs, acting, replay_pending) -> int:
        """How many MCS from ``mcs`` on can run as one kernel call: no steppable step due, a sweep
        in each (not the skipped MCS 0 of 4.7+), no replay, no per-attempt trace, and no snapshot
        inside the stretch (one may follow its last MCS)."""
        sim = self.sim
        if replay_pending or sim._trace is not None or (mcs == 0 and not self.sweep_at_mcs0):
            return 1
        n = 0
        m = mcs
        while m < self.steps and n < self.MAX_BATCH:
            if any(self._due(s, m) for s in acting):
                break
            n += 1
            m += 1
            if self.snapshot and self.snapshot_every and m % self.snapshot_every == 0:
                break
        return max(n, 1)

    def _call(self, s, method, mcs, *args):
        self.current = (s, method, mcs)
        getattr(s, method)(*args)
        self.current = None

    def run(self) -> RunResult:
        """Run the schedule.  A signal (see :mod:`cpm.interrupts`) stops it before the next MCS:
        no finish()/on_stop(), and :class:`~cpm.interrupts.RunInterrupted` is raised carrying
        this run's result (so the caller can write the run folder)."""
        sim = self.sim
        potts = sim.model.potts
        res = self.result
        # the recorded trace is read (and checked) before anything runs: a missing or broken
        # file is one message, not a failure after the steppables' start()
        self._replay_trace = self._read_replay_trace() if potts.test_run else None
        self._t_loop = time.perf_counter()
        if potts.test_output_generate and sim.output_dir:
            os.makedirs(sim.output_dir, exist_ok=True)
            res.trace_path = os.path.join(sim.output_dir, "potts_data_output.csv")
            sim.start_trace(res.trace_path)
        try:
            interrupts.clear()
            with interrupts.deferring():
                self._schedule(res)
        except KeyboardInterrupt as e:            # a second signal, or Python's own Ctrl-C
            if not res.seconds:
                res.seconds = time.perf_counter() - self._t_loop
            ri = e if isinstance(e, interrupts.RunInterrupted) else interrupts.RunInterrupted(signal.SIGINT)
            res.interrupted = ri.name
            if ri.result is None:
                ri.result = res
            if ri is e:
                raise
            raise ri from None
        finally:
            sim.stop_trace()
        if res.interrupted:
            raise interrupts.RunInterrupted(signal.Signals[res.interrupted], result=res)
        return res

    def _schedule(self, res: RunResult) -> None:
        sim = self.sim
        potts = sim.model.potts
        replay_pending = bool(potts.test_run)
        before = [s for s in self.steppables if getattr(s, "runBeforeMCS", 0)]
        after = [s for s in self.steppables if not getattr(s, "runBeforeMCS", 0)]
        ordered = before + after
        for s in ordered:
            self._check_frequency(s)
        acting = [s for s in ordered if self._acts(s)]       # steppables whose step() does something
        t_loop = self._t_loop = time.perf_counter()
        try:
            for s in ordered:
                self._call(s, "start", -1)
                if hasattr(s, "add_steering_panel"):
                    self._call(s, "add_steering_panel", -1)
            t_loop = self._t_loop = time.perf_counter()
            mcs = 0
            broke = False
            while mcs < self.steps:
                if interrupts.pending() is not None:    # a signal: stop here, no finish()/on_stop()
                    res.interrupted = signal.Signals(interrupts.pending()).name
                    res.seconds = time.perf_counter() - t_loop
                    return
                if self.stop_requested:       # tested only before an MCS, as CompuCell3D's main_loop:
                    broke = True              # a stop asked for in the last MCS still ends in finish()
                    break
                sim.mcs = mcs
                quiet = self._quiet(mcs, acting, replay_pending)
                if quiet > 1:
                    # nothing Python-side happens in these MCS: one kernel call for all of them
                    sim.sweeps(quiet)
                    res.sweeps += quiet
                    mcs += quiet
                    res.mcs = mcs
                    if self.snapshot and self.snapshot_every and mcs % self.snapshot_every == 0:
                        self.snapshot(mcs)
                    if self.progress:
                        self.progress(mcs, self.steps, time.perf_counter() - t_loop)
                    continue
                for s in before:
                    if self._due(s, mcs) and self._acts(s):
                        s.mcs = mcs
                        self._call(s, "step", mcs, mcs)
                if mcs != 0 or self.sweep_at_mcs0:
                    if replay_pending:
                        res.replay = self._replay()
                        replay_pending = False
                        sim.run_steppers(mcs)          # the C++ steppables (PDE solvers) follow the sweep
                    else:
                        sim.sweep()
                    res.sweeps += 1
                for s in after:
                    if self._due(s, mcs) and self._acts(s):
                        s.mcs = mcs
                        self._call(s, "step", mcs, mcs)
                for cb in self.steer_callbacks:
                    cb()
                mcs += 1
                res.mcs = mcs
                if self.snapshot and self.snapshot_every and mcs % self.snapshot_every == 0:
                    self.snapshot(mcs)
                if self.progress:
                    self.progress(mcs, self.steps, time.perf_counter() - t_loop)
            res.seconds = time.perf_counter() - t_loop
            res.stopped = broke
            if replay_pending and not broke:
                res.replay_skipped = (f"no sweep ran in {res.mcs} MCS (CompuCell3D {sim.semantics.label} "
                                      f"semantics {'skip' if not self.sweep_at_mcs0 else 'sweep at'} MCS 0), so the "
                                      f"recorded trace was not replayed; traces recorded by CompuCell3D < 4.7 "
                                      f"(which swept at MCS 0) need --cc3d-version 4.2.4")
            if res.stopped:
                for s in ordered:
                    if hasattr(s, "on_stop"):
                        self._call(s, "on_stop", res.mcs)
            else:
                for s in ordered:
                    self._call(s, "finish", res.mcs)
        finally:
            if not res.seconds:
                res.seconds = time.perf_counter() - t_loop

    def _read_replay_trace(self):
        """The <TestRun/> scene's recorded trace (potts_data_output.csv beside the project or model,
        or in the project folder above a bare Simulation/<model>.xml); :class:`cpm.io.trace.TraceError`
        names the file when it is missing or broken."""
        from cpm.io.trace import TraceError, read_trace
        sim = self.sim
        path = sim.model.potts_trace_path if hasattr(sim.model, "potts_trace_path") else None
        if path is None:
            base = os.path.dirname(sim.model.project.path) if sim.model.project else \
                os.path.dirname(sim.model.source_file or ".")
            path = os.path.join(base, "potts_data_output.csv")
            up = os.path.join(os.path.dirname(os.path.abspath(base)), "potts_data_output.csv")
            if not os.path.exists(path) and os.path.basename(os.path.abspath(base)) == "Simulation" and \
                    os.path.exists(up):
                path = up                   # a bare Simulation/<model>.xml: the project folder above
        if not os.path.exists(path):
            raise TraceError(f"{path}: <TestRun/> replays CompuCell3D's recorded trace, but there is no "
                             f"potts_data_output.csv here (record one with <TestOutputGenerate/> in CompuCell3D)")
        return read_trace(path)

    def _replay(self):
        from cpm.io.trace import replay
        sim = self.sim
        t0 = time.perf_counter()
        trace = getattr(self, "_replay_trace", None) or self._read_replay_trace()
        # replay() runs the before-sweep hooks itself
        r = replay(sim, trace, energy_tol=getattr(sim, "trace_tolerances", None))
        sim.sweep_seconds += time.perf_counter() - t0
        sim.stats.evaluated += r.checked
        # the recorded copies followed (a mismatching row returns before its copy is applied)
        applied = r.checked if r.ok else r.checked - 1
        sim.stats.accepted += int((trace.data[:applied, 7] != 0).sum())
        return r
