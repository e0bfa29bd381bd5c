"""LengthConstraint: E = Σ_cells λ_L (L − L_T)²  (+ λ_L (L_min − L_minT)² in 3D)  (cc3d-semantics §4.6).

The variant is fixed by the lattice shape, as CompuCell3D decides at init: z = 1 → the xy
formula, x = 1 → yz, y = 1 → xz, otherwise 3D.

2D (plane axes a, b): with C_aa = Σ(a − ā)², C_bb, C_ab from the MomentOfInertia sums,
CompuCell3D's tensor entries are I_1 = C_bb, I_2 = C_aa, I_12 = −C_ab and
``L = 4·sqrt((½(I_1+I_2) + ½·sqrt((I_1−I_2)² + 4·I_12²)) / V)`` (the full major axis of the
equivalent ellipse).  minorTargetLength has no effect in 2D.

3D: the eigenvalues r_i of the inertia tensor come from CompuCell3D's Cardano solver
(``solveCubicEquationRealCoeeficients``, reproduced below with the same operations), the
semi-axes are ``sqrt(2.5/V·(r_j + r_k − r_i))`` sorted by CompuCell3D's insertion sort
(std::sort of three values, which matters only when one of them is NaN), and
``L = 2·a_max``, ``L_min = 2·a_min``.

ΔE of the copy tgt: old → new is Σ over new and old of E(after) − E(before), the after
moments coming from the exact int64 sums with the pixel added (new, V+1) or removed (old,
V−1); an old cell of volume 1 has L_after = 0.  A NaN ΔE (degenerate 3D shapes give a
negative radicand at rounding level) is replaced by 0, for the whole attempt, as
CompuCell3D's ``_get_non_nan_energy`` does.

Parameters: per cell (``cf`` columns LEN_LAMBDA, LEN_TARGET, LEN_MINOR, set by
``setLengthConstraintData``); when a cell's λ is 0 the ``<LengthEnergyParameters>`` row of
its type is used instead (λ stored as float32 there, as in CompuCell3D).

Precision: CompuCell3D ≤ 4.4.0 evaluated the 2D lengths through float32 casts
(``sqrt((float)(½(I1+I2) + ½·sqrtf((float)D)) / (float)V)``); 4.4.1+ (commit 3ba5146b)
uses doubles.  Both are implemented; ``Semantics.length_constraint_float32`` selects the
float32 one.  It is worth having: with λ = 20 and |L − L_T| ≈ 10 one float32 ulp of L moves
ΔE by ≈ 1e-3, more than a TestRun's 3e-4, and CompuCell3D's recorded traces were made by a
float build.  Rounding to float32 is sensitive to the last bits of the double tensor (ties
are frequent: ½(I1+I2) is often a short binary fraction), so the float32 path does not use
the exact sums: the term keeps CompuCell3D's own incremental double tensor (an ``after``
hook replaying the MomentOfInertia watcher operation for operation) and evaluates the
after-tensor with CompuCell3D's incremental formulas.  With that the float-era traces are
reproduced to the CSV's 6 decimals.  The double path (4.4.1+) and the 3D formula (double in
every version) use the exact int64 sums of the inertia tracker.  Lengths are computed for
every cell, also with λ = 0, because CompuCell3D does so (in 3D a NaN length then zeroes
the attempt's ΔE).  On periodic lattices both CompuCell3D and this term use raw pixel
coordinates (no unwrapping), so a cell crossing a periodic boundary gets a meaningless
length, as in CompuCell3D (the float32 path mixes in CenterOfMass's shifted sums exactly as
CompuCell3D's MomentOfInertia does).
"""
from __future__ import annotations

import cmath
import math

import numpy as np

from cpm.kernels.jit import hot, term

from cpm.cells import (LEN_LAMBDA, LEN_MINOR, LEN_TARGET, SX, SXX, SXY, SXZ, SYZ, TYPE, VOLUME)
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.state import CF, CI

NAME = "LengthConstraint"
XY, XZ, YZ, D3 = 0, 1, 2, 3
_PI = math.acos(-1.0)


