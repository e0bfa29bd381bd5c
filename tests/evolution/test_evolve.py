"""cpm evolve: GA operators, worker independence, kill-and-resume, config errors (stub fitness: no simulation)."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cpm.protocell import evolve as E
from cpm.protocell import ga
from cpm.protocell.genome import CODES, Genome

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIG = os.path.join(ROOT, "models", "protocell", "evolve.yaml")


def stub_cfg(**kw):
    return E.load_config(CONFIG, {"fitness": "stub", "generations": 3, **kw})


def test_paper_config_loads():
    cfg = E.validate(__import__("yaml").safe_load(open(CONFIG)))
    assert (cfg["population"], cfg["survivors"], cfg["children"], cfg["random"]) == (32, 6, 13, 13)
    assert cfg["mutation"] == 0.01 and cfg["generations"] == 50
    assert (cfg["runs"], cfg["cycles"]) == (4, 10) and cfg["survivor_fitness"] == "reevaluate"


@pytest.mark.parametrize("align", ["none", "direction", "overlap"])
def test_next_generation_counts_and_validity(align):
    p = ga.GAParams(align=align, mutation=0.2)
    rng = np.random.Generator(np.random.PCG64(3))
    pop = ga.random_population(rng, p)
    assert len(pop) == 32 and all(len(g.codes) == 25 and set(g.codes) <= set(CODES) for g in pop)
    fit = rng.random(32)
    new, roles = ga.next_generation(rng, pop, fit, p, directions=list(rng.uniform(-180, 180, 32)))
    assert len(new) == 32
    assert roles.count("survivor") == 6 and roles.count("child") == 13 and roles.count("random") == 13
    order = ga.rank(fit)
    assert new[:6] == [pop[i] for i in order[:6]]          # survivors unchanged, best first
    assert all(isinstance(g, Genome) and g.side == 5 and set(g.codes) <= set(CODES) for g in new)


def test_crossover_uses_two_distinct_parents():
    p = ga.GAParams(population=4, survivors=2, children=2, random=0, mutation=0.0)
    a, b = Genome((4,) * 25), Genome((5,) * 25)
    rng = np.random.Generator(np.random.PCG64(0))
    new, _ = ga.next_generation(rng, [a, b, Genome((0,) * 25), Genome((3,) * 25)], [2, 1, 0, 0], p)
    for child in new[2:]:
        assert set(child.codes) == {4, 5}                  # genes from both distinct parents


def test_mutation_changes_to_a_different_code():
    rng = np.random.Generator(np.random.PCG64(1))
    g = Genome((4,) * 25)
    m = ga.mutate(rng, g, 1.0)
    assert all(c != 4 and c in CODES for c in m.codes)
    assert ga.mutate(rng, g, 0.0) == g
    codes = (3, 4)
    assert ga.mutate(rng, Genome((3,) * 25), 1.0, codes) == Genome((4,) * 25)


def test_proportions_respected():
    p = ga.GAParams(codes=(0, 4), proportions=(0.0, 1.0))
    rng = np.random.Generator(np.random.PCG64(2))
    assert all(set(g.codes) == {4} for g in ga.random_population(rng, p))


def test_rotation_alignment():
    a = Genome.parse("4444454445444455555555555")
    b = a.rotate(1)
    assert ga.align_parent(a, b, "overlap") == a
    assert ga.align_parent(a, b, "direction", 0.0, 90.0) == a
    assert ga.align_parent(a, b, "none") == b


@pytest.mark.parametrize("raw,needle", [
    ({"align": "sideways"}, "align: 'sideways'; allowed values: none, direction, overlap"),
    ({"survivor_fitness": "forget"}, "survivor_fitness: 'forget'; allowed values: reevaluate, keep"),
    ({"survivors": 6, "children": 13, "random": 12}, "must equal population 32"),
    ({"mutation": 2}, "mutation: 2.0 must be a probability in [0, 1]"),
    ({"popsize": 3}, "unknown config key(s) popsize; allowed keys: seed, population"),
    ({"codes": [1, 2]}, "codes: [1, 2]; allowed values"),
    ({"layout": "round"}, "layout: 'round'; allowed values: cartesian, hex"),
    ({"fitness": "magic"}, "fitness: 'magic'; allowed values: simulation, stub or 'module:function'"),
    ({"runs": 0}, "runs: 0 must be an integer >= 1"),
])
def test_bad_config_message(raw, needle):
    with pytest.raises(E.ConfigError) as e:
        E.validate(raw)
    assert needle in str(e.value)


def test_bad_config_via_cli(tmp_path, capsys):
    from cpm.cli import main
    bad = tmp_path / "bad.yaml"
    bad.write_text("align: sideways\n")
    assert main(["evolve", str(bad), "--out", str(tmp_path / "o")]) == 1          # bad input: exit 1
    assert f"{bad}:1: align: 'sideways'; allowed values: none, direction, overlap" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def _csv(d):
    with open(os.path.join(d, "generations.csv")) as f:
        return f.read()


def test_same_result_with_1_and_2_workers(tmp_path):
    cfg = stub_cfg()
    E.run(cfg, str(tmp_path / "a"), workers=1, progress=False, plots=False)
    E.run(cfg, str(tmp_path / "b"), workers=2, progress=False, plots=False)
    assert _csv(tmp_path / "a") == _csv(tmp_path / "b")
    ck = E.load_checkpoint(str(tmp_path / "a"))
    assert ck.next_generation == 3 and len(ck.history) == 3
    h = ck.history[0]
    assert len(h.results[0]["vectors"]) == cfg["runs"] and ck.rng_state["bit_generator"] == "PCG64"


def _need_local_dask():
    """Skip (with the reason) where dask is not installed or a LocalCluster cannot start here
    (no local sockets); a cluster that starts must then give the same evolution."""
    pytest.importorskip("dask.distributed")
    from dask.distributed import LocalCluster
    try:
        LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0").close()
    except Exception as e:                      # pragma: no cover - environment dependent
        pytest.skip(f"cannot start a dask LocalCluster here: {e!r}")



def test_same_result_with_dask(tmp_path):
    _need_local_dask()
    cfg = stub_cfg(generations=2)
    E.run(cfg, str(tmp_path / "a"), workers=1, progress=False, plots=False)
    E.run(cfg, str(tmp_path / "d"), scheduler="local", progress=False, plots=False)
    assert _csv(tmp_path / "a") == _csv(tmp_path / "d")


def test_real_simulation_same_with_dask(tmp_path):
    """The simulation fitness through dask workers (pickled task, kernels loaded in the workers)
    equals the in-process evaluation: population 4, T = 1, K = 1."""
    _need_local_dask()
    cfg = E.load_config(CONFIG, {"fitness": "simulation", "population": 4, "generations": 1, "runs": 1,
                                 "cycles": 1})
    E.run(cfg, str(tmp_path / "a"), workers=1, progress=False, plots=False)
    E.run(cfg, str(tmp_path / "d"), scheduler="local", progress=False, plots=False)
    assert _csv(tmp_path / "a") == _csv(tmp_path / "d")


def test_keep_survivor_fitness(tmp_path):
    cfg = stub_cfg(survivor_fitness="keep")
    ck = E.run(cfg, str(tmp_path / "k"), workers=1, progress=False, plots=False)
    h0, h1 = ck.history[0], ck.history[1]
    order = ga.rank([r["F"] for r in h0.results])
    assert [r["F"] for r in h1.results[:6]] == [h0.results[i]["F"] for i in order[:6]]


def test_in_process_resume_equals_uninterrupted(tmp_path):
    cfg = stub_cfg(generations=4)
    E.run(cfg, str(tmp_path / "full"), workers=1, progress=False, plots=False)
    E.run(cfg, str(tmp_path / "part"), workers=1, progress=False, plots=False, stop_after=2)
    E.run({}, str(tmp_path / "part"), workers=1, resume=True, progress=False, plots=False)
    assert _csv(tmp_path / "full") == _csv(tmp_path / "part")


def _cpm(args, env=None, **kw):
    cmd = [sys.executable, "-c", "import sys; from cpm.cli import main; sys.exit(main(sys.argv[1:]))"] + args
    e = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""), **(env or {})}
    return subprocess.Popen(cmd, env=e, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def test_sigkill_and_resume_equals_uninterrupted(tmp_path):
    """SIGKILL the process group mid-generation at a known point: the stub hangs after the whole
    first generation plus 5 evaluations of the second (a deterministic gate, not a timer)."""
    full, cut = str(tmp_path / "full"), str(tmp_path / "cut")
    args = ["evolve", CONFIG, "--generations", "4", "--workers", "1", "--quiet"]
    cfg = E.load_config(CONFIG, {"fitness": "stub", "generations": 4})
    E.run(cfg, full, workers=1, progress=False, plots=False)
    first = len(E.load_checkpoint(full).history[0].population)
    counter = str(tmp_path / "evaluations")
    p = _cpm(args + ["--out", cut], env={E.FITNESS_ENV: "stub", "CPM_EVOLVE_STUB_COUNTER": counter,
                                         "CPM_EVOLVE_STUB_HANG_AFTER": str(first + 5)},
             start_new_session=True)
    ck, part = os.path.join(cut, E.CHECKPOINT), os.path.join(cut, E.PARTIAL)
    t0 = time.time()
    lines = 0
    while time.time() - t0 < 90 and p.poll() is None:
        if os.path.exists(ck) and os.path.exists(part):
            with open(part) as f:
                lines = sum(1 for ln in f if ln.endswith("\n"))
            if lines >= 5:
                break
        time.sleep(0.02)
    assert p.poll() is None, "the evolution ended before it could be killed: " + p.stderr.read().decode()
    assert lines == 5                                         # the gate held the sixth evaluation
    os.killpg(p.pid, signal.SIGKILL)                          # the run and its worker processes
    p.wait()
    done = E.load_checkpoint(cut).next_generation
    assert 1 <= done < 4                                     # killed after the first checkpoint, before the end
    q = _cpm(["evolve", "--resume", cut, "--workers", "1", "--quiet"], env={E.FITNESS_ENV: "stub"})
    out, err = q.communicate(timeout=120)
    assert q.returncode == 0, err.decode()
    assert _csv(full) == _csv(cut)
    with open(os.path.join(cut, "evolve.log")) as f:
        assert "resume generation" in f.read()
    for name in ("fig5_fitness.png", "fig9_composition.png", "best_morphologies.png", "best.csv"):
        assert os.path.exists(os.path.join(cut, name))


def test_plot_redraws(tmp_path):
    d = str(tmp_path / "p")
    E.run(stub_cfg(generations=2), d, workers=1, progress=False, plots=False)
    from cpm.cli import main
    assert main(["evolve", "--plot", d]) == 0
    assert os.path.getsize(os.path.join(d, "fig9_composition.png")) > 0


def test_seeds_depend_on_generation_and_index_only():
    s = {E.individual_seed(1, g, i) for g in range(5) for i in range(32)}
    assert len(s) == 160
    assert E.individual_seed(1, 2, 3) == E.individual_seed(1, 2, 3) != E.individual_seed(2, 2, 3)


def test_real_simulation_smoke(tmp_path):
    """One real generation: population 4, T = 1, K = 1 (about 10 s)."""
    cfg = E.load_config(CONFIG, {"population": 4, "generations": 1, "runs": 1, "cycles": 1})
    assert cfg["fitness"] == "simulation" or os.environ.get(E.FITNESS_ENV)
    assert (cfg["survivors"], cfg["children"], cfg["random"]) == (2, 2, 0)
    ck = E.run(cfg, str(tmp_path / "r"), workers=1, progress=False)
    res = ck.history[0].results
    assert len(res) == 4 and all(np.isfinite(r["F"]) and len(r["vectors"]) == 1 for r in res)
    assert len(ck.next_population) == 4
    assert os.path.exists(tmp_path / "r" / "fig5_fitness.png")


def test_per_run_tasks_give_evaluate_results(tmp_path):
    """The GA schedules each run of a genome as its own task (fitness_of_runs of run_replicate
    records); that equals evaluate()'s K runs of the same genome and seed exactly, and a
    generation on 2 processes equals one in this process: K = 3, T = 1."""
    from cpm.protocell.replicates import evaluate
    cfg = E.load_config(CONFIG, {"fitness": "simulation", "population": 4, "generations": 1, "runs": 3,
                                 "cycles": 1})
    genome = "4444444444544455555555555"
    got = E.simulation_fitness(genome, 11, cfg)
    ev = evaluate(genome, runs=3, cycles=1, seed=11, layout=cfg["layout"], scale=cfg["scale"], zone=cfg["zone"],
                  zones_per_lattice=cfg["zones_per_lattice"], cc3d_version=cfg["cc3d_version"],
                  sampler=cfg["sampler"], jobs=1)
    assert got["vectors"] == np.asarray(ev.vectors).tolist()
    assert (got["F"], got["D"], got["sigma"]) == (ev.F, ev.D_um, ev.sigma_deg)
    E.run(cfg, str(tmp_path / "a"), workers=1, progress=False, plots=False)
    E.run(cfg, str(tmp_path / "p"), workers=2, progress=False, plots=False)
    assert _csv(tmp_path / "a") == _csv(tmp_path / "p")
