"""``cpm evolve``: the paper's genetic algorithm over protocell morphologies, resumable.

    from cpm.protocell.evolve import load_config, run
    cfg = load_config("models/protocell/evolve.yaml", overrides={"generations": 5})
    run(cfg, "out/evo", workers=2)

* Configuration (the paper's: models/protocell/evolve.yaml, packaged as :func:`paper_config_path`;
  every key optional, see :data:`DEFAULTS`):
  population sizes, mutation rate, genome side / codes / proportions, parent alignment,
  evaluation settings (K runs of T cycles, layout, scale, zone, ...), whether survivors are
  re-evaluated with new seeds each generation (``survivor_fitness: reevaluate``, as the
  authors did) or keep their fitness (``keep``), and the fitness function
  (``simulation``, ``stub`` — a cheap deterministic stand-in for tests — or ``module:function``).
* Seeds: the GA's draws come from ``numpy.random.Generator(PCG64(seed))``; individual i of
  generation g is evaluated with master seed ``derive_seed(derive_seed(seed, g), i)`` (run l
  of it with ``derive_seed(that, l)``), so results do not depend on the number or kind of
  workers.
* Evaluation goes through cpm's task runner (:mod:`cpm.tasks`) on a ``concurrent.futures``
  executor: processes (``--workers N``, default all cores), ``--workers 1`` in this process,
  or a ``dask.distributed`` cluster (``--scheduler ADDRESS``; dask is optional:
  ``pip install "cpm-potts[dask]"``).  One evaluation is one task, keyed by :func:`eval_key`
  (the simulation fitness: one task per run, ``<key>:run<l>``).  The next generation's random
  genomes do not depend on this generation's fitness (:func:`predicted_random`), so their runs
  are queued behind this generation's and fill its tail (:class:`cpm.tasks.Ahead`).
* After every generation ``checkpoint.json`` is replaced atomically: a typed, versioned record
  (:mod:`cpm.protocell.checkpoint`, validated on load) with every generation's population,
  roles, seeds and results, the next population and the generator's ``bit_generator.state``.
  Finished evaluations of the generation in progress are journalled in ``partial.jsonl`` as
  they arrive, so a run killed mid-generation loses only the evaluations in flight.
  ``--resume DIR`` continues to exactly the result of an uninterrupted run.
* One generation of :func:`run` is :func:`evaluate_generation` (carried survivors, journal,
  runner), :func:`advance` (the GA step), :func:`save_generation` (checkpoint, journal, tables)
  and a log line; :func:`start_run` / :func:`resume_run` make the first checkpoint or read it.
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
import re
import sys
import time
from concurrent.futures import Executor
from typing import Callable, Optional

import numpy as np

from cpm.rng import derive_seed
from cpm.tasks import Ahead, InlineExecutor, Journal, Task, atomic_write, dask_executor, process_pool, run_tasks

from . import checkpoint, ga
from .checkpoint import Checkpoint, CheckpointError, GenerationRecord, check_result  # noqa: F401 (CheckpointError: for callers)
from .genome import (CELL_DIAMETER, CODES, STATE_OF_CODE, Genome, GenomeError, check_layout, check_scale,
                     morphology_extent)

CHECKPOINT = "checkpoint.json"
PARTIAL = "partial.jsonl"
CONFIG_OUT = "config.json"
FITNESS_ENV = "CPM_EVOLVE_FITNESS"        # overrides the config's fitness (tests: "stub")


class ConfigError(ValueError):
    """A bad evolution configuration or input file (exit 1).  Messages about one config key start
    with ``key: ``; :attr:`key` holds it, so the file's line can be added (:func:`load_config`)."""

    def __init__(self, msg: str, key: Optional[str] = None):
        super().__init__(msg)
        m = re.match(r"([a-z_]+): ", msg)
        self.key = key if key is not None else (m.group(1) if m else None)


