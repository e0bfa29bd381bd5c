"""Replicates of the protocell model: K runs of T actuation cycles, spread over processes.

The one function the evolution code needs::

    from cpm.protocell import evaluate
    ev = evaluate("5350305554554405444054044", runs=4, cycles=10, seed=1)
    ev.F, ev.D_um, ev.sigma_deg, ev.vectors          # Eq. 6 fitness, D, σ, (K, 2) array

* Each run is one lattice: by default one walled zone of side ``zone`` (400 px, the
  authors' value) holding one replicate; ``zones_per_lattice`` = 4, 9, ... packs that many
  replicates into one lattice as the authors did (a g×g grid of zones).  The boundary
  sampler's cost follows the cell boundaries, not the lattice area, so both give the same
  statistics (docs/protocell.md shows the comparison) and one zone per lattice is the default.
* Seeds: lattice ``l`` of an evaluation uses ``cpm.rng.derive_seed(seed, l)``; runs are
  independent, so the results do not depend on ``jobs`` (the number of processes).
* Per process the model file is parsed once (:func:`model_spec`), the kernels are compiled
  once (cached on disk and in the process by ``cpm.kernels.compose``) and every run gets a
  fresh ``Simulation`` with the genome's cells written directly (no PIF file).
* Processes: ``jobs`` worker processes (default: all cores) from one pool kept for the
  life of the calling process (forked after the parent has loaded the kernels, so workers
  start warm); ``jobs=1`` runs in the calling process.  Pass ``executor=`` to use your own
  ``concurrent.futures`` executor.  Everything crossing the process boundary is plain
  data (:class:`RunTask` in, :class:`RunResult` out), so it pickles.
* :func:`evaluate_many` spreads the runs of many genomes over the same pool (one GA
  generation in one call).

The runs use the project's own steppables (models/protocell/Simulation/
protocellSteppables.py), i.e. the same code ``cpm run protocell.cc3d`` runs.
"""
from __future__ import annotations

import atexit
import dataclasses
import importlib.util
import math
import os
import time
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Callable, Iterable, Optional, Sequence

import numpy as np

from cpm.resources import protocell_file
from cpm.rng import derive_seed
from cpm.tasks import InlineExecutor, Task, process_pool
from cpm.tasks import run_tasks as _run

from . import metrics as M
from .resolution import check_resolution, rescale_model, steppable_params
from .genome import (DEFAULT_ZONE, Genome, GenomeError, build_layout, check_layout, check_scale, pif_boxes,
                     resolve_genome, zones_grid)

PROJECT_DIR = str(protocell_file())     # packaged with cpm (cpm/resources.py; models/protocell in the repository)
PROJECT_FILE = os.path.join(PROJECT_DIR, "protocell.cc3d")
MODEL_XML = os.path.join(PROJECT_DIR, "Simulation", "protocell.xml")
STEPPABLES_PY = os.path.join(PROJECT_DIR, "Simulation", "protocellSteppables.py")
PROJECT_VERSION = "4.2.4"              # what protocell.cc3d declares
PERIOD = 100
CYCLE_MCS = 400


def steps_for_cycles(cycles: int) -> int:
    """((2 + 2)·T + 1)·100 MCS for T actuation cycles (T = 10: 4100)."""
    return ((2 + 2) * int(cycles) + 1) * PERIOD


# ---------------------------------------------------------------------- per-process caches
_MODELS: dict = {}
_STEPPABLE_MODULE = None


def model_spec(version: Optional[str] = None, path: str = PROJECT_FILE):
    """The parsed model (cached per process and version).  ``version`` None = the project's 4.2.4."""
    key = (os.path.abspath(path), version or PROJECT_VERSION)
    m = _MODELS.get(key)
    if m is None:
        import warnings
        from cc3dml.parse import load_model
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m = load_model(path, cc3d_version=key[1])
        _MODELS[key] = m
    return m


