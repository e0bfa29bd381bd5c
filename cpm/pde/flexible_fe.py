"""FlexibleDiffusionSolverFE and FastDiffusionSolver2DFE: CompuCell3D's older explicit solvers.

What CompuCell3D 4.8 does (``FlexibleDiffusionSolverFE.cpp``, ``FastDiffusionSolver2DFE.cpp``),
in float32 as there.  Where it differs from DiffusionSolverFE (cpm/pde/diffusion_fe.py):

* One ``step()``: secretion first, once, with the constants as written (no division by a
  sub-step count), then for each field in XML order ``1 + ExtraTimesPerMCS`` diffusion steps.
  A field whose global DiffusionConstant and DecayConstant are both 0 is not diffused.
* Only the global constants (per-type coefficients are ignored) and the step
  ``c' = (DeltaT/DeltaX²)·D·(Σ_n c_n − N c0) + c0 − DeltaT·(k·c0)``.  FlexibleDiffusionSolverFE sums
  CompuCell3D's first-order offsets (4 in 2D, 6 in 3D, its order); a site of a DoNotDiffuseTo
  type keeps c0 (minus decay) and neighbours of those types are left out of the sum and of N;
  their type is read from the cell lattice at the neighbour's flat index (CompuCell3D's unchecked
  ``getQuick``: a neighbour beyond an edge reads the site that index lands on, Medium past the
  ends).  DoNotDecayIn types do not decay.  ``<CouplingTerm>`` adds ``a·c0·c_other`` (c_other as
  the other field stands when this one is updated: fields are updated one after the other), and
  only when no field has ExtraTimesPerMCS; then ConcentrationThresholds clamp.
  FastDiffusionSolver2DFE (z = 1 only) sums (y+1, x+1, y−1, x−1), N = 4, and applies neither
  DoNotDiffuseTo, coupling nor thresholds.
* Boundaries: ghost layers as DiffusionSolverFE's (``bc_ghosts``: Periodic copies, ConstantValue,
  ConstantDerivative c_edge ∓ v·DeltaX; without ``<BoundaryConditions>`` the Potts boundary:
  Periodic, else a zero derivative), and every site reads its neighbours from them (no
  boundary-indicator branch, no DiffusionSolverFE max-x quirk).
* Secretion kernels are DiffusionSolverFE's (Secretion with Uptake, SecretionOnContact,
  ConstantConcentration, in CompuCell3D's alphabetical order), with unscaled constants.

The solver runs after each Metropolis sweep, every ``Frequency`` MCS, and wherever
PDESolverCaller calls it inside the sweep (cpm/pde/fixed.py).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.cells import TYPE
from cpm.kernels.jit import OPTIONS as OPT
from cpm.neighbors import offsets as neighbor_offsets
from cpm.pde.diffusion_fe import (K_PERIODIC, KIND, NTYPES, _Field, bc_ghosts, fill_expression, fill_types,
                                  secrete, secrete_constant, secrete_on_contact)


@njit(**OPT)
def flex_diffuse(c, scratch, field, ci, flat, off, coef, dt, decay, avoid, use_avoid, no_decay, storage,
                 cpl_rows, cpl_coef, thresholds, use_thresholds, nx, ny, nz):
    """One explicit step of one field into ``scratch``, then copied back (CompuCell3D's swap)."""
    NX = nx + 2
    NY = ny + 2
    n_lat = nx * ny * nz
    nk = flat.shape[0]
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                c0 = c[p]
                cell = field[(x - 1) + nx * ((y - 1) + ny * (z - 1))]
                t0 = 0 if cell == 0 else ci[cell, TYPE]
                if use_avoid and avoid[t0]:
                    if no_decay[t0]:
                        scratch[p] = c0
                    else:
                        scratch[p] = c0 - dt * (decay * c0)
                    continue
                csum = np.float32(0.0)
                nn = 0
                for k in range(nk):
                    if use_avoid:
                        q = (x - 1 + off[k, 0]) + nx * ((y - 1 + off[k, 1]) + ny * (z - 1 + off[k, 2]))
                        nc = field[q] if 0 <= q < n_lat else 0      # CompuCell3D's unchecked getQuick
                        if avoid[0 if nc == 0 else ci[nc, TYPE]]:
                            continue
                    csum += c[p + flat[k]]
                    nn += 1
                u = coef * (csum - np.float32(nn) * c0) + c0
                if not no_decay[t0]:
                    u -= dt * (decay * c0)
                if cpl_rows.shape[0] > 0:
                    ct = np.float32(0.0)
                    for j in range(cpl_rows.shape[0]):
                        ct += cpl_coef[j] * c0 * storage[cpl_rows[j], p]
                    u += ct
                if use_thresholds:
                    if u > thresholds[1]:
                        u = thresholds[1]
                    if u < thresholds[0]:
                        u = thresholds[0]
                scratch[p] = u
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                c[p] = scratch[p]


def type_flags(ids) -> np.ndarray:
    out = np.zeros(NTYPES, dtype=np.uint8)
    for t in ids:
        out[t] = 1
    return out


class _FlexField:
    """One field's constants as CompuCell3D's flexible solvers hold them (float32)."""

    def __init__(self, fs, fd, index, use_coupling):
        f32 = np.float32
        self.spec, self.data, self.name = fs, fd, fs.name
        self.secr = _Field(fs, 0, f32(1.0), n_sub=1)          # unscaled secretion tables
        self.D = f32(fs.diffusion_constant)
        self.k = f32(fs.decay_constant)
        self.dt = f32(fd.delta_t)
        dx = f32(fd.delta_x)
        dt_dx2 = f32(self.dt / f32(dx * dx))
        self.coef = f32(f32(dt_dx2 * f32(1.0)) * self.D)      # dt_dx2 · latticeScaling (1: square) · D
        self.active = not (fs.diffusion_constant == 0.0 and fs.decay_constant == 0.0)
        self.reps = 1 + int(fd.extra_times)
        self.avoid = type_flags(fd.do_not_diffuse_to)
        self.no_decay = type_flags(fd.do_not_decay_in)
        self.use_avoid = bool(fd.do_not_diffuse_to)
        cpl = fd.coupling if use_coupling else ()
        self.cpl_rows = np.array([index[n] for n, _ in cpl], dtype=np.int64)
        self.cpl_coef = np.array([a for _, a in cpl], dtype=np.float32)
        self.bc_kinds = np.array([KIND[k] for k in fs.bc_kinds], dtype=np.int64)
        self.bc_vals = np.array(fs.bc_values, dtype=np.float64)
        self.use_thresholds = fs.thresholds is not None
        self.thresholds = np.array(fs.thresholds if fs.thresholds else (0.0, 0.0), dtype=np.float32)


class FlexibleDiffusionSolverFE:
    """One ``<Steppable Type="FlexibleDiffusionSolverFE">``: its fields and the per-call step."""
    name = "FlexibleDiffusionSolverFE"
    thresholds_apply = True
    avoid_applies = True

    _secrete = staticmethod(secrete)     # the Secretion kernel (FlexibleDiffusionSolverADE: its own uptake test)

    def __init__(self, spec, sim):
        self.spec = spec
        self.sim = sim
        self.frequency = max(int(spec.frequency), 1)
        self.dims = sim.lattice.dims
        index = sim.fields.index
        # CompuCell3D applies coupling terms only when no field of the solver has ExtraTimesPerMCS
        use_coupling = self.avoid_applies and all(fd.extra_times == 0 for fd in spec.flex)
        self.fields = [_FlexField(fs, fd, index, use_coupling) for fs, fd in zip(spec.fields, spec.flex)]
        if not self.thresholds_apply:
            for f in self.fields:
                f.use_thresholds = False
        if not self.avoid_applies:
            for f in self.fields:
                f.use_avoid = False
        P = sim.fields.n_padded
        self.tp = np.zeros(P, dtype=np.uint8)
        self.scratch = np.zeros(P, dtype=np.float32)
        self.potts_periodic = np.array([b == "Periodic" for b in sim.lattice.boundary], dtype=np.int64)
        self.off = self._offsets()
        NX, NY, _ = sim.fields.padded_dims
        self.flat = np.ascontiguousarray(self.off[:, 0] + NX * (self.off[:, 1] + NY * self.off[:, 2])).astype(np.int64)
        self.potts_off = np.ascontiguousarray(neighbor_offsets(1, self.dims, tuple(bool(v) for v in self.potts_periodic)))
        self.steps = 0

    def _offsets(self) -> np.ndarray:
        return np.ascontiguousarray(neighbor_offsets(1, self.dims, tuple(bool(v) for v in self.potts_periodic)))

    def row(self, f) -> np.ndarray:
        return self.sim.fields.storage[self.sim.fields.index[f.name]]

    # ---------------------------------------------------------------- start()
    def start(self):
        """Initial concentrations: InitialConcentrationExpression, else ConcentrationFileName."""
        nx, ny, nz = self.dims
        for f in self.fields:
            fs = f.spec
            row = self.row(f)
            if fs.initial_expression and self.expression_applies:
                from cpm.model.expr import compile_law
                prog, consts, depth = compile_law(fs.initial_expression, builtins=("x", "y", "z"),
                                                  where="InitialConcentrationExpression", example="x*y")
                code = np.array(prog, dtype=np.int64).reshape(-1, 2)
                fill_expression(row, code, np.array(consts + [0.0], dtype=np.float64), np.zeros(depth + 1),
                                nx, ny, nz)
            elif fs.initial_points is not None:
                row[:] = 0.0
                xyz, vals = fs.initial_points
                if len(vals):
                    row[self.sim.fields.flat_index(xyz[:, 0], xyz[:, 1], xyz[:, 2])] = vals

    expression_applies = True

    # ---------------------------------------------------------------- step()
    def step(self, mcs: int):
        self.secrete_all()
        self.diffuse_all()
        self.steps += 1

    def secrete_all(self):
        sim = self.sim
        nx, ny, nz = self.dims
        fill_types(self.tp, sim.lattice.field, sim.cells.ci, nx, ny, nz)
        for f in self.fields:
            s = f.secr
            c = self.row(f)
            for kind in s.kinds:
                if kind == "ConstantConcentration":
                    secrete_constant(c, self.tp, s.has_cc, s.cc, nx, ny, nz)
                elif kind == "Secretion":
                    self._secrete(c, self.tp, s.has_secr, s.secr, bool(f.spec.uptake), s.has_up, s.up_max,
                                  s.up_rel, nx, ny, nz)
                else:
                    secrete_on_contact(c, sim.lattice.field, sim.cells.ci, s.has_soc_row, s.has_soc, s.soc,
                                       self.potts_off, self.potts_periodic, nx, ny, nz)

    def diffuse_all(self):
        sim = self.sim
        nx, ny, nz = self.dims
        storage = sim.fields.storage
        for f in self.fields:
            if not f.active:
                continue
            c = self.row(f)
            for _ in range(f.reps):
                bc_ghosts(c, nx, ny, nz, f.bc_kinds, f.bc_vals, np.float32(f.data.delta_x), False)
                flex_diffuse(c, self.scratch, sim.lattice.field, sim.cells.ci, self.flat, self.off, f.coef, f.dt,
                             f.k, f.avoid, f.use_avoid, f.no_decay, storage, f.cpl_rows, f.cpl_coef, f.thresholds,
                             f.use_thresholds, nx, ny, nz)

    def info(self) -> dict:
        return {f.name: {"steps_per_mcs": f.reps if f.active else 0, "coef": float(f.coef), "decay": float(f.k)}
                for f in self.fields}


class FastDiffusionSolver2DFE(FlexibleDiffusionSolverFE):
    """``<Steppable Type="FastDiffusionSolver2DFE">``: the 2D five-point variant (no DoNotDiffuseTo,
    coupling or thresholds; neighbours summed as y+1, x+1, y−1, x−1)."""
    name = "FastDiffusionSolver2DFE"
    thresholds_apply = False
    avoid_applies = False

    def _offsets(self) -> np.ndarray:
        if self.dims[2] != 1:
            raise ValueError(f"FastDiffusionSolver2DFE needs z = 1, got {self.dims}")
        return np.array([[0, 1, 0], [1, 0, 0], [0, -1, 0], [-1, 0, 0]], dtype=np.int64)