class UsageError(ConfigError):
    """Bad command-line use: an option value or combination that cannot work (exit 2)."""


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
    limit = max_side(cfg["zone"], cfg["scale"], cfg["layout"])
    if cfg["side"] > limit:
        need = zone_needed(cfg["side"], cfg["scale"], cfg["layout"])
        allowed = f"1 to {limit}" if limit >= 1 else "none"
        raise ConfigError(f"side: {cfg['side']}; allowed range: {allowed} for zone {cfg['zone']} px, scale "
                          f"{cfg['scale']}, {cfg['layout']} layout (a {cfg['side']}x{cfg['side']} morphology needs "
                          f"a zone of at least {need} px)")
    try:
        cfg["stub_delay"] = float(cfg["stub_delay"])
    except (TypeError, ValueError):
        raise ConfigError(f"stub_delay: {cfg['stub_delay']!r} must be a number of seconds") from None
    ga_params(cfg).check()
    return cfg


def zone_needed(side: int, scale: int, layout: str) -> int:
    """The smallest zone (px) that holds a side × side genome (genome.check_zone's rule, which
    reads only the genome's side)."""
    from types import SimpleNamespace
    return morphology_extent(SimpleNamespace(side=side), scale, layout) + 4


def max_side(zone: int, scale: int, layout: str) -> int:
    """The largest genome side whose morphology fits a zone of ``zone`` px (0: none fits)."""
    n = max(0, (zone - 5 - (int(scale * CELL_DIAMETER / 2) if layout == "hex" else 0)) // (CELL_DIAMETER * scale))
    while n > 0 and zone_needed(n, scale, layout) > zone:      # the formula checked against check_zone's rule
        n -= 1
    while zone_needed(n + 1, scale, layout) <= zone:
        n += 1
    return n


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


def paper_config_path() -> str:
    """The packaged paper setting (``cpm evolve`` without CONFIG; ``--print-config`` writes it);
    :class:`cpm.resources.ResourceError` if the installation lacks it."""
    from cpm.resources import protocell_file, require
    return str(require(protocell_file("evolve.yaml"), "the paper's evolution config"))


def read_config_file(path: str):
    """The YAML value in ``path`` (None for an empty file); :class:`ConfigError` with the file's
    name (and line) for a missing, unreadable, non-text or non-YAML file."""
    import yaml
    if os.path.isdir(path):
        raise ConfigError(f"{path}: is a folder, not an evolution config (a YAML file such as the one "
                          f"`cpm evolve --print-config` writes)")
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        raise ConfigError(f"{path}: config file not found") from None
    except OSError as e:
        raise ConfigError(f"{path}: cannot be read ({e.strerror or e})") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[:e.start].count(b"\n") + 1
        raise ConfigError(f"{path}:{line}: not UTF-8 text (byte 0x{data[e.start]:02x}); an evolution config is a "
                          f"YAML text file such as the one `cpm evolve --print-config` writes") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f":{mark.line + 1}" if mark is not None else ""
        what = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{path}{where}: not valid YAML: {what}") from None


def _key_line(path: str, key: Optional[str]) -> Optional[int]:
    """Line of ``key`` in the config file (top level or under ``evaluation:``), if it is there."""
    if not key:
        return None
    import yaml
    try:
        with open(path, encoding="utf-8") as f:
            root = yaml.compose(f)
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return None
    nodes = [root]
    while nodes:
        node = nodes.pop(0)
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if getattr(k, "value", None) == key:
                    return k.start_mark.line + 1
                if getattr(k, "value", None) == "evaluation":
                    nodes.append(v)
    return None


def load_config(path: Optional[str] = None, overrides: Optional[dict] = None) -> dict:
    """The validated config from the YAML file ``path`` (none: the defaults) with the command
    line's ``overrides`` (None values ignored; ``population`` alone rescales survivors / children
    / random).  A bad file raises :class:`ConfigError` (``path:line: key: ...``), a bad override
    :class:`UsageError` (``--key value: ...``)."""
    raw = read_config_file(path) if path else {}
    try:
        cfg = validate(raw)
    except ConfigError as e:
        line = _key_line(path, e.key) if path else None
        raise ConfigError(f"{path}{f':{line}' if line else ''}: {e}" if path else str(e), e.key) from None
    ov = {k: v for k, v in (overrides or {}).items() if v is not None}
    given = dict(ov)
    try:
        if "population" in ov and not any(k in ov for k in ("survivors", "children", "random")):
            cfg = rescale_counts(cfg, int(ov.pop("population")))
        cfg = validate({**cfg, **ov})
    except ConfigError as e:
        if e.key in given:
            raise UsageError(f"--{e.key} {given[e.key]}: {str(e)[len(e.key) + 2:]}", e.key) from None
        opts = ", ".join(f"--{k} {v}" for k, v in given.items())
        raise UsageError(f"with {opts}: {e}", e.key) from None
    env = os.environ.get(FITNESS_ENV)
    if env:
        cfg = validate({**cfg, "fitness": env})
    delay = os.environ.get("CPM_EVOLVE_STUB_DELAY")
    if delay:
        cfg = validate({**cfg, "stub_delay": float(delay)})
    return cfg


# ---------------------------------------------------------------------- fitness functions
def _replicate_tasks(genome: str, seed: int, cfg: dict) -> list:
    from .replicates import replicate_tasks
    return replicate_tasks(genome, cfg["runs"], cfg["cycles"], seed=seed, layout=cfg["layout"], scale=cfg["scale"],
                           zone=cfg["zone"], zones_per_lattice=cfg["zones_per_lattice"],
                           cc3d_version=cfg["cc3d_version"], sampler=cfg["sampler"])


def fitness_of_runs(records: list, cfg: dict) -> dict:
    """F, D, σ and per-run vectors of one genome from its runs' :func:`replicates.run_replicate`
    records (any order; none for a genome without cells: zero vectors, as ``evaluate``)."""
    from . import metrics as M
    from .replicates import replicate_vectors
    vec = replicate_vectors(records, cfg["runs"])
    m = M.summarize(vec, cfg["cycles"])
    return {"F": m.F, "D": m.D_um, "sigma": m.sigma_deg, "direction": m.mean_direction_deg,
            "vectors": vec.tolist(), "seconds": float(sum(r["seconds"] for r in records))}


def simulation_fitness(genome: str, seed: int, cfg: dict) -> dict:
    """F, D, σ and per-run vectors from K real runs of T cycles (in this process): the runs
    :func:`evaluate_generation` schedules one task each, here one after the other."""
    from .replicates import run_replicate
    return fitness_of_runs([run_replicate(t) for t in _replicate_tasks(genome, seed, cfg)], cfg)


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
def make_executor(cfg: dict, workers: Optional[int] = None, scheduler: Optional[str] = None):
    """(executor, closer) for the run: a dask cluster (``scheduler``), this process (``workers``
    1) or ``workers`` forked processes (default all cores; started after the kernels are loaded
    here, so they start warm)."""
    if scheduler:
        try:
            return dask_executor(scheduler)
        except ImportError as e:
            raise UsageError(f"--scheduler {scheduler}: {e}") from None
    from .replicates import default_jobs
    n = default_jobs() if workers is None else int(workers)
    if n <= 1:
        return InlineExecutor(), lambda: None
    if cfg["fitness"] == "simulation":
        from .replicates import warm_up
        warm_up(cfg["cc3d_version"], cfg["sampler"])
    ex = process_pool(n)
    return ex, lambda: ex.shutdown(wait=False, cancel_futures=True)


# ---------------------------------------------------------------------- files
def _state_to_json(state: dict) -> dict:
    return json.loads(json.dumps(state, default=lambda o: o.tolist() if hasattr(o, "tolist") else int(o)))


def load_checkpoint(out: str) -> Checkpoint:
    """The validated checkpoint of the evolution in folder ``out`` (:class:`CheckpointError` if unusable)."""
    return checkpoint.load(os.path.join(out, CHECKPOINT))


def eval_key(generation: int, index: int, seed: int, genome: str) -> str:
    """The task key of one evaluation: everything its result depends on besides the saved config."""
    return f"g{generation}:i{index}:s{seed}:{genome}"


def _legacy_key(rec: dict) -> str:
    """partial.jsonl lines written before the task runner: generation, index, seed, genome fields."""
    return eval_key(int(rec["generation"]), int(rec["index"]), int(rec["seed"]), str(rec["genome"]))


def _checked_result(r) -> dict:
    """A journal record: a genome's evaluation result, or one run's record (``replicate``)."""
    def fail(what):
        raise ValueError("the result" + what)
    if isinstance(r, dict) and r.get("replicate") is True:
        if isinstance(r.get("index"), bool) or not isinstance(r.get("index"), int) or \
                not isinstance(r.get("seconds"), (int, float)):
            fail(" is a run record without an integer index and seconds")
        check_result({"F": 0.0, "D": 0.0, "sigma": 0.0, "vectors": r.get("vectors")}, fail)
        return r
    return check_result(r, fail)


def partial_journal(out: str) -> Journal:
    """Finished evaluations of the generation in progress (emptied after each checkpoint)."""
    return Journal(os.path.join(out, PARTIAL), decode=_checked_result, key_of=_legacy_key)


def write_tables(out: str, history: list):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["generation", "index", "role", "genome", "F", "D", "sigma", "seed"])
    best = io.StringIO()
    wb = csv.writer(best, lineterminator="\n")
    wb.writerow(["generation", "genome", "F", "D", "sigma"])
    for h in history:
        for i, g in enumerate(h.population):
            r = h.results[i]
            w.writerow([h.generation, i, h.roles[i], g, repr(r["F"]), repr(r["D"]), repr(r["sigma"]), h.seeds[i]])
        b = ga.rank([r["F"] for r in h.results])[0]
        r = h.results[b]
        wb.writerow([h.generation, h.population[b], repr(r["F"]), repr(r["D"]), repr(r["sigma"])])
    atomic_write(os.path.join(out, "generations.csv"), buf.getvalue())
    atomic_write(os.path.join(out, "best.csv"), best.getvalue())