def steppable_module():
    """The project's steppables module, imported once per process (with the cc3d aliases)."""
    global _STEPPABLE_MODULE
    if _STEPPABLE_MODULE is None:
        from steppables.compat import aliases
        with aliases():
            spec = importlib.util.spec_from_file_location("cpm_protocell_steppables", STEPPABLES_PY)
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
        _STEPPABLE_MODULE = mod
    return _STEPPABLE_MODULE


# ---------------------------------------------------------------------- one run
@dataclass(frozen=True)
class RunTask:
    """One lattice: ``n_used`` replicates of ``genome`` (plain data; pickles)."""
    genome: str
    cycles: int
    seed: int
    index: int = 0
    layout: str = "cartesian"
    scale: int = 1
    zone: int = DEFAULT_ZONE
    zones_per_lattice: int = 1
    n_used: int = 1
    cc3d_version: Optional[str] = None
    sampler: str = "boundary"
    vectorised: bool = True
    count_violations: bool = False          # exact sampler + per-attempt record (slow): violating copies
    connectivity_check_every: int = 0
    resolution: int = 1                     # pixels per µm (cpm.protocell.resolution); 1: the paper's
    length_constraint_float32: Optional[bool] = None   # None: as the version; True/False forces it
    tag: object = None                      # caller's label (evaluate_many)


@dataclass
class RunResult:
    index: int
    seed: int
    vectors: np.ndarray                     # (n_used, 2) final − initial per zone
    initial: np.ndarray                     # (n_used, 2)
    final: np.ndarray
    track_mcs: list
    tracks: np.ndarray                      # (n_used, n_samples, 2) every 400 MCS (from MCS 0)
    n_cells: int                            # Protocells alive at the end
    wall_seconds: float                     # the whole run in its process (setup included)
    loop_seconds: float                     # the MCS loop
    sweep_seconds: float                    # inside the Metropolis kernel
    steppable_seconds: dict                 # per steppable class, inside step()
    setup_seconds: float
    accepted: int
    evaluated: int
    violations: Optional[dict] = None       # count_violations: {"accepted": n, "evaluated_violating": m, ...}
    disconnected: list = field(default_factory=list)
    tag: object = None
    pid: int = 0


class _ViolationCounter:
    """Stands in for the trace writer of the exact sampler: counts, per attempt the kernel
    records, the accepted copies whose Connectivity ΔE was non-zero (a local break)."""

    def __init__(self, sim, rows: int = 1 << 15):
        names = [tk.name for tk in sim.term_kernels]
        self.col = 9 + names.index("Connectivity") if "Connectivity" in names else None
        self.buffer = np.zeros((rows, 10 + len(sim.term_out)), dtype=np.float64)
        self.accepted_violating = 0
        self.evaluated_violating = 0
        self.evaluated = 0
        self.accepted = 0

    def write(self, rows):
        self.evaluated += len(rows)
        acc = rows[:, 7] != 0
        self.accepted += int(acc.sum())
        if self.col is not None:
            v = rows[:, self.col] != 0
            self.evaluated_violating += int(v.sum())
            self.accepted_violating += int((v & acc).sum())

    def close(self):
        pass

    def summary(self) -> dict:
        return {"accepted_violating": self.accepted_violating, "evaluated_violating": self.evaluated_violating,
                "accepted": self.accepted, "evaluated": self.evaluated}


