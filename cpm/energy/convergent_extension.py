"""ConvergentExtension (CompuCell3D ``plugins/ConvergentExtension``; CSV column and steerable
name "ConvergentExtansion", CompuCell3D's spelling).

Each cell c with an α (its type listed, α ≠ 0) has a signed lever δ_c(q) = α_c e_c ρ_c(q): e_c
its eccentricity, ρ_c(q) = (o × (q − COM_c))_z / |o| the distance of point q from the line
through c's centre along its orientation vector o (xy components).  For the copy of ``new``
onto p (now ``old``), over the plugin's neighbours q of p with cell n ≠ Medium, α_n ≠ 0:

    n ≠ old, old has α:   +δ_old(p) δ_n(q)                 (stored e, o of both; skipped if
                                                            either has volume 1)
    n ≠ new, new has α:   −δ'_new(p) δ_n(q)   if n ≠ old    (skipped if either has volume 1)
                          −δ'_new(p) δ''_old(q) if n = old  (skipped if V_new = 1 or V_old ≤ 2)

δ'_new: new's tensor, centre and eccentricity after gaining p, o' = (Ixy, λ+ − Ixx) (if Ixy = 0:
(0, √Ixx) when Ixx > Iyy, else (√Iyy, 0)).  δ''_old: old's after losing p, with two of
CompuCell3D's slips kept: its λ± use new's radical, and its centre is (x̄', x̄').  The stored e
and o are MomentOfInertia's (updated on every write, float32 in CompuCell3D's CellG): in a 2D
lattice plane e = √(1 − λ−/λ+) and o = (I12, λ+ − I11) of that plane's tensor (the xy-plane
sets lX, lY; xz sets lX, lZ; yz lY, lZ; 3D sets nothing, so e = 0 there); a stored o = 0 is
replaced as above.  ≤ 4.2.4 (``Semantics.inertia_ecc_from_new_cell``) the cell losing a pixel got
the eccentricity of the cell gaining it, and 1 when that was Medium (CompuCell3D read unset
locals there; of the candidates - 1 as for a NaN ratio, its own, unchanged - only 1 reproduces
the ConvergentExtension trace: 0 of 1002 rows off, against 95 for the others).  A NaN ΔE is 0.

Arithmetic: CompuCell3D's, on its own incremental double tensor (``track_cc3d_tensor``,
LengthConstraint's replay of the MomentOfInertia watcher, on this term's table ``P[2]``) in its
operation order.  No total energy exists (ΔE is not a difference of a state function):
tests/energy/test_convergent_extension.py compares ΔE with a recomputation from the pixels.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import TYPE, VOLUME, XCM, YCM
from cpm.energy.length_constraint import track_cc3d_tensor
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.generic import Slot, F4, F8, I8
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "ConvergentExtension"
COLUMN = "ConvergentExtansion"
P_ALPHA, P_OFF, P_IT, P_FLAT, P_MARGIN, P_OR, P_G = range(7)    # P_IT = 2: track_cc3d_tensor's slot
ECC, LX, LY, LZ = range(4)                      # P_OR columns (float32, as CellG)
G_PLANE, G_OLD_RULE = range(2)                  # P_G: lattice plane (below), ≤ 4.2.4 rule flag
NONE, XY, XZ, YZ = range(4)                     # the plane MomentOfInertia orients in (NONE: 3D)


@hot
def min_max(i11, i22, i12):
    """(λ−, λ+) of a 2×2 tensor, CompuCell3D's minMaxComps."""
    radical = 0.5 * math.sqrt((i11 - i22) * (i11 - i22) + 4.0 * i12 * i12)
    return 0.5 * (i11 + i22) - radical, 0.5 * (i11 + i22) + radical


@hot
def orient_cell(c, It, O, plane):
    """MomentOfInertia's orientation vector of cell c in the lattice plane; returns λ−/λ+."""
    if plane == XY:
        i11, i22, i12, a, b = It[c, 0], It[c, 1], It[c, 3], LX, LY
    elif plane == XZ:
        i11, i22, i12, a, b = It[c, 0], It[c, 2], It[c, 4], LX, LZ
    else:
        i11, i22, i12, a, b = It[c, 1], It[c, 2], It[c, 5], LY, LZ
    lmin, lmax = min_max(i11, i22, i12)
    O[c, a] = np.float32(i12)
    O[c, b] = np.float32(lmax - i11)
    return lmin / lmax


