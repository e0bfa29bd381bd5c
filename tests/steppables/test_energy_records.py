"""``self.get_energy_calculations()`` (steppables/energy_records.py): with <EnergyFunctionCalculator
Type="Statistics"/> a steppable's step(mcs) iterates MCS mcs's energy-evaluated attempts as
(accepted, {function: ΔE}) as CompuCell3D's Statistics calculator keeps them; checked row by row
against the engine's potts_data_output.csv trace of an identical run, and against the sweep's
evaluated/accepted counts.  Without the Statistics calculator the records are empty, as CompuCell3D's."""
import numpy as np
import pytest

from cpm.io.trace import read_trace
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables
from tests.helpers import contact, fill_random_cells, make_model, volume


def scene(statistics):
    m = make_model(dims=(20, 20, 1), plugins=[volume(), contact()],
                   energy_function_calculator="Statistics" if statistics else "")
    sim = Simulation(m, sampler="exact", seed=11)
    fill_random_cells(sim, 8, seed=4)
    return sim


class Records(SteppableBasePy):
    def __init__(self):
        SteppableBasePy.__init__(self, frequency=1)
        self.by_mcs, self.counts = {}, {}
        self._last = (0, 0)

    def step(self, mcs):
        st = self._session.sim.stats
        self.by_mcs[mcs] = list(self.get_energy_calculations())
        self.counts[mcs] = (st.evaluated - self._last[0], st.accepted - self._last[1])
        self._last = (st.evaluated, st.accepted)


def test_records_are_the_attempts_of_the_mcs_as_the_trace_has_them(tmp_path):
    s = Records()
    run_steppables(scene(True), [s], steps=3)
    ref = scene(False)
    path = tmp_path / "potts_data_output.csv"
    ref.start_trace(str(path))
    run_steppables(ref, [Records()], steps=3)
    trace = read_trace(str(path))
    rows = [r for recs in s.by_mcs.values() for r in recs]
    assert len(rows) == trace.n_rows > 0
    col = {n: 9 + i for i, n in enumerate(trace.energy_columns)}
    for (accepted, energies), t in zip(rows, trace.data):
        assert set(energies) == {"Volume", "Contact"}
        assert accepted == bool(t[7])
        for name, v in energies.items():
            assert v == pytest.approx(t[col[name]], abs=5e-7)        # the CSV keeps 6 decimals
    for mcs, recs in s.by_mcs.items():                              # cleared at each new MCS
        assert (len(recs), sum(a for a, _ in recs)) == s.counts[mcs]


def test_without_the_statistics_calculator_there_are_no_records():
    s = Records()
    run_steppables(scene(False), [s], steps=2)
    assert s.by_mcs == {0: [], 1: []}
