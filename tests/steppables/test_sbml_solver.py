"""SBML/Antimony models per cell through libRoadRunner (steppables/sbml/): CompuCell3D's API.

Needs the ``sbml`` extra (libroadrunner, antimony); skipped with that reason otherwise."""
import math

import numpy as np
import pytest

pytest.importorskip("roadrunner", reason='libRoadRunner is not installed (the sbml extra: pip install -e ".[sbml]")')
pytest.importorskip("antimony", reason='Antimony is not installed (the sbml extra: pip install -e ".[sbml]")')

from steppables import MitosisSteppableBase, SteppableBasePy, run_steppables  # noqa: E402
from tests.steppables.stp_helpers import small_sim  # noqa: E402

K, S0 = 0.3, 2.0
DECAY = f"model decay()\n  S -> ; k*S\n  k = {K}; S = {S0}\nend"
TWO = "model two()\n  A -> B; k1*A\n  B -> ; k2*B\n  k1 = 0.5; k2 = 0.1; A = 10; B = 0\nend"
BIRTH_DEATH = "model bd()\n  A -> B; k1*A\n  k1 = 0.02; A = 100; B = 0\nend"


class Body(SteppableBasePy):
    """start/step bodies given as functions of (steppable[, mcs])."""

    def __init__(self, start=None, step=None, frequency=1):
        SteppableBasePy.__init__(self, frequency=frequency)
        self._start, self._step = start, step

    def start(self):
        if self._start:
            self._start(self)

    def step(self, mcs):
        if self._step:
            self._step(self, mcs)


def _run(start=None, step=None, steps=10, n_cells=8, seed=1, extra=()):
    sim = small_sim(n_cells=n_cells, seed=seed)
    s = Body(start, step)
    run_steppables(sim, [s, *extra], steps=steps)
    return s


def _first(s):
    return next(iter(s.cell_list))


# ------------------------------------------------------------------ integration is libRoadRunner's
def test_exponential_decay_matches_the_analytic_solution_within_the_integrator_tolerance():
    """S' = -k S with CVODE at rtol 1e-10: after n steps of h, S0 exp(-k n h).  CVODE bounds each
    internal step's local error by rtol|S| + atol; restarted at every timestep_sbml (CompuCell3D
    integrates each step as its own simulate call) it takes O(10) internal steps per timestep, its
    first ones at order 1, so the relative error grows by at most ~100 rtol per timestep.  With
    libRoadRunner's default rtol 1e-6 (what CompuCell3D's ignored 'relative' option leaves) the
    error is ~1e-5: the bound fails, so the test also shows the option is applied."""
    h, n, rtol = 0.1, 10, 1e-10
    seen = []

    def start(s):
        s.set_sbml_global_options({"relative": rtol, "absolute": 1e-12})
        s.add_antimony_to_cell_types(model_string=DECAY, model_name="dp", cell_types=[1, 2], step_size=h)

    def step(s, mcs):
        s.timestep_sbml()
        seen.append([c.sbml.dp["S"] for c in s.cell_list])

    s = _run(start, step, steps=n)
    assert _first(s).sbml._rr_dp.getIntegrator().getValue("relative_tolerance") == rtol
    for i, row in enumerate(seen, start=1):
        exact = S0 * math.exp(-K * i * h)
        assert all(abs(v - exact) <= 100 * i * rtol * exact for v in row), (i, row[0], exact)


def test_rk4_integrator_takes_one_rk4_step_per_timestep():
    """With integrator='rk4' each timestep is one classical RK4 step of the model's step size,
    so S_n = S0 R(-k h)^n, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, to rounding (n products)."""
    h, n = 0.5, 12
    z = -K * h
    R = 1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24
    seen = []

    def start(s):
        s.add_antimony_to_cell(model_string=DECAY, model_name="dp", cell=_first(s), step_size=h, integrator="rk4")

    s = _run(start, lambda s, mcs: (s.timestep_sbml(), seen.append(_first(s).sbml.dp["S"])), steps=n)
    assert _first(s).sbml._rr_dp.getIntegrator().getName() == "rk4"
    for i, v in enumerate(seen, start=1):
        assert v == pytest.approx(S0 * R ** i, rel=1e-13)


