"""``cpm evolve``: the paper's genetic algorithm over protocell morphologies, resumable.

    from cpm.evolution.evolve import load_config, run
    cfg = load_config("models/protocell/evolve.yaml", overrides={"generations": 5})
    run(cfg, "out/evo", workers=2)

* Configuration (models/protocell/evolve.yaml; every key optional, see :data:`DEFAULTS`):
  population sizes, mutation rate, genome side / codes / proportions, parent alignment,
  evaluation settings (K runs of T cycles, layout, scale, zone, ...), whether survivors are
  re-evaluated with new seeds each generation (``survivor_fitness: reevaluate``, as the
  authors did) or keep their fitness (``keep``), and the fitness function
  (``simulation``, ``stub`` — a cheap deterministic stand-in for tests — or ``module:function``).
* Seeds: the GA's draws come from ``numpy.random.Generator(PCG64(seed))``; individual i of
  generation g is evaluated with master seed ``derive_seed(derive_seed(seed, g), i)`` (run l
  of it with ``derive_seed(that, l)``), so results do not depend on the number or kind of
  workers.
* Evaluation goes through a ``concurrent.futures.Executor``: processes (``--workers N``,
  default all cores), ``--workers 1`` in this process, or a ``dask.distributed`` cluster
  (``--scheduler ADDRESS``; dask is optional: ``pip install cpm[dask]``).
* After every generation ``checkpoint.json`` is replaced atomically (temp file +
  ``os.replace``): history of every generation (population, roles, seeds, F, D, σ, per-run
  vectors), the next population and the generator's ``bit_generator.state``.  Finished
  evaluations of the generation in progress are appended to ``partial.jsonl`` as they
  arrive, so a run killed mid-generation loses only the evaluations in flight.  ``--resume
  DIR`` continues to exactly the result of an uninterrupted run.
* Outputs: ``generations.csv``, ``best.csv``, ``evolve.log``, ``fig5_fitness.png``,
  ``fig9_composition.png``, ``best_morphologies.png`` (:func:`plot` redraws them).
"""
from __future__ import annotations

import csv
import importlib
import io
import json
import math
import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from typing import Callable, Optional

import numpy as np

from cpm.rng import derive_seed

from . import ga
from .genome import CODES, STATE_OF_CODE, Genome, GenomeError, check_layout, check_scale

CHECKPOINT = "checkpoint.json"
PARTIAL = "partial.jsonl"
CONFIG_OUT = "config.json"
FITNESS_ENV = "CPM_EVOLVE_FITNESS"        # overrides the config's fitness (tests: "stub")


class ConfigError(ValueError):
    """A bad evolution configuration (the message names the key and the allowed values)."""


DEFAULTS = {
    "seed": 0,
    "population": 32,
    "survivors": 6,
    "children": 13,
    "random": 13,
    "mutation": 0.01,
    "generations": 50,
    "side": 5,
    "codes": [0, 3, 4, 5],
    "proportions": [0.25, 0.25, 0.25, 0.25],
    "align": "none",
    "survivor_fitness": "reevaluate",
    "fitness": "simulation",
    "runs": 4,
    "cycles": 10,
    "layout": "cartesian",
    "scale": 1,
    "zone": 400,
    "zones_per_lattice": 1,
    "cc3d_version": None,
    "sampler": "boundary",
    "stub_delay": 0.0,
}
SURVIVOR_MODES = ("reevaluate", "keep")
FITNESS_NAMES = ("simulation", "stub")
SAMPLERS = ("boundary", "exact")
CC3D_VERSIONS = (None, "4.2.4", "4.8")


# ---------------------------------------------------------------------- configuration
def _int(cfg, key, lo=None):
    v = cfg[key]
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) and not (isinstance(v, float) and v.is_integer()):
        raise ConfigError(f"{key}: {v!r} must be an integer" + (f" >= {lo}" if lo is not None else ""))
    v = int(v)
    if lo is not None and v < lo:
        raise ConfigError(f"{key}: {v} must be an integer >= {lo}")
    cfg[key] = v
    return v