# ---------------------------------------------------------------------- starting and resuming
def _prepare_out(out: str) -> None:
    if os.path.exists(out) and not os.path.isdir(out):
        raise UsageError(f"--out {out}: is a file, not a folder; choose a folder for the evolution's outputs")
    try:
        os.makedirs(out, exist_ok=True)
        probe = os.path.join(out, f".cpm-write-test{os.getpid()}")
        open(probe, "w").close()
        os.remove(probe)
    except OSError as e:
        raise ConfigError(f"--out {out}: cannot write there ({e.strerror or e}); choose a writable folder") from None


def start_run(cfg: dict, out: str) -> tuple:
    """(checkpoint, generator) of a new evolution in ``out`` (refused where one is already)."""
    _prepare_out(out)
    if os.path.exists(os.path.join(out, CHECKPOINT)):
        raise UsageError(f"{out} already holds an evolution ({CHECKPOINT}); use --resume {out} to continue it or "
                         f"choose another --out")
    rng = np.random.Generator(np.random.PCG64(cfg["seed"]))
    pop = ga.random_population(rng, ga_params(cfg))
    ck = Checkpoint(config=cfg, next_population=[str(g) for g in pop], next_roles=["random"] * len(pop),
                    next_carried=[None] * len(pop), rng_state=_state_to_json(rng.bit_generator.state))
    if os.path.exists(os.path.join(out, PARTIAL)):
        os.remove(os.path.join(out, PARTIAL))
    return ck, rng