# ------------------------------------------------------------------ shared numerics
@hot
def length_2d(I1, I2, I12, V, f32):
    """CompuCell3D's 2D length from tensor entries (double, or the ≤4.4.0 float32 casts)."""
    D = (I1 - I2) * (I1 - I2) + 4.0 * I12 * I12
    if f32:
        s = np.sqrt(np.float32(D))
        X = 0.5 * (I1 + I2) + 0.5 * np.float64(s)
        q = np.float32(X) / np.float32(V)
        return 4.0 * np.float64(np.sqrt(q))
    return 4.0 * np.sqrt((0.5 * (I1 + I2) + 0.5 * np.sqrt(D)) / V)


@hot
def cubic_roots_real(a0, a1, a2, a3):
    """Real parts of the three roots of a0 t³ + a1 t² + a2 t + a3, in the order and with
    the operations of CompuCell3D's Cardano solver (Fisher, Complex Variables)."""
    if a0 == 0.0:
        return 0.0, 0.0, 0.0
    A3 = a3 / a0
    A2 = a2 / a0
    A1 = a1 / a0
    a = A2 - 1.0 / 3.0 * A1 * A1
    b = 2 / 27.0 * A1 * A1 * A1 - 1.0 / 3.0 * A1 * A2 + A3
    d = -A1 / 3
    if a == 0.0:
        bc = complex(-b, 0.0)
        r = abs(bc) ** (1 / 3.0)
        th = cmath.phase(bc) / 3.0
        return (r * math.cos(th) + d, r * math.cos(th + 2 * _PI / 3) + d,
                r * math.cos(th + 4 * _PI / 3) + d)
    lam = cmath.sqrt(complex(-a, -0.0) / 3.0)
    beta = lam ** (-3.0) * b
    p1 = (-beta - cmath.sqrt(beta * beta - complex(4.0, 0.0))) / 2.0
    rho = abs(p1) ** (1 / 3.0)
    arg = cmath.phase(p1) / 3.0
    out0 = 0.0
    out1 = 0.0
    out2 = 0.0
    for k in range(3):
        g = cmath.rect(rho, arg + (0.0 if k == 0 else (2 * _PI / 3 if k == 1 else 4 * _PI / 3)))
        q = g + 1.0 / g
        root = lam * q + d
        if k == 0:
            out0 = root.real
        elif k == 1:
            out1 = root.real
        else:
            out2 = root.real
    return out0, out1, out2


@hot
def _sort3(a, b, c):
    """std::sort of three doubles (libstdc++ insertion sort, operator<), NaN behaviour included."""
    # insert b
    if b < a:
        a, b = b, a
    # insert c
    if c < a:
        a, b, c = c, a, b
    elif c < b:
        b, c = c, b
    return a, b, c


@hot
def axes_3d(Ixx, Iyy, Izz, Ixy, Ixz, Iyz, V):
    """(L_major, L_minor) = 2·(largest, smallest semi-axis) of the equivalent ellipsoid."""
    a1 = Ixx + Iyy + Izz
    a2 = Ixy * Ixy + Ixz * Ixz + Iyz * Iyz - Ixx * Iyy - Ixx * Izz - Iyy * Izz
    a3 = (Ixx * Iyy * Izz + 2 * Ixy * Ixz * Iyz - Ixx * Iyz * Iyz - Iyy * Ixz * Ixz
          - Izz * Ixy * Ixy)
    r0, r1, r2 = cubic_roots_real(-1.0, a1, a2, a3)
    f = 2.5 / V
    s0, s1, s2 = _sort3(np.sqrt(f * (r1 + r2 - r0)), np.sqrt(f * (r0 + r2 - r1)),
                        np.sqrt(f * (r0 + r1 - r2)))
    return 2.0 * s2, 2.0 * s0


@hot
def _central(V, s1, s2, s11, s22, s12):
    """(Σ(1−m1)², Σ(2−m2)², Σ(1−m1)(2−m2)) from raw sums, V > 0."""
    m1 = s1 / V
    m2 = s2 / V
    return s11 - V * m1 * m1, s22 - V * m2 * m2, s12 - V * m1 * m2