def test_timestep_advances_each_model_by_its_own_step_size():
    """Two cells, step sizes 0.1 and 0.4, and a free-floating model at 0.2: after 5 timestep_sbml()
    the clocks are 0.5, 2.0, 1.0 and the values follow (RK4: exact polynomial)."""
    def start(s):
        a, b = list(s.cell_list)[:2]
        s.add_antimony_to_cell(model_string=DECAY, model_name="dp", cell=a, step_size=0.1, integrator="rk4")
        s.add_antimony_to_cell(model_string=DECAY, model_name="dp", cell=b, step_size=0.1, integrator="rk4")
        s.set_step_size_for_cell(model_name="dp", cell=b, step_size=0.4)
        s.add_free_floating_antimony(model_string=DECAY, model_name="ff", step_size=0.2, integrator="rk4")

    s = _run(start, lambda s, mcs: s.timestep_sbml(), steps=5)
    a, b = list(s.cell_list)[:2]
    rk4 = lambda h, n: S0 * (1 - K * h + (K * h) ** 2 / 2 - (K * h) ** 3 / 6 + (K * h) ** 4 / 24) ** n
    assert a.sbml._rr_dp.timeStart == pytest.approx(0.5) and b.sbml._rr_dp.timeStart == pytest.approx(2.0)
    assert s.sbml._rr_ff.timeStart == pytest.approx(1.0)
    assert a.sbml.dp["S"] == pytest.approx(rk4(0.1, 5), rel=1e-13)
    assert b.sbml.dp["S"] == pytest.approx(rk4(0.4, 5), rel=1e-13)
    assert s.sbml.ff["S"] == pytest.approx(rk4(0.2, 5), rel=1e-13)


def test_cvode_timestep_equals_compucell3d_simulate_call_bit_for_bit():
    """timestep() uses RoadRunner.oneStep for CVODE; CompuCell3D calls simulate(t0, t0 + h,
    steps=1).  Same numbers, bit for bit, including writes between steps and an event."""
    import random

    import roadrunner
    model = ("model ev()\n  A -> B; k1*A\n  B -> ; k2*B\n  k1 = 0.5; k2 = 0.1; A = 10; B = 0\n"
             "  at (A < 1): A = 5\nend")
    holder = {}

    def start(s):
        s.add_antimony_to_cell(model_string=model, model_name="m", cell=_first(s), step_size=0.07)
        holder["ref"] = roadrunner.RoadRunner(_first(s).sbml._rr_m.getCurrentSBML())
        holder["t"] = 0.0
        holder["rnd"] = random.Random(3)

    def step(s, mcs):
        ref, rnd, cell = holder["ref"], holder["rnd"], _first(s)
        if rnd.random() < 0.3:
            v = rnd.uniform(0, 10)
            cell.sbml.m["A"] = v
            ref.model["A"] = v
        s.timestep_sbml()
        t0 = holder["t"]
        holder["t"] = t1 = t0 + 0.07
        ref.simulate(t0, t1, steps=1)
        assert (cell.sbml.m["A"], cell.sbml.m["B"]) == (ref["A"], ref["B"])

    _run(start, step, steps=40)


