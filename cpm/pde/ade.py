"""FlexibleDiffusionSolverADE: CompuCell3D's alternating-direction explicit (Saul'yev) diffusion.

What CompuCell3D 4.8's ``FlexibleDiffusionSolverADE.cpp`` does, in float32 as there (padded
coordinates i = x + 1 ...; mu = D·DeltaT/DeltaX², d = number of axes longer than 1,
A = (1 − d·mu)/(1 + d·mu), B = mu/(1 + d·mu)):

1. Ghost layers from the Potts boundary only (Periodic copies, else the adjacent layer; the
   ``<BoundaryConditions>`` element is not read).
2. U = V = a copy of c.  The sites of the first and last layer of each axis get one
   forward-Euler step ``mu·(Σ_n c_n − N c0) + c0`` from the old values (x layers, then y, then z;
   the z layers loop their y index up to nz, not ny, as CompuCell3D does — clamped to the
   lattice here where CompuCell3D would run past it).
3. Forward sweep over the inner sites (i, j, k ascending, from layer 2 on axes longer than 1):
   ``U = A·c0 + B·Σ_n U_n`` (neighbours already swept are new); backward sweep (descending):
   ``V = A·c0 + B·Σ_n V_n``.  Neighbours of a DoNotDiffuseTo type are left out of the sums (N
   counts only in step 2); in the backward sweep CompuCell3D looks their type up two pixels
   off (at i+1 instead of i−1: its ``Point3D(i + 1, ...)``), reproduced.  Types beyond the
   lattice read as Medium (``get``).
4. Every site: ``½(U + V) − DeltaT·k·c0`` (DoNotDiffuseTo sites: c0 minus decay; DoNotDecayIn:
   no decay), ``<CouplingTerm>`` a·c0·c_other with the old values of every field, thresholds.

Secretion first, once per step, as FlexibleDiffusionSolverFE's but with the ADE's own uptake
test: ``c > MaxUptake`` takes MaxUptake, else ``c·RelativeUptakeRate``.  One step per MCS
(no ExtraTimesPerMCS).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.cells import TYPE
from cpm.kernels.jit import OPTIONS as OPT
from cpm.model.spec import BC_DERIVATIVE, BC_PERIODIC
from cpm.pde.diffusion_fe import KIND, bc_ghosts
from cpm.pde.flexible_fe import FlexibleDiffusionSolverFE, _FlexField


@njit(**OPT)
def _type_at(field, ci, x, y, z, nx, ny, nz):
    """Cell type at lattice (x, y, z); Medium off the lattice (Field3D::get)."""
    if x < 0 or y < 0 or z < 0 or x >= nx or y >= ny or z >= nz:
        return 0
    c = field[x + nx * (y + ny * z)]
    return 0 if c == 0 else ci[c, TYPE]


@njit(**OPT)
def _sum(src, p, i, j, k, tx, ty, tz, off, flat, field, ci, avoid, use_avoid, nx, ny, nz):
    """Σ_n src[p + n] over the first-order offsets, skipping DoNotDiffuseTo neighbours whose type
    CompuCell3D looks up at lattice (tx, ty, tz) + offset; also returns the count."""
    s = np.float32(0.0)
    cnt = 0
    for m in range(flat.shape[0]):
        if use_avoid:
            if avoid[_type_at(field, ci, tx + off[m, 0], ty + off[m, 1], tz + off[m, 2], nx, ny, nz)]:
                continue
        s += src[p + flat[m]]
        cnt += 1
    return s, cnt


@njit(**OPT)
def ade_step(c, out, U, V, field, ci, off, flat, mu, A, B, dt, decay, avoid, use_avoid, no_decay,
             storage, cpl_rows, cpl_coef, thresholds, use_thresholds, nx, ny, nz):
    NX = nx + 2
    NY = ny + 2
    NZ = nz + 2
    offX = 2 if nx > 1 else 1
    offY = 2 if ny > 1 else 1
    offZ = 2 if nz > 1 else 1
    for p in range(c.shape[0]):
        U[p] = c[p]
    # 2. forward-Euler on the boundary layers (x, then y, then z)
    for axis in range(3):
        for b in range(2):
            if axis == 0:
                la, lb, lc = NY - 2, NZ - 2, 0
            elif axis == 1:
                la, lb, lc = NX - 2, NZ - 2, 0
            else:
                la, lb, lc = NX - 2, min(NZ - 2, NY - 2), 0   # sic: CompuCell3D's j < NZ - 1
            for a1 in range(1, la + 1):
                for a2 in range(1, lb + 1):
                    if axis == 0:
                        i = 1 if b == 0 else NX - 2
                        j, k = a1, a2
                    elif axis == 1:
                        j = 1 if b == 0 else NY - 2
                        i, k = a1, a2
                    else:
                        k = 1 if b == 0 else NZ - 2
                        i, j = a1, a2
                    p = i + NX * (j + NY * k)
                    c0 = c[p]
                    s, cnt = _sum(c, p, i, j, k, i - 1, j - 1, k - 1, off, flat, field, ci, avoid, use_avoid,
                                  nx, ny, nz)
                    U[p] = mu * (s - np.float32(cnt) * c0) + c0
    for p in range(c.shape[0]):
        V[p] = U[p]
    # 3. the two sweeps over the inner sites
    for i in range(offX, NX - offX):
        for j in range(offY, NY - offY):
            for k in range(offZ, NZ - offZ):
                p = i + NX * (j + NY * k)
                s, cnt = _sum(U, p, i, j, k, i - 1, j - 1, k - 1, off, flat, field, ci, avoid, use_avoid,
                              nx, ny, nz)
                U[p] = A * c[p] + B * s
    for i in range(NX - 1 - offX, offX - 1, -1):
        for j in range(NY - 1 - offY, offY - 1, -1):
            for k in range(NZ - 1 - offZ, offZ - 1, -1):
                p = i + NX * (j + NY * k)
                s, cnt = _sum(V, p, i, j, k, i + 1, j + 1, k + 1, off, flat, field, ci, avoid, use_avoid,
                              nx, ny, nz)
                V[p] = A * c[p] + B * s
    # 4. average, decay, coupling, thresholds
    for z in range(1, nz + 1):
        for y in range(1, ny + 1):
            for x in range(1, nx + 1):
                p = x + NX * (y + NY * z)
                c0 = c[p]
                t0 = _type_at(field, ci, x - 1, y - 1, z - 1, nx, ny, nz)
                if avoid[t0]:
                    if no_decay[t0]:
                        out[p] = c0
                    else:
                        out[p] = c0 - dt * (decay * c0)
                    continue
                u = np.float32(0.5 * (np.float64(U[p]) + np.float64(V[p])))
                if not no_decay[t0]:
                    u -= dt * (decay * c0)
                if cpl_rows.shape[0] > 0:
                    ct = np.float32(0.0)
                    for m in range(cpl_rows.shape[0]):
                        ct += cpl_coef[m] * c0 * storage[cpl_rows[m], p]
                    u += ct
                if use_thresholds:
                    if u > thresholds[1]:
                        u = thresholds[1]
                    if u < thresholds[0]:
                        u = thresholds[0]
                out[p] = u


@njit(**OPT)
def ade_secrete(c, tp, has, val, do_uptake, has_up, up_max, up_rel, nx, ny, nz):
    """The ADE's Secretion with Uptake: c += s; then c > MaxUptake ? −MaxUptake : −c·rate."""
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
                    if cur > up_max[t]:
                        c[p] = c[p] - up_max[t]
                    else:
                        c[p] = c[p] - cur * up_rel[t]