@hot
def _cell_params(c, ci, cf, T):
    lam = cf[c, LEN_LAMBDA]
    tgt = cf[c, LEN_TARGET]
    minor = cf[c, LEN_MINOR]
    if lam == 0.0:
        t = ci[c, TYPE]
        if T[t, 3] != 0.0:
            lam = T[t, 0]
            tgt = T[t, 1]
            minor = T[t, 2]
    return lam, tgt, minor


@hot
def _side_2d(c, dv, pa, pb, ci, cf, T, a, b, cross, f32):
    """E(after) − E(before) for cell c gaining (dv = +1) or losing (dv = −1) the pixel (pa, pb)."""
    lam, tgt, minor = _cell_params(c, ci, cf, T)
    if lam == 0.0:
        return 0.0              # 2D lengths are always finite: nothing to propagate
    V = ci[c, VOLUME]
    s1 = np.float64(ci[c, SX + a])
    s2 = np.float64(ci[c, SX + b])
    s11 = np.float64(ci[c, SXX + a])
    s22 = np.float64(ci[c, SXX + b])
    s12 = np.float64(ci[c, cross])
    caa, cbb, cab = _central(np.float64(V), s1, s2, s11, s22, s12)
    L0 = length_2d(cbb, caa, -cab, V, f32)
    e0 = lam * (L0 - tgt) * (L0 - tgt)
    V1 = V + dv
    if V1 <= 0:
        L1 = 0.0
    else:
        caa, cbb, cab = _central(np.float64(V1), s1 + dv * pa, s2 + dv * pb, s11 + dv * pa * pa,
                                 s22 + dv * pb * pb, s12 + dv * pa * pb)
        L1 = length_2d(cbb, caa, -cab, V1, f32)
    e1 = lam * (L1 - tgt) * (L1 - tgt)
    return e1 - e0


@term
def delta_2d(idx, x, y, z, new, old, S, P):
    ci, cf = S[CI], S[CF]
    T = P[0]
    g = P[1]
    a = g[1]
    b = g[2]
    cross = g[3]
    f32 = g[4] != 0
    pa = np.float64(x if a == 0 else (y if a == 1 else z))
    pb = np.float64(x if b == 0 else (y if b == 1 else z))
    e = 0.0
    if new != 0:
        e += _side_2d(new, 1, pa, pb, ci, cf, T, a, b, cross, f32)
    if old != 0:
        e += _side_2d(old, -1, pa, pb, ci, cf, T, a, b, cross, f32)
    if e != e:
        return 0.0
    return e


