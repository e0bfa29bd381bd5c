"""stop_simulation() in the last MCS: CompuCell3D's main_loop tests the stop flag only at the
top of the next iteration (``while cur_step < sim.getNumSteps(): if user_stop_simulation_flag:
run_finish_flag = False; break``), so a stop requested during MCS Steps-1 is never seen and
finish() runs, not on_stop(); cpm's Runner does the same."""
from steppables import run_steppables
from tests.steppables.stp_helpers import Recorder, small_sim


def _run(stop_at, steps=5):
    log = []

    class Stopper(Recorder):
        def step(self, mcs):
            super().step(mcs)
            if mcs == stop_at:
                self.stop_simulation()

    run_steppables(small_sim(version="4.8.0"), [Stopper("S", log)], steps=steps)
    return log


def test_stop_before_the_last_mcs_calls_on_stop():
    assert _run(stop_at=3)[-1] == ("on_stop", "S")


def test_stop_in_the_last_mcs_still_calls_finish_as_compucell3d():
    assert _run(stop_at=4)[-1] == ("finish", "S")
