"""OrientedGrowth: a penalty for pixels farther than a target width from a cell's elongation axis
(CompuCell3D's OrientedGrowth plugin, 2D: z is ignored).

Per cell (``data[c]`` float32, CompuCell3D's OrientedGrowthData): the unit elongation axis
(ex, ey), the target width w, and whether elongation is enabled (0/1).  For a copy of ``new``
onto pixel p = (x, y) of ``old``, each enabled non-Medium cell c of the two contributes

    d_c = |(COM_c − p) · (ey, −ex)|          the distance of p from c's axis through its COM
    e_c = Penalty + (d_c − w_c)² / Falloff     if d_c > w_c, else 0

and ΔE = e_new − e_old, with CompuCell3D's arithmetic: COM_c is the cell's pre-copy xCOM/yCOM
(xCM / volume; 0 for a cell without pixels, and 0 throughout when the model loads no
CenterOfMass, which is what keeps xCOM in CompuCell3D), the difference COM − p rounded to
float, the dot product and |.| in float, (d − w)² and the division in double, and the new
cell's width truncated to an integer (``int myTargetWidth`` in CompuCell3D's new-cell branch;
the old-cell branch keeps the float).  The energy accumulates as CompuCell3D's:
``e −= Penalty; e −= q_old; e += Penalty; e += q_new``.

A new cell's data are zeros (elongation disabled).  Set them from Python through
``self.orientedGrowthPlugin`` (steppables/facades/oriented_growth.py): ``setElongationAxis``
normalises (ex, ey) in CompuCell3D's float arithmetic and disables the cell for a zero vector.

No ``total``: ΔE prices only the copied pixel against the current COM, not the change of every
pixel's distance when the COM moves, so it is not the difference of a configuration energy.
Tests compare it with a plain recomputation of the formula.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import VOLUME, XCM
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI

NAME = "OrientedGrowth"
EX, EY, WIDTH, ENABLED = 0, 1, 2, 3          # columns of the per-cell data
DEFAULT_PENALTY, DEFAULT_FALLOFF = 99999.0, 1.0


@hot
def _com(c, ci, cf, com_on):
    """CompuCell3D's (xCOM, yCOM) of cell c before the copy."""
    V = ci[c, VOLUME]
    if com_on == 0 or V <= 0:
        return 0.0, 0.0
    return cf[c, XCM] / np.float64(V), cf[c, XCM + 1] / np.float64(V)


@hot
def _offset(c, x, y, ci, cf, data, com_on, truncate_width):
    """(outside, d − w as double) for cell c and pixel (x, y)."""
    nx_ = data[c, EY]
    ny_ = data[c, EX] * np.float32(-1.0)
    cx, cy = _com(c, ci, cf, com_on)
    vx = np.float32(cx - np.float64(x))
    vy = np.float32(cy - np.float64(y))
    d = abs(vx * nx_ + vy * ny_)
    w = data[c, WIDTH]
    if truncate_width:
        w = np.float32(np.int64(w))
    if d > w:
        return True, np.float64(d - w)
    return False, 0.0


@hot
def delta(idx, x, y, z, new, old, S, P):
    ci, cf = S[CI], S[CF]
    data, consts, com_on = P[0], P[1], P[2][0]
    penalty = consts[0]
    falloff = consts[1]
    e = 0.0
    if old != 0 and data[old, ENABLED] != 0:
        out, off = _offset(old, x, y, ci, cf, data, com_on, False)
        if out:
            e -= penalty
            e -= off * off / falloff
    if new != 0 and data[new, ENABLED] != 0:
        out, off = _offset(new, x, y, ci, cf, data, com_on, True)
        if out:
            e += penalty
            e += off * off / falloff
    return e


class OrientedGrowthTerm(Term):
    name = NAME
    hooks = frozenset({"resize", "steer"})

    def __init__(self, params, sim):
        self.sim = sim
        self.data = np.zeros((max(int(sim.cells.capacity), 2), 4), dtype=np.float32)
        self.consts = np.zeros(2, dtype=np.float64)
        self.com_on = np.array([1 if sim.model.has("CenterOfMass") else 0], dtype=np.int64)
        self._set(params)

    def _set(self, params):
        self.params = params
        self.consts[0] = params.penalty
        self.consts[1] = params.falloff

    def kernel(self, sim) -> TermKernel:
        self.P = (self.data, self.consts, self.com_on)
        return TermKernel(NAME, __name__, "delta", self.P, trackers=frozenset({"com"}), total=None, owner=self)

    def resize(self, sim):
        """The cell table grew: grow the per-cell data with it (new rows: zeros)."""
        cap = int(sim.cells.capacity)
        if self.data.shape[0] < cap:
            d = np.zeros((cap, 4), dtype=np.float32)
            d[: self.data.shape[0]] = self.data
            self.data = d
            self.P = (self.data, self.consts, self.com_on)
        return self.P

    def steer(self, spec, sim):
        """CompuCell3D's update(): Penalty and Falloff re-read (same arrays)."""
        self._set(spec.params)

    # ---- per-cell data (cells are ids), CompuCell3D's float arithmetic
    def set_width(self, c: int, width: float) -> None:
        self.data[c, WIDTH] = np.float32(width)

    def set_axis(self, c: int, ex: float, ey: float) -> None:
        """Normalised (ex, ey) as CompuCell3D: float arguments, the magnitude sqrt(ex² + ey²)
        in double stored to float, each component float / float; a zero vector disables."""
        fx, fy = np.float32(ex), np.float32(ey)
        mag = np.float32(np.sqrt(np.float64(fx) ** 2 + np.float64(fy) ** 2))
        if mag == 0:
            self.data[c, ENABLED] = 0
        else:
            self.data[c, EX] = fx / mag
            self.data[c, EY] = fy / mag

    def set_enabled(self, c: int, enabled: bool) -> None:
        self.data[c, ENABLED] = 1 if enabled else 0


# no generic-kernel slot: a model with this term runs on its specialised kernel
GENERIC_SLOTS = ()


def make_term(p, sim) -> OrientedGrowthTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return OrientedGrowthTerm(p.params, sim)