# ---- ≤ 4.4.0 (float32) path: CompuCell3D's own incremental double tensor and its formulas
@hot
def track_cc3d_tensor(idx, x, y, z, new, old, S, P):
    """``after`` hook: CompuCell3D's MomentOfInertia watcher, operation for operation, on the
    term's own double tensor ``P[2]`` (iXX, iYY, iZZ, iXY, iXZ, iYZ), from the post-copy volume
    and CenterOfMass numerators.  Its rounding decides float32 ties in the old formula."""
    ci, cf = S[CI], S[CF]
    It = P[2]
    px = np.float64(x)
    py = np.float64(y)
    pz = np.float64(z)
    if new != 0:
        Vi = ci[new, VOLUME]
        V = np.float64(Vi)
        if Vi == 1:
            for k in range(6):
                It[new, k] = 0.0
        if Vi > 1:
            xo = (cf[new, 0] - px) / (V - 1)
            yo = (cf[new, 1] - py) / (V - 1)
            zo = (cf[new, 2] - pz) / (V - 1)
        else:
            xo = 0.0
            yo = 0.0
            zo = 0.0
        xc = cf[new, 0] / V
        yc = cf[new, 1] / V
        zc = cf[new, 2] / V
        Vm = np.float64(Vi - 1)
        It[new, 0] = It[new, 0] + Vm * (yo * yo + zo * zo) - V * (yc * yc + zc * zc) + py * py + pz * pz
        It[new, 1] = It[new, 1] + Vm * (xo * xo + zo * zo) - V * (xc * xc + zc * zc) + px * px + pz * pz
        It[new, 2] = It[new, 2] + Vm * (xo * xo + yo * yo) - V * (xc * xc + yc * yc) + px * px + py * py
        It[new, 3] = It[new, 3] - Vm * xo * yo + V * xc * yc - px * py
        It[new, 4] = It[new, 4] - Vm * xo * zo + V * xc * zc - px * pz
        It[new, 5] = It[new, 5] - Vm * yo * zo + V * yc * zc - py * pz
    if old != 0:
        Vi = ci[old, VOLUME]
        V = np.float64(Vi)
        xo = (cf[old, 0] + px) / (V + 1)
        yo = (cf[old, 1] + py) / (V + 1)
        zo = (cf[old, 2] + pz) / (V + 1)
        if Vi >= 1:
            xc = cf[old, 0] / V
            yc = cf[old, 1] / V
            zc = cf[old, 2] / V
        else:
            xc = 0.0
            yc = 0.0
            zc = 0.0
        Vp = np.float64(Vi + 1)
        It[old, 0] = It[old, 0] + Vp * (yo * yo + zo * zo) - V * (yc * yc + zc * zc) - py * py - pz * pz
        It[old, 1] = It[old, 1] + Vp * (xo * xo + zo * zo) - V * (xc * xc + zc * zc) - px * px - pz * pz
        It[old, 2] = It[old, 2] + Vp * (xo * xo + yo * yo) - V * (xc * xc + yc * yc) - px * px - py * py
        It[old, 3] = It[old, 3] - Vp * xo * yo + V * xc * yc + px * py
        It[old, 4] = It[old, 4] - Vp * xo * zo + V * xc * zc + px * pz
        It[old, 5] = It[old, 5] - Vp * yo * zo + V * yc * zc + py * pz


@hot
def _side_2d_cc3d(c, gain, pa, pb, ci, cf, T, It, a, b, cross):
    """CompuCell3D ≤ 4.4.0's changeEnergy_xy/xz/yz for one cell, float32 casts included."""
    lam, tgt, minor = _cell_params(c, ci, cf, T)
    if lam == 0.0:
        return 0.0
    Vi = ci[c, VOLUME]
    V = np.float64(Vi)
    fV = np.float64(np.float32(Vi))
    I1 = It[c, a]
    I2 = It[c, b]
    I12 = It[c, cross]
    ca = cf[c, a] / fV
    cb = cf[c, b] / fV
    L0 = length_2d(I1, I2, I12, Vi, True)
    if gain:
        fV1 = np.float64(np.float32(Vi) + np.float32(1.0))
        na = (cf[c, a] + pa) / fV1
        nb = (cf[c, b] + pb) / fV1
        n1 = I1 + V * cb * cb - (V + 1) * (nb * nb) + pb * pb
        n2 = I2 + V * ca * ca - (V + 1) * (na * na) + pa * pa
        n12 = I12 - V * ca * cb + (V + 1) * na * nb - pa * pb
        L1 = length_2d(n1, n2, n12, Vi + 1, True)
    elif Vi <= 1:
        L1 = 0.0                  # CompuCell3D computes 0/0 here and then sets the length to 0
    else:
        fV1 = np.float64(np.float32(Vi) - np.float32(1.0))
        na = (cf[c, a] - pa) / fV1
        nb = (cf[c, b] - pb) / fV1
        n1 = I1 + V * (cb * cb) - (V - 1) * (nb * nb) - pb * pb
        n2 = I2 + V * (ca * ca) - (V - 1) * (na * na) - pa * pa
        n12 = I12 - V * (ca * cb) + (V - 1) * na * nb + pa * pb
        L1 = length_2d(n1, n2, n12, Vi - 1, True)
    e0 = lam * (L0 - tgt) * (L0 - tgt)
    e1 = lam * (L1 - tgt) * (L1 - tgt)
    return e1 - e0


