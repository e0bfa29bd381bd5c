"""VectorFieldPolarization: copies that move a cell's centre of mass along the vector field at
its centre are favoured (CompuCell3D's VectorFieldPolarization plugin).

For a copy of ``new`` onto pixel p of ``old``, each non-Medium cell c of the two contributes

    ΔE_c = −|λ · f(⌊COM_c⌉) · d_c|

with d_c the displacement of c's centre of mass the copy would cause (old loses p, new gains
it) and f the vector field at the pre-copy COM rounded to the nearest site (C's ``round``: half
away from zero).  CompuCell3D's ``proposedInvariantCOMShiftDueToPixelCopy``: the "after"
numerator from ``precalculateCentroid`` (ExternalPotential's :func:`_precalc`) divided by the
double V ± 1 (an old cell of volume 1 keeps its COM: d = 0), minus the "before" COM xCM / V,
through ``distanceVectorCoordinatesInvariant`` without a boundary strategy (``_inv_diff``); the
dot product in double of the float field components.  The rounded COM can reach ``dim`` on a
periodic axis (CompuCell3D's shifted sums allow xCM / V up to dim), where CompuCell3D reads
past its array; here the index wraps (dim → 0).  Reads the CenterOfMass tracker (xCM); a model
without CenterOfMass is refused (CompuCell3D would compute with xCM = 0).

The field: ``<Field Name="Fibers"/>`` names it (default "VectorFieldCpp"); float32 (nx, ny, nz,
3), created with the plugin and filled with (x, y, 0) at every site (CompuCell3D's extraInit),
with a second int32 field "intNpyFieldCpp" = x·y the plugin also creates (only Python reads
it).  Both are ``Simulation.shared_fields`` entries, so ``self.field.Fibers`` in a steppable is
the array the kernel reads: writes act on the next copy attempt.

No ``total``: −|·| of a displacement is a local, sign-free proxy (a cycle of copies sums to a
negative ΔE), not the difference of a configuration energy; tests recompute the formula.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import VOLUME, XCM
from cpm.energy.external_potential import _inv_diff, _precalc
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS

NAME = "VectorFieldPolarization"
DEFAULT_FIELD = "VectorFieldCpp"
INT_FIELD = "intNpyFieldCpp"


@hot
def _cround(v):
    """C's round(): half away from zero, as an int64."""
    if v >= 0.0:
        return np.int64(np.floor(v + 0.5))
    return np.int64(np.ceil(v - 0.5))


@hot
def _site(v, n):
    i = _cround(v)
    if i >= n or i < 0:
        i = i % n
    return i


@hot
def _shift(c, inc, x, y, z, ci, cf, dims):
    """(dx, dy, dz): proposedInvariantCOMShiftDueToPixelCopy for cell c gaining (inc = 1) or
    losing (inc = −1) (x, y, z)."""
    V = np.float64(ci[c, VOLUME])
    cx = cf[c, XCM]
    cy = cf[c, XCM + 1]
    cz = cf[c, XCM + 2]
    bx = cx / V
    by = cy / V
    bz = cz / V
    if inc < 0 and ci[c, VOLUME] <= 1:
        ax, ay, az = bx, by, bz
    else:
        W = V + np.float64(inc)
        ax = _precalc(np.float64(x), cx, V, inc, dims[0]) / W
        ay = _precalc(np.float64(y), cy, V, inc, dims[1]) / W
        az = _precalc(np.float64(z), cz, V, inc, dims[2]) / W
    return _inv_diff(ax, bx, dims[0]), _inv_diff(ay, by, dims[1]), _inv_diff(az, bz, dims[2])


@hot
def _term(c, inc, x, y, z, ci, cf, dims, vf, lam):
    dx, dy, dz = _shift(c, inc, x, y, z, ci, cf, dims)
    V = np.float64(ci[c, VOLUME])
    i = _site(cf[c, XCM] / V, dims[0])
    j = _site(cf[c, XCM + 1] / V, dims[1])
    k = _site(cf[c, XCM + 2] / V, dims[2])
    fx = np.float64(vf[i, j, k, 0])
    fy = np.float64(vf[i, j, k, 1])
    fz = np.float64(vf[i, j, k, 2])
    return -abs(lam * (fx * dx + fy * dy + fz * dz))


@hot
def delta(idx, x, y, z, new, old, S, P):
    ci, cf, dims = S[CI], S[CF], S[DIMS]
    vf, lam = P[0], P[1][0]
    e = 0.0
    if old != 0:
        e += _term(old, -1, x, y, z, ci, cf, dims, vf, lam)
    if new != 0:
        e += _term(new, 1, x, y, z, ci, cf, dims, vf, lam)
    return e


def initial_fields(dims) -> tuple[np.ndarray, np.ndarray]:
    """The vector field (x, y, 0) and the int field x·y of CompuCell3D's extraInit."""
    nx, ny, nz = (int(d) for d in dims)
    gx, gy, _ = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    vf = np.zeros((nx, ny, nz, 3), dtype=np.float32)
    vf[..., 0] = gx
    vf[..., 1] = gy
    return vf, (gx * gy).astype(np.int32)


class VectorFieldPolarizationTerm(Term):
    name = NAME
    hooks = frozenset({"steer"})

    def __init__(self, params, sim):
        if not sim.model.has("CenterOfMass"):
            raise NotImplementedError(
                'VectorFieldPolarization without the CenterOfMass plugin is not implemented yet (CompuCell3D '
                'would compute with xCM = 0): add <Plugin Name="CenterOfMass"/> to the model')
        self.field_name = params.field_name
        self.field, self.int_field = initial_fields(sim.lattice.dims)
        self.lam = np.array([params.polarization_lambda], dtype=np.float64)
        sim.shared_fields[self.field_name] = self.field
        sim.shared_fields.setdefault(INT_FIELD, self.int_field)

    def kernel(self, sim) -> TermKernel:
        self.P = (self.field, self.lam)
        return TermKernel(NAME, __name__, "delta", self.P, trackers=frozenset({"com"}), total=None, owner=self)

    def steer(self, spec, sim):
        """CompuCell3D's update(): PolarizationLambda re-read (the field stays)."""
        self.lam[0] = spec.params.polarization_lambda


# no generic-kernel slot: a model with this term runs on its specialised kernel
GENERIC_SLOTS = ()


def make_term(p, sim) -> VectorFieldPolarizationTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return VectorFieldPolarizationTerm(p.params, sim)