def build_simulation(task: RunTask):
    """(Simulation, steppables, layout) for one task: the cached model with this task's lattice,
    steps and cells, and fresh instances of the project's steppables."""
    from cpm.io.initializers import apply_pif_boxes
    from cpm.simulation import Simulation
    genome = Genome.parse(task.genome)
    r = task.resolution
    lay = build_layout(genome, task.zone, task.scale, task.layout, task.zones_per_lattice, task.n_used, r)
    base = rescale_model(model_spec(task.cc3d_version), r)
    potts = dataclasses.replace(base.potts, dim=lay.dims, steps=steps_for_cycles(task.cycles), random_seed=None)
    model = dataclasses.replace(base, potts=potts, initializers=[])
    sampler = "exact" if task.count_violations else task.sampler
    sim = Simulation(model, sampler=sampler, seed=task.seed, cc3d_version=task.cc3d_version or PROJECT_VERSION,
                     length_constraint_float32=task.length_constraint_float32)
    sim.warm_up()
    apply_pif_boxes(sim, pif_boxes(lay))
    mod = steppable_module()
    params = {"zone": task.zone, "vectorised": task.vectorised, "cycles": None,
              "connectivity_check_every": task.connectivity_check_every}
    if r != 1:
        scaled = steppable_params(mod.PARAMETERS, r)
        params.update({k: v for k, v in scaled.items() if v != mod.PARAMETERS[k]})
    stp = [mod.ConstraintInitializerSteppable(frequency=1, params=params),
           mod.ActuationSteppable(frequency=10, params=params),
           mod.LinkUpdaterSteppable(frequency=10, params=params),
           mod.RecordSteppable(frequency=100, params=params)]
    return sim, stp, lay


def run_task(task: RunTask) -> RunResult:
    """Run one lattice (in this process) and measure it."""
    from steppables import run_steppables
    t0 = time.perf_counter()
    sim, stp, lay = build_simulation(task)
    counter = None
    if task.count_violations:
        counter = _ViolationCounter(sim)
        sim._trace = counter               # the exact sampler's per-attempt record, kept in memory
    timing = {type(s).__name__: 0.0 for s in stp}

    def timed(s):
        fn = s.step
        name = type(s).__name__

        def step(mcs):
            t = time.perf_counter()
            fn(mcs)
            timing[name] += time.perf_counter() - t
        return step

    for s in stp:
        if type(s).__name__ != "ConstraintInitializerSteppable":
            s.step = timed(s)
    t_setup = time.perf_counter() - t0
    res = run_steppables(sim, stp)
    rec = stp[-1]
    n = task.n_used
    um = 1.0 / task.resolution                # pixels → µm
    initial = np.asarray(rec.initial, dtype=np.float64)[:n] * um
    final = np.asarray(rec.final, dtype=np.float64)[:n] * um
    tracks = np.stack([np.asarray(t)[:n] for t in rec.zone_tracks], axis=1) * um if rec.zone_tracks else \
        np.zeros((n, 0, 2))
    from cpm.cells import ALIVE, TYPE
    ci = sim.cells.ci
    n_cells = int(((ci[:sim.cells.next_id, ALIVE] != 0) & (ci[:sim.cells.next_id, TYPE] == rec.PROTOCELL)).sum())
    if counter is not None:
        sim._trace = None
    return RunResult(index=task.index, seed=task.seed, vectors=final - initial, initial=initial, final=final,
                     track_mcs=list(rec.track_mcs), tracks=tracks, n_cells=n_cells,
                     wall_seconds=time.perf_counter() - t0, loop_seconds=float(res.seconds),
                     sweep_seconds=float(sim.sweep_seconds), steppable_seconds=timing, setup_seconds=t_setup,
                     accepted=int(sim.stats.accepted), evaluated=int(sim.stats.evaluated),
                     violations=None if counter is None else counter.summary(),
                     disconnected=list(rec.disconnected), tag=task.tag, pid=os.getpid())


# ---------------------------------------------------------------------- processes
_POOLS: dict = {}
_WARM: set = set()


def warm_up(cc3d_version: Optional[str] = None, sampler: str = "boundary") -> float:
    """Load (or compile) the kernels and the steppables in this process; seconds taken."""
    key = (cc3d_version or PROJECT_VERSION, sampler)
    if key in _WARM:
        return 0.0
    t0 = time.perf_counter()
    task = RunTask(genome="4" + "0" * 24, cycles=0, seed=1, zone=64, cc3d_version=cc3d_version, sampler=sampler)
    build_simulation(task)
    steppable_module()
    from cpm.protocell import fastpath
    from cpm.simulation import Simulation  # noqa: F401
    fastpath._components(np.zeros(4, dtype=np.int32), 2, 2, np.zeros(1, dtype=np.uint8), 1)
    _WARM.add(key)
    return time.perf_counter() - t0


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:                     # pragma: no cover
        return max(1, os.cpu_count() or 1)


