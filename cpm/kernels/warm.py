"""Compile a kernel module's entry points into numba's disk cache, in this process or in a
background one.

``compile_entry_points`` makes every call the run loop and the write path will make, with
zero work (0 attempts, 0 MCS, no pixels), so no later call compiles or loads code lazily.
``spawn`` starts ``python -m cpm.kernels.warm <args.pkl>`` detached: it imports the module
file, compiles the same entry points from a pickled copy of the arguments, and writes the
``compiled`` marker (``compose.mark_compiled``) that makes the next run choose that module.
``spawn_warmup`` starts ``python -m cpm.kernels.warm --generic``: every generic kernel, as
``cpm warmup`` compiles them (a fresh machine's first run starts it).
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np


def compile_entry_points(K, sampler: str, S, TP, A, rng_state, term_out, full: bool = False,
                         locked: bool = False) -> None:
    """Compile (or load) ``K``'s entry points for these argument types (``rebuild_boundary`` too
    for the boundary sampler).  ``full`` also compiles ``evaluate`` and ``constraint_value``
    (Python-side queries: ``Simulation.delta_energy``, trace replay).  A module no process has
    compiled yet is compiled under its compile lock (``compose.compiling``: a second process
    waits, then loads), and marked compiled; ``locked``: the caller holds the lock."""
    from cpm.kernels import compose
    digest = K.DIGEST
    if locked or compose.is_compiled(digest):
        _compile(K, sampler, S, TP, A, rng_state, term_out, full)
        return
    with compose.compiling(digest):
        _compile(K, sampler, S, TP, A, rng_state, term_out, full)
        compose.mark_compiled(digest)


def _compile(K, sampler, S, TP, A, rng_state, term_out, full) -> None:
    import numba
    K.set_pixels(np.zeros(0, dtype=np.int64), np.int32(0), S, TP)
    stats = np.zeros(4, dtype=np.int64)
    state = rng_state.copy()
    if getattr(K, "EXACT_STREAMS", False) and not hasattr(K, "packed"):   # the raw generic exact module
        from cpm.kernels.generic import stream_pair
        state = stream_pair(state)
    # the samplers' one compiled entry point each, with zero MCS (sweep_*/sweeps_* are Python
    # wrappers of them; with 0 MCS nothing reads the state, which may be stand_in's 1-element arrays)
    if sampler == "exact":
        trace = np.zeros((0, 10), dtype=np.float64)
        K.run_exact(0, 0, False, 0, 0, S, TP, A, state, term_out, trace, stats)
    else:
        K.run_boundary(0, 0, False, 0, S, TP, A, state, term_out, stats)
    mod = getattr(K, "module", K)
    ty = numba.typeof
    if sampler == "boundary":                    # initializers and type changes call it (small)
        mod.rebuild_boundary.compile((ty(S),))
    if full:
        tp = K.packed(TP) if hasattr(K, "packed") else TP
        i8, i4 = numba.int64, numba.int32
        mod.evaluate.compile((i8, i8, i4, i4, ty(S), ty(tp), ty(A), ty(term_out)))
        mod.constraint_value.compile((i8, i4, i4, ty(S), ty(tp)))


def stand_in(obj):
    """Arrays replaced by zero arrays of the same dtype and ndim, shape (1, ...): the same numba
    types, so compiling for them is compiling for the real ones, and the zero-work calls of
    ``compile_entry_points`` read nothing past element 0 (an empty active-pair set)."""
    if isinstance(obj, np.ndarray):
        return np.zeros((1,) * obj.ndim, dtype=obj.dtype)
    if isinstance(obj, tuple):
        return tuple(stand_in(o) for o in obj)
    return obj


def spawn(digest: str, module_path: Path, sampler: str, S, TP, A, rng_state, term_out) -> bool:
    """Compile module ``digest`` in a detached low-priority process (at most one per digest
    at a time: a lock file).  Returns False when one is already running."""
    from cpm.kernels import compose
    d = compose._cache_dir()
    if not compose.try_lock(digest):
        return False
    args = d / f"k_{digest}.args.pkl"
    tmp = args.with_suffix(f".{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        pickle.dump((digest, str(module_path), sampler) + stand_in((S, TP, A)) + (rng_state, term_out), f)
    os.replace(tmp, args)
    root = str(Path(__file__).resolve().parents[2])            # the folder holding the cpm package
    env = dict(os.environ, CPM_KERNEL="specialised",
               PYTHONPATH=os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH")) if p))
    try:
        p = subprocess.Popen([sys.executable, "-m", "cpm.kernels.warm", str(args)], env=env, start_new_session=True,
                             stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except BaseException:
        compose.unlock(digest)
        raise
    if getattr(p, "pid", None):
        compose.set_lock_owner(digest, p.pid)     # the lock lives as long as the compiling process
    return True


# The lock name of the background ``cpm warmup`` (spawn_warmup): one at a time per cache folder.
WARMUP_LOCK = "generic-warmup"


def spawn_warmup() -> bool:
    """Compile every generic kernel (what ``cpm warmup`` does: both samplers, so that later new
    term sets start at once whichever sampler they use) in a detached low-priority process;
    False when one is already running."""
    from cpm.kernels import compose
    if not compose.try_lock(WARMUP_LOCK):
        return False
    root = str(Path(__file__).resolve().parents[2])            # the folder holding the cpm package
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH")) if p))
    try:
        p = subprocess.Popen([sys.executable, "-m", "cpm.kernels.warm", "--generic"], env=env, start_new_session=True,
                             stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except BaseException:
        compose.unlock(WARMUP_LOCK)
        raise
    if getattr(p, "pid", None):
        compose.set_lock_owner(WARMUP_LOCK, p.pid)
    return True


# The generic kernels (cpm/kernels/generic.py), one per sampler: (sampler, random stream, a
# CompuCell3D version with that stream, label).  The exact one serves both exact streams
# (compose.EXACT_STREAMS).  `cpm warmup` (cpm/cli/warmup.py) compiles these.
GENERIC_KERNELS = (
    ("boundary", "fast", "4.8.0", "boundary sampler (xoshiro256**)"),
    ("exact", "mt", "4.8.0", "exact sampler (MersenneTwister, CompuCell3D >= 4.3, and Knuth's Legacy "
                             "generator, older versions)"),
)


def queries_marker(digest: str) -> str:
    """The marker name saying that ``digest``'s Python-side queries are compiled too."""
    return f"{digest}.queries"


