"""Evaluations per second of the paper's evolution setting with 1 and N workers, and the time of
one full evolution (population 32 × 50 generations, T = 10, K = 4) projected from them.

    python benchmarks/evolve_throughput.py [--generations 2] [--workers 1,2] [--population 32]
        [--compare OLD_TREE --rounds 2] [--json out/bench/evolve_throughput.json]

Runs `cpm evolve`'s own loop (cpm.protocell.evolve.run) on models/protocell/evolve.yaml with the
real simulation fitness, in a fresh output folder each time, on a process pool this script makes
(so the workers' CPU time can be read back: they are reaped before it is).  Per worker count:

* wall seconds and evaluations per wall second, with the load average before and after (on a
  shared machine the wall clock measures the other jobs too);
* CPU seconds per evaluation (this process + its workers);
* occupancy: the share of (workers × wall) during which a worker was running a task (from each
  task's start and end inside the worker): what the schedule leaves idle (generation ends, the
  GA step), independent of how many CPUs the machine gave the workers meanwhile;
* the idle-machine projection: CPU seconds of the workers / workers / occupancy, the wall time on
  a machine with a free core per worker (the quantity the target is stated in); the full-evolution
  projections scale it to 32 × 50 evaluations.

``--compare OLD_TREE`` runs the same measurement for the working tree this script is in and for
another checkout (e.g. ``git worktree add /tmp/old <commit>``), interleaved round by round
(new, old per worker count), each in its own process with PYTHONPATH = that tree and its own
CPM_CACHE_DIR (under the system temp folder, or --cache-root), so both run on the same machine
under the same load.  Targets (issue 19): full evolution <= 20 minutes on 2 cores, 2 workers >=
1.9x one.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import warnings
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
TREE = Path(os.environ.get("CPM_BENCH_TREE") or HERE)          # the cpm checkout measured
sys.path.insert(0, str(TREE))

CONFIG = str(TREE / "models" / "protocell" / "evolve.yaml")
FULL = 50 * 32


def _timed(fn, *args):
    """Run in a worker: the task's result and its start / end (CLOCK_MONOTONIC is system-wide)."""
    t0 = time.perf_counter()
    r = fn(*args)
    return r, t0, time.perf_counter(), os.getpid()


class TimedPool(ProcessPoolExecutor):
    """A process pool recording each task's start and end inside its worker (``spans``)."""

    def __init__(self, workers: int):
        import multiprocessing
        ctx = multiprocessing.get_context("fork")
        super().__init__(max_workers=workers, mp_context=ctx)
        self.spans: list = []

    def submit(self, fn, /, *args, **kwargs):
        inner = super().submit(_timed, fn, *args)
        outer: Future = Future()

        def done(f):
            if f.cancelled():
                outer.cancel()
                outer.set_running_or_notify_cancel()
                return
            e = f.exception()
            if e is not None:
                outer.set_exception(e)
                return
            r, t0, t1, pid = f.result()
            self.spans.append((t0, t1, pid))
            outer.set_result(r)
        inner.add_done_callback(done)
        return outer


def _cpu_self():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def measure(cfg, workers: int) -> dict:
    """One evolution of cfg on ``workers`` (1: in this process) in a temporary folder."""
    from cpm.protocell import evolve as E
    load0 = os.getloadavg()
    ex = TimedPool(workers) if workers > 1 else None
    c_self, c_kids = _cpu_self(), _cpu_children()
    with tempfile.TemporaryDirectory(prefix="cpm_evolve_bench_") as d:
        t0 = time.perf_counter()
        kw = {"executor": ex} if ex is not None else {"workers": 1}
        E.run(cfg, d, progress=False, plots=False, **kw)
        wall = time.perf_counter() - t0
    if ex is not None:
        ex.shutdown(wait=True)                      # reaped: their CPU time is in RUSAGE_CHILDREN
    cpu_main = _cpu_self() - c_self
    cpu_workers = _cpu_children() - c_kids if ex is not None else cpu_main
    n = cfg["generations"] * cfg["population"]
    busy = sum(t1 - t0_ for t0_, t1, _ in ex.spans) if ex is not None else wall
    occ = min(1.0, busy / (workers * wall))
    idle_wall = cpu_workers / workers / occ
    return {"workers": workers, "evaluations": n, "wall_s": wall, "evals_per_s": n / wall,
            "projected_full_wall_s": FULL * wall / n, "cpu_main_s": cpu_main, "cpu_workers_s": cpu_workers,
            "cpu_s_per_evaluation": (cpu_main + (cpu_workers if ex is not None else 0.0)) / n,
            "occupancy": occ, "idle_machine_wall_s": idle_wall, "idle_machine_evals_per_s": n / idle_wall,
            "projected_full_idle_s": FULL * idle_wall / n, "loadavg_before": load0, "loadavg_after": os.getloadavg()}


