"""Seconds per protocell genome evaluation, the Python share of a run, and zones per lattice.

    python benchmarks/protocell_eval.py [--quick] [--json out/bench/protocell_eval.json]

1. Evolution setting (T = 10, K = 4) for an evolved genome: single process (jobs = 1) and all
   cores (the persistent pool, warm), wall seconds per evaluation (median of --repeats).
2. Analysis setting (T = 50, K = 10): measured with --full, else estimated from the T = 10
   runs (cost is linear in MCS).
3. Where the time goes inside one run: Metropolis kernel, steppables (vectorised and
   CompuCell3D per-cell loops), the rest of the MCS loop, set-up.
4. Zones per lattice: the same K runs as 1 zone per lattice and as 4 zones per lattice
   (the authors' layout): time, and whether the displacement statistics agree
   (permutation tests on distance, dx, dy).
Target: one T = 10, K = 4 evaluation in under 2 s on 2 cores.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import machine, write_json

GENOME = "5350305554554405444054044"          # evolved, trial 1 (25 cells but for 3 gaps: 22 cells)


def timed_evaluations(genome, runs, cycles, jobs, repeats, seed0=100, cpu=None):
    """Wall seconds and results of ``repeats`` evaluations; ``cpu`` (a list): this process's CPU
    seconds of each are appended (meaningful for jobs = 1: on a shared machine the robust measure)."""
    from cpm.protocell import evaluate
    secs, evs = [], []
    for k in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        ev = evaluate(genome, runs=runs, cycles=cycles, jobs=jobs, seed=seed0 + k)
        secs.append(time.perf_counter() - t)
        if cpu is not None:
            cpu.append(time.process_time() - c)
        evs.append(ev)
    return secs, evs


def share(evs):
    loop = sum(e.timing()["loop"] for e in evs)
    sweeps = sum(e.timing()["sweeps"] for e in evs)
    stp = sum(e.timing()["steppables"] for e in evs)
    setup = sum(e.timing()["setup"] for e in evs)
    by = {}
    for e in evs:
        for k, v in e.timing()["steppables_by_class"].items():
            by[k] = by.get(k, 0.0) + v
    return {"loop_s": loop, "kernel_s": sweeps, "steppables_s": stp, "other_loop_s": loop - sweeps - stp,
            "setup_s": setup, "kernel_share": sweeps / loop, "steppable_share": stp / loop,
            "python_share": (loop - sweeps) / loop, "steppables_by_class_s": by}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repeats, no zone comparison at K = 16")
    ap.add_argument("--full", action="store_true", help="also measure T = 50, K = 10 (minutes)")
    ap.add_argument("--repeats", type=int, default=None)
    ap.add_argument("--json", default="out/bench/protocell_eval.json")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    from cpm.protocell import evaluate, metrics as M
    from cpm.protocell.replicates import default_jobs, pool, warm_up
    reps = args.repeats or (1 if args.quick else 3)
    jobs = default_jobs()
    out = {"machine": machine(), "genome": GENOME, "jobs_all": jobs, "target_s": 2.0}
    t = time.perf_counter()
    warm_up()
    out["warm_up_s"] = time.perf_counter() - t
    pool(jobs)                                   # start the workers once (what a GA does)
    evaluate(GENOME, runs=jobs, cycles=1, jobs=jobs)

    print("1. evolution setting: T = 10, K = 4", flush=True)
    load0 = os.getloadavg()
    c1: list = []
    s1, e1 = timed_evaluations(GENOME, 4, 10, 1, reps, cpu=c1)
    sN, eN = timed_evaluations(GENOME, 4, 10, jobs, reps, seed0=200)
    out["T10_K4"] = {"jobs_1_s": s1, "jobs_all_s": sN, "jobs_1_median_s": statistics.median(s1),
                     "jobs_all_median_s": statistics.median(sN), "jobs_1_cpu_s": c1,
                     "jobs_1_cpu_median_s": statistics.median(c1), "loadavg_before": load0,
                     "loadavg_after": os.getloadavg()}
    print(f"   1 process: {statistics.median(s1):.2f} s per evaluation ({statistics.median(c1):.2f} CPU s); "
          f"{jobs} processes: {statistics.median(sN):.2f} s  (target 2 s; load average "
          f"{load0[0]:.1f} -> {os.getloadavg()[0]:.1f})", flush=True)

    print("2. analysis setting: T = 50, K = 10", flush=True)
    if args.full:
        s, e = timed_evaluations(GENOME, 10, 50, 1, 1)
        sn, en = timed_evaluations(GENOME, 10, 50, jobs, 1)
        out["T50_K10"] = {"jobs_1_s": s[0], "jobs_all_s": sn[0], "measured": True}
    else:
        per_run = statistics.median(s1) / 4
        mcs_ratio = 20100 / 4100
        est1 = per_run * mcs_ratio * 10
        estN = statistics.median(sN) / 4 * jobs * mcs_ratio * 10 / jobs
        out["T50_K10"] = {"jobs_1_s": est1, "jobs_all_s": estN, "measured": False}
    print(f"   1 process: {out['T50_K10']['jobs_1_s']:.1f} s; {jobs} processes: {out['T50_K10']['jobs_all_s']:.1f} s"
          f"{'' if out['T50_K10']['measured'] else ' (estimated from T = 10)'}", flush=True)

    print("3. where the time goes (jobs = 1 runs)", flush=True)
    sh = share(e1)
    out["python_share_vectorised"] = sh
    _, ep = timed_evaluations(GENOME, 2, 10, 1, 1, seed0=300)
    ev_pc = evaluate(GENOME, runs=2, cycles=10, jobs=1, seed=300, vectorised=False)
    sp = share([ev_pc])
    out["python_share_per_cell"] = sp
    print(f"   vectorised steppables: kernel {100 * sh['kernel_share']:.1f} %, steppables "
          f"{100 * sh['steppable_share']:.2f} %, rest of the loop {100 * sh['other_loop_s'] / sh['loop_s']:.2f} %",
          flush=True)
    print(f"   CompuCell3D per-cell steppables: kernel {100 * sp['kernel_share']:.1f} %, steppables "
          f"{100 * sp['steppable_share']:.2f} %", flush=True)
    r = e1[0].run_results[0]
    out["per_run_cpu_s"] = statistics.median(c1) / 4
    out["per_run"] = {"mcs": 4100, "kernel_ms_per_mcs": 1e3 * r.sweep_seconds / 4100,
                      "evaluations_per_mcs": r.evaluated / 4100,
                      "kernel_us_per_evaluation": 1e6 * r.sweep_seconds / max(r.evaluated, 1),
                      "accepted_per_mcs": r.accepted / 4100}
    print(f"   kernel: {out['per_run']['kernel_ms_per_mcs']:.2f} ms per MCS, {out['per_run']['evaluations_per_mcs']:.0f} "
          f"energy evaluations per MCS, {out['per_run']['kernel_us_per_evaluation']:.2f} µs each", flush=True)

    print("4. zones per lattice", flush=True)
    K, T = (8, 3) if args.quick else (16, 5)
    g = "4444444444544455555555555"
    zres = {}
    for z in (1, 4):
        t = time.perf_counter()
        ev = evaluate(g, runs=K, cycles=T, jobs=1, seed=7, zones_per_lattice=z)
        zres[z] = (time.perf_counter() - t, ev)
    cmp = M.compare_samples(zres[1][1].vectors, zres[4][1].vectors, n_perm=4000, seed=1)
    out["zones"] = {"K": K, "T": T, "genome": g,
                    "seconds": {str(z): zres[z][0] for z in zres},
                    "metrics": {str(z): zres[z][1].metrics.to_dict() for z in zres},
                    "tests": cmp}
    for z in (1, 4):
        m = zres[z][1].metrics
        print(f"   {z} zone(s) per lattice: {zres[z][0]:.1f} s for K = {K}, T = {T}: D = {m.D_um:.2f} µm, "
              f"σ_c = {m.sigma_circular_deg:.1f}°, direction {m.mean_direction_deg:.1f}°", flush=True)
    print("   permutation tests (1 vs 4 zones): " + ", ".join(f"{k} p = {v['p_value']:.2f}" for k, v in cmp.items()),
          flush=True)
    write_json(args.json, out)
    print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
