"""Evaluations per second of the paper's evolution setting with 1 and N workers, and the wall
time of one full evolution (population 32 × 50 generations, T = 10, K = 4) projected from them.

    python benchmarks/evolve_throughput.py [--generations 1] [--workers 1,2] [--json out/bench/evolve_throughput.json]

Runs `cpm evolve`'s own loop (cpm.protocell.evolve.run) on models/protocell/evolve.yaml with
the real simulation fitness for --generations generations per worker count, in a fresh output
folder each time; wall seconds (the quantity the target is stated in; run it on an otherwise idle
machine).  Target (evolution issue): one full evolution under 30 minutes here.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import machine, write_json

CONFIG = str(Path(__file__).resolve().parent.parent / "models" / "protocell" / "evolve.yaml")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generations", type=int, default=1)
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--population", type=int, default=None, help="smoke runs only (the setting is 32)")
    ap.add_argument("--cycles", type=int, default=None, help="smoke runs only (the setting is T = 10)")
    ap.add_argument("--json", default="out/bench/evolve_throughput.json")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    from cpm.protocell import evolve as E
    from cpm.protocell.replicates import warm_up
    warm_up()
    cfg = E.load_config(CONFIG, {"generations": args.generations, "seed": args.seed,
                                 "population": args.population, "cycles": args.cycles})
    full = 50 * 32
    out = {"machine": machine(), "config": {k: cfg[k] for k in ("population", "runs", "cycles", "seed")},
           "generations": args.generations, "by_workers": {}}
    for w in [int(v) for v in args.workers.split(",")]:
        with tempfile.TemporaryDirectory(prefix="cpm_evolve_bench_") as d:
            t0 = time.perf_counter()
            E.run(cfg, d, workers=w, progress=False, plots=False)
            wall = time.perf_counter() - t0
        n = args.generations * cfg["population"]
        rate = n / wall
        out["by_workers"][str(w)] = {"evaluations": n, "wall_s": wall, "evals_per_s": rate,
                                     "projected_full_wall_s": full / rate}
        print(f"{w} worker(s): {n} evaluations in {wall:.1f} s wall: {rate:.3f} evaluations/s "
              f"-> one full evolution ({full} evaluations) ~ {full / rate / 60:.0f} min", flush=True)
    write_json(args.json, out)
    print(f"JSON: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
