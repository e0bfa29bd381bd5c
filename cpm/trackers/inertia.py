"""MomentOfInertia tracker: raw coordinate sums and second moments as exact int64.

CompuCell3D keeps the tensor incrementally in doubles with no periodic handling
(cc3d-semantics §5.4); we keep Σx, Σy, Σz, Σx², Σy², Σz², Σxy, Σxz, Σyz exactly and
derive the tensor on demand (``tensor``), which equals CompuCell3D's to rounding.
"""
import numpy as np
from numba import njit

from cpm.kernels.jit import hot

from cpm.cells import SX, SY, SZ, SXX, SYY, SZZ, SXY, SXZ, SYZ, VOLUME


@hot
def inertia_change(ci, c, x, y, z, sign):
    ci[c, SX] += sign * x
    ci[c, SY] += sign * y
    ci[c, SZ] += sign * z
    ci[c, SXX] += sign * x * x
    ci[c, SYY] += sign * y * y
    ci[c, SZZ] += sign * z * z
    ci[c, SXY] += sign * x * y
    ci[c, SXZ] += sign * x * z
    ci[c, SYZ] += sign * y * z


@hot
def tensor_from_sums(V, sx, sy, sz, sxx, syy, szz, sxy, sxz, syz):
    """(Ixx, Iyy, Izz, Ixy, Ixz, Iyz) with CompuCell3D's sign convention Ixy = -Σ(x-x̄)(y-ȳ)."""
    if V <= 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    mx = sx / V
    my = sy / V
    mz = sz / V
    cxx = sxx - V * mx * mx          # Σ(x-x̄)²
    cyy = syy - V * my * my
    czz = szz - V * mz * mz
    cxy = sxy - V * mx * my
    cxz = sxz - V * mx * mz
    cyz = syz - V * my * mz
    return cyy + czz, cxx + czz, cxx + cyy, -cxy, -cxz, -cyz


def tensor(ci, c):
    r = ci[c]
    return tensor_from_sums(r[VOLUME], r[SX], r[SY], r[SZ], r[SXX], r[SYY], r[SZZ], r[SXY], r[SXZ], r[SYZ])


def recompute_sums(field, dims, cell_id):
    """Σ and second moments of one cell from the lattice (tests)."""
    nx, ny, nz = dims
    idx = np.nonzero(field == cell_id)[0].astype(np.int64)
    x = idx % nx
    y = (idx // nx) % ny
    z = idx // (nx * ny)
    return (x.sum(), y.sum(), z.sum(), (x * x).sum(), (y * y).sum(), (z * z).sum(),
            (x * y).sum(), (x * z).sum(), (y * z).sum())
