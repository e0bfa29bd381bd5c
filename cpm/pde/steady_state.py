"""SteadyStateDiffusionSolver / SteadyStateDiffusionSolver2D: CompuCell3D's FISHPACK Helmholtz solve.

Per MCS and field (CompuCell3D 4.8's ``SteadyStateDiffusionSolver[2D].cpp``):

1. The right-hand side F on the lattice: with <ManageSecretionInPython/> the field's current
   values (a steppable wrote the secretion there); with <OxygenSecretion> (3D) ``-bf/60 (...)``
   at cells of a listed type; with <Secretion>/<Uptake> ``-s`` at secreting sites (Medium: the
   Medium entry; cells: their type's), then, where the current value c > 0 and the type takes
   up, ``min(MaxUptake, c RelativeUptakeRate)`` (or ``MaxUptake c / (c + MM)`` without a
   relative rate) replacing it, every other site 0; with none of these, 0 everywhere.
2. ConstantValue planes put their value times ``D dt / dx^2`` into F (x planes, then y, then z,
   later ones winning at edges); F and the boundary values are divided by ``D dt / dx^2``.
3. FISHPACK's discrete problem on each axis of N sites: grid points ``x_i = i h``,
   ``h = N / (N - 1)``; Periodic uses the N - 1 points 0 .. N - 2 cyclically (site N - 1 gets
   site 0's value); ConstantValue fixes the end point; ConstantDerivative v adds the mirror
   ghost ``u_-1 = u_1 - 2 h v`` (so F_0 += 2 v / h, F_end -= 2 v / h).  The equation
   ``sum_axes (u_i-1 - 2 u_i + u_i+1) / h^2 - (k dx^2 / D) u = F`` is solved exactly here by
   diagonalising each axis' matrix (``numpy.linalg.eig``) and dividing in that basis; with
   ``k = 0`` and no ConstantValue plane the problem is singular and, as FISHPACK does, the
   inconsistent constant part of F is dropped (the solution's constant is chosen as 0 in the
   eigenbasis; FISHPACK's may differ by a constant).
4. The solution (double) is stored as the float field steppables and Chemotaxis read.

CompuCell3D's quirks kept: the list of boundary conditions is indexed by field number (see
``SteadyStateDiffusionSolverSpec``); the 3D solver's ``ConstantValue`` min / ``ConstantDerivative``
max on z reads the max-z derivatives from its min-z array; the derivative arrays persist
between fields and steps.
"""
from __future__ import annotations

import functools

import numpy as np

from cpm.cells import TYPE
from cpm.model.steady_state import DERIVATIVE, PERIODIC, VALUE


def _mode(lo, hi) -> int:
    """FISHPACK's xBDCND of an axis from its two planes."""
    if lo == PERIODIC or hi == PERIODIC:
        return 0
    return {(VALUE, VALUE): 1, (VALUE, DERIVATIVE): 2, (DERIVATIVE, DERIVATIVE): 3, (DERIVATIVE, VALUE): 4}[(lo, hi)]


def unknowns(mode: int, n: int) -> np.ndarray:
    """The grid indices FISHPACK solves for on an axis of n points."""
    return {0: np.arange(0, n - 1), 1: np.arange(1, n - 1), 2: np.arange(1, n), 3: np.arange(0, n),
            4: np.arange(0, n - 1)}[mode]


@functools.lru_cache(maxsize=32)
def axis_operator(mode: int, n: int):
    """(V, V^-1, mu): the axis' second-difference matrix on its unknowns, A = V diag(mu) V^-1."""
    h = n / (n - 1)
    idx = unknowns(mode, n)
    m = len(idx)
    A = np.zeros((m, m))
    for r in range(m):
        A[r, r] = -2.0
        for nb in (idx[r] - 1, idx[r] + 1):
            if mode == 0:
                A[r, nb % m] += 1.0
                continue
            if nb < 0 or nb > n - 1:            # mirror ghost of a derivative end
                nb = idx[r] + (1 if nb < 0 else -1)
            j = np.searchsorted(idx, nb)
            if j < m and idx[j] == nb:
                A[r, j] += 1.0                  # a fixed (ConstantValue) end is moved to the right side
    A /= h * h
    mu, V = np.linalg.eig(A)
    mu, V = mu.real, V.real
    return V, np.linalg.inv(V), mu