# ------------------------------------------------------------------ reading and writing species
def test_species_read_and_written_from_steppables_reach_the_integration():
    """cell.sbml.m['A'] = v, set_sbml_value and self.sbml.ff[...] = v set the state the next step
    integrates from; get_sbml_value / get_sbml_state / cell.sbml read it back."""
    log = {}

    def start(s):
        cells = list(s.cell_list)
        s.add_antimony_to_cell_ids(model_string=TWO, model_name="m", cell_ids=[c.id for c in cells[:3]],
                                   step_size=0.1, integrator="rk4")
        s.add_free_floating_antimony(model_string=TWO, model_name="ff", step_size=0.1, integrator="rk4")

    def step(s, mcs):
        a, b, c = list(s.cell_list)[:3]
        if mcs == 2:
            a.sbml.m["A"] = 0.0                   # no more A: B only decays from here
            assert s.set_sbml_value("m", "k2", 0.0, cell=b)
            s.sbml.ff["A"] = 0.0
            log["b_before"] = s.get_sbml_value("m", "B", cell=b)
            log["b_total"] = s.get_sbml_value("m", "A", cell=b) + log["b_before"]
        s.timestep_sbml()
        if mcs == 2:
            log["a"] = (a.sbml.m["A"], s.get_sbml_state("m", cell=a)["B"])
            log["b"] = b.sbml.m["B"]
            log["ff"] = s.sbml.ff["A"]
            log["c_A"] = c.sbml.m["A"]

    s = _run(start, step, steps=3)
    assert log["a"][0] == 0.0 and log["ff"] == 0.0
    # b: k2 = 0 from MCS 2 on -> B grows by what A loses (A + B is conserved from then)
    a, b, c = list(s.cell_list)[:3]
    assert b.sbml.m["A"] + b.sbml.m["B"] == pytest.approx(log["b_total"], rel=1e-12)
    assert log["b"] > log["b_before"]
    # c was untouched: A = 10 R(-k1 h)^3
    z = -0.5 * 0.1
    assert log["c_A"] == pytest.approx(10 * (1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24) ** 3, rel=1e-13)
    assert "A" in a.sbml.m and sorted(s.get_sbml_state("m", cell=a).getFloatingSpeciesIds()) == ["A", "B"]
    assert s.get_sbml_simulator("m", cell=list(s.cell_list)[4]) is None
    assert not hasattr(list(s.cell_list)[4].sbml, "m")


def test_initial_conditions_and_options_are_applied():
    def start(s):
        s.add_antimony_to_cell(model_string=TWO, model_name="m", cell=_first(s), step_size=0.5,
                               initial_conditions={"A": 3.0, "k1": 0.0},
                               options={"relative": 1e-9, "absolute": 1e-11, "stiff": False})

    s = _run(start, lambda s, mcs: s.timestep_sbml(), steps=4)
    rr = _first(s).sbml._rr_m
    ig = rr.getIntegrator()
    assert (ig.getValue("relative_tolerance"), ig.getValue("absolute_tolerance"), ig.getValue("stiff")) == \
        (1e-9, 1e-11, False)
    assert rr["A"] == 3.0 and rr["B"] == 0.0          # k1 = 0: nothing moves


def test_delete_sbml_from_cell_and_free_floating():
    def start(s):
        s.add_antimony_to_cell_types(model_string=DECAY, model_name="dp", cell_types=[1, 2], step_size=0.1)
        s.add_free_floating_antimony(model_string=DECAY, model_name="ff")

    def step(s, mcs):
        if mcs == 1:
            s.delete_sbml_from_cell(model_name="dp", cell=_first(s))
            s.delete_free_floating_sbml("ff")
        s.timestep_sbml()

    s = _run(start, step, steps=3)
    first, second = list(s.cell_list)[:2]
    assert s.get_sbml_simulator("dp", cell=first) is None and s.get_sbml_simulator("ff") is None
    assert second.sbml._rr_dp.timeStart == pytest.approx(0.3)


def test_a_dead_cells_models_are_released_and_never_stepped():
    held = {}

    def start(s):
        s.add_antimony_to_cell_types(model_string=DECAY, model_name="dp", cell_types=[1, 2], step_size=0.1)

    def step(s, mcs):
        if mcs == 1:
            victim = _first(s)
            held["id"], held["rr"] = victim.id, victim.sbml._rr_dp
            s.delete_cell(victim)
        s.timestep_sbml()

    s = _run(start, step, steps=4)
    cell = s.inventory.attemptFetchingCellById(held["id"])
    assert cell is None
    assert "SBMLSolver" not in s._session.inventory.cell_dict(held["id"])
    assert held["rr"].timeStart == pytest.approx(0.1)      # stepped at MCS 0 only


