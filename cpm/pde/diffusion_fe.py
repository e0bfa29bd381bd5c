"""DiffusionSolverFE: CompuCell3D's explicit (forward-Euler) diffusion, decay and secretion.

What CompuCell3D 4.8's CPU solver does (``DiffusionSolverFE.cpp``, ``DiffusionSolverFE_CPU.cpp``,
``DiffSecrData.cpp``), reproduced step by step in float32:

* Units: the constants are per pixel and per MCS (``DeltaX``/``DeltaT`` do not scale them).
  Each field gets ``n = max(ceil(Dmax / Dstable), ceil(kmax / 1))`` sub-steps per MCS, with
  ``Dmax``/``kmax`` the largest diffusion/decay coefficient over all types (negative ones
  count as 0) and ``Dstable = 0.23`` on a lattice with a dimension 1 (2D), ``0.14`` in 3D;
  every diffusion, decay, secretion and uptake constant is divided by ``n`` (constant
  concentrations are not).  ``n = 0`` (nothing diffuses or decays): secretion runs once.
* One sub-step: ghost cells get their boundary values, then every site is updated from
  the old values (a scratch array) with the first-order neighbours of CompuCell3D's
  offset table (4 in 2D, 6 in 3D, its order):
  ``c' = D0 (Σ_n c_n − N c0) + (1 − k0) c0`` where neighbours whose type has
  ``|D| < FLT_EPSILON`` are left out of the sum and of ``N``; when any
  ``<DiffusionCoefficient CellType>`` is given ("variable diffusion") the first term is
  halved and ``½ Σ_n D_n (c_n − c0)`` added (so the flux between two sites uses the mean
  of their coefficients); then the optional ConcentrationThresholds clamp.  After the
  update: ConstantConcentration, then Secretion with Uptake, then SecretionOnContact (the
  order of CompuCell3D's ``std::set`` of secretion kinds).
* Boundaries (six planes): Periodic copies the opposite layer; ConstantValue v puts v
  in the ghost; ConstantDerivative v puts c_edge ∓ v (min plane −, max plane +).  On
  axes longer than 2 pixels the edge sites use these values directly and a ConstantValue
  or ConstantDerivative neighbour always counts (whatever the ghost's type), as in
  CompuCell3D.  Ghost sites take the type of the site they copy for the diffusivity test.
* Uptake: ``c −= min(MaxUptake, c_before · RelativeUptakeRate)`` (``c_before`` = the value
  before this sub-step's secretion).  SecretionOnContact: a site of type T next to a site
  of type U (another cell, Potts neighbourhood of order 1) becomes ``c_before + s(T, U)``,
  the last matching neighbour deciding; Medium sites do not skip Medium neighbours.

The solver runs in ``Simulation.run_steppers`` after each Metropolis sweep (CompuCell3D's
``Simulator::step``: C++ steppables follow the sweep), every ``Frequency`` MCS.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.cells import TYPE
from cpm.kernels.expr import evaluate
from cpm.model.diffusion import NTYPES, field_substeps, type_tables as _type_tables
from cpm.model.spec import BC_DERIVATIVE, BC_PERIODIC, BC_VALUE
from cpm.neighbors import neighbor_index, offsets as neighbor_offsets

from cpm.kernels.jit import OPTIONS as OPT
FLT_EPS = np.float32(np.finfo(np.float32).eps)
# CompuCell3D's BoundaryConditionSpecifier: plane kinds and the indicator values
K_PERIODIC, K_VALUE, K_DERIVATIVE = 0, 1, 2
KIND = {BC_PERIODIC: K_PERIODIC, BC_VALUE: K_VALUE, BC_DERIVATIVE: K_DERIVATIVE}
INTERNAL, BOUNDARY = -2, -1
MIN_X, MAX_X, MIN_Y, MAX_Y, MIN_Z, MAX_Z = range(6)
STABLE_2D, STABLE_3D = np.float32(0.23), np.float32(0.14)


# ------------------------------------------------------------------ kernels
@njit(**OPT)
def fill_types(tp, field, ci, nx, ny, nz):
    """The padded cell-type array from the lattice (CompuCell3D's init_cell_type_and_id_arrays)."""
    NX = nx + 2
    NY = ny + 2
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                c = field[x + nx * (y + ny * z)]
                t = 0 if c == 0 else ci[c, TYPE]
                tp[(x + 1) + NX * ((y + 1) + NY * (z + 1))] = t


@njit(**OPT)
def prep_type_ghosts(tp, nx, ny, nz, per):
    """prepCellTypeField: ghost layers of the type array (periodic copy or the adjacent layer)."""
    NX = nx + 2
    NY = ny + 2
    NZ = nz + 2
    for y in range(NY):
        for z in range(NZ):
            r = NX * (y + NY * z)
            if per[0]:
                tp[r] = tp[r + nx]
                tp[r + nx + 1] = tp[r + 1]
            else:
                tp[r] = tp[r + 1]
                tp[r + nx + 1] = tp[r + nx]
    for x in range(NX):
        for z in range(NZ):
            if per[1]:
                tp[x + NX * (0 + NY * z)] = tp[x + NX * (ny + NY * z)]
                tp[x + NX * (ny + 1 + NY * z)] = tp[x + NX * (1 + NY * z)]
            else:
                tp[x + NX * (0 + NY * z)] = tp[x + NX * (1 + NY * z)]
                tp[x + NX * (ny + 1 + NY * z)] = tp[x + NX * (ny + NY * z)]
    for x in range(NX):
        for y in range(NY):
            if per[2]:
                tp[x + NX * (y + NY * 0)] = tp[x + NX * (y + NY * nz)]
                tp[x + NX * (y + NY * (nz + 1))] = tp[x + NX * (y + NY * 1)]
            else:
                tp[x + NX * (y + NY * 0)] = tp[x + NX * (y + NY * 1)]
                tp[x + NX * (y + NY * (nz + 1))] = tp[x + NX * (y + NY * nz)]


@njit(**OPT)
def bc_ghosts(c, nx, ny, nz, kinds, vals, dx, fe_quirk=True):
    """boundaryConditionInit (detailed branch): the concentration ghost layers of one field
    (``fe_quirk``: DiffusionSolverFE's max-x ConstantDerivative test of ny; ReactionDiffusionSolverFE
    has none)."""
    NX = nx + 2
    NY = ny + 2
    d = np.float32(dx)
    if nx > 1:
        for y in range(1, ny + 1):
            for z in range(1, nz + 1):
                r = NX * (y + NY * z)
                if kinds[0] == K_PERIODIC or kinds[1] == K_PERIODIC:
                    c[r] = c[r + nx]
                    c[r + nx + 1] = c[r + 1]
                else:
                    if kinds[0] == K_VALUE:
                        c[r] = np.float32(vals[0])
                    elif kinds[0] == K_DERIVATIVE:
                        c[r] = c[r + 1] - np.float32(vals[0]) * d
                    if kinds[1] == K_VALUE:
                        c[r + nx + 1] = np.float32(vals[1])
                    elif kinds[1] == K_DERIVATIVE and (ny > 1 or not fe_quirk):   # sic: DSFE tests ny here
                        c[r + nx + 1] = c[r + nx] + np.float32(vals[1]) * d
    if ny > 1:
        for x in range(1, nx + 1):
            for z in range(1, nz + 1):
                lo = x + NX * (0 + NY * z)
                hi = x + NX * (ny + 1 + NY * z)
                if kinds[2] == K_PERIODIC or kinds[3] == K_PERIODIC:
                    c[lo] = c[x + NX * (ny + NY * z)]
                    c[hi] = c[x + NX * (1 + NY * z)]
                else:
                    if kinds[2] == K_VALUE:
                        c[lo] = np.float32(vals[2])
                    elif kinds[2] == K_DERIVATIVE:
                        c[lo] = c[x + NX * (1 + NY * z)] - np.float32(vals[2]) * d
                    if kinds[3] == K_VALUE:
                        c[hi] = np.float32(vals[3])
                    elif kinds[3] == K_DERIVATIVE:
                        c[hi] = c[x + NX * (ny + NY * z)] + np.float32(vals[3]) * d
    if nz > 1:
        for x in range(1, nx + 1):
            for y in range(1, ny + 1):
                lo = x + NX * (y + NY * 0)
                hi = x + NX * (y + NY * (nz + 1))
                if kinds[4] == K_PERIODIC or kinds[5] == K_PERIODIC:
                    c[lo] = c[x + NX * (y + NY * nz)]
                    c[hi] = c[x + NX * (y + NY * 1)]
                else:
                    if kinds[4] == K_VALUE:
                        c[lo] = np.float32(vals[4])
                    elif kinds[4] == K_DERIVATIVE:
                        c[lo] = c[x + NX * (y + NY * 1)] - np.float32(vals[4]) * d
                    if kinds[5] == K_VALUE:
                        c[hi] = np.float32(vals[5])
                    elif kinds[5] == K_DERIVATIVE:
                        c[hi] = c[x + NX * (y + NY * nz)] + np.float32(vals[5]) * d


@njit(**OPT)
def _bc_neighbor(nb, kinds, vals, c0):
    """The value a ConstantValue/ConstantDerivative ghost neighbour contributes (double, as in
    CompuCell3D: the central site's value for the derivative, DeltaX taken as 1)."""
    if kinds[nb] == K_VALUE:
        return vals[nb]
    if nb == MIN_X or nb == MIN_Y or nb == MIN_Z:
        return np.float64(c0) - vals[nb] * 1.0
    return np.float64(c0) + vals[nb] * 1.0


@njit(**OPT)
def diffuse(c, scratch, tp, ind, diff, decay, flat, variable, kinds, vals, thresholds, use_thresholds,
            nx, ny, nz):
    """One forward-Euler sub-step of one field (diffuseSingleField), in place (via ``scratch``)."""
    NX = nx + 2
    NY = ny + 2
    nk = flat.shape[0]
    half = np.float32(2.0)
    one = np.float32(1.0)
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
                nn = nk
                if ind[p] == INTERNAL:
                    for k in range(nk):
                        q = p + flat[k]
                        if abs(diff[tp[q]]) < FLT_EPS:
                            nn -= 1
                            continue
                        csum += c[q]
                    csum -= np.float32(nn) * c0
                    csum *= D0
                    if variable and diffusive:
                        csum /= half
                        for k in range(nk):
                            q = p + flat[k]
                            vsum += diff[tp[q]] * (c[q] - c0)
                        vsum /= half
                else:
                    for k in range(nk):
                        q = p + flat[k]
                        nb = ind[q]
                        if nb == INTERNAL or nb == BOUNDARY or kinds[nb] == K_PERIODIC:
                            if abs(diff[tp[q]]) < FLT_EPS:
                                nn -= 1
                                continue
                            csum += c[q]
                        else:
                            csum = np.float32(np.float64(csum) + _bc_neighbor(nb, kinds, vals, c0))
                    csum -= np.float32(nn) * c0
                    csum *= D0
                    if variable and diffusive:
                        csum /= half
                        for k in range(nk):
                            q = p + flat[k]
                            nb = ind[q]
                            co = c[q]
                            if not (nb == INTERNAL or nb == BOUNDARY or kinds[nb] == K_PERIODIC):
                                co = np.float32(_bc_neighbor(nb, kinds, vals, c0))
                            vsum += diff[tp[q]] * (co - c0)
                        vsum /= half
                u = (csum + vsum) + (one - decay[t0]) * c0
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


@njit(**OPT)
def secrete_constant(c, tp, has, val, nx, ny, nz):
    """ConstantConcentration: c = value in every site of a listed type (Medium included)."""
    NX = nx + 2
    NY = ny + 2
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                t = tp[p]
                if has[t]:
                    c[p] = val[t]


@njit(**OPT)
def secrete(c, tp, has, val, do_uptake, has_up, up_max, up_rel, nx, ny, nz):
    """Secretion (c += s) then Uptake (c −= min(MaxUptake, c_before · RelativeUptakeRate))."""
    NX = nx + 2
    NY = ny + 2
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                t = tp[p]
                cur = c[p]
                if has[t]:
                    c[p] = cur + val[t]
                if do_uptake and has_up[t]:
                    if cur * up_rel[t] > up_max[t]:
                        c[p] = c[p] - up_max[t]
                    else:
                        c[p] = c[p] - cur * up_rel[t]


@njit(**OPT)
def secrete_on_contact(c, field, ci, has_row, has, val, off, per, nx, ny, nz):
    """SecretionOnContact over the Potts first-order neighbours (the last matching one decides)."""
    NX = nx + 2
    NY = ny + 2
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                cell = field[x + nx * (y + ny * z)]
                t = 0 if cell == 0 else ci[cell, TYPE]
                if not has_row[t]:
                    continue
                p = (x + 1) + NX * ((y + 1) + NY * (z + 1))
                cur = c[p]
                for k in range(off.shape[0]):
                    q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], nx, ny, nz, per[0], per[1], per[2])
                    if q < 0:
                        continue
                    nc = field[q]
                    if cell != 0 and nc == cell:
                        continue
                    u = 0 if nc == 0 else ci[nc, TYPE]
                    if has[t, u]:
                        c[p] = cur + val[t, u]