def _worker_init():
    # a worker forked from a warm parent has everything loaded already; a spawned one loads here
    warm_up()


def pool(jobs: Optional[int] = None) -> Executor:
    """The process pool for ``jobs`` workers, created on first use and kept (shut down at exit)."""
    jobs = default_jobs() if jobs is None else int(jobs)
    ex = _POOLS.get(jobs)
    if ex is None:
        warm_up()
        ex = process_pool(jobs, initializer=_worker_init)
        _POOLS[jobs] = ex
    return ex


def shutdown_pools():
    for ex in _POOLS.values():
        ex.shutdown(wait=False, cancel_futures=True)
    _POOLS.clear()


atexit.register(shutdown_pools)


def executor_for(tasks: Sequence[RunTask], jobs: Optional[int] = None, executor: Optional[Executor] = None):
    """The executor :func:`run_tasks` uses: ``executor`` if given, this process for ``jobs`` 1 or one
    task (kernels loaded here first), else the kept pool of ``jobs`` processes."""
    jobs = default_jobs() if jobs is None else int(jobs)
    if executor is not None:
        return executor
    if jobs <= 1 or len(tasks) <= 1:
        for t in tasks:
            warm_up(t.cc3d_version, "exact" if t.count_violations else t.sampler)
        return InlineExecutor()
    return pool(jobs)


def run_tasks(tasks: Sequence[RunTask], jobs: Optional[int] = None, executor: Optional[Executor] = None,
              progress: Optional[Callable[[int, int], None]] = None, store=None) -> list:
    """Run tasks through :func:`cpm.tasks.run_tasks` (in order of completion internally),
    returning results in task order.  ``progress(done, total)`` after each run; ``store`` (a
    :mod:`cpm.tasks` store of :func:`encode_result` values) keeps them on disk, keyed by
    :func:`task_key`."""
    tasks = list(tasks)
    if not tasks:
        return []
    keyed = [Task(task_key(t) if store is not None else str(k), run_task, (t,)) for k, t in enumerate(tasks)]
    def tick(t):
        if t.done > t.cached:
            progress(t.done, t.total)
    got = _run(keyed, executor_for(tasks, jobs, executor), store=store, progress=tick if progress else None)
    return [got[t.key] for t in keyed]


def task_key(t: RunTask) -> str:
    """A file-name safe key naming everything a run's result depends on (the tag excluded)."""
    d = dataclasses.asdict(t)
    d.pop("tag")
    text = ",".join(f"{k}={d[k]}" for k in sorted(d))
    import hashlib
    return f"run-{t.genome}-s{t.seed}-{hashlib.sha256(text.encode()).hexdigest()[:16]}"


def encode_result(r: RunResult) -> dict:
    """A RunResult as JSON (arrays as shape + row-major values: float64 round-trips exactly)."""
    d = {}
    for f in dataclasses.fields(r):
        v = getattr(r, f.name)
        d[f.name] = {"shape": list(v.shape), "values": v.ravel().tolist()} if isinstance(v, np.ndarray) else v
    return d


def decode_result(d: dict) -> RunResult:
    kw = {}
    for f in dataclasses.fields(RunResult):
        v = d[f.name]
        if f.name in ("vectors", "initial", "final", "tracks"):
            v = np.asarray(v["values"], dtype=np.float64).reshape(v["shape"])
        elif f.name == "disconnected":
            v = [tuple(x) for x in v]
        kw[f.name] = v
    return RunResult(**kw)


