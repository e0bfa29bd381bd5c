"""The replicate runner: seeds from one master seed, results independent of the number of
processes, plain-data results that pickle, empty genomes, zones sharing a lattice."""
import pickle

import numpy as np
import pytest

from cpm.protocell import evaluate, evaluate_many
from cpm.protocell.genome import GenomeError
from cpm.protocell.replicates import RunTask, _tasks_for, run_task
from cpm.rng import derive_seed

TWO = "4000050000000000000000000"


def test_each_run_seed_is_derived_from_the_master_seed():
    from cpm.protocell.genome import Genome
    tasks = _tasks_for(Genome.parse(TWO), 5, 1, 123, "cartesian", 1, 100, 1, None, "boundary", True, False, 0)
    assert [t.seed for t in tasks] == [derive_seed(123, l) for l in range(5)]
    assert [t.index for t in tasks] == list(range(5))
    four = _tasks_for(Genome.parse(TWO), 5, 1, 123, "cartesian", 1, 100, 4, None, "boundary", True, False, 0)
    assert [(t.seed, t.n_used) for t in four] == [(derive_seed(123, 0), 4), (derive_seed(123, 1), 1)]


def test_results_do_not_depend_on_the_number_of_processes():
    kw = dict(runs=3, cycles=1, zone=100, seed=7)
    one = evaluate(TWO, jobs=1, **kw)
    two = evaluate(TWO, jobs=2, **kw)
    assert np.array_equal(one.vectors, two.vectors)
    assert np.array_equal(one.tracks, two.tracks)
    assert one.metrics == two.metrics
    assert len({r.pid for r in two.run_results}) >= 1
    again = evaluate(TWO, jobs=1, **kw)
    assert np.array_equal(one.vectors, again.vectors)
    other = evaluate(TWO, jobs=1, runs=3, cycles=1, zone=100, seed=8)
    assert not np.array_equal(one.vectors, other.vectors)


def test_evaluate_many_equals_evaluate_with_the_same_seeds():
    kw = dict(runs=2, cycles=1, zone=100)
    many = evaluate_many([TWO, "hand-crafted-right"], seeds=[3, 4], jobs=2, **kw)
    assert [e.genome for e in many] == [TWO, "4444444444544455555555555"]
    assert many[1].name == "hand-crafted-right"
    single = evaluate("hand-crafted-right", seed=4, jobs=1, **kw)
    assert np.array_equal(many[1].vectors, single.vectors)


def test_results_are_plain_data_that_pickle():
    t = RunTask(genome=TWO, cycles=1, seed=1, zone=64)
    r = run_task(pickle.loads(pickle.dumps(t)))
    r2 = pickle.loads(pickle.dumps(r))
    assert np.array_equal(r.vectors, r2.vectors) and r2.vectors.shape == (1, 2)
    assert r.track_mcs == [0, 400] and r.tracks.shape == (1, 2, 2)
    assert r.n_cells == 2
    assert r.loop_seconds >= r.sweep_seconds > 0
    ev = evaluate(TWO, runs=1, cycles=1, zone=64, jobs=1)
    ev2 = pickle.loads(pickle.dumps(ev))
    assert ev2.F == ev.F and ev2.to_dict()["runs"] == 1


def test_empty_genome_does_not_simulate():
    ev = evaluate("0" * 25, runs=3, cycles=10, jobs=1)
    assert ev.vectors.shape == (3, 2) and not ev.vectors.any()
    assert ev.F == 0 and ev.D_um == 0 and not ev.run_results


def test_argument_errors():
    with pytest.raises(GenomeError):
        evaluate(TWO, runs=0, jobs=1)
    with pytest.raises(GenomeError):
        evaluate(TWO, cycles=0, jobs=1)
    with pytest.raises(GenomeError, match="layout"):
        evaluate(TWO, layout="round", jobs=1)
    with pytest.raises(GenomeError, match="too small"):
        evaluate("hand-crafted-right", zone=50, jobs=1)


def test_several_zones_per_lattice_hold_independent_replicates():
    ev = evaluate(TWO, runs=4, cycles=1, zone=100, zones_per_lattice=4, seed=2, jobs=1)
    assert len(ev.run_results) == 1 and ev.run_results[0].vectors.shape == (4, 2)
    r = ev.run_results[0]
    # each zone's morphology starts in its own zone
    for k, p in enumerate(r.initial):
        zx, zy = divmod(k, 2)
        assert zx * 100 < p[0] < (zx + 1) * 100 and zy * 100 < p[1] < (zy + 1) * 100
    assert len({tuple(v) for v in ev.vectors.round(9).tolist()}) == 4


@pytest.mark.slow
def test_one_or_four_zones_per_lattice_give_the_same_statistics():
    """Same genome, K = 16 runs as 16 lattices of one zone and as 4 lattices of four zones:
    permutation tests on distance, dx and dy find no difference (p > 0.001 each)."""
    from cpm.protocell import metrics as M
    kw = dict(runs=16, cycles=2, zone=120, jobs=None)
    one = evaluate("hand-crafted-right", zones_per_lattice=1, seed=31, **kw)
    four = evaluate("hand-crafted-right", zones_per_lattice=4, seed=32, **kw)
    assert len(four.run_results) == 4
    tests = M.compare_samples(one.vectors, four.vectors, n_perm=4000, seed=1)
    for name, t in tests.items():
        assert t["p_value"] > 1e-3, (name, t)


def test_run_results_round_trip_exactly_through_the_task_store(tmp_path):
    """What cpm reproduce keeps in DIR/runs/: a RunResult as JSON and back, bit for bit; a second
    run_tasks with the same tasks reads every result from the store instead of running."""
    from cpm.protocell.replicates import decode_result, encode_result, run_tasks, task_key
    from cpm.tasks import JsonDir
    t = RunTask(genome=TWO, cycles=1, seed=5, zone=64, tag="row-a")
    r = run_task(t)
    back = decode_result(pickle.loads(pickle.dumps(encode_result(r))))
    for name in ("vectors", "initial", "final", "tracks"):
        assert getattr(back, name).dtype == np.float64 and np.array_equal(getattr(back, name), getattr(r, name))
    assert back.disconnected == r.disconnected and back.n_cells == r.n_cells and back.tag == "row-a"
    assert task_key(t) == task_key(RunTask(genome=TWO, cycles=1, seed=5, zone=64, tag="other"))   # tag not in key
    assert task_key(t) != task_key(RunTask(genome=TWO, cycles=1, seed=6, zone=64))
    store = JsonDir(str(tmp_path / "runs"), encode_result, decode_result)
    tasks = [t, RunTask(genome=TWO, cycles=1, seed=6, zone=64)]
    first = run_tasks(tasks, jobs=1, store=store)
    assert np.array_equal(first[0].vectors, r.vectors)
    calls = []
    again = run_tasks(tasks, jobs=1, store=store, progress=lambda d, n: calls.append(d))
    assert calls == [] and all(np.array_equal(a.vectors, b.vectors) for a, b in zip(first, again))
