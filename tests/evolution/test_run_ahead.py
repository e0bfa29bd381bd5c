"""Overlapping generations: the next generation's random genomes are known before this one is
evaluated (cpm.protocell.evolve.predicted_random), and cpm.tasks.Ahead runs a later batch's tasks
in an earlier batch's tail without changing any result (stub fitness and plain functions: no
simulation)."""
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from cpm.protocell import evolve as E
from cpm.protocell.checkpoint import Checkpoint
from cpm.tasks import Ahead, Journal, Task, run_tasks
from tests.evolution.test_evolve import CONFIG, stub_cfg


@pytest.mark.parametrize("align", ["none", "direction", "overlap"])
def test_predicted_random_genomes_are_the_next_generations(align):
    """For any fitness values the GA step draws the same random genomes, so the prediction made
    before the evaluation equals what advance() then draws (5 generations of random fitness)."""
    cfg = stub_cfg(align=align, seed=5)
    rng = np.random.Generator(np.random.PCG64(cfg["seed"]))
    pop = [str(g) for g in E.ga.random_population(rng, E.ga_params(cfg))]
    ck = Checkpoint(config=cfg, next_population=pop, next_roles=["random"] * len(pop),
                    next_carried=[None] * len(pop), rng_state=E._state_to_json(rng.bit_generator.state))
    fit = np.random.default_rng(1)
    for _ in range(5):
        pred = E.predicted_random(ck)
        n = len(pop)
        results = [{"F": float(f), "D": 0.0, "sigma": 0.0, "direction": float(d), "vectors": [], "seconds": 0.0}
                   for f, d in zip(fit.normal(size=n), fit.uniform(0, 360, size=n))]
        E.advance(ck, [0] * n, results, rng)
        got = [(i, g) for i, (g, r) in enumerate(zip(ck.next_population, ck.next_roles)) if r == "random"]
        assert len(got) == cfg["random"] > 0
        assert pred == got


def _slow(key, secs, log, lock):
    with lock:
        log.append(("start", key, time.perf_counter()))
    time.sleep(secs)
    with lock:
        log.append(("end", key, time.perf_counter()))
    return {"k": key}


def _boom(key):
    raise RuntimeError(f"ahead task {key} failed")


def test_ahead_tasks_fill_the_tail_and_are_taken_over(tmp_path):
    """Batch 1's last long task leaves a worker free: the queued task of batch 2 starts then, runs
    once, and batch 2 takes it over: same results, stored in batch 2's store only."""
    log, lock = [], threading.Lock()
    b1 = [Task("a", _slow, ("a", 0.02, log, lock)), Task("b", _slow, ("b", 0.6, log, lock))]
    b2 = [Task("x", _slow, ("x", 0.05, log, lock)), Task("y", _slow, ("y", 0.05, log, lock))]
    ahead = Ahead()
    ahead.add(b2[:1])
    with ThreadPoolExecutor(2) as ex:
        r1 = run_tasks(b1, ex, store=Journal(str(tmp_path / "1.jsonl")), window=2, ahead=ahead)
        t_return = time.perf_counter()
        r2 = run_tasks(b2, ex, store=Journal(str(tmp_path / "2.jsonl")), window=2, ahead=ahead)
    assert r1 == {"a": {"k": "a"}, "b": {"k": "b"}} and r2 == {"x": {"k": "x"}, "y": {"k": "y"}}
    starts = {k: t for e, k, t in log if e == "start"}
    assert sorted(k for e, k, _ in log if e == "start") == ["a", "b", "x", "y"]      # x ran once
    assert starts["x"] < t_return                       # during batch 1's tail
    assert set(Journal(str(tmp_path / "1.jsonl")).load()) == {"a", "b"}
    assert set(Journal(str(tmp_path / "2.jsonl")).load()) == {"x", "y"}
    assert len(ahead) == 0


def test_ahead_never_runs_in_process():
    """In this process (InlineExecutor, window 1) nothing runs ahead: a batch returns with its
    ahead tasks still queued, and the next batch runs them as its own."""
    ran = []
    ahead = Ahead()
    ahead.add([Task("x", ran.append, ("x",))])
    run_tasks([Task("a", ran.append, ("a",))], ahead=ahead)
    assert ran == ["a"] and ahead.queue
    run_tasks([Task("x", ran.append, ("x",))], ahead=ahead)
    assert ran == ["a", "x"] and len(ahead) == 0


def test_ahead_failure_is_raised_by_the_batch_that_needs_it():
    ahead = Ahead()
    ahead.add([Task("x", _boom, ("x",))])
    with ThreadPoolExecutor(2) as ex:
        assert run_tasks([Task("a", time.sleep, (0.2,))], ex, window=2, ahead=ahead) == {"a": None}
        with pytest.raises(RuntimeError, match="ahead task x failed"):
            run_tasks([Task("x", _boom, ("x",))], ex, window=2, ahead=ahead)


def test_discarded_ahead_tasks_are_dropped():
    ahead = Ahead()
    ahead.add([Task("g1:a", abs, (1,)), Task("g2:b", abs, (2,))])
    ahead.discard(lambda k: k.startswith("g1:"))
    assert [t.key for t in ahead.queue] == ["g2:b"] and len(ahead) == 1


class _Recording(ThreadPoolExecutor):
    """Threads, recording when each evaluation (by seed) was submitted and when it finished."""

    def __init__(self):
        super().__init__(2)
        self.submitted, self.finished = [], {}

    def submit(self, fn, *args, **kw):
        seed = args[2]
        self.submitted.append((seed, time.perf_counter()))
        f = super().submit(fn, *args, **kw)
        f.add_done_callback(lambda _f, s=seed: self.finished.setdefault(s, time.perf_counter()))
        return f


def test_evolution_starts_the_next_random_genomes_early_same_result(tmp_path):
    """With two workers, generation 1's random individuals are submitted before generation 0's
    last evaluation finished, each evaluation runs once, and generations.csv equals the one-worker
    run's."""
    cfg = stub_cfg(generations=2, population=8, stub_delay=0.1)    # 0.1 s: the margin for thread wake-ups
    E.run(cfg, str(tmp_path / "a"), workers=1, progress=False, plots=False)
    ex = _Recording()
    try:
        E.run(cfg, str(tmp_path / "t"), executor=ex, progress=False, plots=False)
    finally:
        ex.shutdown()
    with open(tmp_path / "a" / "generations.csv") as f, open(tmp_path / "t" / "generations.csv") as g:
        assert f.read() == g.read()
    n, r = cfg["population"], cfg["random"]
    seeds = [s for s, _ in ex.submitted]
    assert len(seeds) == len(set(seeds)) == 2 * n                  # none ran twice, none was lost
    last0 = max(ex.finished[E.individual_seed(cfg["seed"], 0, i)] for i in range(n))
    rand1 = {E.individual_seed(cfg["seed"], 1, i) for i in range(n - r, n)}
    assert r > 0
    assert min(t for s, t in ex.submitted if s in rand1) < last0