def _along(M, G, axis):
    return np.moveaxis(np.tensordot(M, G, axes=([1], [axis])), 0, axis)


def solve_helmholtz(F, modes, bd, lam):
    """FISHPACK's solution of ``Lap_h u + lam u = F`` on the lattice array F (boundary values of
    ConstantValue ends inside F, derivative arrays ``bd[axis] = (lo, hi)``, constants)."""
    dims = F.shape
    u = np.array(F, dtype=np.float64)
    G = u.copy()
    sel = []
    for a, (mode, n) in enumerate(zip(modes, dims)):
        h = n / (n - 1)
        idx = unknowns(mode, n)
        sel.append(idx)
        sl = [slice(None)] * len(dims)
        if mode in (3, 4):                     # derivative at min: F_0 += 2 v / h
            sl[a] = 0
            G[tuple(sl)] += 2.0 * bd[a][0] / h
        if mode in (2, 3):                     # derivative at max: F_end -= 2 v / h
            sl[a] = n - 1
            G[tuple(sl)] -= 2.0 * bd[a][1] / h
    # fixed ends: their values times 1/h^2 move to the right side of their unknown neighbours
    for a, (mode, n) in enumerate(zip(modes, dims)):
        h2 = (n / (n - 1)) ** 2
        ends = {1: ((0, 1), (n - 1, n - 2)), 2: ((0, 1),), 4: ((n - 1, n - 2),)}.get(mode, ())
        for fixed, nb in ends:
            src = [slice(None)] * len(dims)
            dst = [slice(None)] * len(dims)
            src[a], dst[a] = fixed, nb
            G[tuple(dst)] -= u[tuple(src)] / h2
    g = G[np.ix_(*sel)]
    ops = [axis_operator(mode, n) for mode, n in zip(modes, dims)]
    for a, (V, Vi, mu) in enumerate(ops):
        g = _along(Vi, g, a)
    den = np.full(g.shape, lam)
    for a, (V, Vi, mu) in enumerate(ops):
        shape = [1] * len(dims)
        shape[a] = len(mu)
        den = den + mu.reshape(shape)
    scale = max(float(np.abs(den).max()), 1e-300)
    singular = np.abs(den) < 1e-12 * scale
    g = np.where(singular, 0.0, g / np.where(singular, 1.0, den))
    for a, (V, Vi, mu) in enumerate(ops):
        g = _along(V, g, a)
    u[np.ix_(*sel)] = g
    for a, (mode, n) in enumerate(zip(modes, dims)):
        if mode == 0:                          # the periodic end repeats the first point
            src = [slice(None)] * len(dims)
            dst = [slice(None)] * len(dims)
            src[a], dst[a] = 0, n - 1
            u[tuple(dst)] = u[tuple(src)]
    return u