# ---------------------------------------------------------------------- evaluations
@dataclass
class Evaluation:
    """The K runs of one genome and the paper's metrics over them (plain data; pickles)."""
    genome: str
    name: Optional[str]
    runs: int
    cycles: int
    layout: str
    scale: int
    zone: int
    zones_per_lattice: int
    cc3d_version: str
    seed: int
    vectors: np.ndarray                   # (K, 2) µm
    tracks: np.ndarray                    # (K, n_samples, 2) absolute positions every 400 MCS
    track_mcs: list
    metrics: M.Metrics
    seconds: float                        # wall time of the evaluation
    run_results: list = field(default_factory=list)

    # the numbers the GA and the CLI read
    @property
    def F(self) -> float:
        return self.metrics.F

    @property
    def D_um(self) -> float:
        return self.metrics.D_um

    @property
    def sigma_deg(self) -> float:
        return self.metrics.sigma_deg

    @property
    def sigma_circular_deg(self) -> float:
        return self.metrics.sigma_circular_deg

    @property
    def mean_direction_deg(self) -> float:
        return self.metrics.mean_direction_deg

    def timing(self) -> dict:
        """Seconds summed over runs: whole runs, MCS loops, Metropolis kernel, steppables."""
        rr = self.run_results
        st: dict = {}
        for r in rr:
            for k, v in r.steppable_seconds.items():
                st[k] = st.get(k, 0.0) + v
        loop = sum(r.loop_seconds for r in rr)
        sweep = sum(r.sweep_seconds for r in rr)
        stp = sum(st.values())
        return {"wall": self.seconds, "runs_total": sum(r.wall_seconds for r in rr), "loop": loop, "sweeps": sweep,
                "steppables": stp, "steppables_by_class": st, "setup": sum(r.setup_seconds for r in rr),
                "python_share_of_loop": (loop - sweep) / loop if loop > 0 else float("nan"),
                "steppable_share_of_loop": stp / loop if loop > 0 else float("nan")}

    def to_dict(self, full: bool = False) -> dict:
        d = {"genome": self.genome, "name": self.name, "runs": self.runs, "cycles": self.cycles,
             "layout": self.layout, "scale": self.scale, "zone": self.zone,
             "zones_per_lattice": self.zones_per_lattice, "cc3d_version": self.cc3d_version, "seed": self.seed,
             **self.metrics.to_dict(), "vectors": self.vectors.tolist(), "seconds": self.seconds}
        d["timing"] = self.timing()
        if full:
            rr = self.run_results
            d["initial"] = np.concatenate([r.initial for r in rr])[:self.runs].tolist() if rr else []
            d["final"] = np.concatenate([r.final for r in rr])[:self.runs].tolist() if rr else []
            d["track_mcs"] = list(self.track_mcs)
            d["tracks"] = self.tracks.tolist()
            d["n_cells"] = [r.n_cells for r in self.run_results]
            v = [r.violations for r in self.run_results if r.violations]
            if v:
                d["violations"] = {k: sum(x[k] for x in v) for k in v[0]}
            dis = [r.disconnected for r in self.run_results if r.disconnected]
            if dis:
                d["disconnected"] = dis
        return d


def _tasks_for(genome: Genome, runs: int, cycles: int, seed: int, layout: str, scale: int, zone: int,
               zones_per_lattice: int, cc3d_version, sampler: str, vectorised: bool, count_violations: bool,
               connectivity_check_every: int, tag=None, resolution: int = 1) -> list:
    g = zones_grid(zones_per_lattice)
    per = g * g
    tasks = []
    n_lat = math.ceil(runs / per)
    for l in range(n_lat):
        used = min(per, runs - l * per)
        tasks.append(RunTask(genome=str(genome), cycles=int(cycles), seed=derive_seed(seed, l), index=l,
                             layout=layout, scale=scale, zone=int(zone), zones_per_lattice=per, n_used=used,
                             cc3d_version=cc3d_version, sampler=sampler, vectorised=vectorised,
                             count_violations=count_violations, connectivity_check_every=connectivity_check_every,
                             resolution=resolution, tag=tag))
    return tasks


