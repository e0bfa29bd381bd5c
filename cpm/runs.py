"""One run of a simulation: build it from a model spec, run it with a progress bar and frames,
write its run folder.  The engine-level steps that both the library (cpm.api, which also
loads model files) and CompuCell3D's Python layer (CompuCellSetup.run) go through.
"""
from __future__ import annotations

import os
import sys
import time
from typing import Optional

from cpm.run import Runner
from cpm.simulation import Simulation


def simulation(model, sampler: str = "boundary", seed: Optional[int] = None,
               cc3d_version: Optional[str] = None, output_dir: Optional[str] = None,
               initialize: bool = True) -> Simulation:
    """The simulation of a model spec, kernels loaded, initializers applied (``initialize``)."""
    if model.potts.test_output_generate and sampler != "exact":
        print("note: <TestOutputGenerate/> records CompuCell3D's attempt stream; using --sampler exact",
              file=sys.stderr)
        sampler = "exact"
    sim = Simulation(model, sampler=sampler, seed=seed, cc3d_version=cc3d_version, output_dir=output_dir)
    sim.warm_up()
    if initialize:
        sim.initialize()
    return sim


class ProgressBar:
    """A one-line progress bar with MCS/s on stderr, for runs longer than ~2 s."""

    def __init__(self, stream=None, min_seconds: float = 2.0):
        self._stream = stream          # None: sys.stderr as it is when drawing (not at import)
        self.min_seconds = min_seconds
        self.last = 0.0
        self.shown = False

    @property
    def stream(self):
        return self._stream if self._stream is not None else sys.stderr

    def __call__(self, mcs, total, elapsed):
        if elapsed < self.min_seconds and mcs < total:
            return
        now = time.perf_counter()
        if mcs < total and now - self.last < 0.2:
            return
        self.last = now
        frac = mcs / total if total else 1.0
        width = 30
        bar = "#" * int(frac * width) + "-" * (width - int(frac * width))
        rate = mcs / elapsed if elapsed > 0 else 0.0
        eta = (total - mcs) / rate if rate > 0 else 0.0
        self.stream.write(f"\r[{bar}] {mcs}/{total} MCS  {rate:8.1f} MCS/s  ETA {eta:6.1f} s")
        self.shown = True
        if mcs >= total:
            self.stream.write("\n")
        self.stream.flush()


def run(sim: Simulation, steps: Optional[int] = None, out: Optional[str] = None, steppables=(),
        progress=None, snapshot_every: int = 0, runner: Optional[Runner] = None, png_every: int = 0):
    """``snapshot_every``: record a frame (cpm/io/frames.py) every N MCS and at the end;
    ``png_every``: a PNG of the cell field every N MCS (``snapshots/``)."""
    from cpm.io import outputs
    if out:
        outputs.ensure_dir(out)
        sim.output_dir = out
    snap, every = None, 0
    if out and (snapshot_every or png_every):
        from cpm.io.frames import Snapshots
        snap = Snapshots(sim, out, snapshot_every, png_every)
        every = snap.every
    r = runner or Runner(sim, steppables, steps=steps, progress=progress,
                         snapshot_every=every, snapshot=snap)
    if runner is not None:
        r.progress, r.snapshot_every, r.snapshot = progress, every, snap
        if steps is not None:
            r.steps = int(steps)
    from cpm.interrupts import RunInterrupted, shielded
    try:
        result = r.run()
    except RunInterrupted as e:            # keep the last frame of an interrupted run too
        if snap is not None and e.result is not None:
            with shielded():
                snap.finish(e.result.mcs)
        raise
    if snap is not None:
        snap.finish(result.mcs)
    return result


def write_outputs(sim, result, out, extra=None) -> dict:
    """summary.json, cells.csv and field.png of a run (also of an interrupted one: its
    summary says ``"interrupted": true``).  Signals wait until the files are written."""
    from cpm.interrupts import shielded
    with shielded():
        return _write_outputs(sim, result, out, extra)


def _write_outputs(sim, result, out, extra=None) -> dict:
    from cpm.io import outputs
    outputs.ensure_dir(out)
    # the summary first: it is the smallest file and says how far the run got
    summary = outputs.write_summary(sim, result, os.path.join(out, "summary.json"), extra)
    outputs.write_cells_csv(sim, os.path.join(out, "cells.csv"))
    if sim.lattice.dims[2] >= 1:
        m = sim.model
        label = m.source_file or (m.project.path if getattr(m, "project", None) is not None else None) or "model"
        mcs = result.mcs if result is not None else sim.mcs + 1
        title = f"{os.path.basename(label)} — MCS {mcs}"
        from cpm.viewer.render import role_picture       # cells with a role (cell.dict): coloured by it
        if not role_picture(sim, os.path.join(out, "field.png"), title=title):
            outputs.render_field(sim, os.path.join(out, "field.png"), title=title)
    return summary