def show(tag: str, r: dict) -> None:
    la = f"load {r['loadavg_before'][0]:.1f}->{r['loadavg_after'][0]:.1f}"
    print(f"{tag}{r['workers']} worker(s): {r['evaluations']} evaluations, {r['wall_s']:.1f} s wall "
          f"({r['evals_per_s']:.3f}/s, full {r['projected_full_wall_s'] / 60:.0f} min; {la}); "
          f"{r['cpu_s_per_evaluation']:.2f} CPU s/evaluation, occupancy {r['occupancy']:.3f} -> idle machine "
          f"{r['idle_machine_evals_per_s']:.3f}/s, full {r['projected_full_idle_s'] / 60:.1f} min", flush=True)


def run_here(args) -> dict:
    warnings.simplefilter("ignore")
    from cpm.protocell import evolve as E
    from cpm.protocell.replicates import warm_up
    warm_up()
    cfg = E.load_config(CONFIG, {"generations": args.generations, "seed": args.seed,
                                 "population": args.population, "cycles": args.cycles})
    out = {"tree": str(TREE), "commit": _commit(TREE),
           "config": {k: cfg[k] for k in ("population", "runs", "cycles", "seed", "generations")}, "by_workers": {}}
    for w in [int(v) for v in args.workers.split(",")]:
        r = measure(cfg, w)
        out["by_workers"][str(w)] = r
        show(f"[{out['commit'][:8]}] ", r)
    by = out["by_workers"]
    if "1" in by and "2" in by:
        out["speedup_2_over_1_wall"] = by["1"]["wall_s"] / by["1"]["evaluations"] / (by["2"]["wall_s"] / by["2"]["evaluations"])
        out["speedup_2_over_1_idle"] = by["1"]["idle_machine_wall_s"] / by["1"]["evaluations"] / (
            by["2"]["idle_machine_wall_s"] / by["2"]["evaluations"])
    return out


def _commit(tree: Path) -> str:
    try:
        c = subprocess.run(["git", "-C", str(tree), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(tree), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return c + ("+dirty" if dirty else "")
    except OSError:
        return "unknown"


def compare(args) -> dict:
    """Interleaved rounds: for each worker count, this tree then OLD, each a fresh process."""
    trees = {"new": HERE, "old": Path(args.compare).resolve()}
    root = Path(args.cache_root or tempfile.gettempdir())
    out = {"rounds": []}
    for k in range(args.rounds):
        rnd = {}
        for w in args.workers.split(","):
            for name, tree in trees.items():
                env = dict(os.environ, CPM_BENCH_TREE=str(tree), PYTHONPATH=str(tree),
                           CPM_CACHE_DIR=str(root / f"cpm_bench_cache_{name}"))
                with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
                    js = f.name
                cmd = [sys.executable, str(Path(__file__).resolve()), "--workers", w, "--generations",
                       str(args.generations), "--seed", str(args.seed), "--json", js]
                for opt in ("population", "cycles"):
                    if getattr(args, opt) is not None:
                        cmd += [f"--{opt}", str(getattr(args, opt))]
                print(f"round {k + 1}, {name} ({tree}), {w} worker(s)", flush=True)
                subprocess.run(cmd, env=env, check=True)
                with open(js) as f:
                    res = json.load(f)
                os.unlink(js)
                rnd.setdefault(name, {"commit": res["commit"], "by_workers": {}})["by_workers"][w] = res["by_workers"][w]
        out["rounds"].append(rnd)
    print("\nsummary (idle-machine projection of the full evolution, min; wall-clock projection in brackets):")
    for k, rnd in enumerate(out["rounds"]):
        for name in trees:
            bw = rnd[name]["by_workers"]
            cells = ", ".join(f"{w} worker(s) {bw[w]['projected_full_idle_s'] / 60:.1f} "
                              f"[{bw[w]['projected_full_wall_s'] / 60:.0f}]" for w in bw)
            sp = ""
            if "1" in bw and "2" in bw:
                sp = (f"; 2 over 1: {bw['1']['idle_machine_wall_s'] / bw['1']['evaluations'] / (bw['2']['idle_machine_wall_s'] / bw['2']['evaluations']):.2f}x"
                      f" [{bw['1']['wall_s'] / bw['1']['evaluations'] / (bw['2']['wall_s'] / bw['2']['evaluations']):.2f}x]")
            print(f"  round {k + 1} {name} {rnd[name]['commit'][:8]}: {cells}{sp}")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generations", type=int, default=2,
                    help="generations per measurement (>= 2 shows the overlap of generations; default 2)")
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--population", type=int, default=None, help="default: the setting's 32")
    ap.add_argument("--cycles", type=int, default=None, help="smoke runs only (the setting is T = 10)")
    ap.add_argument("--compare", default=None, help="another cpm checkout, measured interleaved with this one")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--cache-root", default=None)
    ap.add_argument("--json", default="out/bench/evolve_throughput.json")
    args = ap.parse_args(argv)
    if args.compare:
        out = compare(args)
    else:
        out = run_here(args)
    from benchmarks.common import machine, write_json
    out["machine"] = machine()
    write_json(args.json, out)
    print(f"JSON: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