@njit(**OPT)
def fill_expression(c, code, consts, stack, nx, ny, nz):
    """InitialConcentrationExpression: muParser's double value at (x, y, z), stored as float."""
    NX = nx + 2
    NY = ny + 2
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                v = evaluate(code, consts, stack, stack, np.float64(x), np.float64(y), np.float64(z))
                c[(x + 1) + NX * ((y + 1) + NY * (z + 1))] = np.float32(v)


def bc_indicator(dims) -> np.ndarray:
    """boundaryConditionIndicatorInit: INTERNAL everywhere, then (z, y, then x, the later axis
    winning at edges) the ghost planes MIN/MAX and the edge sites BOUNDARY on axes longer than 2."""
    nx, ny, nz = dims
    ind = np.full((nx + 2, ny + 2, nz + 2), INTERNAL, dtype=np.int8, order="F")
    if nz > 2:
        ind[:, :, 0] = MIN_Z
        ind[:, :, nz + 1] = MAX_Z
        ind[1:nx + 1, 1:ny + 1, 1] = BOUNDARY
        ind[1:nx + 1, 1:ny + 1, nz] = BOUNDARY
    if ny > 2:
        ind[:, 0, :] = MIN_Y
        ind[:, ny + 1, :] = MAX_Y
        ind[1:nx + 1, 1, 1:nz + 1] = BOUNDARY
        ind[1:nx + 1, ny, 1:nz + 1] = BOUNDARY
    if nx > 2:
        ind[0, :, :] = MIN_X
        ind[nx + 1, :, :] = MAX_X
        ind[1, 1:ny + 1, 1:nz + 1] = BOUNDARY
        ind[nx, 1:ny + 1, 1:nz + 1] = BOUNDARY
    return np.ascontiguousarray(ind.ravel(order="F"))


