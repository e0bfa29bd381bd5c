"""Directionality study (issue 14): large pools of runs of one morphology, its rotations and a
mirror image, under chosen CompuCell3D semantics with single version switches changed.

    from cpm.protocell import study
    s = study.Setting("hand-crafted-right", version="4.2.4", cycles=10, zone=400, runs=24)
    got = study.run_settings([s], jobs=2, store=study.journal("out/directionality/runs.jsonl"))
    got[s]                                        # (24, 2) displacement vectors, µm

* A :class:`Setting` names everything its runs depend on; run l of a setting uses seed
  ``derive_seed(setting.seed, l)`` (the same seeds as ``evaluate(..., seed=setting.seed)``), and
  its task key is ``replicates.task_key`` plus the switches, so a study interrupted at any point
  resumes from the store (:mod:`cpm.tasks`) with identical results.
* Switches change one behaviour of the version (cpm.model.versions.Semantics) and keep the rest:
  ``sweep_at_mcs0`` (bool: a Potts sweep at MCS 0, CompuCell3D <= 4.6), ``connectivity_penalty``
  (float: the Connectivity penalty; 4.2.4 reads the XML's 100000, 4.7+ adds 64) and
  ``length_constraint_float32`` (bool: LengthConstraint's float32 arithmetic, <= 4.4).  The
  random generator is no switch here: the boundary sampler the protocell runs use draws from the
  project's own stream under every version (Simulation.rng_kind == "fast").
* Frames: :func:`common_frame` turns each genome's vectors so that its expected direction
  (genomes.yaml ``expected_direction_deg``) is +x, so rotations pool; a mirror image
  (``mirror_of``) is reflected back (y -> -y) before it is compared with its original.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from cpm.model.versions import Semantics
from cpm.tasks import InlineExecutor, Journal, Task
from cpm.tasks import run_tasks as _run

from . import replicates as R
from .genome import Genome, named_genomes

ROTATIONS = ("hand-crafted-right", "hand-crafted-up", "hand-crafted-left", "hand-crafted-down")
SWITCH_NAMES = ("sweep_at_mcs0", "connectivity_penalty", "length_constraint_float32")


def mirror(genome: Genome) -> Genome:
    """The morphology reflected top <-> bottom (lattice y -> -y): position j of each row -> n-1-j."""
    return Genome(tuple(int(v) for v in genome.grid()[:, ::-1].ravel()), genome.side)


@dataclass(frozen=True)
class Setting:
    """``runs`` runs of a named genome (genomes.yaml) at one semantics, T and zone."""
    genome_name: str
    version: str = "4.2.4"
    cycles: int = 10
    zone: int = 400
    runs: int = 24
    seed: int = 14
    switches: tuple = ()                  # sorted ((name, value), ...) of SWITCH_NAMES

    def __post_init__(self):
        for k, _ in self.switches:
            if k not in SWITCH_NAMES:
                raise ValueError(f"unknown switch {k!r}; choose from {', '.join(SWITCH_NAMES)}")
        object.__setattr__(self, "switches", tuple(sorted(self.switches)))

    @property
    def genome(self) -> Genome:
        return named_genomes()[self.genome_name]["genome"]

    @property
    def label(self) -> str:
        sw = "".join(f"+{k}={v}" for k, v in self.switches)
        return f"{self.version}{sw}"

    def run_tasks(self) -> list:
        """The RunTasks of this setting (switches travel beside them)."""
        lc = dict(self.switches).get("length_constraint_float32")
        return [R.RunTask(genome=str(self.genome), cycles=int(self.cycles), seed=R.derive_seed(self.seed, l),
                          index=l, zone=int(self.zone), cc3d_version=self.version,
                          length_constraint_float32=lc)
                for l in range(int(self.runs))]

    def key(self, task: R.RunTask) -> str:
        k = R.task_key(task)
        sw = [(n, v) for n, v in self.switches if n != "length_constraint_float32"]   # in the RunTask already
        if sw:
            k += "-" + "-".join(f"{n}{v}" for n, v in sw).replace(".", "p")
        return k


class _Switched(Semantics):
    """A version's semantics with its MCS-0 sweep set explicitly."""

    def __init__(self, base: Semantics, sweep: bool):
        object.__setattr__(self, "version", base.version)
        object.__setattr__(self, "length_constraint_precision_override", base.length_constraint_precision_override)
        object.__setattr__(self, "_sweep", bool(sweep))

    @property
    def sweep_at_mcs0(self) -> bool:
        return self._sweep


