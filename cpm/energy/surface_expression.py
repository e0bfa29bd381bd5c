"""Surface with a ``<SurfaceEnergyExpression>``: E = Σ_cells f(λ, s·S, S_T), f the user's
muParser expression in LambdaSurface, Surface and Starget (CompuCell3D's SurfacePlugin with
energyExpressionDefined; cpm/energy/surface.py is the quadratic default).

ΔE = Σ_{c ∈ {new, old}} f(λ_c, s(S_c + ΔS_c), T_c) − f(λ_c, s S_c, T_c), (ΔS_new, ΔS_old) from
``cpm.trackers.surface.surface_change`` and s = ScaleSurface, as CompuCell3D's diffEnergy
("after − before"), with the parameters of the plugin's mode: global (as written), by type
(SurfaceEnergyParameters: |target|, as the front end stores it; CompuCell3D's expression
branch passes a negative per-type target unchanged, not reproduced) or by cell (the cells' float targetSurface, lambdaSurface, promoted to double).
No generic slot: a model with an energy expression runs on its specialised kernel.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import LAMBDA_SURFACE, SURFACE, TARGET_SURFACE, TYPE
from cpm.energy.base import surfaces_from_lattice
from cpm.energy.term import Term
from cpm.energy.volume_expression import BY_CELL, BY_TYPE, GLOBAL, compile_expression
from cpm.kernels.compose import TermKernel
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot
from cpm.kernels.state import CI, CP
from cpm.trackers.surface import surface_change

NAME = "Surface"
VARIABLES = ("LambdaSurface", "Surface", "Starget")   # CompuCell3D's order: variables 0, 1, 2


@hot
def _params(c, ci, cp, P):
    mode = P[2][0]
    if mode == GLOBAL:
        return P[1][0, 1], P[1][0, 0]
    if mode == BY_TYPE:
        t = ci[c, TYPE]
        return P[1][t, 1], P[1][t, 0]
    return np.float64(cp[c, LAMBDA_SURFACE]), np.float64(cp[c, TARGET_SURFACE])


@hot
def _change(c, dS, ci, cp, P):
    law, scale = P[0], P[3][0]
    lam, tgt = _params(c, ci, cp, P)
    s = np.float64(ci[c, SURFACE]) * scale
    before = evaluate(law[0], law[1], law[2], law[2], lam, s, tgt)
    after = evaluate(law[0], law[1], law[2], law[2], lam, s + np.float64(dS) * scale, tgt)
    return after - before


@hot
def delta(idx, x, y, z, new, old, S, P):
    ci, cp = S[CI], S[CP]
    dsn, dso = surface_change(idx, x, y, z, new, old, S)
    e = 0.0
    if new != 0:
        e += _change(new, dsn, ci, cp, P)
    if old != 0:
        e += _change(old, dso, ci, cp, P)
    return e


class SurfaceExpressionTerm(Term):
    name = NAME

    def __init__(self, params, n_types: int, scale: float, column: str = NAME):
        self.params = params
        self.column = column
        self.law = compile_expression(params.expression, params.expression_variables, VARIABLES,
                                      "SurfaceEnergyExpression")
        mode = {"global": GLOBAL, "by_type": BY_TYPE, "by_cell": BY_CELL}[params.mode]
        if mode == BY_TYPE:
            self.table = np.zeros((n_types, 2), dtype=np.float64)
            for t, (target, lam) in params.by_type.items():
                self.table[t] = (target, lam)
        else:
            self.table = np.array([[params.target, params.lambda_]], dtype=np.float64)
        self.mode = np.array([mode], dtype=np.int64)
        self.scale = np.array([scale], dtype=np.float64)

    def kernel(self, sim) -> TermKernel:
        self.P = (self.law, self.table, self.mode, self.scale)
        return TermKernel(self.column, __name__, "delta", self.P, trackers=frozenset({"surface"}),
                          total=self.total, owner=self)

    def total(self, sim) -> float:
        """Σ over created cells (a dead one at S = 0) of f(λ, s·S, T), S recounted from the lattice."""
        lat = sim.lattice
        Sarr = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets, sim.cells.capacity)
        ci, cp = sim.cells.ci, sim.cells.cp
        e = 0.0
        for c in sim.cells.created_ids():
            lam, tgt = _params(int(c), ci, cp, self.P)
            e += evaluate(self.law[0], self.law[1], self.law[2], self.law[2], lam,
                          float(Sarr[c]) * self.scale[0], tgt)
        return float(e)


GENERIC_SLOTS = ()          # specialised kernel only


def make_term(p, sim, scale: float) -> SurfaceExpressionTerm:
    """Surface's term when its PluginSpec has an expression (cpm/energy/surface.py dispatches here)."""
    return SurfaceExpressionTerm(p.params, sim.n_types, scale, column=p.xml_name or "Surface")