@term
def delta_2d_cc3d(idx, x, y, z, new, old, S, P):
    ci, cf = S[CI], S[CF]
    T = P[0]
    g = P[1]
    It = P[2]
    a = g[1]
    b = g[2]
    cross = g[5]
    pa = np.float64(x if a == 0 else (y if a == 1 else z))
    pb = np.float64(x if b == 0 else (y if b == 1 else z))
    e = 0.0
    if new != 0:
        e += _side_2d_cc3d(new, True, pa, pb, ci, cf, T, It, a, b, cross)
    if old != 0:
        e += _side_2d_cc3d(old, False, pa, pb, ci, cf, T, It, a, b, cross)
    if e != e:
        return 0.0
    return e


@hot
def _tensor3(V, sx, sy, sz, sxx, syy, szz, sxy, sxz, syz):
    cxx, cyy, cxy = _central(V, sx, sy, sxx, syy, sxy)
    mx = sx / V
    mz = sz / V
    my = sy / V
    czz = szz - V * mz * mz
    cxz = sxz - V * mx * mz
    cyz = syz - V * my * mz
    return cyy + czz, cxx + czz, cxx + cyy, -cxy, -cxz, -cyz


@hot
def _side_3d(c, dv, px, py, pz, ci, cf, T):
    lam, tgt, minor = _cell_params(c, ci, cf, T)
    V = np.float64(ci[c, VOLUME])
    r = ci[c]
    sx = np.float64(r[SX])
    sy = np.float64(r[SX + 1])
    sz = np.float64(r[SX + 2])
    sxx = np.float64(r[SXX])
    syy = np.float64(r[SXX + 1])
    szz = np.float64(r[SXX + 2])
    sxy = np.float64(r[SXY])
    sxz = np.float64(r[SXZ])
    syz = np.float64(r[SYZ])
    Ixx, Iyy, Izz, Ixy, Ixz, Iyz = _tensor3(V, sx, sy, sz, sxx, syy, szz, sxy, sxz, syz)
    L0, m0 = axes_3d(Ixx, Iyy, Izz, Ixy, Ixz, Iyz, V)
    e0 = lam * ((L0 - tgt) * (L0 - tgt) + (m0 - minor) * (m0 - minor))
    V1 = V + dv
    if V1 <= 0.0:
        L1 = 0.0
        m1 = 0.0
    else:
        Ixx, Iyy, Izz, Ixy, Ixz, Iyz = _tensor3(
            V1, sx + dv * px, sy + dv * py, sz + dv * pz, sxx + dv * px * px, syy + dv * py * py,
            szz + dv * pz * pz, sxy + dv * px * py, sxz + dv * px * pz, syz + dv * py * pz)
        L1, m1 = axes_3d(Ixx, Iyy, Izz, Ixy, Ixz, Iyz, V1)
    e1 = lam * ((L1 - tgt) * (L1 - tgt) + (m1 - minor) * (m1 - minor))
    return e1 - e0


@hot
def delta_3d(idx, x, y, z, new, old, S, P):
    ci, cf = S[CI], S[CF]
    T = P[0]
    e = 0.0
    px = np.float64(x)
    py = np.float64(y)
    pz = np.float64(z)
    if new != 0:
        e += _side_3d(new, 1.0, px, py, pz, ci, cf, T)
    if old != 0:
        e += _side_3d(old, -1.0, px, py, pz, ci, cf, T)
    if e != e:
        return 0.0
    return e


# ------------------------------------------------------------------ Python side
def variant_for(dims) -> int:
    """CompuCell3D's choice at init: x = 1 → yz, else y = 1 → xz, else z = 1 → xy, else 3D."""
    nx, ny, nz = dims
    if nx == 1:
        return YZ
    if ny == 1:
        return XZ
    if nz == 1:
        return XY
    return D3


_PLANES = {XY: (0, 1, SXY), XZ: (0, 2, SXZ), YZ: (1, 2, SYZ)}
_TCOL = {SXY: 3, SXZ: 4, SYZ: 5}          # column of the cross term in the (iXX..iYZ) tensor


def _cell_id(cell) -> int:
    return int(getattr(cell, "id", cell))