def apply_switches(sim, switches: dict) -> None:
    """Change the switches in a built (not yet run) Simulation."""
    if "connectivity_penalty" in switches:
        terms = [t for t in sim.terms if getattr(t, "name", None) == "Connectivity"]
        if not terms:
            raise ValueError("connectivity_penalty switch: the model has no Connectivity plugin")
        for t in terms:
            t.set_penalty(float(switches["connectivity_penalty"]))
    if "sweep_at_mcs0" in switches:
        sim.semantics = _Switched(sim.semantics, switches["sweep_at_mcs0"])   # the Runner reads it at start


def run_one(task: R.RunTask, switches: tuple = ()) -> dict:
    """One run with the switches applied; the compact result a study keeps (vector in µm)."""
    sw = {k: v for k, v in switches if k != "length_constraint_float32"}
    if not sw:
        r = R.run_task(task)
    else:
        build = R.build_simulation

        def switched(t):                   # run_task looks build_simulation up in its module
            sim, stp, lay = build(t)
            apply_switches(sim, sw)
            return sim, stp, lay
        R.build_simulation = switched
        try:
            r = R.run_task(task)
        finally:
            R.build_simulation = build
    out = {"vector": [float(x) for x in r.vectors[0]], "seed": int(r.seed), "n_cells": int(r.n_cells),
           "wall_seconds": float(r.wall_seconds), "loop_seconds": float(r.loop_seconds)}
    if r.tracks.shape[1] >= 2:           # the authors' figure-script window: MCS 0 -> last 400-MCS sample
        out["trajectory_vector"] = [float(x) for x in r.tracks[0, -1] - r.tracks[0, 0]]
        out["trajectory_mcs"] = [int(r.track_mcs[0]), int(r.track_mcs[-1])]
    return out


def journal(path: str) -> Journal:
    return Journal(path)


def run_settings(settings: Sequence[Setting], jobs: int = 2, store=None, progress=None) -> dict:
    """{setting: (runs, 2) vectors} for every setting, resumable through ``store``.  Submission
    order: the largest T first, then round-robin over the settings (run 0 of each, run 1 of each,
    ...), so a study stopped early holds balanced partial pools."""
    order = []
    for i, s in enumerate(settings):
        for t in s.run_tasks():
            order.append((-s.cycles, t.index, i, s, t))
    order.sort(key=lambda x: x[:3])
    tasks = [Task(s.key(t), run_one, (t, s.switches)) for *_, s, t in order]
    if not tasks:
        return {}
    executor = InlineExecutor() if int(jobs) <= 1 else R.pool(int(jobs))
    got = _run(tasks, executor, store=store, progress=progress)
    out: dict = {s: [None] * s.runs for s in settings}
    for (*_, s, t), task in zip(order, tasks):
        out[s][t.index] = got[task.key]["vector"]
    return {s: np.asarray(v, dtype=np.float64).reshape(-1, 2) for s, v in out.items()}


# ---------------------------------------------------------------------- frames
def expected_direction(genome_name: str) -> float:
    e = named_genomes()[genome_name]
    return float(e.get("expected_direction_deg", 0.0))


def turn(vectors, degrees: float) -> np.ndarray:
    """Vectors rotated by ``degrees`` counter-clockwise."""
    v = np.asarray(vectors, dtype=np.float64).reshape(-1, 2)
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], axis=1)


def common_frame(genome_name: str, vectors) -> np.ndarray:
    """Vectors turned so the genome's expected direction is +x (rotations pool in this frame)."""
    return turn(vectors, -expected_direction(genome_name))


def reflect_y(vectors) -> np.ndarray:
    v = np.asarray(vectors, dtype=np.float64).reshape(-1, 2).copy()
    v[:, 1] = -v[:, 1]
    return v


def pool(results: dict, names: Sequence[str] = ROTATIONS, **match) -> np.ndarray:
    """The vectors of the settings matching ``match`` (Setting fields) for ``names``, in the common
    frame, concatenated in ``names`` order."""
    parts = []
    for n in names:
        for s, v in results.items():
            if s.genome_name == n and all(getattr(s, k) == x for k, x in match.items()):
                parts.append(common_frame(n, v))
    return np.concatenate(parts) if parts else np.zeros((0, 2))


