"""ReactionDiffusionSolverFVM: CompuCell3D's explicit finite-volume reaction-diffusion solver.

What CompuCell3D 4.8's ``ReactionDiffusionSolverFVM.cpp`` does on a square lattice (the spec:
``cpm/model/fvm.py``), in double precision per finite volume (one per site):

* dc/dt of field i at volume p = sum over its surfaces s (CompuCell3D's neighbour order 1,
  4 in 2D, 6 in 3D) of a flux ``f0 c_p + f1 c_q + f2`` (q the volume across s), plus the
  reactions ``Mult(...) c_p + Indep(...)`` (muParser, in the fields' symbols at p, x, y, z and
  t = the solver's time in seconds), plus secretion.  Surface fluxes, with L the length
  across s and D_p the diffusivity at p:
    diffusive      D = 2 D_p D_q / (D_p + D_q) (0 if either is 0): (-D/L^2, D/L^2, 0)
    permeable      (<SimplePermInt/>, between two different cells or a cell and Medium):
                   (-bias_p P/L, bias_q P/L, 0) with the permeation coefficient P and the
                   bias coefficients of the two sides (CompuCell3D's getPermeableCoefficients)
    ConstantValue  v on the lattice boundary: (-2 D_p/L^2, 0, 2 D_p v/L^2)
    ConstantDerivative v (every boundary by default, v = 0): (0, 0, -D_p v/L)
  Diffusivity: the DiffusionConstant; by type: the cell's coefficient (set from its type
  the first time the solver steps, then per cell; CompuCell3D never re-reads the type), the
  constant in Medium; diffusivity field in medium / everywhere: the float field
  ``<Name>Diff`` (steppables write it) in Medium / at every site.
* Secretion (per site, by the site's cell type, Medium = 0): a type with <Secretion> adds
  its rate minus ``min(MaxUptake, c * RelativeUptakeRate)`` if it has Uptake (Uptake alone
  does nothing); else SecretionOnContact adds, for a cell, the rates of every distinct type
  it touches; else ConstantConcentration sets c (before the fluxes are computed).
* One MCS = DeltaT seconds: without <AutoTimeSubStep/> one explicit step of DeltaT; with it,
  steps of ``min over volumes and fields of 1 / (|sum f0 + Mult| + 1.001 sum |f1|)`` (never
  past the MCS's end), secretion recomputed each step.  Update: ``c = max(c + dt (dc/dt), 0)``.
* Python writes of a concentration go to the double value (as a float, CompuCell3D's field
  wrap); cpm's float32 field arrays (what Chemotaxis and steppables read) are the floats of
  the doubles after each step, and a value a steppable changed there is read back before
  the next step (a write of exactly the current float is not seen: a difference of less
  than one float rounding).
* A volume fixed by ``useFixedFVConcentration`` takes its value before the fluxes are
  computed (CompuCell3D sets it during the parallel flux pass; neighbours may see either).

Not implemented (a clear error): FluctuationCompensator, hexagonal lattices (CompuCell3D
refuses them too).  Like the other C++ solvers it runs after each sweep, every Frequency MCS.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.cells import TYPE
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import OPTIONS as OPT
from cpm.model.expr import compile_vars, is_zero
from cpm.model.fvm import (BC_FLUX, BC_VALUE, MODE_BY_TYPE, MODE_CONSTANT, MODE_FIELD_EVERYWHERE,
                           MODE_FIELD_IN_MEDIUM)
from cpm.neighbors import offsets as neighbor_offsets

K_ZERO, K_DIFFUSIVE, K_PERMEABLE, K_FLUX, K_VALUE = 0, 1, 2, 3, 4
BUILTINS = ("x", "y", "z", "t")
SURFACE_NAMES = {(0, 1): "MaxX", (0, -1): "MinX", (1, 1): "MaxY", (1, -1): "MinY", (2, 1): "MaxZ", (2, -1): "MinZ"}


@njit(**OPT)
def _flux(kind, v, Dp, Dq, L, q, same_cell, perm, bias, nbias):
    """(f0, f1, f2) of one surface (CompuCell3D's surface flux functions)."""
    if kind == K_DIFFUSIVE or (kind == K_PERMEABLE and same_cell):
        if q < 0 or Dp * Dq == 0:
            return 0.0, 0.0, 0.0
        out = 2 * Dp * Dq / (Dp + Dq) / L / L
        return -out, out, 0.0
    if kind == K_PERMEABLE:
        if q < 0:
            return 0.0, 0.0, 0.0
        out = perm / L
        return -bias * out, nbias * out, 0.0
    if kind == K_FLUX:
        return 0.0, 0.0, -Dp * v / L
    if kind == K_VALUE:
        out = 2 * Dp / L / L
        return -out, 0.0, out * v
    return 0.0, 0.0, 0.0


@njit(**OPT)
def fvm_pass(i, conc, aux, D, kind, bcv, nbr, slen, cellid, ctype, fixed, cperm, cbias, perm_tab, bias_tab,
             use_cif, cout, mcode, mconsts, mstack, has_mult, icode, iconsts, istack, has_indep, vars, t,
             dims, stable, dtmin):
    """dc/dt of field ``i`` into ``aux[i]`` (solve()), and with ``stable`` each volume's largest
    stable step into ``dtmin`` (solveStable(); the sums in its order)."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    ns = nbr.shape[1]
    nf = conc.shape[0]
    n = conc.shape[1]
    for p in range(n):
        if fixed[p]:
            continue
        c0 = conc[i, p]
        Dp = D[p]
        a = 0.0
        den1 = 0.0
        den2 = 0.0
        cp = cellid[p]
        for s in range(ns):
            q = nbr[p, s]
            Dq = 0.0
            same = True
            perm = 0.0
            bias = 1.0
            nbias = 1.0
            k = kind[p, s]
            if q >= 0:
                Dq = D[q]
                cq = cellid[q]
                same = cq == cp
                if k == K_PERMEABLE and not same:
                    tq = ctype[q]
                    tp = ctype[p]
                    if cp > 0:
                        perm = cperm[cp, tq]
                        bias = cbias[cp, tq]
                        nbias = cbias[cq, tp] if cq > 0 else bias_tab[0, tp]
                    else:
                        perm = perm_tab[0, tq]
                        bias = bias_tab[0, tq]
                        nbias = cbias[cq, 0]
            f0, f1, f2 = _flux(k, bcv[p, s], Dp, Dq, slen[s], q, same, perm, bias, nbias)
            if stable:
                den1 += f0
                a += f2
            else:
                a += f0 * c0 + f2
            if q >= 0:
                if stable:
                    den2 += abs(f1)
                a += f1 * conc[i, q]
                if use_cif and cp > 0 and cellid[q] != cp:
                    outward = cout[cp] - (cout[cellid[q]] if cellid[q] > 0 else 0.0)
                    a += -Dp * outward / slen[s]
        mult = 0.0
        indep = 0.0
        if has_mult or has_indep:
            z = p // (nx * ny)
            y = (p - z * nx * ny) // nx
            x = p - nx * (y + ny * z)
            vars[0] = x
            vars[1] = y
            vars[2] = z
            vars[3] = t
            for j in range(nf):
                vars[4 + j] = conc[j, p]
            if has_mult:
                mult = evaluate(mcode, mconsts, mstack, vars, vars[0], vars[1], vars[2])
            if has_indep:
                indep = evaluate(icode, iconsts, istack, vars, vars[0], vars[1], vars[2])
        if stable:
            den1 += mult
            den = abs(den1) + 1.001 * den2
            a += den1 * c0 + indep
            if den > 0 and 1.0 / den < dtmin[p]:
                dtmin[p] = 1.0 / den
        else:
            a += mult * c0 + indep
        aux[i, p] += a


@njit(**OPT)
def fvm_secrete(i, conc, secr, ctype, cellid, has_secr, rate, has_up, up_max, up_rel, has_soc_row, soc,
                nbr_types, has_cc, cc):
    """One field's secretion rates into ``secr[i]`` (ConstantConcentration sets the value)."""
    for p in range(conc.shape[1]):
        t = ctype[p]
        r = 0.0
        if has_secr[t]:
            r = np.float64(rate[t])
            if has_up[t]:
                u = conc[i, p] * np.float64(up_rel[t])
                m = np.float64(up_max[t])
                r -= m if m < u else u
        elif has_soc_row[t]:
            c = cellid[p]
            if c > 0:
                for u in range(soc.shape[1]):
                    if nbr_types[c, u]:
                        r += np.float64(soc[t, u])
        elif has_cc[t]:
            conc[i, p] = np.float64(cc[t])
        secr[i, p] += r


class ReactionDiffusionSolverFVM:
    """One ``<Steppable Type="ReactionDiffusionSolverFVM">``."""
    name = "ReactionDiffusionSolverFVM"

    def __init__(self, spec, sim):
        if spec.fluctuation_compensator:
            raise NotImplementedError("ReactionDiffusionSolverFVM: <FluctuationCompensator/> is not implemented yet")
        if getattr(sim.lattice, "hexagonal", False):
            raise NotImplementedError("ReactionDiffusionSolverFVM on a hexagonal lattice (CompuCell3D refuses it too)")
        self.spec = spec
        self.sim = sim
        self.frequency = max(int(spec.frequency), 1)
        self.dims = tuple(sim.lattice.dims)
        nx, ny, nz = self.dims
        self.n = nx * ny * nz
        self.fields = list(spec.diffusion_fields)
        self.names = [f.name for f in self.fields]
        self.index = {n: i for i, n in enumerate(self.names)}
        nf = len(self.fields)
        self.nt = int(sim.n_types)
        self.inc_time = float(spec.delta_t)
        self.phys_time = 0.0
        self.integration_time_step = self.inc_time
        self.auto = bool(spec.auto_substep)
        self.lengths = tuple(float(v) for v in spec.lengths)
        self.steps = 0
        self._surfaces()
        self.conc = np.zeros((nf, self.n), dtype=np.float64)
        self.aux = np.zeros_like(self.conc)
        self.secr = np.zeros_like(self.conc)
        self.kind = np.zeros((nf, self.n, self.ns), dtype=np.int8)
        self.bcv = np.zeros((nf, self.n, self.ns), dtype=np.float64)
        self.fixed = np.zeros((nf, self.n), dtype=np.bool_)
        self.fixed_val = np.zeros((nf, self.n), dtype=np.float64)
        self.dtmin = np.zeros(self.n, dtype=np.float64)
        self.symbols = [f.symbol for f in self.fields]
        self.vars = np.zeros(len(BUILTINS) + nf, dtype=np.float64)
        self.mode = [f.mode for f in self.fields]
        self.constant_d = [float(f.diffusion_constant) for f in self.fields]
        self._tables()
        self._cells_loaded = False
        self._cap = 0
        self._grow(int(sim.cells.ci.shape[0]))
        self.use_cif = False
        self.expr = [None] * nf
        for i, f in enumerate(self.fields):
            self.set_expression(i, f.multiplier, f.independent)
            self.kind[i, :, :] = K_PERMEABLE if f.simple_permeable else K_DIFFUSIVE
            self._boundaries(i, f)
            if f.initial_expression:
                code, consts, stack = compile_vars(f.initial_expression, ("x", "y", "z"),
                                                   where="InitialConcentrationExpression", example="x/50")
                x, y, z = self._coords()
                v = np.empty(self.n)
                for p in range(self.n):
                    v[p] = evaluate(code, consts, stack, stack, float(x[p]), float(y[p]), float(z[p]))
                self.conc[i] = v
        self._sync_out()

    # ---------------------------------------------------------------- geometry
    def _coords(self):
        nx, ny, _ = self.dims
        p = np.arange(self.n)
        return p % nx, (p // nx) % ny, p // (nx * ny)

    def _surfaces(self):
        dims = self.dims
        per = tuple(b == "Periodic" for b in self.sim.lattice.boundary)
        # CompuCell3D's order of the 4 (2D) or 6 faces (its table for a lattice >= 3 wide)
        off = neighbor_offsets(1, (3, 3, 3 if dims[2] > 1 else 1))
        self.ns = off.shape[0]
        self.surface_index = {}
        self.surface_axis = np.zeros(self.ns, dtype=np.int64)
        self.surface_sign = np.zeros(self.ns, dtype=np.int64)
        for s, o in enumerate(off):
            a = int(np.flatnonzero(o)[0])
            sign = int(np.sign(o[a]))
            self.surface_axis[s], self.surface_sign[s] = a, sign
            self.surface_index[SURFACE_NAMES[(a, sign)]] = s
        self.slen = np.array([np.float32(self.lengths[a]) for a in self.surface_axis], dtype=np.float64)
        x, y, z = self._coords()
        nbr = np.full((self.n, self.ns), -1, dtype=np.int64)
        nx, ny, nz = dims
        for s, o in enumerate(off):
            xx, yy, zz = x + o[0], y + o[1], z + o[2]
            ok = np.ones(self.n, dtype=bool)
            for c, size, periodic in ((xx, nx, per[0]), (yy, ny, per[1]), (zz, nz, per[2])):
                if periodic:
                    c %= size
                else:
                    ok &= (c >= 0) & (c < size)
            nbr[ok, s] = (xx + nx * (yy + ny * zz))[ok]
        self.nbr = nbr

    def _boundaries(self, i, f):
        """The lattice boundary volumes' surfaces (z planes, then y, then x): ConstantValue or
        ConstantDerivative; a Periodic (solver) axis keeps its diffusive surfaces."""
        x, y, z = self._coords()
        nx, ny, nz = self.dims
        axes = (2, 1, 0) if nz > 1 else (1, 0)
        for a in axes:
            c, size = (x, y, z)[a], self.dims[a]
            for j, pos in ((2 * a, 0), (2 * a + 1, size - 1)):
                kind = f.bc_kinds[j]
                if kind not in (BC_VALUE, BC_FLUX):
                    continue
                s = self.surface_index[("MinX", "MaxX", "MinY", "MaxY", "MinZ", "MaxZ")[j]]
                at = c == pos
                self.kind[i, at, s] = K_VALUE if kind == BC_VALUE else K_FLUX
                self.bcv[i, at, s] = float(np.float32(f.bc_values[j]))

    # ---------------------------------------------------------------- per-type and per-cell tables
    def _tables(self):
        nf, nt = len(self.fields), self.nt
        f32 = np.float32
        self.type_d = np.zeros((nf, nt))
        self.perm_tab = np.zeros((nf, nt, nt))
        self.bias_tab = np.ones((nf, nt, nt))
        self.has_secr = np.zeros((nf, 256), dtype=np.bool_)
        self.rate = np.zeros((nf, 256), dtype=np.float32)
        self.has_up = np.zeros((nf, 256), dtype=np.bool_)
        self.up_max = np.zeros((nf, 256), dtype=np.float32)
        self.up_rel = np.zeros((nf, 256), dtype=np.float32)
        self.has_soc_row = np.zeros((nf, 256), dtype=np.bool_)
        self.soc = np.zeros((nf, 256, nt), dtype=np.float32)
        self.has_cc = np.zeros((nf, 256), dtype=np.bool_)
        self.cc = np.zeros((nf, 256), dtype=np.float32)
        for i, f in enumerate(self.fields):
            self.type_d[i, :] = f.diffusion_constant
            for t, v in f.diffusion_by_type.items():
                if t < nt:
                    self.type_d[i, t] = v
            for (a, b), v in f.permeation.items():
                self.perm_tab[i, a, b] = v
            for (a, b), v in f.permeation_bias.items():
                self.bias_tab[i, a, b] = v
            for t, v in f.secretion.items():
                self.has_secr[i, t], self.rate[i, t] = True, f32(v)
            for t, (mx, rel) in f.uptake.items():
                self.has_up[i, t], self.up_max[i, t], self.up_rel[i, t] = True, f32(mx), f32(rel)
            for t, row in f.secretion_on_contact.items():
                self.has_soc_row[i, t] = True
                for u, v in row.items():
                    if u < nt:
                        self.soc[i, t, u] = f32(v)
            for t, v in f.constant_concentration.items():
                self.has_cc[i, t], self.cc[i, t] = True, f32(v)
        self.any_soc = bool(self.has_soc_row.any())

    def _grow(self, cap):
        if cap <= self._cap:
            return
        nf, nt = len(self.fields), self.nt
        old = self._cap

        def grown(a, shape, fill):
            b = np.full(shape, fill, dtype=np.float64 if a is None else a.dtype)
            if a is not None:
                b[:old] = a
            return b

        g = getattr
        self.cell_d = [grown(g(self, "cell_d")[i] if old else None, (cap,), 0.0) for i in range(nf)]
        self.cell_perm = [grown(g(self, "cell_perm")[i] if old else None, (cap, nt), 0.0) for i in range(nf)]
        self.cell_bias = [grown(g(self, "cell_bias")[i] if old else None, (cap, nt), 1.0) for i in range(nf)]
        self.cell_out = [grown(g(self, "cell_out")[i] if old else None, (cap,), 0.0) for i in range(nf)]
        loaded = np.zeros(cap, dtype=np.bool_)
        if old:
            loaded[:old] = self.cell_loaded
        self.cell_loaded = loaded
        self._cap = cap

    def _load_cells(self, ids):
        """CompuCell3D's loadCellData for these cells: coefficients from their current types."""
        ci = self.sim.cells.ci
        types = ci[ids, TYPE]
        for i in range(len(self.fields)):
            self.cell_d[i][ids] = self.type_d[i, types]
            self.cell_perm[i][ids] = self.perm_tab[i, types]
            self.cell_bias[i][ids] = self.bias_tab[i, types]
            self.cell_out[i][ids] = 0.0
        self.cell_loaded[ids] = True

    def _cell_state(self):
        sim = self.sim
        self._grow(int(sim.cells.ci.shape[0]))
        cellid = sim.lattice.field.astype(np.int64)
        present = np.unique(cellid)
        present = present[present > 0]
        if not self._cells_loaded:
            self._load_cells(present)
            self._cells_loaded = True
        else:
            new = present[~self.cell_loaded[present]]
            if new.size:          # CompuCell3D leaves a cell made after its first step uninitialised
                self._load_cells(new)
        ctype = np.where(cellid > 0, sim.cells.ci[cellid, TYPE], 0).astype(np.int64)
        return cellid, ctype

    def _diffusivity(self, i, cellid, ctype):
        mode = self.mode[i]
        if mode == MODE_CONSTANT:
            return np.full(self.n, self.constant_d[i])
        if mode == MODE_BY_TYPE:
            medium = np.full(self.n, self.constant_d[i])
        else:
            medium = self.sim.fields.view(self.fields[i].diffusivity_field).ravel(order="F").astype(np.float64)
            if mode == MODE_FIELD_EVERYWHERE:
                return medium
        return np.where(cellid > 0, self.cell_d[i][cellid], medium)

    # ---------------------------------------------------------------- the float32 field arrays
    def _sync_in(self):
        fields = self.sim.fields
        for i, name in enumerate(self.names):
            v = fields.view(name).ravel(order="F")
            changed = v != self.conc[i].astype(np.float32)
            if changed.any():
                self.conc[i, changed] = v[changed].astype(np.float64)

    def _sync_out(self):
        fields = self.sim.fields
        nx, ny, nz = self.dims
        for i, name in enumerate(self.names):
            fields.view(name)[:, :, :] = self.conc[i].astype(np.float32).reshape((nx, ny, nz), order="F")

    # ---------------------------------------------------------------- CompuCell3D's start() / step()
    def start(self):
        """CompuCell3D's start() does nothing (the initial expressions were applied when built)."""

    def step(self, mcs: int):
        self._sync_in()
        cellid, ctype = self._cell_state()
        nbr_types = self._neighbor_types() if self.any_soc else np.zeros((1, 1), dtype=np.bool_)
        nf = len(self.fields)
        D = [self._diffusivity(i, cellid, ctype) for i in range(nf)]
        dims = np.array(self.dims, dtype=np.int64)
        perm_zero = np.zeros((1, 1))
        int_time = 0.0
        while int_time < self.inc_time:
            for i in range(nf):
                fvm_secrete(i, self.conc, self.secr, ctype, cellid, self.has_secr[i], self.rate[i], self.has_up[i],
                            self.up_max[i], self.up_rel[i], self.has_soc_row[i], self.soc[i], nbr_types,
                            self.has_cc[i], self.cc[i])
                fx = self.fixed[i]
                if fx.any():
                    self.conc[i, fx] = self.fixed_val[i, fx]
            self.dtmin[:] = np.inf
            for i in range(nf):
                e = self.expr[i]
                fvm_pass(i, self.conc, self.aux, D[i], self.kind[i], self.bcv[i], self.nbr, self.slen, cellid, ctype,
                         self.fixed[i], self.cell_perm[i] if self.fields[i].simple_permeable else perm_zero,
                         self.cell_bias[i] if self.fields[i].simple_permeable else perm_zero,
                         self.perm_tab[i], self.bias_tab[i], self.use_cif, self.cell_out[i],
                         e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], self.vars, self.phys_time, dims,
                         self.auto, self.dtmin)
            if self.auto:
                dt = min(float(self.dtmin.min()), self.inc_time - int_time)
            else:
                dt = self.inc_time - int_time
            self.integration_time_step = dt
            np.maximum(self.conc + (self.aux + self.secr) * dt, 0.0, out=self.conc)
            self.aux[:] = 0.0
            self.secr[:] = 0.0
            int_time += dt
            self.phys_time += dt
        self._sync_out()
        self.steps += 1

    def _neighbor_types(self):
        from cpm.trackers.neighbor import neighbor_table
        out = np.zeros((self._cap, max(self.nt, 1)), dtype=np.bool_)
        ci = self.sim.cells.ci
        for c, rows in neighbor_table(self.sim).items():
            for nid, _ in rows:
                out[c, 0 if nid == 0 else ci[nid, TYPE]] = True
        return out

    # ---------------------------------------------------------------- what steppables may change
    def field_index(self, name) -> int:
        if name not in self.index:
            raise KeyError(f"ReactionDiffusionSolverFVM: Unknown field name: {name} (fields: {', '.join(self.names)})")
        return self.index[name]

    def surface(self, name) -> int:
        if name not in self.surface_index:
            raise KeyError(f"ReactionDiffusionSolverFVM: Unknown surface name: {name} "
                           f"(surfaces: {', '.join(self.surface_index)})")
        return self.surface_index[name]

    def site(self, x, y, z) -> int:
        nx, ny, nz = self.dims
        if not (0 <= x < nx and 0 <= y < ny and 0 <= z < nz):
            raise IndexError(f"ReactionDiffusionSolverFVM: point ({x}, {y}, {z}) is not in the lattice")
        return int(x) + nx * (int(y) + ny * int(z))

    def set_expression(self, i, multiplier=None, independent=None):
        """New reaction expressions of field ``i`` (setFieldExpressionMultiplier/Independent + load)."""
        names = BUILTINS + tuple(self.symbols)
        old = self.expr[i]
        parts = []
        for k, text in enumerate((multiplier, independent)):
            if text is None:
                parts.append(old[4 * k:4 * k + 4])
                continue
            code, consts, stack = compile_vars(text or "0.0", names, where=("ExpressionMult", "ExpressionIndep")[k],
                                               example=f"-0.1*{self.symbols[i]}")
            parts.append((code, consts, stack, not is_zero(code, consts)))
        self.expr[i] = tuple(parts[0]) + tuple(parts[1])

    def set_surface(self, i, p, s, kind, value=0.0):
        self.kind[i, p, s] = kind
        self.bcv[i, p, s] = value

    def fix_volume(self, i, p, value):
        self.fixed[i, p] = True
        self.fixed_val[i, p] = value

    def get_concentration(self, i, p) -> float:
        self._sync_in()
        return float(np.float32(self.conc[i, p]))

    def set_concentration(self, i, p, value):
        self._sync_in()
        self.conc[i, p] = float(np.float32(value))
        nx, ny, _ = self.dims
        self.sim.fields.view(self.names[i])[p % nx, (p // nx) % ny, p // (nx * ny)] = np.float32(value)

    def cell_arrays(self, cid):
        self._grow(cid + 1)
        if not self.cell_loaded[cid] and self._cells_loaded:
            self._load_cells(np.array([cid]))
        return cid

    def set_cell_outward_flux(self, i, cid, value):
        self.cell_arrays(cid)
        self.cell_out[i][cid] = float(np.float32(value))
        self.use_cif = any(bool(np.any(a != 0)) for a in self.cell_out)

    def info(self) -> dict:
        return {f.name: {"mode": f.mode, "symbol": f.symbol, "multiplier": f.multiplier,
                         "independent": f.independent} for f in self.fields}


__all__ = ["ReactionDiffusionSolverFVM", "fvm_pass", "fvm_secrete", "K_ZERO", "K_DIFFUSIVE", "K_PERMEABLE",
           "K_FLUX", "K_VALUE"]
