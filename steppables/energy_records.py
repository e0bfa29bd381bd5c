"""``self.get_energy_calculations()``: CompuCell3D's per-attempt energy records
(``EnergyFunctionCalculatorStatistics``, declared by ``<EnergyFunctionCalculator Type="Statistics"/>``
in ``<Potts>``).

CompuCell3D records, for every copy attempt whose energy it evaluates, each energy function's
change and whether the copy was accepted, and clears the records at the first attempt of the next
MCS: a steppable's ``step(mcs)`` iterates the attempts of MCS ``mcs`` as ``(accepted, {function
name: ΔE})``.  Without the Statistics calculator the lists are empty (CompuCell3D's default
calculator keeps none).

Here the records come from the engine's per-attempt trace (the rows of ``potts_data_output.csv``,
cpm/io/trace.py), which exists on the exact sampler, CompuCell3D's own attempt stream: a project
declaring the Statistics calculator runs on it (said once, steppables/compucellsetup.py).
"""
from __future__ import annotations

import numpy as np

from cpm.io.trace import BUFFER_ROWS


class EnergyRecorder:
    """Stands where the simulation's trace writer would (``sim._trace``): keeps the rows of the
    MCS being swept, ``(accepted, ΔE per term)``, in the order of the model's energy functions."""

    def __init__(self, sim):
        self.sim = sim
        names = [(tk.name, i) for i, tk in enumerate(sim.term_kernels) if tk.in_sum]
        self.names = [n for n, _ in names]
        self.columns = [9 + i for _, i in names]
        self.buffer = np.zeros((BUFFER_ROWS, 10 + len(sim.term_out)), dtype=np.float64)
        self.mcs = None
        self.rows: list[np.ndarray] = []

    def write(self, rows: np.ndarray) -> None:
        if self.sim.mcs != self.mcs:                 # the first attempt of a new MCS clears the records
            self.mcs = self.sim.mcs
            self.rows = []
        if len(rows):
            self.rows.append(np.array(rows[:, [7] + self.columns], dtype=np.float64))

    def close(self) -> None:
        pass

    def records(self):
        data = np.concatenate(self.rows) if self.rows else np.zeros((0, 1 + len(self.names)))
        return [(bool(r[0]), dict(zip(self.names, (float(v) for v in r[1:])))) for r in data]


def install(sim):
    """The recorder for a Statistics project on the exact sampler (None otherwise)."""
    if getattr(sim.model.potts, "energy_function_calculator", "") != "Statistics" or sim.sampler != "exact":
        return None
    if sim._trace is not None:
        raise NotImplementedError("EnergyFunctionCalculator Statistics together with TestOutputGenerate "
                                  "is not implemented yet")
    sim._trace = EnergyRecorder(sim)
    return sim._trace


class EnergyDataList:
    """CompuCell3D's EnergyDataList: iterates ``(accepted, {function name: ΔE})`` of the last MCS."""

    def __init__(self, records):
        self._records = list(records)

    def __iter__(self):
        return iter(self._records)

    def __len__(self):
        return len(self._records)


def get_energy_calculations(self):
    session = self._need_session("get_energy_calculations")
    rec = getattr(session, "energy_recorder", None)
    return EnergyDataList(rec.records() if rec is not None else [])