# ---------------------------------------------------------------------- reading a store
def collect(settings: Sequence[Setting], store, field: str = "vector") -> dict:
    """{setting: (n, 2) vectors} of the runs ``store`` (a cpm.tasks store, e.g. :func:`journal`)
    holds so far, in run order; n < setting.runs for a setting not finished (nothing is run).
    ``field``: "vector" (MCS 100 -> end, the paper's definition) or "trajectory_vector" (MCS 0 ->
    the last 400-MCS sample, the authors' figure script; only runs that stored it)."""
    held = store.load() if hasattr(store, "load") else store
    out = {}
    for s in settings:
        v = [held[k][field] for k in (s.key(t) for t in s.run_tasks()) if k in held and field in held[k]]
        out[s] = np.asarray(v, dtype=np.float64).reshape(-1, 2)
    return out


# ---------------------------------------------------------------------- statistics of pools
SUMMARY = ("D_um", "sigma_branch_deg", "sigma_circular_deg", "within_30_deg", "mean_direction_deg")


def summary(vectors, n_boot: int = 2000, seed: int = 0) -> dict:
    """N and, per statistic of :data:`SUMMARY`, the value and its 95 % percentile bootstrap CI."""
    from . import metrics as M
    v = np.asarray(vectors, dtype=np.float64).reshape(-1, 2)
    out = {"n": int(len(v))}
    for k in SUMMARY:
        out[k] = M.STATISTICS[k](v) if len(v) else float("nan")
        out[k + "_ci"] = list(M.bootstrap_ci(v, k, n_boot=n_boot, seed=seed)) if len(v) > 1 else [out[k]] * 2
    return out


def compare(a, b, statistic="sigma_circular_deg", n: int = 2000, seed: int = 0) -> dict:
    """stat(a) − stat(b) for two pools: bootstrap SE (each pool resampled on its own), z, and a
    two-sided permutation p (runs shuffled between the pools)."""
    from . import metrics as M
    f = M.STATISTICS[statistic]
    a = np.asarray(a, dtype=np.float64).reshape(-1, 2)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 2)
    diff = f(a) - f(b)
    rng = np.random.default_rng(seed)
    boot = [f(a[rng.integers(0, len(a), len(a))]) - f(b[rng.integers(0, len(b), len(b))]) for _ in range(n)]
    se = float(np.std(boot, ddof=1))
    both = np.concatenate([a, b])
    hits = 0
    for _ in range(n):
        p = rng.permutation(len(both))
        if abs(f(both[p[:len(a)]]) - f(both[p[len(a):]])) >= abs(diff) - 1e-12:
            hits += 1
    return {"statistic": statistic, "a": float(f(a)), "b": float(f(b)), "n_a": int(len(a)), "n_b": int(len(b)),
            "difference": float(diff), "se": se, "z": float(diff / se) if se > 0 else float("nan"),
            "p_permutation": (hits + 1) / (n + 1)}


def spread_test(groups: Sequence, statistic="sigma_circular_deg", n: int = 2000, seed: int = 0) -> dict:
    """Do several pools (e.g. the four rotations, in the common frame) share one value of the
    statistic?  Test statistic: the variance of the per-group values; two-sided in the sense
    that any difference raises it; p by permutation of runs between groups."""
    from . import metrics as M
    f = M.STATISTICS[statistic]
    gs = [np.asarray(g, dtype=np.float64).reshape(-1, 2) for g in groups]
    sizes = np.cumsum([len(g) for g in gs])[:-1]
    obs_vals = [f(g) for g in gs]
    obs = float(np.var(obs_vals))
    both = np.concatenate(gs)
    rng = np.random.default_rng(seed)
    hits = 0
    for _ in range(n):
        parts = np.split(both[rng.permutation(len(both))], sizes)
        if np.var([f(g) for g in parts]) >= obs - 1e-12:
            hits += 1
    return {"statistic": statistic, "values": [float(x) for x in obs_vals], "sizes": [len(g) for g in gs],
            "p_permutation": (hits + 1) / (n + 1)}