class SteadyStateDiffusionSolver:
    """One ``<Steppable Type="SteadyStateDiffusionSolver">`` or ``...2D``."""

    def __init__(self, spec, sim):
        self.spec = spec
        self.sim = sim
        self.name = spec.type
        self.frequency = max(int(spec.frequency), 1)
        self.dims = tuple(sim.lattice.dims)
        self.axes = 2 if spec.two_d else 3
        n = max(self.dims) + 1
        self.bd = np.zeros((3, 2, n))          # CompuCell3D's bda..bdf, kept between fields and steps
        self.steps = 0

    def start(self):
        from cpm.kernels.expr import evaluate
        from cpm.model.expr import compile_vars
        nx, ny, nz = self.dims
        for fs in self.spec.fields:
            v = self.sim.fields.view(fs.name)
            if fs.initial_expression:
                code, consts, stack = compile_vars(fs.initial_expression, ("x", "y", "z"),
                                                   where="InitialConcentrationExpression", example="x*y")
                for x in range(nx):
                    for y in range(ny):
                        for z in range(nz):
                            v[x, y, z] = evaluate(code, consts, stack, stack, float(x), float(y), float(z))
            elif fs.initial_points is not None:
                v[:, :, :] = 0.0
                xyz, vals = fs.initial_points
                if len(vals):
                    v[xyz[:, 0], xyz[:, 1], xyz[:, 2]] = vals

    def _types(self):
        lat = self.sim.lattice
        cid = lat.field.reshape(self.dims, order="F").astype(np.int64)
        return cid, np.where(cid > 0, self.sim.cells.ci[cid, TYPE], 0)

    def _rhs(self, fs, cur, cid, ctype):
        f32 = np.float32
        if fs.manage_in_python:
            return cur.astype(np.float64)
        F = np.zeros(self.dims)
        if fs.oxygen:
            for t, p in fs.oxygen.items():
                at = (cid > 0) & (ctype == t)
                c = cur[at].astype(np.float64)
                new = p.bf / 60.0 * ((p.pblood - p.beta * c) + (p.pblood ** p.n / (p.pblood ** p.n + p.Khem ** p.n)
                                     - (c * p.beta) ** p.n / ((c * p.beta) ** p.n + p.Khem ** p.n)) * p.Hb * p.delta
                                     / p.alpha)
                F[at] = -new
            return F
        if not fs.secretes:
            return F
        for t, s in fs.secretion.items():
            at = (cid == 0) if t == 0 else ((cid > 0) & (ctype == t))
            F[at] = -float(f32(s))
        c = cur.astype(np.float32)
        for t, (mx, rel, mm) in fs.uptake.items():
            at = ((cid == 0) if t == 0 else ((cid > 0) & (ctype == t))) & (c > 0)
            if f32(rel):
                u = np.where(c * f32(rel) > f32(mx), f32(mx), c * f32(rel))
            else:
                u = f32(mx) * (c / (c + f32(mm)))
            F[at] = u[at]
        return F

    def step(self, mcs: int):
        cid, ctype = self._types()
        for i, fs in enumerate(self.spec.fields):
            view = self.sim.fields.view(fs.name)
            F = self._rhs(fs, view, cid, ctype)
            D, k = float(np.float32(fs.diffusion_constant)), float(np.float32(fs.decay_constant))
            dt_dx2 = float(np.float32(fs.delta_t)) / (float(np.float32(fs.delta_x)) ** 2)
            bc = self.spec.boundary[i] if i < len(self.spec.boundary) else None
            modes = []
            for a in range(self.axes):
                if bc is None:
                    modes.append(0)
                    continue
                lo, hi = bc.kinds[2 * a], bc.kinds[2 * a + 1]
                mode = _mode(lo, hi)
                modes.append(mode)
                sl_lo = [slice(None)] * 3
                sl_hi = [slice(None)] * 3
                sl_lo[a], sl_hi[a] = 0, self.dims[a] - 1
                if mode in (1, 2):
                    F[tuple(sl_lo)] = bc.values[2 * a] * dt_dx2 * D
                if mode in (1, 4):
                    F[tuple(sl_hi)] = bc.values[2 * a + 1] * dt_dx2 * D
                if mode in (3, 4):
                    self.bd[a, 0, :] = bc.values[2 * a]
                if mode in (2, 3):
                    if a == 2 and mode == 2:             # sic: hw3crt's zmax derivative from the zmin array
                        self.bd[2, 0, :] = bc.values[5]
                    else:
                        self.bd[a, 1, :] = bc.values[2 * a + 1]
            lam = -k * float(np.float32(fs.delta_t)) / (dt_dx2 * D)
            F = F / (dt_dx2 * D)
            bd = [(self.bd[a, 0, 0], self.bd[a, 1, 0]) for a in range(self.axes)]
            if self.axes == 2:
                u = solve_helmholtz(F[:, :, 0], modes, bd, lam)[:, :, None]
            else:
                u = solve_helmholtz(F, modes, bd, lam)
            view[:, :, :] = u.astype(np.float32)
        self.steps += 1

    def info(self) -> dict:
        return {fs.name: {"D": fs.diffusion_constant, "decay": fs.decay_constant} for fs in self.spec.fields}