def resume_run(out: str, overrides: Optional[dict] = None) -> tuple:
    """(checkpoint, generator) of the evolution saved in ``out``; ``overrides`` may set
    ``generations`` (at least the generations done), the environment the fitness."""
    if not os.path.isdir(out):
        what = "is a file, not an evolution folder" if os.path.exists(out) else "does not exist"
        raise ConfigError(f"--resume {out}: {what} (nothing to resume); start one with "
                          f"cpm evolve CONFIG.yaml --out {out}")
    if not os.path.exists(os.path.join(out, CHECKPOINT)):
        raise ConfigError(f"--resume {out}: no {CHECKPOINT} there (nothing to resume); start one with "
                          f"cpm evolve CONFIG.yaml --out {out}")
    ck = load_checkpoint(out)
    saved = dict(ck.config)
    gens = (overrides or {}).get("generations")
    if gens is not None and gens != saved["generations"]:
        done = ck.next_generation
        if gens < done:
            raise UsageError(f"--generations {gens}: {out} has already run {done} generation(s) (of the "
                             f"{saved['generations']} configured); give --generations {done} or more, or leave it "
                             f"out to finish the {saved['generations']}")
        saved["generations"] = gens
    if os.environ.get(FITNESS_ENV):
        saved["fitness"] = os.environ[FITNESS_ENV]
    ck.config = validate(saved)
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = ck.rng_state
    return ck, rng