def validate(raw: dict) -> dict:
    """A complete, checked configuration (a new dict) from ``raw``; raises :class:`ConfigError`."""
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(f"an evolution config is a mapping of keys ({', '.join(DEFAULTS)}), got "
                          f"{type(raw).__name__}")
    raw = dict(raw)
    ev = raw.pop("evaluation", None)          # nested evaluation settings are accepted too
    if isinstance(ev, dict):
        for k, v in ev.items():
            raw.setdefault(k, v)
    unknown = [k for k in raw if k not in DEFAULTS]
    if unknown:
        raise ConfigError(f"unknown config key(s) {', '.join(map(str, unknown))}; allowed keys: "
                          f"{', '.join(DEFAULTS)}")
    cfg = {**DEFAULTS, **raw}
    for k, lo in (("seed", 0), ("population", 1), ("survivors", 0), ("children", 0), ("random", 0),
                  ("generations", 1), ("side", 1), ("runs", 1), ("cycles", 1), ("zone", 10),
                  ("zones_per_lattice", 1)):
        _int(cfg, k, lo)
    try:
        m = float(cfg["mutation"])
    except (TypeError, ValueError):
        raise ConfigError(f"mutation: {cfg['mutation']!r} must be a probability in [0, 1]") from None
    if not 0.0 <= m <= 1.0:
        raise ConfigError(f"mutation: {m} must be a probability in [0, 1]")
    cfg["mutation"] = m
    codes = cfg["codes"]
    if not isinstance(codes, (list, tuple)) or len(codes) < 2 or any(c not in CODES for c in codes) \
            or len(set(codes)) != len(codes):
        raise ConfigError(f"codes: {codes!r}; allowed values: a list of at least two distinct codes from "
                          f"{list(CODES)} (0 no cell, 3 passive, 4 early, 5 late)")
    cfg["codes"] = [int(c) for c in codes]
    prop = cfg["proportions"]
    if prop is None or (prop == DEFAULTS["proportions"] and len(codes) != 4):
        prop = [1.0 / len(codes)] * len(codes)
    if isinstance(prop, dict):
        try:
            prop = [float(prop.get(c, prop.get(str(c), 0.0))) for c in cfg["codes"]]
        except (TypeError, ValueError):
            raise ConfigError(f"proportions: {cfg['proportions']!r} must map codes to non-negative numbers") from None
    try:
        prop = [float(x) for x in prop]
    except (TypeError, ValueError):
        raise ConfigError(f"proportions: {cfg['proportions']!r} must be non-negative numbers, one per code") from None
    if len(prop) != len(cfg["codes"]) or any(x < 0 for x in prop) or sum(prop) <= 0:
        raise ConfigError(f"proportions: {prop!r}; allowed values: {len(cfg['codes'])} non-negative numbers "
                          f"(one per code {cfg['codes']}) with a positive sum")
    cfg["proportions"] = [x / sum(prop) for x in prop]
    for key, allowed in (("align", ga.ALIGN_MODES), ("survivor_fitness", SURVIVOR_MODES),
                         ("sampler", SAMPLERS)):
        if cfg[key] not in allowed:
            raise ConfigError(f"{key}: {cfg[key]!r}; allowed values: {', '.join(allowed)}")
    if cfg["cc3d_version"] is not None:
        cfg["cc3d_version"] = str(cfg["cc3d_version"])
    if cfg["cc3d_version"] not in CC3D_VERSIONS:
        raise ConfigError(f"cc3d_version: {cfg['cc3d_version']!r}; allowed values: null (the project's 4.2.4), "
                          f"4.2.4, 4.8")
    fit = cfg["fitness"]
    if not isinstance(fit, str) or (fit not in FITNESS_NAMES and ":" not in fit):
        raise ConfigError(f"fitness: {fit!r}; allowed values: {', '.join(FITNESS_NAMES)} or 'module:function'")
    try:
        cfg["layout"] = check_layout(cfg["layout"])
    except GenomeError:
        raise ConfigError(f"layout: {cfg['layout']!r}; allowed values: cartesian, hex") from None
    try:
        cfg["scale"] = check_scale(cfg["scale"])
    except GenomeError:
        raise ConfigError(f"scale: {cfg['scale']!r}; allowed values: 1, 2, 3") from None
    try:
        cfg["stub_delay"] = float(cfg["stub_delay"])
    except (TypeError, ValueError):
        raise ConfigError(f"stub_delay: {cfg['stub_delay']!r} must be a number of seconds") from None
    ga_params(cfg).check()
    return cfg