def _collect(genome: Genome, name, runs, cycles, seed, layout, scale, zone, zones_per_lattice, cc3d_version,
             results: list, seconds: float) -> Evaluation:
    results = sorted(results, key=lambda r: r.index)
    vec = np.concatenate([r.vectors for r in results], axis=0)[:runs] if results else np.zeros((0, 2))
    tracks = np.concatenate([r.tracks for r in results], axis=0)[:runs] if results else np.zeros((0, 0, 2))
    mcs = results[0].track_mcs if results else []
    return Evaluation(genome=str(genome), name=name, runs=int(runs), cycles=int(cycles), layout=layout, scale=scale,
                      zone=int(zone), zones_per_lattice=int(zones_per_lattice),
                      cc3d_version=cc3d_version or PROJECT_VERSION, seed=int(seed), vectors=vec, tracks=tracks,
                      track_mcs=mcs, metrics=M.summarize(vec, cycles), seconds=seconds, run_results=results)


def _check(runs, cycles, layout, scale, zone, genome=None, zones_per_lattice=1, resolution=1):
    if int(runs) < 1:
        raise GenomeError(f"runs must be >= 1, got {runs}")
    if int(cycles) < 1:
        raise GenomeError(f"cycles must be >= 1 (the initial position is taken at MCS 100), got {cycles}")
    if genome is not None:                     # validate here, not in a worker
        build_layout(genome, zone, scale, layout, zones_per_lattice, 1, resolution)
    return check_layout(layout), check_scale(scale), int(zone)


def replicate_tasks(genome, runs: int, cycles: int, *, seed: int, layout: str = "cartesian", scale: int = 1,
                    zone: int = DEFAULT_ZONE, zones_per_lattice: int = 1, cc3d_version: Optional[str] = None,
                    sampler: str = "boundary") -> list:
    """The RunTasks :func:`evaluate` runs for these settings (none for a genome without cells): a
    caller that schedules runs itself (the GA: every run of a generation is one task) gets the same
    runs, and :func:`replicate_vectors` of their results gives :func:`evaluate`'s vectors."""
    g, _ = resolve_genome(genome)
    layout, scale, zone = _check(runs, cycles, layout, scale, zone, g, zones_per_lattice)
    if g.n_cells == 0:
        return []
    return _tasks_for(g, int(runs), cycles, seed, layout, scale, zone, zones_per_lattice, cc3d_version, sampler,
                      True, False, 0)


def run_replicate(task: RunTask) -> dict:
    """One RunTask's result as a small JSON record (a worker's answer in the GA's journal)."""
    r = run_task(task)
    return {"replicate": True, "index": int(r.index), "vectors": np.asarray(r.vectors).tolist(),
            "seconds": float(r.wall_seconds)}


def replicate_vectors(records: Sequence[dict], runs: int) -> np.ndarray:
    """(runs, 2) vectors of :func:`run_replicate` records, in run order (as :func:`evaluate`)."""
    recs = sorted(records, key=lambda r: r["index"])
    if not recs:
        return np.zeros((int(runs), 2))
    return np.concatenate([np.asarray(r["vectors"], dtype=np.float64).reshape(-1, 2) for r in recs])[:int(runs)]


