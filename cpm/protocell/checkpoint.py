"""The evolution checkpoint (``checkpoint.json``): a typed, versioned record, validated on load.

Schema 1 (the layout ``cpm evolve`` has written since it existed, now with ``schema_version``;
a file without the field is read as that same layout)::

    {"schema_version": 1,
     "config":          the run's validated config (cpm.protocell.evolve.validate),
     "history":         [one GenerationRecord per finished generation, generation 0 first],
     "next_generation": len(history),
     "next_population": genome strings of the generation to evaluate next,
     "next_roles":      "survivor" / "child" / "random" per individual,
     "next_carried":    per individual the survivor's result to keep (survivor_fitness: keep) or null,
     "rng_state":       numpy's PCG64 bit_generator.state after the GA step that made next_population}

A result is ``{"F", "D", "sigma", "direction", "vectors", "seconds"}`` (numbers; ``vectors``: K
pairs).  Every inconsistency found on load is a :class:`CheckpointError` naming the file, the
field and what to do; nothing half-read is used.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Optional

import numpy as np

from .genome import Genome, GenomeError

SCHEMA_VERSION = 1
ROLES = ("survivor", "child", "random")
RESULT_NUMBERS = ("F", "D", "sigma")


class CheckpointError(ValueError):
    """A checkpoint that cannot be used: ``str()`` is the one-line message for the user."""

    def __init__(self, path: str, what: str, advice: Optional[str] = None):
        self.path, self.what = path, what
        self.advice = advice or ("the file was changed or damaged after cpm wrote it (it is replaced "
                                 "atomically): restore it from a copy, or start a new evolution with another "
                                 "--out (the finished generations are listed in generations.csv)")
        super().__init__(f"{path}: {what}; {self.advice}")


@dataclass
class GenerationRecord:
    """One evaluated generation: individual i is ``population[i]`` with ``roles[i]``, evaluated
    with master seed ``seeds[i]``, giving ``results[i]``."""
    generation: int
    population: list
    roles: list
    seeds: list
    results: list


@dataclass
class Checkpoint:
    config: dict
    history: list = field(default_factory=list)            # [GenerationRecord]
    next_generation: int = 0
    next_population: list = field(default_factory=list)
    next_roles: list = field(default_factory=list)
    next_carried: list = field(default_factory=list)
    rng_state: dict = field(default_factory=dict)
    schema_version: int = SCHEMA_VERSION

    @property
    def finished(self) -> bool:
        return self.next_generation >= self.config["generations"]

    def to_json(self) -> dict:
        d = asdict(self)
        return {"schema_version": d.pop("schema_version"), **d}

    def save(self, path: str) -> None:
        from cpm.tasks import atomic_write
        atomic_write(path, json.dumps(self.to_json()))

    @classmethod
    def from_json(cls, d, path: str = "checkpoint.json") -> "Checkpoint":
        return _Reader(path).checkpoint(d)


def load(path: str) -> Checkpoint:
    """The checkpoint in ``path``, validated; :class:`CheckpointError` for anything else."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except IsADirectoryError:
        raise CheckpointError(path, "is a folder, not a checkpoint file") from None
    except OSError as e:
        raise CheckpointError(path, f"cannot be read ({e.strerror or e})",
                              "check the file's permissions") from None
    if not data.strip():
        raise CheckpointError(path, "is empty")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CheckpointError(path, f"is not a text (UTF-8) file: byte {e.start} is 0x{data[e.start]:02x}") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        cut = " (the file is cut short)" if e.pos >= len(text.rstrip()) else ""
        raise CheckpointError(path, f"line {e.lineno} column {e.colno}: not valid JSON: {e.msg}{cut}") from None
    return _Reader(path).checkpoint(d)


