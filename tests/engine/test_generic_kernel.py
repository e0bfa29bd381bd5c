"""The generic kernel (cpm/kernels/generic.py) gives the same chain as the kernel specialised
to a model's terms: the same accepted copies, field and cell table, bit for bit, after N MCS,
for 2D and 3D scenes, both samplers, hard constraints, FPP links, a source-dependent term;
and the policy that chooses between them (CPM_KERNEL)."""
import numpy as np
import pytest

from cpm.kernels import compose, generic
from cpm.simulation import Simulation
from tests.conftest import model_path
from tests.helpers import contact, make_model, volume

SCENES = [
    # (model, sampler, seed, MCS): cellsort; the protocell model (FPP + LengthConstraint +
    # Connectivity + per-cell Volume/Surface); chemotaxis (source pixel); 3D LengthConstraint +
    # ConnectivityGlobal (a hard constraint); exact and boundary samplers
    ("models/cellsort/cellsort.xml", "boundary", 11, 30),
    ("models/cellsort/cellsort.xml", "exact", 11, 5),
    ("models/protocell/protocell.cc3d", "exact", 3, 3),
    ("@chemotaxis_by_cell_id_test_run/chemotaxis_by_cell_id.cc3d", "boundary", 5, 20),
    ("@elongationTest3D_test_run/elongationTest3D.cc3d", "exact", 5, 3),
    # the generic exact kernel serves both exact streams (compose.EXACT_STREAMS): Knuth's Legacy
    # generator of CompuCell3D < 4.3 beside the MersenneTwister rows above
    ("models/cellsort/cellsort.xml@4.2.4", "exact", 11, 5),
]


def _run(path, sampler, seed, mcs, kind, monkeypatch):
    from cpm import api
    monkeypatch.setenv("CPM_KERNEL", kind)
    path, _, version = str(path).partition("@4")
    sim = api.simulation(path, sampler=sampler, seed=seed, cc3d_version=("4" + version) if version else None)
    if version:
        assert sim.rng_kind == "knuth"
    assert sim.kernel_kind == kind, sim.generic_reason
    api.run(sim, steps=mcs)
    n = sim.cells.next_id
    return sim, (sim.stats.accepted, sim.lattice.field.copy(), sim.cells.ci[:n].copy(), sim.cells.cf[:n].copy(),
                 sim.cells.cp[:n].copy())


@pytest.mark.parametrize("model,sampler,seed,mcs", SCENES, ids=lambda v: str(v).split("/")[-1])
def test_generic_and_specialised_kernels_give_identical_runs(model, sampler, seed, mcs, monkeypatch, tmp_path):
    path = model_path(model)
    monkeypatch.chdir(tmp_path)
    a_sim, a = _run(path, sampler, seed, mcs, "generic", monkeypatch)
    b_sim, b = _run(path, sampler, seed, mcs, "specialised", monkeypatch)
    assert a_sim.K.DIGEST != b_sim.K.DIGEST
    assert a[0] == b[0] and a[0] > 0
    for x, y, what in zip(a[1:], b[1:], ("field", "ci", "cf", "cp")):
        assert x.shape == y.shape and x.dtype == y.dtype, what
        assert np.array_equal(x.view(np.uint8), y.view(np.uint8)), what       # bit for bit (NaN too)


def test_every_term_of_these_scenes_has_a_generic_slot():
    from cc3dml.parse import load_model
    for model, sampler, _, _ in SCENES:
        sim = Simulation(load_model(model_path(model.partition("@4")[0])), sampler=sampler, seed=1)
        plan, why = generic.pack_plan(sim.term_kernels, sim.trackers)
        assert plan is not None, (model, why)
        assert [generic.SLOTS[i].key for i in plan.slots] == [tk.key for tk in sim.term_kernels]


def test_a_term_declared_twice_gets_the_specialised_kernel(monkeypatch):
    monkeypatch.setenv("CPM_KERNEL", "generic")
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    plan, why = generic.pack_plan(sim.term_kernels + sim.term_kernels[:1], sim.trackers)
    assert plan is None and "declared twice" in why


def test_a_params_type_other_than_the_slots_gets_the_specialised_kernel():
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    tk = sim.term_kernels[0]
    tk.params = tuple(a.astype(np.float32) for a in tk.params)
    plan, why = generic.pack_plan(sim.term_kernels, sim.trackers)
    assert plan is None and "params type" in why


def test_unknown_cpm_kernel_value_is_one_clear_error(monkeypatch):
    monkeypatch.setenv("CPM_KERNEL", "fast")
    with pytest.raises(ValueError, match="CPM_KERNEL='fast': expected auto, generic or specialised"):
        Simulation(make_model((12, 12, 1), plugins=[volume()]), seed=1)


@pytest.mark.parametrize("spec_ready,generic_ready,kind,background", [
    (True, True, "specialised", None),          # compiled before: the fast kernel at once
    (False, True, "generic", "specialised"),    # a new term set: generic now, specialised next run
    (False, False, "specialised", "generic"),   # a fresh machine: today's compile, generic for later
])
def test_auto_mode_chooses_by_what_is_compiled(spec_ready, generic_ready, kind, background, monkeypatch):
    monkeypatch.setenv("CPM_KERNEL", "auto")
    gdigest, _ = compose.generic_digest("boundary", "fast")
    monkeypatch.setattr(compose, "is_compiled", lambda d: generic_ready if d == gdigest else spec_ready)
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    assert sim.kernel_kind == kind and sim._background == background