# ---------------------------------------------------------------------- one generation
def evaluation_tasks(cfg: dict, gen: int, pop: list, seeds: list, todo: list) -> tuple:
    """(tasks, index, need) evaluating individuals ``todo`` of generation ``gen``, largest
    morphologies first (cost ~ cells: a generation does not end on one long evaluation while the
    other workers idle; results go by key, so the order changes nothing else).  ``index``: task
    key -> individual; ``need``: individual -> runs to wait for (simulation fitness).

    The simulation fitness runs as one task per run (lattice), not per genome: a generation's last
    tasks are then single runs and every worker stays busy to the end.  A genome's result is the
    same function of the same runs (fitness_of_runs), so the GA is unchanged."""
    todo = sorted(todo, key=lambda i: -Genome.parse(pop[i]).n_cells)
    per_run = cfg["fitness"] == "simulation"
    tasks, index, need = [], {}, {}
    for i in todo:
        key = eval_key(gen, i, seeds[i], pop[i])
        if not per_run:
            tasks.append(Task(key, evaluate_one, (cfg["fitness"], pop[i], seeds[i], cfg)))
            index[key] = i
            continue
        from .replicates import run_replicate
        rts = _replicate_tasks(pop[i], seeds[i], cfg)
        need[i] = len(rts)
        for rt in rts:
            tasks.append(Task(f"{key}:run{rt.index}", run_replicate, (rt,)))
            index[tasks[-1].key] = i
    if per_run:                              # a run of a big genome first, then round robin: no long tail
        tasks.sort(key=lambda t: (int(t.key.rsplit(":run", 1)[1]), todo.index(index[t.key])))
    return tasks, index, need


def predicted_random(ck: Checkpoint) -> list:
    """(index, genome) of the random individuals of generation ``ck.next_generation + 1``, drawn now.

    The GA step draws the same sequence whatever the fitness values: parent index pairs, crossover
    masks and mutation draws of fixed sizes (side²), then the random genomes (ga.next_generation;
    no alignment mode draws).  So ``ga.next_generation`` on a copy of the generator, with any
    fitness, gives the next generation's random genomes before this one is evaluated.  Used only
    to start their runs early: their task keys hold the genome and seed, so a wrong prediction
    would only waste work, never change a result."""
    cfg = ck.config
    rng = np.random.Generator(np.random.PCG64())
    rng.bit_generator.state = ck.rng_state
    pop = [Genome.parse(g) for g in ck.next_population]
    new, roles = ga.next_generation(rng, pop, [0.0] * len(pop), ga_params(cfg), [float("nan")] * len(pop))
    return [(i, str(g)) for i, (g, r) in enumerate(zip(new, roles)) if r == "random"]


def _run_ahead(ck: Checkpoint, ahead: Ahead) -> None:
    """Queue the next generation's random individuals' tasks in ``ahead`` (none after the last)."""
    cfg, nxt = ck.config, ck.next_generation + 1
    if nxt >= cfg["generations"]:
        return
    rand = predicted_random(ck)
    pop = {i: g for i, g in rand}
    seeds = {i: individual_seed(cfg["seed"], nxt, i) for i in pop}
    tasks, _, _ = evaluation_tasks(cfg, nxt, pop, seeds, list(pop))
    ahead.add(tasks)


