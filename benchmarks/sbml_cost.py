"""What per-cell SBML models cost: 1,000 cells each carrying a two-species ODE model
(A -> B at k1 A, B -> at k2 B; Antimony, libRoadRunner's CVODE at rtol 1e-10, atol 1e-12,
step 0.1 per MCS), seconds per ``timestep_sbml()`` and per MCS, against:

* libRoadRunner's own integration: the same 1,000 simulators advanced by the bare C++ call
  (``_roadrunner.RoadRunner_oneStep``) in a minimal loop -- what is left for cpm's Python;
* CompuCell3D's call, ``rr.simulate(t, t + h, steps=1)`` per simulator (its RoadRunnerPy);
* the same model in plain NumPy: classical RK4 over all cells at once (10 sub-steps per MCS),
  and the exact solution's error for each.

The scene is the peer scene (Volume + Contact, T 10, periodic) at L = 640: 32×32 cells of
10×10 px, the first 1,000 of which carry a model; "per MCS" is a full MCS of ``cpm``'s schedule
(sweep + steppable) with and without the model step.  Prints a table and writes JSON.

    python benchmarks/sbml_cost.py [--quick] [--json out/bench/sbml_cost.json]
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from benchmarks.common import machine, peer_scene_xml, place_peer_cells, write_json  # noqa: E402
from cc3dml.parse import parse_xml_string  # noqa: E402
from cpm.simulation import Simulation  # noqa: E402
from steppables import SteppableBasePy, run_steppables  # noqa: E402

K1, K2, A0, H = 0.5, 0.1, 10.0, 0.1
MODEL = f"model two()\n  A -> B; k1*A\n  B -> ; k2*B\n  k1 = {K1}; k2 = {K2}; A = {A0}; B = 0\nend"
N_CELLS = 1000
L = 640


def exact(t):
    """A(t), B(t) of the linear model from A0, B0 = 0."""
    a = A0 * math.exp(-K1 * t)
    b = A0 * K1 / (K2 - K1) * (math.exp(-K1 * t) - math.exp(-K2 * t))
    return a, b


class SBMLBench(SteppableBasePy):
    """start(): the model on cells 1..N_CELLS; step(): timestep_sbml() when ``on``, timed."""

    def __init__(self, on=True, options=None):
        SteppableBasePy.__init__(self, frequency=1)
        self.on = on
        self.options = options
        self.step_seconds = []
        self.setup_seconds = None

    def start(self):
        if not self.on:
            return
        t = time.perf_counter()
        if self.options:
            self.set_sbml_global_options(self.options)
        self.add_antimony_to_cell_ids(model_string=MODEL, model_name="two", cell_ids=list(range(1, N_CELLS + 1)),
                                      step_size=H)
        self.setup_seconds = time.perf_counter() - t

    def step(self, mcs):
        if self.on:
            t = time.perf_counter()
            self.timestep_sbml()
            self.step_seconds.append(time.perf_counter() - t)


def scene(seed=1):
    model = parse_xml_string(peer_scene_xml(L, 10, seed))
    sim = Simulation(model, sampler="boundary", seed=seed)
    n = place_peer_cells(sim, L)
    assert n >= N_CELLS
    return sim


def run_scene(mcs, on, options=None):
    sim = scene()
    st = SBMLBench(on, options)
    sim.sweep()                      # compile (cached on disk after the first run) outside the timing
    t = time.perf_counter()
    run_steppables(sim, [st], steps=mcs)
    wall = time.perf_counter() - t - (st.setup_seconds or 0.0)
    return st, wall / mcs


def interleaved(st, rrs, reps):
    """Seconds per pass over the 1,000 simulators, the variants taken in turn on the same state
    (each pass advances every simulator by H): cpm's timestep_sbml(), the bare C++ oneStep in a
    minimal loop, the same loop without the call, and CompuCell3D's simulate() call."""
    from roadrunner import _roadrunner
    one = _roadrunner.RoadRunner_oneStep
    out = {"timestep_sbml": [], "oneStep": [], "empty": [], "simulate": []}
    for _ in range(reps):
        t0 = time.perf_counter()
        st.timestep_sbml()
        out["timestep_sbml"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for rr in rrs:
            c = rr._clock
            one(rr, c[0], H, True)
            c[0] = c[1] = c[0] + H
        out["oneStep"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for rr in rrs:
            c = rr._clock
            c[0] = c[1] = c[0] + 0.0
        out["empty"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for rr in rrs:
            c = rr._clock
            rr.simulate(c[0], c[0] + H, steps=1)
            c[0] = c[1] = c[0] + H
        out["simulate"].append(time.perf_counter() - t0)
    return {k: min(v) for k, v in out.items()}      # min: the least disturbed pass (shared machine)


def numpy_rk4(n_cells, steps, sub=10):
    """The model for all cells at once: RK4, ``sub`` sub-steps per MCS step H; (s per step, state)."""
    y = np.zeros((2, n_cells))
    y[0] = A0
    h = H / sub

    def f(y):
        return np.stack([-K1 * y[0], K1 * y[0] - K2 * y[1]])

    times = []
    for _ in range(steps):
        t0 = time.perf_counter()
        for _ in range(sub):
            k1 = f(y)
            k2 = f(y + 0.5 * h * k1)
            k3 = f(y + 0.5 * h * k2)
            k4 = f(y + h * k3)
            y = y + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), y


CONFIGS = [("demo options (rtol 1e-10, atol 1e-12)", {"relative": 1e-10, "absolute": 1e-12}),
           ("libRoadRunner defaults (rtol 1e-6)", None)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="20 MCS and 5 interleaved passes instead of 100 and 20")
    ap.add_argument("--json", default="out/bench/sbml_cost.json")
    args = ap.parse_args(argv)
    mcs, reps = (20, 5) if args.quick else (100, 20)

    _, base_mcs = run_scene(mcs, on=False)
    np_step, y = numpy_rk4(N_CELLS, mcs)
    a_exact = exact(mcs * H)[0]
    np_err = float(np.max(np.abs(y[0] - a_exact) / a_exact))
    print(f"SBML cost: {N_CELLS} cells x 2-species ODE (Antimony, CVODE), step {H} per MCS; peer scene L={L} "
          f"(Volume + Contact, {mcs} MCS)")
    print(f"one MCS without SBML: {base_mcs * 1e3:.2f} ms;  plain NumPy RK4 (10 sub-steps, all cells at once): "
          f"{np_step * 1e3:.3f} ms per step, max rel. error of A {np_err:.1e}")
    data = {"machine": machine(), "cells": N_CELLS, "mcs": mcs, "step_size": H, "lattice": L,
            "mcs_without_sbml": base_mcs, "numpy_rk4": {"seconds_per_step": np_step, "relative_error_A": np_err},
            "configs": []}
    hdr = (f"{'integrator options':<38} {'MCS ms':>8} {'timestep':>9} {'libRR':>8} {'Python':>8} "
           f"{'µs/cell':>8} {'share':>6} {'CC3D sim.':>9} {'setup s':>8} {'rel.err A':>9}")
    print(hdr)
    for label, options in CONFIGS:
        st, sbml_mcs = run_scene(mcs, on=True, options=options)
        cells = list(st.cell_list)[:N_CELLS]
        err = max(abs(c.sbml.two["A"] - a_exact) / a_exact for c in cells)
        rrs = [c.sbml._rr_two for c in cells]
        m = interleaved(st, rrs, reps)
        lib = m["oneStep"] - m["empty"]              # libRoadRunner's integration (+ the C call)
        py = m["timestep_sbml"] - lib                 # what cpm's Python adds per pass
        row = {"options": label, "mcs_with_sbml": sbml_mcs, "timestep_sbml_in_run": statistics.median(st.step_seconds),
               "timestep_sbml": m["timestep_sbml"], "libroadrunner_integration": lib, "python_overhead": py,
               "python_overhead_per_cell": py / N_CELLS, "python_share": py / m["timestep_sbml"],
               "compucell3d_simulate_loop": m["simulate"], "bare_onestep_loop": m["oneStep"],
               "empty_loop": m["empty"], "setup_seconds": st.setup_seconds, "relative_error_A": err}
        data["configs"].append(row)
        print(f"{label:<38} {sbml_mcs * 1e3:8.2f} {m['timestep_sbml'] * 1e3:9.2f} {lib * 1e3:8.2f} {py * 1e3:8.2f} "
              f"{py / N_CELLS * 1e6:8.2f} {py / m['timestep_sbml']:6.0%} {m['simulate'] * 1e3:9.2f} "
              f"{st.setup_seconds:8.2f} {err:9.1e}")
    print("(ms per pass over the 1,000 cells, fastest of the interleaved passes; libRR: bare C++ oneStep loop minus an empty loop; Python: "
          "timestep_sbml() minus libRR; CC3D sim.: CompuCell3D's simulate(t, t+h, steps=1) per simulator)")
    write_json(args.json, data)
    print(f"JSON: {args.json}")
    return data


if __name__ == "__main__":
    main()