# ------------------------------------------------------------------ division
class Divider(MitosisSteppableBase):
    def __init__(self, log):
        MitosisSteppableBase.__init__(self, frequency=1)
        self.log = log

    def start(self):
        for c in self.cell_list:
            self.add_antimony_to_cell(model_string=TWO, model_name="m", cell=c, step_size=0.25)

    def step(self, mcs):
        if mcs == 3:
            parent = max(self.cell_list, key=lambda c: c.volume)
            parent.sbml.m["k2"] = 0.05                 # a parameter the copy must carry too
            self.log["before"] = (parent.sbml.m["A"], parent.sbml.m["B"])
            assert self.divide_cell_random_orientation(parent)
        self.timestep_sbml()
        if mcs == 6:
            p, c = self.parent_cell, self.child_cell
            self.log["after"] = ((p.sbml.m["A"], p.sbml.m["B"]), (c.sbml.m["A"], c.sbml.m["B"]))

    def update_attributes(self):
        self.clone_parent_2_child()
        p, c = self.parent_cell, self.child_cell
        self.log["copied"] = (c.sbml.m["A"], c.sbml.m["B"], c.sbml.m["k2"], c.sbml._rr_m.stepSize)
        self.log["distinct"] = c.sbml._rr_m is not p.sbml._rr_m


def test_models_are_copied_on_division_with_their_state():
    """clone_parent_2_child copies the parent's models (CompuCell3D's copy_sbml_simulators): the
    child starts from the parent's current values, parameters and step size, and both then
    integrate the same deterministic model identically but as separate simulators."""
    log = {}
    sim = small_sim(n_cells=6, seed=4)
    run_steppables(sim, [Divider(log)], steps=7)
    assert log["copied"][:2] == log["before"] and log["copied"][2:] == (0.05, 0.25) and log["distinct"]
    (pa, pb), (ca, cb) = log["after"]
    assert (pa, pb) == pytest.approx((ca, cb), rel=1e-6)


def test_copy_sbml_simulators_between_any_two_cells():
    def start(s):
        a = _first(s)
        s.add_antimony_to_cell(model_string=DECAY, model_name="dp", cell=a, step_size=0.1)

    def step(s, mcs):
        a, b = list(s.cell_list)[:2]
        if mcs == 2:
            s.copy_sbml_simulators(from_cell=a, to_cell=b)
            assert b.sbml.dp["S"] == a.sbml.dp["S"]
        s.timestep_sbml()

    s = _run(start, step, steps=4)
    a, b = list(s.cell_list)[:2]
    assert b.sbml.dp["S"] == pytest.approx(a.sbml.dp["S"], rel=1e-8)


# ------------------------------------------------------------------ Gillespie
def _gillespie_run(seed_fixed=None, run_seed=1, n_cells=8, steps=20, dims=(24, 24, 1)):
    """A per step and cell, columns = the cells that kept their model through all steps."""
    traj = {}

    def start(s):
        if seed_fixed is not None:
            s.set_gillespie_integrator_seed(seed_fixed)
        for c in s.cell_list:
            s.add_antimony_to_cell(model_string=BIRTH_DEATH, model_name="g", cell=c, step_size=1,
                                   integrator="gillespie")

    def step(s, mcs):
        s.timestep_sbml()
        for c in s.cell_list:
            traj.setdefault(c.id, []).append(c.sbml.g["A"])

    sim = small_sim(dims=dims, n_cells=n_cells, seed=run_seed)
    run_steppables(sim, [Body(start, step)], steps=steps)
    return np.array([v for v in traj.values() if len(v) == steps]).T


def test_gillespie_with_a_fixed_seed_gives_the_same_trajectory_twice():
    a, b = _gillespie_run(seed_fixed=20), _gillespie_run(seed_fixed=20)
    assert np.array_equal(a, b)
    assert (np.diff(a, axis=0) <= 0).all() and a[-1].min() < 100       # integer jumps down, something happened
    assert np.array_equal(a % 1, np.zeros_like(a))
    # CompuCell3D's semantics: every simulator gets the fixed seed, so identical cells move in lock-step
    assert (a == a[:, :1]).all()
    assert not np.array_equal(a, _gillespie_run(seed_fixed=21))