class LengthConstraintTerm(Term):
    """The energy term (CompuCell3D's plugin methods over the per-cell ``cf`` columns:
    steppables/facades/length_constraint.py)."""
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, n_types: int, dims, float32: bool = False, column: str = NAME, sim=None):
        self.params = params
        self.n_types = n_types
        self.column = column
        self.variant = variant_for(dims)
        self.float32 = bool(float32)
        self.sim = sim
        T = np.zeros((n_types, 4), dtype=np.float64)      # (λ as float32, target, minor, listed)
        if params is not None:
            for t, (target, lam, minor) in params.by_type.items():
                T[t] = (np.float64(np.float32(lam)), target, minor, 1.0)
        self.T = T

    # ---- kernel
    @property
    def cc3d_tensor(self) -> bool:
        """True on the float32 (≤ 4.4.0) path, which keeps CompuCell3D's incremental tensor."""
        return self.float32 and self.variant != D3

    def kernel(self, sim) -> TermKernel:
        self.sim = sim
        after = None
        if self.variant == D3:
            g = np.array([D3, 0, 0, 0, 0, 0], dtype=np.int64)
            fn = "delta_3d"
        else:
            a, b, cross = _PLANES[self.variant]
            g = np.array([self.variant, a, b, cross, 1 if self.float32 else 0, _TCOL[cross]], dtype=np.int64)
            fn = "delta_2d"
            if self.cc3d_tensor:
                fn, after = "delta_2d_cc3d", "track_cc3d_tensor"
        self.g = g
        self.It = np.zeros((sim.cells.capacity if self.cc3d_tensor else 1, 6), dtype=np.float64)
        self.P = (self.T, g, self.It)
        return TermKernel(self.column, __name__, fn, self.P, after=after, trackers=frozenset({"inertia"}),
                          total=self.total, owner=self)

    def resize(self, sim):
        """The cell table grew: grow the CompuCell3D-style tensor with it (float32 path)."""
        if self.cc3d_tensor and self.It.shape[0] < sim.cells.capacity:
            It = np.zeros((sim.cells.capacity, 6), dtype=np.float64)
            It[: self.It.shape[0]] = self.It
            self.It = It
            self.P = (self.T, self.g, self.It)
        return self.P

    # ---- per-cell parameters (cells as ids or objects with .id)
    def _params(self, cell):
        """The (λ, target, minor) the kernel uses for a cell (per cell, else its type's row)."""
        lam, tgt, minor = _cell_params(_cell_id(cell), self.sim.cells.ci, self.sim.cells.cf, self.T)
        return float(lam), float(tgt), float(minor)

    # ---- plain-numpy total (tests)
    def lengths(self, sim, cell_id: int, field=None):
        """(L, L_minor) of a cell recomputed from the lattice (L_minor = 0 in 2D)."""
        field = sim.lattice.field if field is None else field
        s = _sums_from_lattice(field, sim.lattice.dims, cell_id)
        return self._lengths_from_sums(s)

    def _lengths_from_sums(self, s):
        V = s[0]
        if V <= 0:
            return 0.0, 0.0
        if self.variant == D3:
            t = _tensor3(float(V), *[float(v) for v in s[1:]])
            return tuple(float(v) for v in axes_3d(*t, float(V)))
        a, b, cross = _PLANES[self.variant]
        s1, s2 = float(s[1 + a]), float(s[1 + b])
        s11, s22 = float(s[4 + a]), float(s[4 + b])
        s12 = float(s[{SXY: 7, SXZ: 8, SYZ: 9}[cross]])
        caa, cbb, cab = _central(float(V), s1, s2, s11, s22, s12)
        return float(length_2d(cbb, caa, -cab, V, self.float32)), 0.0

    def total(self, sim) -> float:
        ids = sim.cells.created_ids()
        ci, cf = sim.cells.ci, sim.cells.cf
        e = 0.0
        for c in ids:
            lam, tgt, minor = _cell_params(int(c), ci, cf, self.T)
            L, m = self.lengths(sim, int(c))
            e += lam * (L - tgt) ** 2
            if self.variant == D3:
                e += lam * (m - minor) ** 2
        return float(e)