def ga_params(cfg: dict) -> ga.GAParams:
    return ga.GAParams(population=cfg["population"], survivors=cfg["survivors"], children=cfg["children"],
                       random=cfg["random"], mutation=cfg["mutation"], side=cfg["side"], codes=tuple(cfg["codes"]),
                       proportions=tuple(cfg["proportions"]), align=cfg["align"])


def rescale_counts(cfg: dict, population: int) -> dict:
    """Survivors / children / random scaled to a new population size (same proportions)."""
    old = cfg["population"]
    s = max(2 if cfg["children"] else 0, int(round(population * cfg["survivors"] / old)))
    s = min(s, population)
    c = min(population - s, int(round(population * cfg["children"] / old)))
    return {**cfg, "population": population, "survivors": s, "children": c, "random": population - s - c}


def load_config(path: Optional[str] = None, overrides: Optional[dict] = None) -> dict:
    raw: dict = {}
    if path:
        import yaml
        try:
            with open(path) as f:
                raw = yaml.safe_load(f) or {}
        except FileNotFoundError:
            raise ConfigError(f"config file {path!r} not found") from None
        except yaml.YAMLError as e:
            raise ConfigError(f"config file {path!r} is not valid YAML: {e}") from None
    cfg = validate(raw)
    ov = {k: v for k, v in (overrides or {}).items() if v is not None}
    if "population" in ov and not any(k in ov for k in ("survivors", "children", "random")):
        cfg = rescale_counts(cfg, int(ov.pop("population")))
    cfg = validate({**cfg, **ov})
    env = os.environ.get(FITNESS_ENV)
    if env:
        cfg = validate({**cfg, "fitness": env})
    delay = os.environ.get("CPM_EVOLVE_STUB_DELAY")
    if delay:
        cfg = validate({**cfg, "stub_delay": float(delay)})
    return cfg


# ---------------------------------------------------------------------- fitness functions
def simulation_fitness(genome: str, seed: int, cfg: dict) -> dict:
    """F, D, σ and per-run vectors from K real runs of T cycles (in this process)."""
    from .replicates import evaluate
    ev = evaluate(genome, runs=cfg["runs"], cycles=cfg["cycles"], layout=cfg["layout"], scale=cfg["scale"],
                  zone=cfg["zone"], zones_per_lattice=cfg["zones_per_lattice"], cc3d_version=cfg["cc3d_version"],
                  seed=seed, jobs=1, sampler=cfg["sampler"])
    return {"F": ev.F, "D": ev.D_um, "sigma": ev.sigma_deg, "direction": ev.mean_direction_deg,
            "vectors": np.asarray(ev.vectors).tolist(), "seconds": ev.seconds}


def _stub_hang_gate() -> None:
    """Test hook for kill-and-resume: with CPM_EVOLVE_STUB_HANG_AFTER=N and CPM_EVOLVE_STUB_COUNTER=PATH
    in the environment, each stub evaluation appends one byte to PATH and every evaluation after the
    N-th sleeps (up to 120 s), so a test can SIGKILL a run at a known point instead of racing a timer."""
    n = os.environ.get("CPM_EVOLVE_STUB_HANG_AFTER")
    path = os.environ.get("CPM_EVOLVE_STUB_COUNTER")
    if not n or not path:
        return
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, b".")
    finally:
        os.close(fd)
    if os.path.getsize(path) > int(n):
        time.sleep(120.0)