# ------------------------------------------------------------------ one field's packed parameters
class _Field:
    """A field's per-type tables with every rate divided by ``n_sub`` (its own sub-step count,
    or the one a solver imposes on all its fields: ReactionDiffusionSolverFE)."""

    def __init__(self, fs, n_types, stable, n_sub=None):
        self.spec = fs
        self.name = fs.name
        f32 = np.float32
        diff, decay = _type_tables(fs)
        self.variable = bool(fs.diffusion_by_type)
        n = field_substeps(fs, stable) if n_sub is None else int(n_sub)
        self.n_sub = n
        scale = f32(n) if n > 0 else f32(1.0)
        if n > 0:
            diff = (diff / scale).astype(np.float32)
            decay = (decay / scale).astype(np.float32)
        self.diff, self.decay = diff, decay
        self.has_secr = np.zeros(NTYPES, dtype=np.uint8)
        self.secr = np.zeros(NTYPES, dtype=np.float32)
        for t, v in fs.secretion.items():
            self.has_secr[t] = 1
            self.secr[t] = f32(v) / scale if n > 0 else f32(v)
        self.has_up = np.zeros(NTYPES, dtype=np.uint8)
        self.up_max = np.zeros(NTYPES, dtype=np.float32)
        self.up_rel = np.zeros(NTYPES, dtype=np.float32)
        for t, (mx, rel) in fs.uptake.items():
            self.has_up[t] = 1
            self.up_max[t] = f32(mx) / scale if n > 0 else f32(mx)
            self.up_rel[t] = f32(rel) / scale if n > 0 else f32(rel)
        self.has_cc = np.zeros(NTYPES, dtype=np.uint8)
        self.cc = np.zeros(NTYPES, dtype=np.float32)
        for t, v in fs.constant_concentration.items():
            self.has_cc[t] = 1
            self.cc[t] = f32(v)
        self.has_soc_row = np.zeros(NTYPES, dtype=np.uint8)
        self.has_soc = np.zeros((NTYPES, NTYPES), dtype=np.uint8)
        self.soc = np.zeros((NTYPES, NTYPES), dtype=np.float32)
        for t, row in fs.secretion_on_contact.items():
            self.has_soc_row[t] = 1
            for u, v in row.items():
                self.has_soc[t, u] = 1
                self.soc[t, u] = f32(v) / scale if n > 0 else f32(v)
        # which secretion functions CompuCell3D calls, in its (alphabetical std::set) order
        self.kinds = []
        if fs.constant_concentration:
            self.kinds.append("ConstantConcentration")
        if fs.secretion or fs.uptake:
            self.kinds.append("Secretion")
        if fs.secretion_on_contact:
            self.kinds.append("SecretionOnContact")
        self.bc_kinds = np.array([KIND[k] for k in fs.bc_kinds], dtype=np.int64)
        self.bc_vals = np.array(fs.bc_values, dtype=np.float64)
        self.use_thresholds = fs.thresholds is not None
        self.thresholds = np.array(fs.thresholds if fs.thresholds else (0.0, 0.0), dtype=np.float32)