class FlexibleDiffusionSolverADE(FlexibleDiffusionSolverFE):
    """``<Steppable Type="FlexibleDiffusionSolverADE">``: FlexibleDiffusionSolverFE's fields and
    secretion tables, the ADE's step."""
    name = "FlexibleDiffusionSolverADE"
    expression_applies = False

    _secrete = staticmethod(ade_secrete)  # secrete_all is FlexibleDiffusionSolverFE's, with this kernel

    def __init__(self, spec, sim):
        super().__init__(spec, sim)
        # coupling applies whatever ExtraTimesPerMCS says (the ADE ignores it)
        index = sim.fields.index
        self.fields = [_FlexField(fs, fd, index, True) for fs, fd in zip(spec.fields, spec.flex)]
        per = [b == "Periodic" for b in sim.lattice.boundary]
        kinds = [BC_PERIODIC if per[a // 2] else BC_DERIVATIVE for a in range(6)]
        self.ade_kinds = np.array([KIND[k] for k in kinds], dtype=np.int64)
        self.ade_vals = np.zeros(6, dtype=np.float64)
        n = sim.fields.n_padded
        self.U = np.zeros(n, dtype=np.float32)
        self.V = np.zeros(n, dtype=np.float32)
        self.out = np.zeros((len(self.fields), n), dtype=np.float32)
        self.d = sum(1 for v in self.dims if v > 1)

    def diffuse_all(self):
        sim = self.sim
        nx, ny, nz = self.dims
        storage = sim.fields.storage
        f32 = np.float32
        coupled = any(f.cpl_rows.shape[0] for f in self.fields)
        for i, f in enumerate(self.fields):
            c = self.row(f)
            mu = f.coef
            d = f32(self.d)
            A = f32(f32(f32(1.0) - d * mu) / f32(f32(1.0) + d * mu))
            B = f32(mu / f32(f32(1.0) + d * mu))
            bc_ghosts(c, nx, ny, nz, self.ade_kinds, self.ade_vals, f32(1.0), False)
            ade_step(c, self.out[i], self.U, self.V, sim.lattice.field, sim.cells.ci, self.off, self.flat, mu, A, B,
                     f.dt, f.k, f.avoid, f.use_avoid, f.no_decay, storage, f.cpl_rows, f.cpl_coef, f.thresholds,
                     f.use_thresholds, nx, ny, nz)
            if not coupled:               # CompuCell3D swaps each field at once without coupling terms
                self._copy_back(c, self.out[i])
        if coupled:
            for i, f in enumerate(self.fields):
                self._copy_back(self.row(f), self.out[i])

    def _copy_back(self, c, out):
        nx, ny, nz = self.dims
        cv = c.reshape(self.sim.fields.padded_dims, order="F")
        ov = out.reshape(self.sim.fields.padded_dims, order="F")
        cv[1:nx + 1, 1:ny + 1, 1:nz + 1] = ov[1:nx + 1, 1:ny + 1, 1:nz + 1]
