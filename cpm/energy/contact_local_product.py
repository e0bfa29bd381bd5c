"""ContactLocalProduct: contact energy scaled by per-cell cadherin levels (CompuCell3D
``plugins/ContactLocalProduct``).

The neighbour loop is Contact's (own NeighborOrder/Depth, pairs of one cluster skipped,
WeightEnergyByDistance divides by the distance); the pair energy of cells a, b (a the
non-Medium one) with levels c (CompuCell3D's ``jVec``, float32, two entries per cell by
default, both 0) is

    cell-cell:    offset − g(c_a[0], c_b[0]) · K(τa, τb)
    cell-Medium:  offset − K(τa, Medium),  or  offset − c_a[1]  with UseMediumLocal

with g = c·c' (linear, the default), c·c·c'·c' (quadratic), min(c, c'), products and min in
float32 as CompuCell3D's ``float`` arithmetic, or the CustomFunction expression of the two
levels (double).  ``offset`` is EnergyOffset rounded to float32 (a ``float`` member there).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE
from cpm.energy.cell_vectors import VectorContactTerm
from cpm.kernels.generic import Slot, F4, F8, I8
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot, term
from cpm.kernels.pair import OTHER_CLUSTERS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC

NAME = "ContactLocalProduct"
LINEAR, QUADRATIC, MIN, CUSTOM = 0, 1, 2, 3
FUNCTIONS = {"linear": LINEAR, "quadratic": QUADRATIC, "min": MIN, "custom": CUSTOM}
C_FN, C_MEDIUM_LOCAL = 0, 1


@hot
def pair_energy(a, b, ci, jv, K, cfg, offset, code, consts, stack):
    """J(a, b); a and b are never both Medium."""
    if a == 0:
        a, b = b, a
    ta = ci[a, TYPE]
    if b != 0:
        ca = np.float32(jv[a, 0])
        cb = np.float32(jv[b, 0])
        fn = cfg[C_FN]
        if fn == LINEAR:
            g = np.float64(ca * cb)
        elif fn == QUADRATIC:
            g = np.float64(ca * ca * cb * cb)
        elif fn == MIN:
            g = np.float64(ca if ca < cb else cb)
        else:
            g = evaluate(code, consts, stack, stack, np.float64(ca), np.float64(cb), 0.0)
        return offset - g * K[ta, ci[b, TYPE]]
    if cfg[C_MEDIUM_LOCAL] != 0:
        return offset - np.float64(jv[a, 1])
    return offset - K[ta, 0]


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """pair_energy(a, b) / dist[k]; pp = (jv, K, dist, cfg, offset[1], code, consts, stack)."""
    return pair_energy(a, b, ci, pp[0], pp[1], pp[3], pp[4][0], pp[5], pp[6], pp[7]) / pp[2][k]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[2], P[4], P[5],
                      OTHER_CLUSTERS, pair, (P[0], P[1], P[3], P[6], P[7], P[8], P[9], P[10]))


class ContactLocalProductTerm(VectorContactTerm):
    name = NAME

    def __init__(self, params, sim, column: str = NAME):
        super().__init__(params, sim, min_width=2, default_length=2, column=column)
        nt = sim.n_types
        self.K = np.zeros((nt, nt), dtype=np.float64)
        for (a, b), v in params.specificity.items():
            self.K[a, b] = v
        self.cfg = np.array([FUNCTIONS[params.function], 1 if params.medium_local else 0], dtype=np.int64)
        self.offset = np.array([float(np.float32(params.energy_offset))], dtype=np.float64)
        self._prog, self._consts = [], []
        self.code, self.consts, self.stack = np.zeros((0, 2), dtype=np.int64), np.zeros(1), np.zeros(1)
        if params.expression is not None:
            from cpm.model.expr import compile_law
            self._prog, self._consts, depth = compile_law(params.expression, builtins=tuple(params.variables))
            self.code = np.array(self._prog, dtype=np.int64).reshape(-1, 2)
            self.consts = np.array(self._consts + [0.0], dtype=np.float64)
            self.stack = np.zeros(depth + 1, dtype=np.float64)

    def _pack(self):
        return (self.vec.values, self.K, self.off, self.dist, self.flat, self.margin, self.cfg, self.offset,
                self.code, self.consts, self.stack)

    def pair_energy(self, a, b, values) -> float:
        if a == 0:
            a, b = b, a
        ci = self.sim.cells.ci
        ta = int(ci[a, TYPE])
        off = float(self.offset[0])
        if b == 0:
            return off - (float(values[a, 1]) if self.cfg[C_MEDIUM_LOCAL] else float(self.K[ta, 0]))
        ca, cb = np.float32(values[a, 0]), np.float32(values[b, 0])
        fn = int(self.cfg[C_FN])
        if fn == LINEAR:
            g = float(np.float32(ca * cb))
        elif fn == QUADRATIC:
            g = float(np.float32(np.float32(np.float32(ca * ca) * cb) * cb))
        elif fn == MIN:
            g = float(min(ca, cb))
        else:
            from cpm.model.expr import evaluate_law
            g = float(evaluate_law(self._prog, self._consts, float(ca), float(cb), 0.0))
        return off - g * float(self.K[ta, int(ci[b, TYPE])])


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F4, 2), (F8, 2), (I8, 2), (F8, 1), (I8, 1), (I8, 1), (I8, 1), (F8, 1),
                                         (I8, 2), (F8, 1), (F8, 1))),)


def make_term(p, sim) -> ContactLocalProductTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactLocalProductTerm(p.params, sim, column=p.xml_name or "ContactLocalProduct")
