"""Volume with a ``<VolumeEnergyExpression>``: E = Σ_cells f(λ, V, V_T), f the user's muParser
expression in LambdaVolume, Volume and Vtarget (CompuCell3D's VolumePlugin with
energyExpressionDefined; cpm/energy/volume.py is the quadratic default).

ΔE = [f(λ_n, V_n + 1, T_n) − f(λ_n, V_n, T_n)] + [f(λ_o, V_o − 1, T_o) − f(λ_o, V_o, T_o)]
(Medium skipped), each bracket "after − before" as CompuCell3D's customExpressionFunction, with
the parameters of the plugin's mode: global (TargetVolume, LambdaVolume as written), by type
(VolumeEnergyParameters, |target| as CompuCell3D's fabs) or by cell (the cells' float
targetVolume, lambdaVolume, promoted to double).  The mode is a runtime value (``P[2]``).
The expression is compiled once (cpm/model/expr.py) and evaluated by cpm/kernels/expr.py.
No generic slot: a model with an energy expression runs on its specialised kernel.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import LAMBDA_VOLUME, TARGET_VOLUME, TYPE, VOLUME
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot
from cpm.kernels.state import CI, CP
from cpm.model.expr import compile_law

NAME = "Volume"
VARIABLES = ("LambdaVolume", "Volume", "Vtarget")      # CompuCell3D's order: variables 0, 1, 2
GLOBAL, BY_TYPE, BY_CELL = 0, 1, 2


@hot
def _params(c, ci, cp, P):
    """(λ, target) of cell c in the plugin's mode."""
    mode = P[2][0]
    if mode == GLOBAL:
        return P[1][0, 1], P[1][0, 0]
    if mode == BY_TYPE:
        t = ci[c, TYPE]
        return P[1][t, 1], P[1][t, 0]
    return np.float64(cp[c, LAMBDA_VOLUME]), np.float64(cp[c, TARGET_VOLUME])


@hot
def _change(c, dv, ci, cp, P):
    """f(λ, V + dv, T) − f(λ, V, T) for cell c."""
    law = P[0]
    lam, tgt = _params(c, ci, cp, P)
    V = np.float64(ci[c, VOLUME])
    before = evaluate(law[0], law[1], law[2], law[2], lam, V, tgt)
    after = evaluate(law[0], law[1], law[2], law[2], lam, V + dv, tgt)
    return after - before


@hot
def delta(idx, x, y, z, new, old, S, P):
    ci, cp = S[CI], S[CP]
    e = 0.0
    if new != 0:
        e += _change(new, 1.0, ci, cp, P)
    if old != 0:
        e += _change(old, -1.0, ci, cp, P)
    return e


def compile_expression(text, variables, names, where) -> tuple:
    """(code, consts, stack) of an energy expression over ``names``."""
    prog, consts, depth = compile_law(text, variables, builtins=names, where=where)
    return (np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(list(consts) + [0.0], dtype=np.float64),
            np.zeros(depth + 1, dtype=np.float64))


def mode_table(p, n_types) -> tuple[np.ndarray, np.ndarray]:
    """(mode int64[1], table float64[rows, 2] of (target, λ)): one row (global) or one per type."""
    mode = {"global": GLOBAL, "by_type": BY_TYPE, "by_cell": BY_CELL}[p.mode]
    if mode == BY_TYPE:
        table = np.zeros((n_types, 2), dtype=np.float64)
        for t, (target, lam) in p.by_type.items():
            table[t] = (abs(target), lam)
    else:
        table = np.array([[p.target, p.lambda_]], dtype=np.float64)
    return np.array([mode], dtype=np.int64), table


class VolumeExpressionTerm(Term):
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.column = column
        self.law = compile_expression(params.expression, params.expression_variables, VARIABLES,
                                      "VolumeEnergyExpression")
        self.mode, self.table = mode_table(params, n_types)

    def kernel(self, sim) -> TermKernel:
        self.P = (self.law, self.table, self.mode)
        return TermKernel(self.column, __name__, "delta", self.P, total=self.total, owner=self)

    def total(self, sim) -> float:
        """Σ over created cells (a dead one at V = 0) of f(λ, V, T)."""
        ids = sim.cells.created_ids()
        V = np.bincount(sim.lattice.field, minlength=sim.cells.capacity)
        ci, cp = sim.cells.ci, sim.cells.cp
        e = 0.0
        for c in ids:
            lam, tgt = _params(int(c), ci, cp, self.P)
            e += evaluate(self.law[0], self.law[1], self.law[2], self.law[2], lam, float(V[c]), tgt)
        return float(e)


GENERIC_SLOTS = ()          # specialised kernel only


def make_term(p, sim) -> VolumeExpressionTerm:
    """Volume's term when its PluginSpec has an expression (cpm/energy/volume.py dispatches here)."""
    return VolumeExpressionTerm(p.params, sim.n_types, column=p.xml_name or "Volume")