class DiffusionSolverFE:
    """One ``<Steppable Type="DiffusionSolverFE">``: its fields' parameters and the per-MCS step."""
    name = "DiffusionSolverFE"

    def __init__(self, spec, sim):
        self.spec = spec
        self.frequency = max(int(spec.frequency), 1)
        self.sim = sim
        dims = sim.lattice.dims
        self.dims = dims
        self.stable = STABLE_2D if min(dims) == 1 else STABLE_3D
        self.fields = self._make_fields(spec)
        P = sim.fields.n_padded
        self.tp = np.zeros(P, dtype=np.uint8)
        self.scratch = np.zeros(P, dtype=np.float32)
        self.ind = bc_indicator(dims)
        self.potts_periodic = np.array([b == "Periodic" for b in sim.lattice.boundary], dtype=np.int64)
        self.solver_periodic = self.potts_periodic      # CompuCell3D's periodicBoundaryCheckVector
        off = neighbor_offsets(1, dims, tuple(bool(v) for v in self.potts_periodic))
        NX, NY, _ = sim.fields.padded_dims
        self.flat = np.ascontiguousarray(off[:, 0] + NX * (off[:, 1] + NY * off[:, 2])).astype(np.int64)
        self.potts_off = np.ascontiguousarray(off)
        self.steps = 0                       # step() calls so far

    def steer(self, spec):
        """Steering (CompuCell3D's ``update``): new constants, secretion and boundary conditions for
        the same fields, re-scaled; the concentrations stay."""
        old = [f.name for f in self.fields]
        new = [fs.name for fs in spec.fields]
        if new != old:
            raise NotImplementedError(f"steering {self.name}: the fields changed ({old} -> {new}); adding, "
                                      f"removing or renaming fields while running is not supported (nor is it in "
                                      f"CompuCell3D)")
        self.spec = spec
        self.frequency = max(int(spec.frequency), 1)
        self.fields = self._make_fields(spec)

    def _make_fields(self, spec) -> list:
        return [_Field(fs, self.sim.n_types, self.stable) for fs in spec.fields]

    def row(self, f: _Field) -> np.ndarray:
        return self.sim.fields.storage[self.sim.fields.index[f.name]]

    # ---------------------------------------------------------------- CompuCell3D's start()
    def start(self):
        """Initial concentrations: the expression if given, else the file, else zero."""
        nx, ny, nz = self.dims
        for f in self.fields:
            fs = f.spec
            row = self.row(f)
            if fs.initial_expression:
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
                    idx = self.sim.fields.flat_index(xyz[:, 0], xyz[:, 1], xyz[:, 2])
                    row[idx] = vals               # file order: a later line for a site wins

    # ---------------------------------------------------------------- CompuCell3D's step()
    def step(self, mcs: int):
        sim = self.sim
        nx, ny, nz = self.dims
        ci = sim.cells.ci
        field = sim.lattice.field
        fill_types(self.tp, field, ci, nx, ny, nz)
        for f in self.fields:
            per = np.array([self.solver_periodic[a] or f.bc_kinds[2 * a] == K_PERIODIC
                            or f.bc_kinds[2 * a + 1] == K_PERIODIC for a in range(3)], dtype=np.int64)
            prep_type_ghosts(self.tp, nx, ny, nz, per)
            c = self.row(f)
            if f.n_sub == 0:
                self._secrete(f, c)
            for _ in range(f.n_sub):
                bc_ghosts(c, nx, ny, nz, f.bc_kinds, f.bc_vals, np.float32(f.spec.delta_x))
                diffuse(c, self.scratch, self.tp, self.ind, f.diff, f.decay, self.flat, f.variable, f.bc_kinds,
                        f.bc_vals, f.thresholds, f.use_thresholds, nx, ny, nz)
                self._secrete(f, c)
        self.steps += 1

    def _secrete(self, f: _Field, c):
        nx, ny, nz = self.dims
        for kind in f.kinds:
            if kind == "ConstantConcentration":
                secrete_constant(c, self.tp, f.has_cc, f.cc, nx, ny, nz)
            elif kind == "Secretion":
                secrete(c, self.tp, f.has_secr, f.secr, bool(f.spec.uptake), f.has_up, f.up_max, f.up_rel,
                        nx, ny, nz)
            else:
                sim = self.sim
                secrete_on_contact(c, sim.lattice.field, sim.cells.ci, f.has_soc_row, f.has_soc, f.soc,
                                   self.potts_off, self.potts_periodic, nx, ny, nz)

    def info(self) -> dict:
        """Per field: sub-steps per MCS and the per-sub-step constants (tests, summaries)."""
        return {f.name: {"substeps": f.n_sub, "diffusion": float(f.diff[0]), "decay": float(f.decay[0]),
                         "variable": f.variable} for f in self.fields}
