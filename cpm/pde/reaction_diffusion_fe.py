"""ReactionDiffusionSolverFE: CompuCell3D's explicit reaction-diffusion solver.

What CompuCell3D 4.8's ``ReactionDiffusionSolverFE.cpp`` does on a square lattice, reproduced in
float32 with DiffusionSolverFE's tables, boundary ghosts and secretion kernels (``diffusion_fe``):

* One sub-step count for the whole solver: ``n = max over its fields`` of DiffusionSolverFE's
  per-field count (``max(ceil(Dmax / Dstable), ceil(kmax / 1))``, 0.23 in 2D, 0.14 in 3D);
  every field's diffusion, decay, secretion and uptake constants are divided by ``n``
  (ConstantConcentration is not); the reaction term is multiplied by ``dt = 1/n`` (float).
  With ``n = 0`` (no field diffuses or decays) CompuCell3D's loops run zero times: nothing
  happens, not even secretion or reactions (the front end warns).
* Per MCS: first all secretion, ``n`` times (for each sub-step, each field in XML order:
  ConstantConcentration, Secretion with Uptake, SecretionOnContact); then ``n`` reaction-
  diffusion sub-steps.  In a sub-step every field is updated from the old values of all
  fields (CompuCell3D writes scratch arrays and swaps them after the last field):
  ``c' = D0 (Σ_n c_n − N c0) + (1 − k0) c0 + dt · R(CellType, x, y, z, c_F, c_G, ...)``,
  the diffusion sum only at sites with ``|D0| > FLT_EPSILON``, neighbours with
  ``|D| < FLT_EPSILON`` left out of the sum and of N; with ``<DiffusionCoefficient>`` the
  sum is halved and ``½ Σ_n D_n (c_n − c0)`` added (as DiffusionSolverFE).  ``R`` is the
  field's ``<AdditionalTerm>`` in double (muParser), its result added to the float sum in
  double and stored as float; CellType is the site's type id, x y z its coordinates, and
  each field name the old concentration there.
* Boundaries: before each field's update its ghost layer gets the boundary values (Periodic
  copy, ConstantValue v, ConstantDerivative c_edge ∓ v·DeltaX with the field's DeltaX), and
  the stencil reads the ghosts on every axis (no boundary-indicator branch on a square
  lattice, unlike DiffusionSolverFE); ghost sites have the type of the site they copy, the
  type ghosts being those prepared for the solver's last field.
* Not applied, as in CompuCell3D: ConcentrationThresholds, InitialConcentrationExpression,
  DeltaT, ExtraTimesPerMCS, DoNotDiffuseTo/DoNotDecayIn, CouplingTerm.

Like DiffusionSolverFE it runs after each Metropolis sweep, every ``Frequency`` MCS.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.pde.diffusion_fe import (FLT_EPS, K_PERIODIC, DiffusionSolverFE, _Field, bc_ghosts, field_substeps,
                                  fill_types, prep_type_ghosts)
from cpm.model.expr import compile_vars, is_zero
from cpm.kernels.expr import evaluate

from cpm.kernels.jit import OPTIONS as OPT
BUILTINS = ("CellType", "x", "y", "z")


@njit(**OPT)
def rd_field(c, out, storage, rows, tp, diff, decay, flat, variable, has_term, code, consts, stack, vars, dt,
             nx, ny, nz):
    """One sub-step of one field (solveRDEquationsSingleField, square lattice) into ``out``."""
    NX = nx + 2
    NY = ny + 2
    nk = flat.shape[0]
    nf = rows.shape[0]
    half = np.float32(2.0)
    one = np.float32(1.0)
    dt64 = np.float64(dt)
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                c0 = c[p]
                t0 = tp[p]
                D0 = diff[t0]
                diffusive = abs(D0) > FLT_EPS
                csum = np.float32(0.0)
                vsum = np.float32(0.0)
                if diffusive:
                    nn = nk
                    for k in range(nk):
                        q = p + flat[k]
                        if abs(diff[tp[q]]) < FLT_EPS:
                            nn -= 1
                            continue
                        csum += c[q]
                    csum -= np.float32(nn) * c0
                    csum *= D0
                    if variable:
                        csum /= half
                        for k in range(nk):
                            q = p + flat[k]
                            vsum += diff[tp[q]] * (c[q] - c0)
                        vsum /= half
                u = (csum + vsum) + (one - decay[t0]) * c0
                if has_term:
                    vars[0] = np.float64(t0)
                    vars[1] = np.float64(x - 1)
                    vars[2] = np.float64(y - 1)
                    vars[3] = np.float64(z - 1)
                    for j in range(nf):
                        vars[4 + j] = np.float64(storage[rows[j], p])
                    r = evaluate(code, consts, stack, vars, vars[0], vars[1], vars[2])
                    u = np.float32(np.float64(u) + dt64 * r)
                out[p] = u


class ReactionDiffusionSolverFE(DiffusionSolverFE):
    """One ``<Steppable Type="ReactionDiffusionSolverFE">`` (DiffusionSolverFE's fields, start(),
    secretion and steering; its own sub-step schedule and update)."""
    name = "ReactionDiffusionSolverFE"

    def _make_fields(self, spec) -> list:
        n = max((field_substeps(fs, self.stable) for fs in spec.fields), default=0)
        self.n_sub = n
        names = BUILTINS + tuple(fs.name for fs in spec.fields)
        fields = []
        for fs in spec.fields:
            f = _Field(fs, self.sim.n_types, self.stable, n_sub=n)
            f.code, f.consts, f.stack = compile_vars(fs.additional_term or "0.0", names, where="AdditionalTerm",
                                                     example=f"0.01*{fs.name}")
            f.has_term = not is_zero(f.code, f.consts)
            fields.append(f)
        index = self.sim.fields.index
        self.rows = np.array([index[fs.name] for fs in spec.fields], dtype=np.int64)
        self.vars = np.zeros(len(BUILTINS) + len(spec.fields), dtype=np.float64)
        self.dt = np.float32(1.0 / float(n)) if n > 0 else np.float32(0.0)
        self.rd_scratch = np.zeros((len(spec.fields), self.sim.fields.n_padded), dtype=np.float32)
        return fields

    def step(self, mcs: int):
        sim = self.sim
        nx, ny, nz = self.dims
        fill_types(self.tp, sim.lattice.field, sim.cells.ci, nx, ny, nz)
        storage = sim.fields.storage
        n = self.n_sub
        for call in range(n):                       # all secretion first, n times (scaled by 1/n)
            for f in self.fields:
                if call == 0:
                    per = np.array([self.solver_periodic[a] or f.bc_kinds[2 * a] == K_PERIODIC
                                    or f.bc_kinds[2 * a + 1] == K_PERIODIC for a in range(3)], dtype=np.int64)
                    prep_type_ghosts(self.tp, nx, ny, nz, per)
                self._secrete(f, self.row(f))
        for _ in range(n):                          # then n reaction-diffusion sub-steps
            for i, f in enumerate(self.fields):
                c = storage[self.rows[i]]
                bc_ghosts(c, nx, ny, nz, f.bc_kinds, f.bc_vals, np.float32(f.spec.delta_x), False)
                rd_field(c, self.rd_scratch[i], storage, self.rows, self.tp, f.diff, f.decay, self.flat,
                         f.variable, f.has_term, f.code, f.consts, f.stack, self.vars, self.dt, nx, ny, nz)
            storage[self.rows] = self.rd_scratch     # CompuCell3D's swapArrays, all fields at once
        self.steps += 1

    def info(self) -> dict:
        out = super().info()
        for f in self.fields:
            out[f.name]["reaction"] = f.spec.additional_term if f.has_term else None
        return out