def stub_fitness(genome: str, seed: int, cfg: dict) -> dict:
    """A cheap deterministic stand-in: per-run vectors whose mean length grows with the number
    of active cells and the early/late balance, plus seed noise (no simulation)."""
    from . import metrics as M
    if cfg.get("stub_delay"):
        time.sleep(cfg["stub_delay"])
    _stub_hang_gate()
    g = Genome.parse(genome)
    e = sum(1 for c in g.codes if c == 4)
    l_ = sum(1 for c in g.codes if c == 5)
    p = sum(1 for c in g.codes if c == 3)
    speed = (e + l_) * (1.0 - abs(e - l_) / max(1, e + l_)) - 0.3 * p
    rng = np.random.default_rng(seed)
    k = cfg["runs"]
    ang = rng.normal(0.3 * (e - l_), 0.6, size=k)
    r = np.maximum(0.0, speed + rng.normal(0.0, 1.0, size=k))
    vec = np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1) if g.n_cells else np.zeros((k, 2))
    m = M.summarize(vec, cfg["cycles"])
    return {"F": m.F, "D": m.D_um, "sigma": m.sigma_deg, "direction": m.mean_direction_deg,
            "vectors": vec.tolist(), "seconds": 0.0}


def resolve_fitness(name: str) -> Callable:
    if name == "simulation":
        return simulation_fitness
    if name == "stub":
        return stub_fitness
    mod, _, fn = name.partition(":")
    try:
        return getattr(importlib.import_module(mod), fn)
    except (ImportError, AttributeError) as e:
        raise ConfigError(f"fitness: {name!r} cannot be imported ({e}); allowed values: "
                          f"{', '.join(FITNESS_NAMES)} or 'module:function'") from None


def evaluate_one(fitness_name: str, genome: str, seed: int, cfg: dict) -> dict:
    """What a worker runs: one individual's K runs (picklable by name for processes and dask)."""
    out = dict(resolve_fitness(fitness_name)(genome, seed, cfg))
    for k in ("F", "D", "sigma", "direction"):
        out[k] = float(out.get(k, float("nan")))
    return out


def individual_seed(master: int, generation: int, index: int) -> int:
    return derive_seed(derive_seed(master, generation), index)


# ---------------------------------------------------------------------- executors
class InlineExecutor(Executor):
    """Runs each call at submit time in this process (``--workers 1``)."""

    def submit(self, fn, *args, **kwargs):
        f: Future = Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as e:          # pragma: no cover - propagated via result()
            f.set_exception(e)
        return f


def max_in_flight(executor: Executor) -> int:
    """Evaluations submitted ahead of their results: one in this process, two per worker process
    (workers never idle while a result is recorded), every individual for a dask cluster."""
    if isinstance(executor, InlineExecutor):
        return 1
    if isinstance(executor, ProcessPoolExecutor):
        return 2 * max(1, executor._max_workers)
    return 1 << 30