def test_auto_mode_with_an_uncovered_term_is_specialised(monkeypatch):
    monkeypatch.setenv("CPM_KERNEL", "auto")
    monkeypatch.setattr(generic, "pack_plan", lambda tks, tr: (None, "no slot"))
    monkeypatch.setattr(compose, "is_compiled", lambda d: False)
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    assert sim.kernel_kind == "specialised" and sim._background is None and sim.generic_reason == "no slot"


def test_background_compile_marks_the_specialised_kernel_compiled(monkeypatch, tmp_path):
    """warm.spawn pickles stand-in arguments and starts ``python -m cpm.kernels.warm``; run that
    entry point here (the module is already loaded, so nothing compiles) and check that it
    compiles the entry points for the real argument types, marks the digest and cleans up."""
    import subprocess
    from cpm.kernels import warm
    monkeypatch.setenv("CPM_KERNEL", "specialised")
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    sim.warm_up()
    monkeypatch.setattr(compose, "_cache_dir", lambda: tmp_path)     # locks and arguments: here
    started = []
    monkeypatch.setattr(subprocess, "Popen", lambda cmd, **kw: started.append((cmd, kw)))
    marked = []
    monkeypatch.setattr(compose, "mark_compiled", marked.append)
    digest, src = compose.kernel_digest(sim.term_kernels, sim.trackers, sim.sampler, sim.rng_kind)
    assert warm.spawn(digest, compose.write_source(digest, src), sim.sampler, sim.S, sim.TP, sim.A,
                      sim.rng_state, sim.term_out)
    assert not warm.spawn(digest, compose.write_source(digest, src), sim.sampler, sim.S, sim.TP, sim.A,
                          sim.rng_state, sim.term_out)          # one compile per digest at a time
    (cmd, kw), = started
    assert cmd[1:3] == ["-m", "cpm.kernels.warm"] and kw["env"]["CPM_KERNEL"] == "specialised"
    sigs = {n: len(getattr(sim.K, n).signatures) for n in ("set_pixels", "run_boundary")}
    monkeypatch.setattr(warm.os, "nice", lambda n: 0)          # the child lowers its priority: not this process
    assert warm.main([cmd[3]]) == 0
    assert marked == [digest]
    assert {n: len(getattr(sim.K, n).signatures) for n in sigs} == sigs     # stand-ins have the real types
    assert not list(compose._cache_dir().glob(f"k_{digest}.compiling"))
    assert not list(compose._cache_dir().glob(f"k_{digest}.args.pkl"))


def test_cpm_warmup_compiles_and_marks_the_generic_kernel(capsys):
    from cpm.cli import main
    assert main(["warmup", "--sampler", "boundary"]) == 0
    out = capsys.readouterr()
    assert "1 generic kernel(s) ready" in out.out and "boundary sampler" in out.err
    assert compose.is_compiled(compose.generic_digest("boundary", "fast")[0])


def test_one_process_compiles_a_kernel_at_a_time(monkeypatch, tmp_path):
    """compose's compile lock: taken by one live process at a time, waited for by the others
    (load_generic, compile_entry_points), taken over when its process is gone."""
    import subprocess
    import sys
    monkeypatch.setattr(compose, "_cache_dir", lambda: tmp_path)
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        assert compose.try_lock("d1", pid=holder.pid)
        assert not compose.try_lock("d1")                         # held by a live process
        assert compose.wait_unlocked("d1", timeout=0.5) >= 0.5    # still held after the timeout
    finally:
        holder.kill()
        holder.wait()
    assert compose.wait_unlocked("d1", timeout=5) < 5             # its process is gone: stale
    with compose.compiling("d1") as waited:                       # taken over
        assert waited < 5 and compose._lock_path("d1").read_text() == str(__import__("os").getpid())
    assert not compose._lock_path("d1").exists()


def test_load_generic_waits_for_a_compile_in_another_process(monkeypatch):
    waited = []
    monkeypatch.setattr(compose, "is_compiled", lambda d: False)
    monkeypatch.setattr(compose, "_loaded", {})
    monkeypatch.setattr(compose, "wait_unlocked", lambda d, timeout=0: waited.append(d))
    monkeypatch.setattr(compose, "_load", lambda d, src: d)
    assert compose.load_generic("boundary", "fast") == compose.generic_digest("boundary", "fast")[0]
    assert waited == [compose.generic_digest("boundary", "fast")[0]]


def test_a_fresh_machine_compiles_every_generic_kernel_in_one_background_process(monkeypatch):
    """A first run with no generic kernel compiled starts one detached ``cpm warmup``-like process
    (both samplers: a later exact run starts at once too), not a second while it runs; that
    process warms every kernel of ``cpm warmup`` and frees its lock when done."""
    import subprocess
    from cpm.cli import warmup
    from cpm.kernels import warm
    started = []
    monkeypatch.setattr(subprocess, "Popen", lambda cmd, **kw: started.append(cmd))
    assert warm.spawn_warmup() and not warm.spawn_warmup()
    assert [c[1:] for c in started] == [["-m", "cpm.kernels.warm", "--generic"]]
    warmed = []
    monkeypatch.setattr(warm, "warm_generic", lambda sampler, version: warmed.append(sampler))
    monkeypatch.setattr(warm.os, "nice", lambda n: 0)          # the child lowers its priority: not this process
    assert warm.main(["--generic"]) == 0
    assert warmed == [k[0] for k in warmup.KERNELS] and set(warmed) == {"boundary", "exact"}
    assert not list(compose._cache_dir().glob(f"k_{warm.WARMUP_LOCK}.compiling"))
