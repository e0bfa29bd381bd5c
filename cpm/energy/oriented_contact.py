"""OrientedContact: Contact with CompuCell3D's cell-orientation terms (``plugins/OrientedContact``),
written on the pair template (cpm/kernels/pair.py).

ΔE of copying cell ``new`` onto site p (now ``old``), over the plugin's neighbours q of p
(cell n = σq; every pair counts, clusters are not excluded):

    −[n ≠ old] f(old, n) + [n ≠ new] f(new, n)
    f(a, n) = J(τa, τn) · M(a)    if n is Medium
    f(a, n) = J(τa, τn) + O(a, n) otherwise      (O = 0 if a is Medium)

CompuCell3D's orientation factors, evaluated for the pixel p whichever side a is on (the old
cell too is treated as gaining p: that is CompuCell3D's formula):

- tensors: a "after" = a with p added (V + 1, sums + p); n "after" = n with p removed as
  CompuCell3D writes it (V − 1, Σx − px, but Σx² + px² and Σxy + px·py);
  "before" = the tracked tensor.  Only Ixx, Iyy, Ixy enter (the xy-plane).
- for a tensor: λ± = ½(Ixx + Iyy ± R), R = √((Ixx − Iyy)² + 4Ixy²); eccentricity
  e = √|1 − λ−/(λ+ + ε)|; axis v = (Ixy, ½(Ixx − Iyy − R)); ε = DBL_EPSILON.
- r_c = p − COM_c (COM before the copy, xy components); sin of the angle between r_a and a's
  axis: s = √|1 − c²|, c = r·v / (|r||v| + ε).
- O(a, n) = e_a e_n s_a² |r_a||r_n| (after) − the same (before), both with a's angle
  (CompuCell3D uses s_a on both sides); NaN (e.g. n of volume 1) gives 0.
- M(a) = α (e_a cos asin s_a − e_a' cos asin s_a') with ' = before; "after" without the
  |·| in e and without ε in c (NaN propagates, as in CompuCell3D).

Arithmetic: CompuCell3D's, operation for operation.  The term keeps CompuCell3D's own
incremental double tensor (the ``after`` hook ``track_cc3d_tensor``, LengthConstraint's replay
of the MomentOfInertia watcher, on this term's table ``P[2]``) and rebuilds the coordinate sums
from it and the CenterOfMass numerators as CompuCell3D does.  Exact sums are not enough: when
a tensor is axis-aligned (Ixy = 0, Ixx > Iyy: a cell of straight rows, frequent) the exact
axis is (0, 0) and s = 1, while CompuCell3D's rounding noise in Ixy (~1e-12) gives the x axis;
oriented-cellsort's trace differs by up to 8 in such rows with exact sums, and agrees to its 6
decimals (1546 rows) with CompuCell3D's arithmetic.  No total energy exists (ΔE is not a
difference of a state function): tests/energy/test_oriented_contact.py compares ΔE with a
recomputation from the cells' pixels where the axes are well conditioned.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import VOLUME, XCM, YCM, ZCM
from cpm.energy.contact import type_table
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import hot, term
from cpm.kernels.pair import ALL_PAIRS, pair_delta
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, offsets as neighbor_offsets
from cpm.energy.length_constraint import track_cc3d_tensor   # the after hook: CompuCell3D's tensor in P[2]

NAME = "OrientedContact"
EPS = np.finfo(np.float64).eps              # DBL_EPSILON
P_J, P_OFF, P_IT, P_FLAT, P_MARGIN, P_ALPHA = range(6)   # P_IT = 2: track_cc3d_tensor's slot


@hot
def moved(ci, cf, It, c, px, py, pz, s):
    """(Ixx, Iyy, Ixy) of cell c after gaining (s = 1) or "losing" (s = -1) pixel p, CompuCell3D's
    way: the coordinate sums are rebuilt from its incremental tensor ``It`` and the COM
    numerators; p goes into (s = -1: out of) the first sums and V, and into the second sums
    either way.  Written in CompuCell3D's operation order (its rounding decides near-isotropic
    axes, see the module doc)."""
    Vi = ci[c, VOLUME]
    V = np.float64(Vi)
    Vf = np.float64(np.float32(Vi))                 # CompuCell3D divides by (float) volume
    sx = cf[c, XCM]
    sy = cf[c, YCM]
    sz = cf[c, ZCM]
    xc = sx / Vf
    yc = sy / Vf
    zc = sz / Vf
    ixx = It[c, 0]
    iyy = It[c, 1]
    izz = It[c, 2]
    eq1 = iyy + V * zc * zc + V * xc * xc           # Σx² + Σz²
    eq2 = ixx + V * zc * zc + V * yc * yc           # Σy² + Σz²
    eq3 = izz + V * yc * yc + V * xc * xc           # Σx² + Σy²
    sxx = (eq1 + eq3 - eq2) / 2.0
    szz = (eq1 + eq2 - eq3) / 2.0
    syy = (eq2 + eq3 - eq1) / 2.0
    sxy = (It[c, 3] - xc * sy - xc * sy + V * xc * yc) / -1.0
    Vn = Vf + s
    mx = (sx + s * px) / Vn
    my = (sy + s * py) / Vn
    mz = (sz + s * pz) / Vn
    sx = sx + s * px
    sy = sy + s * py
    sz = sz + s * pz
    sxx = sxx + px * px
    syy = syy + py * py
    szz = szz + pz * pz
    sxy = sxy + px * py
    nxx = szz + syy - (mz * sz + my * sy)
    nyy = szz + sxx - (mz * sz + mx * sx)
    nxy = -sxy + my * sx + mx * sy - np.float64(Vi + s) * mx * my
    return nxx, nyy, nxy


@hot
def axes(ixx, iyy, ixy):
    """(λ+, λ−, v_y) of the xy tensor; the axis is (Ixy, v_y)."""
    root = math.sqrt((ixx - iyy) * (ixx - iyy) + 4.0 * ixy * ixy)
    return 0.5 * ((ixx + iyy) + root), 0.5 * ((ixx + iyy) - root), 0.5 * ((ixx - iyy) - root)


@hot
def sine(rx, ry, vx, vy, eps):
    """√|1 − c²|, c = r·v / (|r||v| + eps): the sine of the angle between r and v."""
    c = (rx * vx + ry * vy) / (math.sqrt((rx * rx + ry * ry) * (vx * vx + vy * vy)) + eps)
    return math.sqrt(abs(1.0 - c * c))


@hot
def ecc(l1, l2, eps):
    return math.sqrt(abs(1.0 - l2 / (l1 + eps)))


@hot
def to_pixel(ci, cf, c, px, py):
    """r = p − COM of cell c before the copy (xy; CompuCell3D divides by (float) volume)."""
    v = np.float64(np.float32(ci[c, VOLUME]))
    return px - cf[c, XCM] / v, py - cf[c, YCM] / v


@hot
def gaining(ci, cf, It, a, px, py, pz, rx, ry):
    """Cell a gaining p: (e, s) before the copy, and (λ+, λ−, Ixy, v_y) after it."""
    l1, l2, vy0 = axes(It[a, 0], It[a, 1], It[a, 3])
    e0 = ecc(l1, l2, EPS)
    s0 = sine(rx, ry, It[a, 3], vy0, EPS)
    ixx, iyy, ixy = moved(ci, cf, It, a, px, py, pz, 1)
    l1, l2, vy1 = axes(ixx, iyy, ixy)
    return e0, s0, l1, l2, ixy, vy1


@hot
def orientation(a, n, px, py, pz, ci, cf, It):
    """O(a, n): a gains p, n "loses" it (module doc)."""
    if a == 0:
        return 0.0
    rax, ray = to_pixel(ci, cf, a, px, py)
    rnx, rny = to_pixel(ci, cf, n, px, py)
    ea0, sa0, l1, l2, ixy, vy1 = gaining(ci, cf, It, a, px, py, pz, rax, ray)
    ea1 = ecc(l1, l2, EPS)
    sa1 = sine(rax, ray, ixy, vy1, EPS)
    l1, l2, _ = axes(It[n, 0], It[n, 1], It[n, 3])
    en0 = ecc(l1, l2, EPS)
    ixx, iyy, ixy = moved(ci, cf, It, n, px, py, pz, -1)      # V = 1: NaN, so O = 0 below
    l1, l2, _ = axes(ixx, iyy, ixy)
    en1 = ecc(l1, l2, EPS)
    rr = math.sqrt((rax * rax + ray * ray) * (rnx * rnx + rny * rny))
    d = ea1 * en1 * sa1 * sa1 * rr - ea0 * en0 * sa0 * sa0 * rr
    if d != d:
        return 0.0
    return d


@hot
def medium_orientation(a, px, py, pz, ci, cf, It, alpha):
    """M(a), the factor of J(τa, Medium): a gains p (module doc)."""
    if a == 0:
        return 1.0
    rx, ry = to_pixel(ci, cf, a, px, py)
    e0, s0, l1, l2, ixy, vy1 = gaining(ci, cf, It, a, px, py, pz, rx, ry)
    e1 = math.sqrt(1.0 - l2 / (l1 + EPS))
    s1 = sine(rx, ry, ixy, vy1, 0.0)
    return e1 * alpha * math.cos(math.asin(s1)) - e0 * alpha * math.cos(math.asin(s0))


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """f(a, b) of the module doc; pp = (J, α, cf, It, px, py, pz)."""
    J, alpha, cf, It, px, py, pz = pp
    if b == 0:
        return J[ta, tb] * medium_orientation(a, px, py, pz, ci, cf, It, alpha[0])
    return J[ta, tb] + orientation(a, b, px, py, pz, ci, cf, It)


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[P_OFF], P[P_FLAT],
                      P[P_MARGIN], ALL_PAIRS, pair, (P[P_J], P[P_ALPHA], S[CF], P[P_IT], np.float64(x),
                                                     np.float64(y), np.float64(z)))


class OrientedContactTerm(Term):
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, n_types: int):
        self.params = params
        self.n_types = n_types

    def kernel(self, sim) -> TermKernel:
        off = neighbor_offsets(self.params.neighbor_order, sim.lattice.dims).astype(np.int64)
        self.It = np.zeros((sim.cells.capacity, 6), dtype=np.float64)
        self.P = (type_table(self.params.energies, self.n_types), off, self.It) \
            + flat_table(off, sim.lattice.dims) + (np.array([self.params.alpha], dtype=np.float64),)
        return TermKernel(NAME, __name__, "delta", self.P, after="track_cc3d_tensor", trackers=frozenset({"com"}),
                          total=None, owner=self)

    def resize(self, sim):
        """The cell table grew: grow the tensor table with it."""
        if self.It.shape[0] < sim.cells.capacity:
            It = np.zeros((sim.cells.capacity, 6), dtype=np.float64)
            It[: self.It.shape[0]] = self.It
            self.It = It
            self.P = self.P[:P_IT] + (It,) + self.P[P_IT + 1:]
        return self.P


PARAMS_TYPE = ((F8, 2), (I8, 2), (F8, 2), (I8, 1), (I8, 1), (F8, 1))
GENERIC_SLOTS = (Slot(__name__, "delta", PARAMS_TYPE, after="track_cc3d_tensor"),)


def make_term(p, sim) -> OrientedContactTerm:
    return OrientedContactTerm(p.params, sim.n_types)