def evaluate(genome, runs: int = 4, cycles: int = 10, *, layout: str = "cartesian", scale: int = 1,
             zone: int = DEFAULT_ZONE, zones_per_lattice: int = 1, cc3d_version: Optional[str] = None,
             seed: int = 0, jobs: Optional[int] = None, executor: Optional[Executor] = None,
             sampler: str = "boundary", vectorised: bool = True, count_violations: bool = False,
             connectivity_check_every: int = 0, resolution: int = 1,
             progress: Optional[Callable[[int, int], None]] = None) -> Evaluation:
    """K = ``runs`` runs of T = ``cycles`` actuation cycles of one genome; the paper's metrics.

    ``genome``: a genome string (codes 0/3/4/5 or letters N/P/E/L), a :class:`Genome`, or a
    name from models/protocell/genomes.yaml.  ``cc3d_version``: CompuCell3D semantics (None:
    the project's 4.2.4; "4.8" for no MCS-0 sweep and Connectivity penalty 64).  ``seed``:
    master seed; run l's seed is ``derive_seed(seed, l)``.  ``jobs``: worker processes (None:
    all cores; 1: this process).  Returns an :class:`Evaluation` (``.F``, ``.D_um``,
    ``.sigma_deg``, ``.vectors`` ...).  A genome with no cells gives zero vectors without
    simulating.  ``resolution``: pixels per µm (1: the paper's 10 px cells; 2: 20 px cells with the
    energy parameters rescaled, see cpm.protocell.resolution; the default zone scales with it);
    vectors and tracks are always in µm."""
    t0 = time.perf_counter()
    g, name = resolve_genome(genome)
    resolution = check_resolution(resolution)
    if zone == DEFAULT_ZONE:
        zone = DEFAULT_ZONE * resolution
    layout, scale, zone = _check(runs, cycles, layout, scale, zone, g, zones_per_lattice, resolution)
    if g.n_cells == 0:
        z = np.zeros((int(runs), 2))
        return Evaluation(str(g), name, int(runs), int(cycles), layout, scale, zone, int(zones_per_lattice),
                          cc3d_version or PROJECT_VERSION, int(seed), z, np.zeros((int(runs), 0, 2)), [],
                          M.summarize(z, cycles), time.perf_counter() - t0, [])
    tasks = _tasks_for(g, int(runs), cycles, seed, layout, scale, zone, zones_per_lattice, cc3d_version, sampler,
                       vectorised, count_violations, connectivity_check_every, resolution=resolution)
    results = run_tasks(tasks, jobs=jobs, executor=executor, progress=progress)
    return _collect(g, name, runs, cycles, seed, layout, scale, zone, zones_per_lattice, cc3d_version, results,
                    time.perf_counter() - t0)


def evaluate_many(genomes: Iterable, runs: int = 4, cycles: int = 10, *, seeds: Optional[Sequence[int]] = None,
                  seed: int = 0, jobs: Optional[int] = None, executor: Optional[Executor] = None,
                  progress: Optional[Callable[[int, int], None]] = None, **kw) -> list:
    """:func:`evaluate` for several genomes at once, all runs in one pool (load-balanced).

    Genome i uses master seed ``seeds[i]`` if given, else ``derive_seed(seed, i)``; the other
    keywords are those of :func:`evaluate`.  Returns Evaluations in input order."""
    t0 = time.perf_counter()
    layout, scale, zone = _check(runs, cycles, kw.pop("layout", "cartesian"), kw.pop("scale", 1),
                                 kw.pop("zone", DEFAULT_ZONE))
    zpl = int(kw.pop("zones_per_lattice", 1))
    version = kw.pop("cc3d_version", None)
    sampler = kw.pop("sampler", "boundary")
    vect = kw.pop("vectorised", True)
    cv = kw.pop("count_violations", False)
    cce = kw.pop("connectivity_check_every", 0)
    if kw:
        raise TypeError(f"evaluate_many: unexpected keyword(s) {', '.join(kw)}")
    items = []
    tasks = []
    for i, gen in enumerate(genomes):
        g, name = resolve_genome(gen)
        _check(runs, cycles, layout, scale, zone, g, zpl)
        s = int(seeds[i]) if seeds is not None else derive_seed(seed, i)
        items.append((g, name, s))
        if g.n_cells:
            tasks += _tasks_for(g, int(runs), cycles, s, layout, scale, zone, zpl, version, sampler, vect, cv, cce,
                                tag=i)
    results = run_tasks(tasks, jobs=jobs, executor=executor, progress=progress)
    by: dict = {}
    for r in results:
        by.setdefault(r.tag, []).append(r)
    out = []
    secs = time.perf_counter() - t0
    for i, (g, name, s) in enumerate(items):
        out.append(_collect(g, name, runs, cycles, s, layout, scale, zone, zpl, version, by.get(i, []), secs)
                   if g.n_cells else evaluate(g, runs, cycles, layout=layout, scale=scale, zone=zone,
                                              cc3d_version=version, seed=s, jobs=1))
    return out
