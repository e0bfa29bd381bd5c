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

_MODEL = """<CompuCell3D>
 <Potts><Dimensions x="8" y="8" z="1"/><Steps>1</Steps><Temperature>10</Temperature></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>4</TargetVolume><LambdaVolume>1</LambdaVolume></Plugin>
</CompuCell3D>"""

KERNELS = (  # (sampler, random stream, a CompuCell3D version with that stream, label)
    ("boundary", "fast", "4.8.0", "boundary sampler (xoshiro256**)"),
    ("exact", "mt", "4.8.0", "exact sampler (MersenneTwister, CompuCell3D >= 4.3, and Knuth's Legacy "
                             "generator, older versions)"),
)


def add_arguments(p):
    p.add_argument("--sampler", choices=("boundary", "exact"), action="append",
                   help="warm only this sampler's kernels (repeatable; default: all)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="compile up to N kernels at once, each in its own process (default 1; "
                        "the test suite uses one per kernel)")
    p.add_argument("--queries", action="store_true",
                   help="also compile the Python-side queries (Simulation.delta_energy, trace replay's "
                        "constraint check): what the test suite uses; about doubles the time")


def warm_one(sampler: str, version: str, queries: bool = False):
    """Compile (or load) the generic kernel for one (sampler, stream); returns (rng kind, seconds,
    was it compiled before)."""
    import os
    from cc3dml.parse import parse_xml_string
    from cpm.kernels import compose
    from cpm.kernels.warm import compile_entry_points
    from cpm.simulation import Simulation
    old = os.environ.get("CPM_KERNEL")
    os.environ["CPM_KERNEL"] = "generic"
    try:
        sim = Simulation(parse_xml_string(_MODEL), sampler=sampler, seed=1, cc3d_version=version)
    finally:
        if old is None:
            os.environ.pop("CPM_KERNEL", None)
        else:
            os.environ["CPM_KERNEL"] = old
    if sim.kernel_kind != "generic":                 # pragma: no cover (Volume always has a slot)
        raise RuntimeError(f"the generic kernel cannot run the warm-up model: {sim.generic_reason}")
    before = compose.is_compiled(sim.K.DIGEST)
    t0 = time.perf_counter()
    compile_entry_points(sim.K, sampler, sim.S, sim.TP, sim.A, sim.rng_state, sim.term_out, full=queries)
    compose.mark_compiled(sim.K.DIGEST)
    if queries:
        compose.mark_compiled(queries_marker(sim.K.DIGEST))
    return sim.rng_kind, time.perf_counter() - t0, before


def queries_marker(digest: str) -> str:
    """The marker name saying that ``digest``'s Python-side queries are compiled too."""
    return f"{digest}.queries"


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