def warm_generic(sampler: str, version: str, queries: bool = False):
    """Compile (or load) the generic kernel for one sampler on a one-term model (8x8, Volume);
    returns (rng kind, seconds, was it compiled before)."""
    import time
    from cpm.kernels import compose
    from cpm.model.spec import CellTypeSpec, ModelSpec, PluginSpec, PottsSpec, VolumeParams
    from cpm.simulation import Simulation
    model = ModelSpec(potts=PottsSpec(dim=(8, 8, 1), temperature=10.0),
                      cell_types=[CellTypeSpec(0, "Medium"), CellTypeSpec(1, "A")],
                      plugins=[PluginSpec("Volume", VolumeParams(mode="global", target=4.0, lambda_=1.0))])
    old = os.environ.get("CPM_KERNEL")
    os.environ["CPM_KERNEL"] = "generic"
    try:
        sim = Simulation(model, sampler=sampler, seed=1, cc3d_version=version)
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


def _warm_generic() -> int:
    from cpm.kernels import compose
    try:
        for sampler, _, version, _ in GENERIC_KERNELS:
            warm_generic(sampler, version)
    finally:
        compose.unlock(WARMUP_LOCK)
    return 0


def main(argv=None) -> int:
    from cpm.kernels import compose
    argv = argv or sys.argv[1:]
    try:
        os.nice(10)
    except OSError:
        pass
    if argv[0] == "--generic":
        return _warm_generic()
    path = Path(argv[0])
    try:
        with open(path, "rb") as f:
            digest, module_path, sampler, S, TP, A, rng_state, term_out = pickle.load(f)
        mod = compose.import_path(digest, module_path)
        compile_entry_points(mod, sampler, S, TP, A, rng_state, term_out, locked=True)
        compose.mark_compiled(digest)
    finally:
        path.unlink(missing_ok=True)
        compose.unlock(path.name.split('.')[0][2:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