def _sums_from_lattice(field, dims, cell_id):
    """(V, Σx, Σy, Σz, Σx², Σy², Σz², Σxy, Σxz, Σyz) of one cell, exact int64."""
    nx, ny, nz = dims
    idx = np.nonzero(field == cell_id)[0].astype(np.int64)
    x, y, z = idx % nx, (idx // nx) % ny, idx // (nx * ny)
    return (len(idx), x.sum(), y.sum(), z.sum(), (x * x).sum(), (y * y).sum(), (z * z).sum(),
            (x * y).sum(), (x * z).sum(), (y * z).sum())


# ------------------------------------------------------------------ MomentOfInertia data for Python
def inertia_tensor(sim, cell) -> tuple[float, float, float, float, float, float]:
    """(iXX, iYY, iZZ, iXY, iXZ, iYZ) of a cell as CompuCell3D's MomentOfInertia reports them
    (Ixy = −Σ(x−x̄)(y−ȳ)), from the exact tracked sums (or the lattice if untracked)."""
    c = _cell_id(cell)
    ci = sim.cells.ci
    V = int(ci[c, VOLUME])
    if V <= 0:
        return (0.0,) * 6
    if "inertia" in getattr(sim, "trackers", ()):
        r = ci[c]
        s = (r[SX], r[SX + 1], r[SX + 2], r[SXX], r[SXX + 1], r[SXX + 2], r[SXY], r[SXZ], r[SYZ])
    else:
        s = _sums_from_lattice(sim.lattice.field, sim.lattice.dims, c)[1:]
    return tuple(float(v) for v in _tensor3(float(V), *[float(v) for v in s]))


def semiaxes(sim, cell) -> tuple[float, float, float]:
    """CompuCell3D's ``MomentOfInertiaPlugin.getSemiaxes(cell)``: in 2D (minor, 0, major) with
    ``2·sqrt(λ/V)`` per eigenvalue λ of the plane tensor (|λmin| < 1e-6 → 0); in 3D the
    ellipsoid semi-axes sorted ascending."""
    c = _cell_id(cell)
    V = float(sim.cells.ci[c, VOLUME])
    Ixx, Iyy, Izz, Ixy, Ixz, Iyz = inertia_tensor(sim, c)
    v = variant_for(sim.lattice.dims)
    if v == D3:
        a1 = Ixx + Iyy + Izz
        a2 = Ixy * Ixy + Ixz * Ixz + Iyz * Iyz - Ixx * Iyy - Ixx * Izz - Iyy * Izz
        a3 = Ixx * Iyy * Izz + 2 * Ixy * Ixz * Iyz - Ixx * Iyz * Iyz - Iyy * Ixz * Ixz - Izz * Ixy * Ixy
        r = cubic_roots_real(-1.0, a1, a2, a3)
        f = 2.5 / V
        ax = sorted(math.sqrt(max(f * (r[(i + 1) % 3] + r[(i + 2) % 3] - r[i]), 0.0)) for i in range(3))
        return tuple(ax)
    i11, i22, i12 = {XY: (Ixx, Iyy, Ixy), XZ: (Ixx, Izz, Ixz), YZ: (Iyy, Izz, Iyz)}[v]
    rad = 0.5 * math.sqrt((i11 - i22) ** 2 + 4.0 * i12 * i12)
    lmin, lmax = 0.5 * (i11 + i22) - rad, 0.5 * (i11 + i22) + rad
    lmin = 0.0 if abs(lmin) < 0.000001 else lmin
    return 2 * math.sqrt(lmin / V), 0.0, 2 * math.sqrt(lmax / V)


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
_P = ((F8, 2), (I8, 1), (F8, 2))
GENERIC_SLOTS = (Slot(__name__, "delta_2d", _P),
                 Slot(__name__, "delta_2d_cc3d", _P, after="track_cc3d_tensor"),
                 Slot(__name__, "delta_3d", _P))


def make_term(p, sim) -> LengthConstraintTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    column = p.xml_name if p.xml_name == "LengthConstraintLocalFlex" else NAME
    return LengthConstraintTerm(p.params, sim.n_types, sim.lattice.dims,
                                float32=sim.semantics.length_constraint_float32, column=column, sim=sim)
