"""The CompuCell3D schedule as steppables see it (cc3d-semantics §3.2, §7.1): call order,
frequencies, the version-dependent sweep at MCS 0, stop_simulation and set_max_mcs."""
import pytest

from steppables import SteppableBasePy, run_steppables
from steppables.base import _resolve_frequency
from tests.steppables.stp_helpers import BeforeRecorder, Recorder, record_sweeps, small_sim


def run(version, steppables, steps, log):
    sim = small_sim(version=version)
    record_sweeps(sim, log)
    return run_steppables(sim, steppables, steps=steps)


def expected_order(steps, sweep_at_0, freqs_before, freqs_after):
    exp = [("start", n) for n, _ in freqs_before] + [("start", n) for n, _ in freqs_after]
    for mcs in range(steps):
        exp += [("step", n, mcs) for n, f in freqs_before if mcs % f == 0]
        if mcs or sweep_at_0:
            exp.append(("sweep", mcs))
        exp += [("step", n, mcs) for n, f in freqs_after if mcs % f == 0]
    exp += [("finish", n) for n, _ in freqs_before] + [("finish", n) for n, _ in freqs_after]
    return exp


@pytest.mark.parametrize("version,sweep_at_0", [("4.8.0", False), ("4.7.0", False), ("4.6.2", True),
                                                ("3.6.1", True)])
def test_call_order_and_frequencies(version, sweep_at_0):
    log = []
    # registration order mixes both kinds: run-before-MCS ones start first, each kind keeps its order
    st = [Recorder("A", log, 1), BeforeRecorder("P", log, 2), Recorder("B", log, 3), BeforeRecorder("Q", log, 1),
          Recorder("C", log, 5)]
    r = run(version, st, 11, log)
    assert log == expected_order(11, sweep_at_0, [("P", 2), ("Q", 1)], [("A", 1), ("B", 3), ("C", 5)])
    assert r.mcs == 11 and r.sweeps == (11 if sweep_at_0 else 10)


def test_stop_simulation_skips_finish_and_calls_on_stop():
    log = []

    class Stopper(Recorder):
        def step(self, mcs):
            super().step(mcs)
            if mcs == 3:
                self.stop_simulation()

    r = run("4.8.0", [Stopper("S", log), Recorder("T", log)], 10, log)
    # the rest of MCS 3 still runs (T gets step(3)); then the loop breaks: on_stop, no finish
    assert log[-4:] == [("step", "S", 3), ("step", "T", 3), ("on_stop", "S"), ("on_stop", "T")]
    assert not any(e[0] == "finish" for e in log)
    assert r.stopped and r.mcs == 4


def test_set_max_mcs_extends_and_shortens():
    for new, want in ((6, 6), (15, 15)):
        log = []

        class Setter(Recorder):
            def step(self, mcs):
                super().step(mcs)
                if mcs == 2:
                    self.set_max_mcs(new)

        r = run("4.8.0", [Setter("S", log)], 9, log)
        assert r.mcs == want and log[-1] == ("finish", "S")
        assert [e[2] for e in log if e[0] == "step"] == list(range(want))


def test_frequency_resolution_as_compucell3d():
    assert _resolve_frequency((), {}) == 1
    assert _resolve_frequency((7,), {}) == 7
    assert _resolve_frequency((object(), 4), {}) == 4         # legacy (simulator, frequency)
    assert _resolve_frequency((), {"frequency": 3}) == 3
    assert _resolve_frequency((), {"_frequency": 2}) == 2
    assert _resolve_frequency((9,), {"frequency": 3}) == 3
    with pytest.raises(TypeError):
        _resolve_frequency(("ten",), {})
    with pytest.raises(TypeError):
        _resolve_frequency((2.5,), {})          # positional: an int, as CompuCell3D insists
    assert SteppableBasePy(frequency=10).frequency == 10
    assert SteppableBasePy(10).frequency == 10


def test_float_and_negative_frequencies_follow_mcs_modulo():
    log = []
    run("4.8.0", [Recorder("F", log, 2.5), Recorder("N", log, -3)], 11, log)
    assert [e[2] for e in log if e[:2] == ("step", "F")] == [0, 5, 10]
    assert [e[2] for e in log if e[:2] == ("step", "N")] == [0, 3, 6, 9]


@pytest.mark.parametrize("bad", [0, None, "2"])
def test_invalid_frequency_rejected_at_start(bad):
    with pytest.raises(ValueError, match="frequency"):
        run("4.8.0", [Recorder("Z", [], bad)], 3, [])


def test_execute_step_at_mcs_0_override():
    from steppables import compucellsetup as setup
    log = []
    sim = small_sim()
    record_sweeps(sim, log)
    # as CompuCell3D's persistent_globals.execute_step_at_mcs_0 (here through the Runner flag)
    from steppables.session import Session
    from cpm.run import Runner
    r = Runner(sim, [Recorder("A", log)], steps=3)
    r.sweep_at_mcs0 = True
    r.run()
    assert ("sweep", 0) in log