def evaluate_generation(ck: Checkpoint, executor: Executor, out: str, meter: "Progress",
                        ahead: Optional[Ahead] = None, look_ahead: bool = True) -> tuple:
    """(seeds, results) of generation ``ck.next_generation``: carried survivors (``keep``), then
    evaluations already in partial.jsonl, then the rest through the task runner (each result
    journalled as it arrives).  With ``ahead``, this generation's tasks that the previous one
    started are taken over and (``look_ahead``) the next generation's random individuals (known
    now, :func:`predicted_random`) fill this generation's tail."""
    cfg, gen, pop = ck.config, ck.next_generation, ck.next_population
    seeds = [individual_seed(cfg["seed"], gen, i) for i in range(len(pop))]
    results: list = [None] * len(pop)
    if cfg["survivor_fitness"] == "keep":
        for i, c in enumerate(ck.next_carried):
            if c is not None:
                results[i] = c
    per_run = cfg["fitness"] == "simulation"
    tasks, index, need = evaluation_tasks(cfg, gen, pop, seeds, [i for i in range(len(pop)) if results[i] is None])
    runs_of = {i: [] for i in need}
    for i, n in need.items():
        if n == 0:                           # no cells: nothing to simulate
            results[i] = fitness_of_runs([], cfg)
    if ahead is not None and look_ahead:
        _run_ahead(ck, ahead)

    def record(task, result, cached):
        i = index[task.key]
        if per_run:
            runs_of[i].append(result)
            if len(runs_of[i]) < need[i]:
                return
            result = fitness_of_runs(runs_of[i], cfg)
        results[i] = result
        if not cached:
            fs = [r["F"] for r in results if r is not None]
            meter.update(gen, cfg["generations"], sum(r is not None for r in results), len(pop), max(fs),
                         float(np.mean(fs)))

    run_tasks(tasks, executor, store=partial_journal(out), on_result=record, ahead=ahead)
    if ahead is not None:                    # this generation's tasks not asked for (none unless mispredicted)
        prefix = f"g{gen}:"
        ahead.discard(lambda k: k.startswith(prefix))
    return seeds, results


def advance(ck: Checkpoint, seeds: list, results: list, rng: np.random.Generator) -> None:
    """The GA step: record the evaluated generation, draw the next population with ``rng``."""
    cfg, gen, pop = ck.config, ck.next_generation, ck.next_population
    p = ga_params(cfg)
    fs = [r["F"] for r in results]
    ck.history.append(GenerationRecord(generation=gen, population=pop, roles=ck.next_roles, seeds=seeds,
                                       results=results))
    new, roles = ga.next_generation(rng, [Genome.parse(g) for g in pop], fs, p,
                                    [r.get("direction", float("nan")) for r in results])
    order = ga.rank(fs)
    ck.next_generation = gen + 1
    ck.next_population = [str(g) for g in new]
    ck.next_roles = roles
    ck.next_carried = [results[order[k]] if k < p.survivors else None for k in range(len(new))]
    ck.rng_state = _state_to_json(rng.bit_generator.state)


def save_generation(out: str, ck: Checkpoint) -> None:
    """Checkpoint first (atomically), then empty the journal: a kill between the two leaves
    journal lines of a finished generation, whose keys no later generation asks for."""
    ck.save(os.path.join(out, CHECKPOINT))
    open(os.path.join(out, PARTIAL), "w").close()
    write_tables(out, ck.history)


def generation_summary(h: GenerationRecord, seconds: float) -> str:
    fs = [r["F"] for r in h.results]
    order = ga.rank(fs)
    top = sorted(fs, reverse=True)[:max(1, int(round(0.2 * len(fs))))]
    return (f"generation {h.generation} done in {seconds:.1f} s: best F {max(fs):.5g} "
            f"({h.population[order[0]]}), mean F {np.mean(fs):.5g}, top-20% mean {np.mean(top):.5g}")


# ---------------------------------------------------------------------- progress and log
class Progress:
    """The terminal line: generation, evaluations done (this generation and the run), rate,
    best and mean F so far, ETA (redrawn at most twice a second and at each generation's end)."""

    def __init__(self, total_evals: int, enabled: bool):
        self.total = total_evals
        self.enabled = enabled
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