@hot
def ecc_of(ratio, old_rule):
    """CompuCell3D's eccentricity of λ−/λ+: 4.2.5+ √(1 − r), 1 if |r| > 1 (NaN stays NaN);
    ≤ 4.2.4 also 1 for NaN."""
    if ratio != ratio:
        return 1.0 if old_rule else ratio
    if abs(ratio) > 1.0:
        return 1.0
    return math.sqrt(1.0 - ratio)


@hot
def track(idx, x, y, z, new, old, S, P):
    """``after`` hook: CompuCell3D's tensor (``track_cc3d_tensor``), then MomentOfInertia's
    orientation of the two cells (new first), as its watcher does."""
    track_cc3d_tensor(idx, x, y, z, new, old, S, P)
    g = P[P_G]
    plane = g[G_PLANE]
    if plane == NONE:
        return
    It, O = P[P_IT], P[P_OR]
    old_rule = g[G_OLD_RULE] != 0
    r_new = np.nan
    if new != 0:
        r_new = orient_cell(new, It, O, plane)
        O[new, ECC] = np.float32(ecc_of(r_new, old_rule))
    if old != 0:
        r = orient_cell(old, It, O, plane)
        if old_rule:
            r = r_new                                 # ≤ 4.2.4: the gaining cell's ratio ...
            if new == 0:
                r = np.nan                            # ... an unset local when that is Medium: e = 1
        O[old, ECC] = np.float32(ecc_of(r, old_rule))


@hot
def axis_or_default(ox, oy, ixx, iyy):
    """An orientation vector, or CompuCell3D's replacement for o = 0: (0, √Ixx) if Ixx > Iyy,
    else (√Iyy, 0)."""
    if ox == 0.0 and oy == 0.0:
        if ixx > iyy:
            return 0.0, math.sqrt(ixx)
        return math.sqrt(iyy), 0.0
    return ox, oy


@hot
def lever(ox, oy, rx, ry):
    """ρ = (o × r)_z / |o|."""
    return (ox * ry - oy * rx) / math.sqrt(ox * ox + oy * oy)


@hot
def stored_lever(c, qx, qy, alpha, ci, cf, It, O):
    """δ_c(q) from the stored eccentricity and orientation."""
    v = np.float64(ci[c, VOLUME])
    ox, oy = axis_or_default(np.float64(O[c, LX]), np.float64(O[c, LY]), It[c, 0], It[c, 1])
    d = alpha * np.float64(O[c, ECC])
    return d * lever(ox, oy, qx - cf[c, XCM] / v, qy - cf[c, YCM] / v)


@hot
def moved_axis(ixx, iyy, ixy, lmin, lmax):
    """(e, o) after a move: e = √(1 − λ−/λ+), o = (Ixy, λ+ − Ixx) or the Ixy = 0 replacement."""
    e = math.sqrt(1.0 - lmin / lmax)
    if ixy != 0.0:
        return e, ixy, lmax - ixx
    if ixx > iyy:
        return e, 0.0, math.sqrt(ixx)
    return e, math.sqrt(iyy), 0.0


