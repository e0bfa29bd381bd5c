"""``cpm warmup``: compile the generic kernels once per machine (numba's disk cache).

The generic kernel (cpm/kernels/generic.py) serves every model whose terms it covers, so
after a warm-up any new model starts simulating within seconds instead of compiling a kernel
for its term set (10-60 s); that model's specialised kernel (full speed) is then compiled in
the background and used from its next run on.  One generic module per sampler: boundary
(xoshiro), and exact, which serves both of CompuCell3D's exact streams (MersenneTwister,
CompuCell3D >= 4.3, and Knuth's Legacy generator, older versions: compose.EXACT_STREAMS).
Each takes one to two minutes of one core to compile; a second warm-up only loads them
(under a second each).

Run it on a fresh install, in CI before the tests, and after upgrading cpm or numba (or
editing an energy term: the kernel cache key covers the term sources).
"""
from __future__ import annotations

import sys
import time

from cpm.kernels.warm import GENERIC_KERNELS as KERNELS, queries_marker, warm_generic as warm_one  # noqa: F401


def add_arguments(p):
    p.add_argument("--sampler", choices=("boundary", "exact"), action="append",
                   help="warm only this sampler's kernels (repeatable; default: all)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="compile up to N kernels at once, each in its own process (default 1; "
                        "the test suite uses one per kernel)")
    p.add_argument("--queries", action="store_true",
                   help="also compile the Python-side queries (Simulation.delta_energy, trace replay's "
                        "constraint check): what the test suite uses; about doubles the time")


def all_compiled(queries: bool = False) -> bool:
    """Whether every generic kernel (and with ``queries`` its queries) is marked compiled."""
    from cpm.kernels import compose
    for sampler, rng, _, _ in KERNELS:
        d = compose.generic_digest(sampler, rng)[0]
        if not compose.is_compiled(queries_marker(d) if queries else d):
            return False
    return True


def _warm_label(item, queries):
    sampler, rng, version, label = item
    kind, secs, before = warm_one(sampler, version, queries)
    if kind != rng:                                  # pragma: no cover (versions.rng_kind changed)
        raise RuntimeError(f"warm-up model for {label} got random stream {kind}")
    return secs, before


def main(args) -> int:
    todo = [k for k in KERNELS if not args.sampler or k[0] in args.sampler]
    out = sys.stderr
    t_all = time.perf_counter()
    jobs = max(1, min(args.jobs or 1, len(todo)))
    if jobs == 1:
        for i, item in enumerate(todo):
            bar = "#" * i + "." * (len(todo) - i)
            out.write(f"[{bar}] {i + 1}/{len(todo)} {item[3]}: compiling or loading ...\n")
            out.flush()
            secs, before = _warm_label(item, args.queries)
            out.write(f"    {'loaded (already compiled)' if before else 'compiled'} in {secs:.1f} s\n")
    else:                                            # one process per kernel: numba compiles on one core
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed
        out.write(f"[{'.' * len(todo)}] compiling or loading {len(todo)} kernels, {jobs} at a time ...\n")
        out.flush()
        with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            futs = {pool.submit(_warm_label, item, args.queries): item for item in todo}
            for n, f in enumerate(as_completed(futs), 1):
                secs, before = f.result()
                out.write(f"[{'#' * n}{'.' * (len(todo) - n)}] {futs[f][3]}: "
                          f"{'loaded (already compiled)' if before else 'compiled'} in {secs:.1f} s\n")
                out.flush()
    print(f"[{'#' * len(todo)}] {len(todo)} generic kernel(s) ready in {time.perf_counter() - t_all:.1f} s; "
          f"new models now start on them at once")
    return 0
