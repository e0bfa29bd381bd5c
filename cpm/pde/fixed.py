"""CompuCell3D's fixed steppers: work Potts does inside a sweep, between copy attempts.

Potts3D::metropolisFast runs every registered fixed stepper before each copy attempt ``a``
(0-based, ``n`` attempts per MCS); PDESolverCaller and the Secretion plugin act at an attempt
only when ``(a − r) % q == 0 and a > r`` with ``r = n % (t + 1)``, ``q = n // (t + 1)`` and ``t``
their per-MCS count, i.e. before attempts ``r + q, r + 2q, ..., r + t·q`` (``t`` times, spread over
the sweep).  The Secretion plugin is registered first, so at a shared attempt it acts before
PDESolverCaller; entries of one stepper act in XML order.

* PDESolverCaller: ``<CallPDE PDESolverName="S" ExtraTimesPerMC="t"/>`` calls solver S's step
  ``t`` more times per MCS (t = 0: never), besides its regular call after the sweep.
* Secretion plugin: each ``<Field Name="F" [ExtraTimesPerMC="e"]>`` secretes ``1 + e`` times per
  MCS with DiffusionSolverFE's kernels and the constants as written (Secretion with Uptake,
  SecretionOnContact, ConstantConcentration in CompuCell3D's alphabetical order).

``Simulation.sweep`` splits the attempts at these points (``events``) and calls ``act``.
"""
from __future__ import annotations

import numpy as np

from cpm.neighbors import offsets as neighbor_offsets
from cpm.pde.diffusion_fe import _Field, fill_types, secrete, secrete_constant, secrete_on_contact


def attempts(n_attempts: int, times: int) -> list[int]:
    """The attempts before which a fixed stepper with per-MCS count ``times`` acts."""
    if times <= 0:
        return []
    q = n_attempts // (times + 1)
    if q == 0:
        raise ValueError(f"{times} calls per MCS need at least {times + 1} copy attempts per MCS, the sweep has "
                         f"{n_attempts} (CompuCell3D divides by zero here)")
    r = n_attempts % (times + 1)
    return [r + k * q for k in range(1, times + 1)]


class PDESolverCaller:
    name = "PDESolverCaller"

    def __init__(self, params, solvers):
        self.calls = []
        for call in params.calls:
            match = [s for s in solvers if getattr(getattr(s, "spec", None), "type", None) == call.solver]
            if not match:
                raise ValueError(f"PDESolverCaller: no PDE solver {call.solver!r} in this model")
            self.calls.append((match[0], int(call.extra_times)))

    def entries(self):
        return [(times, (lambda mcs, s=s: s.step(mcs))) for s, times in self.calls]


class SecretionPlugin:
    """The Secretion plugin's ``<Field>`` secretion (its Python FieldSecretor lives in steppables/)."""
    name = "Secretion"

    def __init__(self, params, sim):
        self.sim = sim
        self.fields = [(sf, _Field(sf.data, 0, np.float32(1.0), n_sub=1)) for sf in params.fields]
        self.tp = np.zeros(sim.fields.n_padded, dtype=np.uint8)
        self.per = np.array([b == "Periodic" for b in sim.lattice.boundary], dtype=np.int64)
        self.off = np.ascontiguousarray(neighbor_offsets(1, sim.lattice.dims, tuple(bool(v) for v in self.per)))
        for sf, _ in self.fields:
            if sf.data.name not in sim.fields:
                raise ValueError(f"Secretion plugin: field {sf.data.name!r} is not a field of any PDE solver")

    def entries(self):
        return [(sf.times_per_mcs, (lambda mcs, f=f: self.secrete(f))) for sf, f in self.fields]

    def secrete(self, f):
        sim = self.sim
        nx, ny, nz = sim.lattice.dims
        fill_types(self.tp, sim.lattice.field, sim.cells.ci, nx, ny, nz)
        c = sim.fields.storage[sim.fields.index[f.name]]
        for kind in f.kinds:
            if kind == "ConstantConcentration":
                secrete_constant(c, self.tp, f.has_cc, f.cc, nx, ny, nz)
            elif kind == "Secretion":
                secrete(c, self.tp, f.has_secr, f.secr, bool(f.spec.uptake), f.has_up, f.up_max, f.up_rel,
                        nx, ny, nz)
            else:
                secrete_on_contact(c, sim.lattice.field, sim.cells.ci, f.has_soc_row, f.has_soc, f.soc, self.off,
                                   self.per, nx, ny, nz)


def build(sim, solvers) -> list:
    """The model's fixed steppers in CompuCell3D's registration order (Secretion first)."""
    out = []
    for p in sim.model.plugins:
        if p.name == "Secretion" and getattr(p.params, "fields", ()):
            out.insert(0, SecretionPlugin(p.params, sim))
        elif p.name == "PDESolverCaller":
            out.append(PDESolverCaller(p.params, solvers))
    return out


def events(fixed, n_attempts: int) -> list:
    """[(attempt, action), ...] in the order CompuCell3D runs them (attempt, then stepper, then entry)."""
    ev = []
    for i, st in enumerate(fixed):
        for j, (times, act) in enumerate(st.entries()):
            for a in attempts(n_attempts, times):
                ev.append((a, i, j, act))
    ev.sort(key=lambda e: e[:3])
    return [(a, act) for a, _, _, act in ev]


def sweep(sim, run_attempts) -> None:
    """One MCS with the fixed steppers: ``run_attempts(start, stop)`` between their actions."""
    a = 0
    for at, act in events(sim.fixed_steppers, sim.n_attempts):
        if at > a:
            run_attempts(a, at)
            a = at
        act(sim.mcs)
    if a < sim.n_attempts:
        run_attempts(a, sim.n_attempts)