@hot
def energy_at(idx, x, y, z, new, old, field, dims, per, ci, cf, alpha, off, flat, margin, It, O):
    px = np.float64(x)
    py = np.float64(y)
    inner = interior(x, y, z, margin, dims)
    nx = dims[0]
    ny = dims[1]
    an = alpha[ci[new, TYPE]] if new != 0 else 0.0
    ao = alpha[ci[old, TYPE]] if old != 0 else 0.0
    vnew = ci[new, VOLUME]
    vold = ci[old, VOLUME]
    d_old = 0.0
    if ao != 0.0:
        d_old = stored_lever(old, px, py, ao, ci, cf, It, O)
    d_new = 0.0
    radical = 0.0
    if an != 0.0:                                  # new's lever after gaining p
        V = np.float64(vnew)
        xc = cf[new, XCM] / V
        yc = cf[new, YCM] / V
        mx = (cf[new, XCM] + px) / (V + 1.0)
        my = (cf[new, YCM] + py) / (V + 1.0)
        ixx = It[new, 0] + V * yc * yc - (V + 1.0) * (my * my) + py * py
        iyy = It[new, 1] + V * xc * xc - (V + 1.0) * (mx * mx) + px * px
        ixy = It[new, 3] - V * xc * yc + (V + 1.0) * mx * my - px * py
        radical = 0.5 * math.sqrt((ixx - iyy) * (ixx - iyy) + 4.0 * ixy * ixy)
        e, ox, oy = moved_axis(ixx, iyy, ixy, 0.5 * (ixx + iyy) - radical, 0.5 * (ixx + iyy) + radical)
        d_new = an * e * lever(ox, oy, px - mx, py - my)
    energy = 0.0
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        n = field[q]
        if n == 0:
            continue
        a = alpha[ci[n, TYPE]]
        if a == 0.0:
            continue
        qx = np.float64(q % nx)
        qy = np.float64((q // nx) % ny)
        vn = ci[n, VOLUME]
        if n != old and ao != 0.0 and vn != 1 and vold != 1:
            energy -= -d_old * stored_lever(n, qx, qy, a, ci, cf, It, O)
        if n != new and an != 0.0:
            if n == old:
                if vnew != 1 and vold > 2:
                    V = np.float64(vold)
                    xc = cf[old, XCM] / V
                    yc = cf[old, YCM] / V
                    mx = (cf[old, XCM] - px) / (V - 1.0)
                    my = (cf[old, YCM] - py) / (V - 1.0)
                    ixx = It[old, 0] + V * (yc * yc) - (V - 1.0) * (my * my) - py * py
                    iyy = It[old, 1] + V * (xc * xc) - (V - 1.0) * (mx * mx) - px * px
                    ixy = It[old, 3] - V * (xc * yc) + (V - 1.0) * mx * my + px * py
                    # CompuCell3D: λ± with new's radical, centre (x̄', x̄')
                    e, ox, oy = moved_axis(ixx, iyy, ixy, 0.5 * (ixx + iyy) - radical, 0.5 * (ixx + iyy) + radical)
                    d = a * e * lever(ox, oy, qx - mx, qy - mx)
                    energy += -d * d_new
            elif vn != 1 and vnew != 1:
                energy += -stored_lever(n, qx, qy, a, ci, cf, It, O) * d_new
    if energy != energy:
        return 0.0
    return energy


@hot
def delta(idx, x, y, z, new, old, S, P):
    return energy_at(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], S[CF], P[P_ALPHA], P[P_OFF],
                     P[P_FLAT], P[P_MARGIN], P[P_IT], P[P_OR])


def plane_of(dims) -> int:
    """MomentOfInertia's choice: x = 1 → yz, else y = 1 → xz, else z = 1 → xy, else none (3D)."""
    nx, ny, nz = dims
    return YZ if nx == 1 else XZ if ny == 1 else XY if nz == 1 else NONE


class ConvergentExtensionTerm(Term):
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, n_types: int, old_rule: bool):
        self.params = params
        self.n_types = n_types
        self.old_rule = old_rule

    def kernel(self, sim) -> TermKernel:
        off = neighbor_offsets(self.params.neighbor_order, sim.lattice.dims).astype(np.int64)
        alpha = np.zeros(self.n_types, dtype=np.float64)
        for t, a in self.params.alpha.items():
            alpha[t] = a
        cap = sim.cells.capacity
        self.It = np.zeros((cap, 6), dtype=np.float64)
        self.O = np.zeros((cap, 4), dtype=np.float32)
        g = np.array([plane_of(sim.lattice.dims), 1 if self.old_rule else 0], dtype=np.int64)
        self.P = (alpha, off, self.It) + flat_table(off, sim.lattice.dims) + (self.O, g)
        return TermKernel(COLUMN, __name__, "delta", self.P, after="track", trackers=frozenset({"com"}),
                          total=None, owner=self)

    def resize(self, sim):
        """The cell table grew: grow the tensor and orientation tables with it."""
        cap = sim.cells.capacity
        if self.It.shape[0] < cap:
            It = np.zeros((cap, 6), dtype=np.float64)
            It[: self.It.shape[0]] = self.It
            O = np.zeros((cap, 4), dtype=np.float32)
            O[: self.O.shape[0]] = self.O
            self.It, self.O = It, O
            P = list(self.P)
            P[P_IT], P[P_OR] = It, O
            self.P = tuple(P)
        return self.P


PARAMS_TYPE = ((F8, 1), (I8, 2), (F8, 2), (I8, 1), (I8, 1), (F4, 2), (I8, 1))
GENERIC_SLOTS = (Slot(__name__, "delta", PARAMS_TYPE, after="track"),)


def make_term(p, sim) -> ConvergentExtensionTerm:
    return ConvergentExtensionTerm(p.params, sim.n_types, sim.semantics.inertia_ecc_from_new_cell)