def test_gillespie_seeds_follow_the_run_seed_when_not_fixed():
    a, b, c = _gillespie_run(run_seed=1), _gillespie_run(run_seed=1), _gillespie_run(run_seed=2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert not (a == a[:, :1]).all()                  # cells draw different seeds


def test_gillespie_mean_follows_the_master_equation():
    """A -> B at k1 = 0.02 per molecule: A(t) ~ Binomial(100, exp(-k1 t)).  The mean over the n
    independent cells after 20 steps of 1 lies within 4 standard errors of 100 p."""
    a = _gillespie_run(run_seed=7, n_cells=400, steps=20, dims=(72, 72, 1))
    n = a.shape[1]
    assert n > 250
    p = math.exp(-0.02 * 20)
    se = math.sqrt(100 * p * (1 - p) / n)
    assert abs(a[-1].mean() - 100 * p) < 4 * se


# ------------------------------------------------------------------ links
def test_models_on_focal_point_plasticity_links():
    """add_antimony_to_link puts a model in link.dict['__sbml__']; link.sbml.<name> is the
    simulator (CompuCell3D returns the RoadRunner there); timestep_sbml steps every live link's
    models; a deleted link's models are released."""
    from pathlib import Path

    from cpm import api
    from steppables.compat import aliases
    project = Path(__file__).resolve().parents[2] / "models" / "fpp_targets" / "fpp_targets.cc3d"
    ramp = "model ramp()\n  -> A; 0.5\n  A = 0\nend"
    log = {}

    def step(s, mcs):
        links = list(s.get_focal_point_plasticity_link_list())
        if mcs == 10:
            assert links, "the scene forms links by MCS 10"
            for link in links:
                s.add_antimony_to_link(link=link, model_string=ramp, model_name="ramp", step_size=0.2)
            log["link"] = links[0]
            log["n"] = len(links)
        if mcs == 15:
            victim = log["link"]
            log["victim_rr"] = victim.sbml.ramp
            s.delete_fpp_link(victim)
        s.timestep_sbml()
        if mcs == 14:
            # every link got 5 steps of 0.2 from MCS 10 to 14: A = 0.5 t = 0.5
            first = s.get_fpp_link_by_cells(log["link"].getObj0(), log["link"].getObj1())
            log["A"] = first.sbml.ramp["A"]
            log["same_dict"] = first.dict is log["link"].dict

    sim = api.simulation(str(project), seed=3)
    with aliases():
        run_steppables(sim, [Body(step=step)], steps=20)
    assert log["A"] == pytest.approx(0.5, rel=1e-9) and log["same_dict"]
    assert log["victim_rr"].timeStart == pytest.approx(1.0)       # 5 steps (MCS 10-14), not after deletion


def test_variable_step_size_option_still_integrates_as_compucell3d_simulate():
    """With variable_step_size on, timestep() goes through simulate() (which fixes the step for
    the call, as CompuCell3D's timestep does): same values as the reference simulate calls."""
    import roadrunner
    holder = {}

    def start(s):
        s.add_antimony_to_cell(model_string=TWO, model_name="m", cell=_first(s), step_size=0.3,
                               options={"variable_step_size": True})
        holder["ref"] = roadrunner.RoadRunner(_first(s).sbml._rr_m.getCurrentSBML())
        holder["ref"].getIntegrator().setValue("variable_step_size", True)

    def step(s, mcs):
        s.timestep_sbml()
        holder["ref"].simulate(0.3 * mcs, 0.3 * mcs + 0.3, steps=1)
        assert _first(s).sbml.m["B"] == holder["ref"]["B"]

    s = _run(start, step, steps=6)
    assert not _first(s).sbml._rr_m._one_step