class _Reader:
    """Validation of a parsed checkpoint; each failure names the field (e.g. ``history[2].seeds[5]``)."""

    def __init__(self, path: str):
        self.path = path

    def fail(self, what: str, advice: Optional[str] = None):
        raise CheckpointError(self.path, what, advice)

    def checkpoint(self, d) -> Checkpoint:
        if not isinstance(d, dict):
            self.fail(f"holds a JSON {type(d).__name__}, not a checkpoint record (an object with config, history, "
                      f"next_population, ...)")
        version = d.get("schema_version", 1)        # files written before the field existed: schema 1
        if isinstance(version, bool) or not isinstance(version, int) or version < 1:
            self.fail(f"schema_version {version!r} is not a schema number (1 .. {SCHEMA_VERSION})")
        if version > SCHEMA_VERSION:
            self.fail(f"was written by a newer cpm (checkpoint schema {version}; this cpm reads schema "
                      f"1 .. {SCHEMA_VERSION})", "resume it with that newer cpm, or start a new evolution "
                                                 "with another --out")
        need = ("config", "history", "next_generation", "next_population", "next_roles", "next_carried",
                "rng_state")
        missing = [k for k in need if k not in d]
        if missing:
            self.fail(f"is missing the field(s) {', '.join(missing)} of a checkpoint record")
        unknown = [k for k in d if k not in need and k != "schema_version"]
        if unknown:
            self.fail(f"has unknown field(s) {', '.join(map(str, unknown))}")
        cfg = self.config(d["config"])
        n, side = cfg["population"], cfg["side"]
        hist = self.list_of(d["history"], "history")
        history = [self.generation(h, k, n, side) for k, h in enumerate(hist)]
        ng = d["next_generation"]
        if isinstance(ng, bool) or not isinstance(ng, int) or ng != len(history):
            self.fail(f"next_generation {ng!r} does not match the {len(history)} generation(s) in history")
        pop = self.genomes(d["next_population"], "next_population", n, side)
        roles = self.roles(d["next_roles"], "next_roles", n)
        carried = self.list_of(d["next_carried"], "next_carried", n)
        carried = [None if c is None else self.result(c, f"next_carried[{i}]") for i, c in enumerate(carried)]
        rng_state = self.rng_state(d["rng_state"])
        return Checkpoint(config=cfg, history=history, next_generation=ng, next_population=pop, next_roles=roles,
                          next_carried=carried, rng_state=rng_state, schema_version=SCHEMA_VERSION)

    def config(self, c) -> dict:
        from .evolve import ConfigError, validate
        if not isinstance(c, dict):
            self.fail(f"config is a JSON {type(c).__name__}, not a mapping of config keys")
        try:
            return validate(c)
        except ConfigError as e:
            self.fail(f"config: {e}")

    def list_of(self, v, name: str, n: Optional[int] = None) -> list:
        if not isinstance(v, list):
            self.fail(f"{name} is a JSON {type(v).__name__}, not a list")
        if n is not None and len(v) != n:
            self.fail(f"{name} has {len(v)} entries, the population is {n}")
        return v

    def genomes(self, v, name: str, n: int, side: int) -> list:
        out = []
        for i, g in enumerate(self.list_of(v, name, n)):
            if not isinstance(g, str):
                self.fail(f"{name}[{i}] is {g!r}, not a genome string")
            try:
                out.append(str(Genome.parse(g, side)))
            except GenomeError as e:
                self.fail(f"{name}[{i}]: {e}")
        return out

    def roles(self, v, name: str, n: int) -> list:
        v = self.list_of(v, name, n)
        for i, r in enumerate(v):
            if r not in ROLES:
                self.fail(f"{name}[{i}] is {r!r}; a role is one of {', '.join(ROLES)}")
        return list(v)

    def seeds(self, v, name: str, n: int) -> list:
        v = self.list_of(v, name, n)
        for i, s in enumerate(v):
            if isinstance(s, bool) or not isinstance(s, int) or s < 0:
                self.fail(f"{name}[{i}] is {s!r}, not a seed (an integer >= 0)")
        return list(v)

    def result(self, r, name: str) -> dict:
        return check_result(r, lambda what: self.fail(f"{name}{what}"))

    def generation(self, h, k: int, n: int, side: int) -> GenerationRecord:
        name = f"history[{k}]"
        if not isinstance(h, dict):
            self.fail(f"{name} is a JSON {type(h).__name__}, not a generation record")
        missing = [f for f in ("generation", "population", "roles", "seeds", "results") if f not in h]
        if missing:
            self.fail(f"{name} is missing {', '.join(missing)}")
        if h["generation"] != k:
            self.fail(f"{name}.generation is {h['generation']!r}, expected {k}")
        res = self.list_of(h["results"], f"{name}.results", n)
        return GenerationRecord(generation=k, population=self.genomes(h["population"], f"{name}.population", n, side),
                                roles=self.roles(h["roles"], f"{name}.roles", n),
                                seeds=self.seeds(h["seeds"], f"{name}.seeds", n),
                                results=[self.result(r, f"{name}.results[{i}]") for i, r in enumerate(res)])

    def rng_state(self, s) -> dict:
        if not isinstance(s, dict):
            self.fail(f"rng_state is a JSON {type(s).__name__}, not numpy's PCG64 generator state")
        try:
            np.random.PCG64().state = s
        except (TypeError, ValueError, KeyError) as e:
            self.fail(f"rng_state is not numpy's PCG64 generator state ({e})")
        return s


def check_result(r, fail) -> dict:
    """``r`` if it is an evaluation result (F, D, sigma numbers; vectors a list of pairs), else
    ``fail(": what is wrong")``, which raises."""
    if not isinstance(r, dict):
        fail(f" is a JSON {type(r).__name__}, not an evaluation result")
    for k in RESULT_NUMBERS:
        v = r.get(k)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            fail(f".{k} is {v!r}, not a number" if k in r else f" has no {k}")
    vec = r.get("vectors", [])
    if not isinstance(vec, list) or any(not isinstance(p, list) or len(p) != 2 or
                                        any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in p)
                                        for p in vec):
        fail(".vectors is not a list of (x, y) number pairs")
    return r