class RunLog:
    """evolve.log (appended: one line per start/resume and per generation) and, with ``echo``,
    the generation lines on stderr."""

    def __init__(self, out: str, echo: bool):
        self.f = open(os.path.join(out, "evolve.log"), "a")
        self.echo = echo

    def line(self, msg: str, echo: bool = False):
        self.f.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {msg}\n")
        self.f.flush()
        if echo and self.echo:
            sys.stderr.write("\n" + msg + "\n")

    def close(self):
        self.f.close()


# ---------------------------------------------------------------------- the run
def run(cfg: dict, out: str, *, workers: Optional[int] = None, scheduler: Optional[str] = None,
        executor: Optional[Executor] = None, resume: bool = False, progress: bool = True,
        plots: bool = True, stop_after: Optional[int] = None) -> Checkpoint:
    """Run (or, with ``resume``, continue) the evolution into ``out``; returns the final checkpoint.

    With ``resume``, ``cfg`` holds only overrides (``generations``).  ``stop_after``: return after
    this many generations of this call (tests)."""
    ck, rng = resume_run(out, cfg) if resume else start_run(cfg, out)
    cfg = ck.config
    atomic_write(os.path.join(out, CONFIG_OUT), json.dumps(cfg, indent=1))
    if resume:
        write_tables(out, ck.history)           # the tables always match the checkpoint
    gens = list(range(ck.next_generation, cfg["generations"]))
    meter = Progress(len(gens) * cfg["population"], progress)
    if stop_after is not None:
        gens = gens[:stop_after]
    log = RunLog(out, progress)
    log.line(f"{'resume' if resume else 'start'} generation {ck.next_generation} of {cfg['generations']}; "
             f"config {json.dumps(cfg)}")
    closer = lambda: None
    ahead = Ahead()
    try:
        if gens and executor is None:
            executor, closer = make_executor(cfg, workers, scheduler)
        for k, _ in enumerate(gens):
            t0 = time.perf_counter()
            # the next generation's random genomes fill this one's tail (not past a stop_after)
            seeds, results = evaluate_generation(ck, executor, out, meter, ahead, look_ahead=k + 1 < len(gens))
            advance(ck, seeds, results, rng)
            save_generation(out, ck)
            log.line(generation_summary(ck.history[-1], time.perf_counter() - t0), echo=True)
    finally:
        ahead.cancel()
        closer()
        log.close()
    if plots and ck.finished:
        plot(out)
    return ck


# ---------------------------------------------------------------------- figures
GENERATIONS_COLUMNS = ("generation", "genome", "F", "D", "sigma")


def read_generations(out: str) -> list:
    """[(generation, [(genome, F, D, sigma)...])...] from ``out``/generations.csv; :class:`ConfigError`
    (``file:line``) for a folder that is not an evolution's or a damaged table."""
    path = os.path.join(out, "generations.csv")
    if not os.path.isdir(out):
        what = "is a file" if os.path.exists(out) else "does not exist"
        raise ConfigError(f"{out}: {what}; --plot takes the --out folder of a cpm evolve run")
    if not os.path.exists(path):
        raise ConfigError(f"{out}: not an evolution folder (no generations.csv); --plot takes the --out folder "
                          f"of a cpm evolve run")
    by: dict = {}
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = csv.DictReader(f)
            missing = [c for c in GENERATIONS_COLUMNS if c not in (rows.fieldnames or [])]
            if missing:
                raise ConfigError(f"{path}:1: the header lacks the column(s) {', '.join(missing)} of a cpm evolve "
                                  f"table; it is not one, or it was damaged (cpm evolve --resume rewrites it)")
            for row in rows:
                n = rows.line_num
                try:
                    g, genome = int(row["generation"]), str(Genome.parse(row["genome"]))
                    vals = tuple(float(row[k]) for k in ("F", "D", "sigma"))
                except (TypeError, ValueError) as e:
                    raise ConfigError(f"{path}:{n}: not a row of a cpm evolve table ({e}); the file was damaged "
                                      f"(cpm evolve --resume rewrites it from the checkpoint)") from None
                by.setdefault(g, []).append((genome, *vals))
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text; it is not a cpm evolve table") from None
    except csv.Error as e:
        raise ConfigError(f"{path}: not a readable table ({e})") from None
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
