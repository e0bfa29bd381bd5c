"""Where a generic kernel's compile goes, and its warm speed (docs/engine-internals.md, compile model).

    python benchmarks/compile_profile.py compile [--sampler exact] [--version 4.8.0] [--no-queries]
    python benchmarks/compile_profile.py speed MODEL [--sampler boundary] [--mcs 1000] [--rounds 3]

``compile``: ``cpm.cli.warmup.warm_one`` under numba's event recorder; run it with an empty
CPM_CACHE_DIR *and* NUMBA_CACHE_DIR to see a cold compile.  Prints CPU and wall seconds, the
LLVM lock's seconds and the functions with the largest exclusive compile time (a function's own
typing, lowering and the LLVM optimisation of everything it links).  ``speed``: MCS per CPU
second of ``sim.sweeps(mcs)`` on the kernel ``--kernel`` names (default generic), after its
entry points are compiled; ``accepted`` must agree between kernels (the same chain).
Both write JSON (``--json``).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.common import machine, write_json  # noqa: E402


def profile_compile(sampler: str, version: str, queries: bool) -> dict:
    import numba.core.event as ev
    stack, rows = [], []

    class Compiles(ev.Listener):
        def on_start(self, e):
            if e.kind == "numba:compile":
                stack.append([e.data["dispatcher"].py_func.__name__, time.perf_counter(), 0.0])

        def on_end(self, e):
            if e.kind == "numba:compile":
                name, t0, child = stack.pop()
                dt = time.perf_counter() - t0
                rows.append((name, dt - child))
                if stack:
                    stack[-1][2] += dt

    llvm = ev.TimingListener()
    ev.register("numba:compile", Compiles())
    ev.register("numba:llvm_lock", llvm)
    t0, c0 = time.perf_counter(), time.process_time()
    from cpm.cli.warmup import warm_one
    kind, secs, before = warm_one(sampler, version, queries=queries)
    by = {}
    for name, ex in rows:
        n, s = by.get(name, (0, 0.0))
        by[name] = (n + 1, s + ex)
    top = sorted(by.items(), key=lambda kv: -kv[1][1])[:20]
    return {"sampler": sampler, "rng": kind, "queries": queries, "was_compiled": before,
            "compile_wall_s": secs, "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
            "llvm_s": llvm.duration, "load": os.getloadavg()[0],
            "inline_template": os.environ.get("CPM_INLINE_TEMPLATE", "1"),
            "top": [{"function": n, "compiles": k, "exclusive_s": round(s, 2)} for n, (k, s) in top]}


def speed(model: str, sampler: str, mcs: int, rounds: int, kernel: str) -> dict:
    os.environ["CPM_KERNEL"] = kernel
    from cpm import api
    sim = api.simulation(model, sampler=sampler, seed=3)
    sim.warm_up()
    sim.sweeps(2)
    rates = []
    for _ in range(rounds):
        c0 = time.process_time()
        sim.sweeps(mcs)
        rates.append(mcs / (time.process_time() - c0))
    return {"model": model, "sampler": sampler, "kernel": sim.kernel_kind, "mcs": mcs,
            "mcs_per_cpu_s": [round(r, 1) for r in rates], "accepted": int(sim.stats.accepted),
            "load": os.getloadavg()[0]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    c = sub.add_parser("compile")
    c.add_argument("--sampler", default="exact", choices=("exact", "boundary"))
    c.add_argument("--version", default="4.8.0", help="CompuCell3D version: 4.8.0 MersenneTwister, 4.2.4 Knuth")
    c.add_argument("--no-queries", action="store_true")
    s = sub.add_parser("speed")
    s.add_argument("model")
    s.add_argument("--sampler", default="boundary", choices=("exact", "boundary"))
    s.add_argument("--mcs", type=int, default=1000)
    s.add_argument("--rounds", type=int, default=3)
    s.add_argument("--kernel", default="generic", choices=("generic", "specialised"))
    for p in (c, s):
        p.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    if a.what == "compile":
        r = profile_compile(a.sampler, a.version, not a.no_queries)
        print(f"{r['sampler']}/{r['rng']}: compile {r['compile_wall_s']:.1f} s wall, process {r['cpu_s']:.1f} CPU s, "
              f"LLVM {r['llvm_s']:.1f} s, load {r['load']:.1f}")
        for t in r["top"]:
            print(f"  {t['function']:28s} x{t['compiles']:<3d} {t['exclusive_s']:7.1f} s")
    else:
        r = speed(a.model, a.sampler, a.mcs, a.rounds, a.kernel)
        print(f"{Path(a.model).name} {a.sampler} {r['kernel']}: {r['mcs_per_cpu_s']} MCS per CPU s, "
              f"accepted {r['accepted']}, load {r['load']:.1f}")
    out = {"benchmark": f"compile_profile {a.what}", "machine": machine(), **r}
    write_json(a.json or f"out/bench/compile_profile_{a.what}.json", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
