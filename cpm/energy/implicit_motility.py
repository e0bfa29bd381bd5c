"""ImplicitMotility: a cell is pushed along its bias vector (CompuCell3D's ImplicitMotility plugin).

For a copy of cell ``new`` onto a pixel of cell ``old`` (Medium takes no part):

    ΔE = − Σ_{c ∈ {old, new}} λ_c · (d_c / |d_c|) · b_c

with d_c the displacement of c's centre of mass the copy would cause (old loses the pixel, new
gains it), d/|d| left at 0 when d = 0, b_c = (biasVecX, biasVecY, biasVecZ) of the cell (``cf``
columns BIAS_VEC_X..Z, double; a new cell has (1, 0, 0) as CompuCell3D's CellG()), and λ_c:

* by type (any ``<MotilityEnergyParameters CellType LambdaMotility/>`` given): the row of the
  cell's type, 0 for a type not listed (CompuCell3D's ``unordered_map::operator[]`` default);
* by cell id (no such row): the cell's ``lambdaMotility`` (``cf`` column LAMBDA_MOTILITY).

The mode is a runtime value (``P[0]``), so steering between the two never recompiles.

d_c comes from ExternalPotential's :func:`_com_shift`, the same arithmetic CompuCell3D's two
plugins share: ``precalculateCentroid`` (the pixel moved next to the centroid on every axis),
the "after" numerator divided by ``(float)(V ± 1)``, ``distanceVectorCoordinatesInvariant``
without a boundary strategy, and the quirk for an old cell of volume 1, whose "after" centroid
is (xCM, zCM, zCM)/V.  It reads the CenterOfMass tracker (the plugin loads CenterOfMass).

No ``total``: the energy of a configuration does not exist.  The unit vector makes ΔE depend
only on the direction of the centroid's step, not on its length, so going round a closed cycle
of configurations (or building one shape in two orders) sums to different, non-zero ΔE
(tests/energy/test_implicit_motility.py shows two paths to one lattice with different sums).
Tests compare ΔE with a plain recomputation of CompuCell3D's formula instead.

Kernel gate ``P[2]``: closed while no live cell has a non-zero λ (by type: no listed type has
one) and every bias is finite (λ = 0 with an infinite or NaN bias gives NaN in CompuCell3D,
so such a cell keeps the term on); refreshed before every sweep and every Python ΔE.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm.cells import ALIVE, BIAS_VEC_X, BIAS_VEC_Y, BIAS_VEC_Z, LAMBDA_MOTILITY, TYPE
from cpm.energy.external_potential import _com_shift
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import OPTIONS, hot
from cpm.kernels.state import CF, CI

NAME = "ImplicitMotility"
BY_TYPE, BY_CELL = 0, 1

# The state view (compose.state_view) passes the slots read here and by _com_shift (the lattice
# dimensions): compose.slots_read follows the jitted helpers a term module calls.


@hot
def _push(c, inc, x, y, z, S, lam):
    """λ · (unit centroid step of c gaining (inc = 1) or losing (inc = −1) (x, y, z)) · b_c."""
    cf = S[CF]
    dx, dy, dz = _com_shift(c, inc, x, y, z, S)
    norm = math.sqrt(dx * dx + dy * dy + dz * dz)
    if norm != 0:
        dx = dx / norm
        dy = dy / norm
        dz = dz / norm
    return lam * (dx * cf[c, BIAS_VEC_X] + dy * cf[c, BIAS_VEC_Y] + dz * cf[c, BIAS_VEC_Z])


@hot
def _lambda(c, ci, cf, P):
    if P[0][0] == BY_TYPE:
        return P[1][ci[c, TYPE]]
    return cf[c, LAMBDA_MOTILITY]


@hot
def delta(idx, x, y, z, new, old, S, P):
    ci, cf = S[CI], S[CF]
    e = 0.0
    if old != 0:
        e -= _push(old, -1, x, y, z, S, _lambda(old, ci, cf, P))
    if new != 0:
        e -= _push(new, 1, x, y, z, S, _lambda(new, ci, cf, P))
    return e


@njit(**OPTIONS)
def _any_active(ci, cf, n, mode, lam_by_type):
    """Whether some live cell can make a non-zero (or NaN) ΔE: λ ≠ 0 (NaN counts) or a
    non-finite bias."""
    for c in range(1, n):
        if ci[c, ALIVE] == 0:
            continue
        lam = lam_by_type[ci[c, TYPE]] if mode == BY_TYPE else cf[c, LAMBDA_MOTILITY]
        if lam != 0:
            return True
        for j in range(BIAS_VEC_X, BIAS_VEC_Z + 1):
            if not math.isfinite(cf[c, j]):
                return True
    return False


class ImplicitMotilityTerm(Term):
    name = NAME
    hooks = frozenset({"before_sweep", "steer"})

    def __init__(self, params, n_types: int, column: str = NAME):
        self.column = column
        self.n_types = n_types
        self.mode_arr = np.zeros(1, dtype=np.int64)
        self.lam_by_type = np.zeros(n_types, dtype=np.float64)
        self.active = np.ones(1, dtype=np.int64)
        self._set(params)

    def _set(self, params):
        self.params = params
        self.mode_arr[0] = BY_TYPE if params.mode == "by_type" else BY_CELL
        self.lam_by_type[:] = 0.0
        for t, lam in params.by_type.items():
            self.lam_by_type[t] = lam

    @property
    def mode(self) -> str:
        return "by_type" if self.mode_arr[0] == BY_TYPE else "by_cell"

    def kernel(self, sim) -> TermKernel:
        self.P = (self.mode_arr, self.lam_by_type, self.active)
        return TermKernel(self.column, __name__, "delta", self.P, trackers=frozenset({"com"}), total=None,
                          owner=self, gate=2)

    def before_sweep(self, sim):
        """λ and the bias vectors change only between kernel calls (steppables, Python)."""
        cells = sim.cells
        self.active[0] = 1 if _any_active(cells.ci, cells.cf, cells.next_id, self.mode_arr[0],
                                          self.lam_by_type) else 0

    def steer(self, spec, sim):
        """CompuCell3D's ``update``: the mode and the per-type table re-read (same arrays)."""
        self._set(spec.params)

    def cell_lambda(self, sim, c: int) -> float:
        """λ of cell ``c`` as the kernel reads it."""
        if self.mode_arr[0] == BY_TYPE:
            return float(self.lam_by_type[sim.cells.ci[c, TYPE]])
        return float(sim.cells.cf[c, LAMBDA_MOTILITY])


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((I8, 1), (F8, 1), (I8, 1)), gate=2),)


def make_term(p, sim) -> ImplicitMotilityTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ImplicitMotilityTerm(p.params, sim.n_types)