def dask_executor(address: str):
    """(executor, closer) for a dask.distributed scheduler address (``local`` starts a LocalCluster
    with two single-threaded worker processes, its dashboard on a free port; the closer shuts the
    client and, for ``local``, the cluster)."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ConfigError("--scheduler needs dask.distributed, which is not installed: "
                          "pip install 'cpm[dask]' (or pip install 'dask[distributed]')") from None
    if address == "local":
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)

        def closer():
            client.close()
            cluster.close()
        return client.get_executor(), closer
    client = Client(address)
    return client.get_executor(), client.close


def make_executor(cfg: dict, workers: Optional[int] = None, scheduler: Optional[str] = None):
    """(executor, closer) for the run."""
    if scheduler:
        return dask_executor(scheduler)
    from .replicates import default_jobs
    n = default_jobs() if workers is None else int(workers)
    if n <= 1:
        return InlineExecutor(), lambda: None
    import multiprocessing
    if cfg["fitness"] == "simulation":
        from .replicates import warm_up
        warm_up(cfg["cc3d_version"], cfg["sampler"])       # forked workers start warm
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    ex = ProcessPoolExecutor(max_workers=n, mp_context=ctx)
    return ex, lambda: ex.shutdown(wait=False, cancel_futures=True)


# ---------------------------------------------------------------------- files
def atomic_write(path: str, text: str):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _state_to_json(state: dict) -> dict:
    return json.loads(json.dumps(state, default=lambda o: o.tolist() if hasattr(o, "tolist") else int(o)))


def load_checkpoint(out: str) -> dict:
    with open(os.path.join(out, CHECKPOINT)) as f:
        return json.load(f)


def _read_partial(out: str, generation: int) -> dict:
    path = os.path.join(out, PARTIAL)
    got: dict = {}
    if not os.path.exists(path):
        return got
    with open(path) as f:
        for line in f:
            try:
                d = json.loads(line)
            except json.JSONDecodeError:          # a line cut by a kill
                continue
            if d.get("generation") == generation:
                got[(int(d["index"]), int(d["seed"]), d["genome"])] = d["result"]
    return got


def write_tables(out: str, history: list):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["generation", "index", "role", "genome", "F", "D", "sigma", "seed"])
    best = io.StringIO()
    wb = csv.writer(best, lineterminator="\n")
    wb.writerow(["generation", "genome", "F", "D", "sigma"])
    for h in history:
        for i, g in enumerate(h["population"]):
            r = h["results"][i]
            w.writerow([h["generation"], i, h["roles"][i], g, repr(r["F"]), repr(r["D"]), repr(r["sigma"]),
                        h["seeds"][i]])
        b = ga.rank([r["F"] for r in h["results"]])[0]
        r = h["results"][b]
        wb.writerow([h["generation"], h["population"][b], repr(r["F"]), repr(r["D"]), repr(r["sigma"])])
    atomic_write(os.path.join(out, "generations.csv"), buf.getvalue())
    atomic_write(os.path.join(out, "best.csv"), best.getvalue())


# ---------------------------------------------------------------------- the run loop
class Progress:
    def __init__(self, total_evals: int, enabled: bool, log):
        self.total = total_evals
        self.enabled = enabled
        self.log = log
        self.t0 = time.perf_counter()
        self.done = 0
        self.last = 0.0

    def update(self, gen, n_gen, done_gen, n_gen_evals, best, mean):
        self.done += 1
        if not self.enabled:
            return
        el = time.perf_counter() - self.t0
        if done_gen < n_gen_evals and el - self.last < 0.5:
            return
        self.last = el
        rate = self.done / el if el > 0 else float("nan")
        left = self.total - self.done
        eta = left / rate if rate and rate > 0 else float("nan")
        eta_s = time.strftime("%H:%M:%S", time.gmtime(eta)) if math.isfinite(eta) else "--:--:--"
        sys.stderr.write(f"\rgen {gen + 1}/{n_gen}  evals {done_gen}/{n_gen_evals} (total {self.done}/{self.total})"
                         f"  {rate:.2f}/s  best F {best:.4g}  mean F {mean:.4g}  ETA {eta_s}   ")
        sys.stderr.flush()


def run(cfg: dict, out: str, *, workers: Optional[int] = None, scheduler: Optional[str] = None,
        executor: Optional[Executor] = None, resume: bool = False, progress: bool = True,
        plots: bool = True, stop_after: Optional[int] = None) -> dict:
    """Run (or, with ``resume``, continue) the evolution into ``out``; returns the final checkpoint.

    ``stop_after``: return after this many generations of this call (tests)."""
    os.makedirs(out, exist_ok=True)
    ck_path = os.path.join(out, CHECKPOINT)
    if resume:
        if not os.path.exists(ck_path):
            raise ConfigError(f"--resume {out}: no {CHECKPOINT} there (nothing to resume)")
        state = load_checkpoint(out)
        saved = state["config"]
        if cfg.get("generations") and cfg["generations"] != saved["generations"]:
            saved = {**saved, "generations": cfg["generations"]}
        if os.environ.get(FITNESS_ENV):
            saved = {**saved, "fitness": os.environ[FITNESS_ENV]}
        cfg = validate(saved)
        rng = np.random.Generator(np.random.PCG64())
        rng.bit_generator.state = state["rng_state"]
    else:
        if os.path.exists(ck_path):
            raise ConfigError(f"{out} already holds an evolution ({CHECKPOINT}); use --resume {out} to continue "
                              f"it or choose another --out")
        rng = np.random.Generator(np.random.PCG64(cfg["seed"]))
        p = ga_params(cfg)
        pop = ga.random_population(rng, p)
        state = {"config": cfg, "history": [], "next_generation": 0, "next_population": [str(g) for g in pop],
                 "next_roles": ["random"] * len(pop), "next_carried": [None] * len(pop),
                 "rng_state": _state_to_json(rng.bit_generator.state)}
        if os.path.exists(os.path.join(out, PARTIAL)):
            os.remove(os.path.join(out, PARTIAL))
    atomic_write(os.path.join(out, CONFIG_OUT), json.dumps(cfg, indent=1))
    p = ga_params(cfg)
    log = open(os.path.join(out, "evolve.log"), "a")
    start_gen = state["next_generation"]
    n_gen = cfg["generations"]
    keep = cfg["survivor_fitness"] == "keep"
    todo_total = sum(1 for _ in range(start_gen, n_gen)) * cfg["population"]
    prog = Progress(todo_total, progress, log)
    log.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {'resume' if resume else 'start'} generation {start_gen} "
              f"of {n_gen}; config {json.dumps(cfg)}\n")
    log.flush()
    closer = lambda: None
    if executor is None and start_gen < n_gen:
        executor, closer = make_executor(cfg, workers, scheduler)
    fit_name = cfg["fitness"]
    done_here = 0
    try:
        for gen in range(start_gen, n_gen):
            tg = time.perf_counter()
            pop = state["next_population"]
            roles = state["next_roles"]
            carried = state["next_carried"]
            seeds = [individual_seed(cfg["seed"], gen, i) for i in range(len(pop))]
            results: list = [None] * len(pop)
            if keep:
                for i, c in enumerate(carried):
                    if c is not None:
                        results[i] = c
            partial = _read_partial(out, gen)
            for i in range(len(pop)):
                if results[i] is None and (i, seeds[i], pop[i]) in partial:
                    results[i] = partial[(i, seeds[i], pop[i])]
            todo = [i for i in range(len(pop)) if results[i] is None]
            # largest morphologies first (cost ~ cells): the generation does not end on one long
            # evaluation while the other workers idle; results are stored by index, so the order
            # changes nothing else
            todo.sort(key=lambda i: -Genome.parse(pop[i]).n_cells)
            window = max_in_flight(executor)
            with open(os.path.join(out, PARTIAL), "a") as pf:
                ndone = len(pop) - len(todo)
                pend: dict = {}
                nxt = 0
                while nxt < len(todo) or pend:
                    # keep at most `window` evaluations in flight: a kill loses only those
                    while nxt < len(todo) and len(pend) < window:
                        i = todo[nxt]
                        pend[executor.submit(evaluate_one, fit_name, pop[i], seeds[i], cfg)] = i
                        nxt += 1
                    finished, _ = wait(list(pend), return_when=FIRST_COMPLETED)
                    for f in finished:
                        i = pend.pop(f)
                        results[i] = f.result()
                        pf.write(json.dumps({"generation": gen, "index": i, "seed": seeds[i], "genome": pop[i],
                                             "result": results[i]}) + "\n")
                        pf.flush()
                        ndone += 1
                        fs = [r["F"] for r in results if r is not None]
                        prog.update(gen, n_gen, ndone, len(pop), max(fs), float(np.mean(fs)))
            fs = [r["F"] for r in results]
            hist = {"generation": gen, "population": pop, "roles": roles, "seeds": seeds, "results": results}
            state["history"].append(hist)
            new, new_roles = ga.next_generation(rng, [Genome.parse(g) for g in pop], fs, p,
                                                [r.get("direction", float("nan")) for r in results])
            order = ga.rank(fs)
            state["next_generation"] = gen + 1
            state["next_population"] = [str(g) for g in new]
            state["next_roles"] = new_roles
            state["next_carried"] = [results[order[k]] if k < p.survivors else None for k in range(len(new))]
            state["rng_state"] = _state_to_json(rng.bit_generator.state)
            state["config"] = cfg
            atomic_write(ck_path, json.dumps(state))
            open(os.path.join(out, PARTIAL), "w").close()
            write_tables(out, state["history"])
            top = sorted(fs, reverse=True)[:max(1, int(round(0.2 * len(fs))))]
            msg = (f"generation {gen} done in {time.perf_counter() - tg:.1f} s: best F {max(fs):.5g} "
                   f"({pop[order[0]]}), mean F {np.mean(fs):.5g}, top-20% mean {np.mean(top):.5g}")
            log.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {msg}\n")
            log.flush()
            if progress:
                sys.stderr.write("\n" + msg + "\n")
            done_here += 1
            if stop_after is not None and done_here >= stop_after:
                break
    finally:
        closer()
        log.close()
    if plots and state["next_generation"] >= n_gen:
        plot(out)
    return state


# ---------------------------------------------------------------------- figures
def read_generations(out: str) -> list:
    """[(generation, [(genome, F, D, sigma)...])...] from generations.csv."""
    by: dict = {}
    with open(os.path.join(out, "generations.csv")) as f:
        for row in csv.DictReader(f):
            by.setdefault(int(row["generation"]), []).append((row["genome"], float(row["F"]), float(row["D"]),
                                                              float(row["sigma"])))
    return sorted(by.items())


def plot(out: str, top_fraction: float = 0.2) -> list:
    """Fig. 5 (range and mean of the top 20 % F per generation), Fig. 9 (cell-type composition of
    the top 20 %) and the final generation's best morphologies, from generations.csv."""
    from .figures import COLOUR_OF_CODE, _plt, draw_genome
    plt = _plt()
    gens = read_generations(out)
    if not gens:
        raise ConfigError(f"{out}/generations.csv holds no generations to plot")
    xs, lo, hi, mean, comp = [], [], [], [], []
    for g, rows in gens:
        rows = sorted(rows, key=lambda r: -r[1] if math.isfinite(r[1]) else math.inf)
        top = rows[:max(1, int(round(top_fraction * len(rows))))]
        f = [r[1] for r in top]
        xs.append(g)
        lo.append(min(f))
        hi.append(max(f))
        mean.append(float(np.mean(f)))
        counts = {c: 0 for c in CODES}
        for r in top:
            for c in Genome.parse(r[0]).codes:
                counts[c] += 1
        tot = sum(counts.values())
        comp.append([counts[c] / tot for c in CODES])
    files = []
    from matplotlib.ticker import MaxNLocator
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.fill_between(xs, lo, hi, color="#9ecae1", alpha=0.6, label=f"range of top {int(top_fraction * 100)} %")
    ax.plot(xs, mean, color="#08519c", lw=1.8, label=f"mean of top {int(top_fraction * 100)} %")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness F")
    ax.set_title("Fitness per generation (cf. paper Fig. 5)")
    ax.legend(frameon=False)
    fig.tight_layout()
    files.append(os.path.join(out, "fig5_fitness.png"))
    fig.savefig(files[-1], dpi=130)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    comp_a = np.array(comp).T
    colours = [COLOUR_OF_CODE[c] if c else "#dddddd" for c in CODES]
    ax.stackplot(xs, comp_a, labels=[STATE_OF_CODE[c] for c in CODES], colors=colours, edgecolor="0.4", lw=0.3)
    ax.set_xlabel("generation")
    ax.set_ylabel("fraction of genes")
    ax.set_ylim(0, 1)
    ax.set_title(f"Cell-type composition of the top {int(top_fraction * 100)} % (cf. paper Fig. 9)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    fig.tight_layout()
    files.append(os.path.join(out, "fig9_composition.png"))
    fig.savefig(files[-1], dpi=130)
    plt.close(fig)
    last_g, rows = gens[-1]
    rows = sorted(rows, key=lambda r: -r[1] if math.isfinite(r[1]) else math.inf)
    seen, best = set(), []
    for r in rows:
        if r[0] not in seen:
            seen.add(r[0])
            best.append(r)
        if len(best) == 6:
            break
    fig, ax = plt.subplots(figsize=(2.0 * len(best), 2.6))
    for k, r in enumerate(best):
        draw_genome(ax, Genome.parse(r[0]), k * 1.2, 0.0, 1.0)
        ax.text(k * 1.2 + 0.5, -0.12, f"F {r[1]:.3g}\nD {r[2]:.3g} µm\nσ {r[3]:.3g}°", ha="center", va="top",
                fontsize=7)
    ax.set_xlim(-0.1, len(best) * 1.2)
    ax.set_ylim(-0.55, 1.1)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"Best morphologies, generation {last_g}", fontsize=9)
    files.append(os.path.join(out, "best_morphologies.png"))
    fig.savefig(files[-1], dpi=130, bbox_inches="tight")
    plt.close(fig)
    return files
