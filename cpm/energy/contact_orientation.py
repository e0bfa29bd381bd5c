"""ContactOrientation: a contact energy that depends on the angle between each cell's orientation
vector and the direction from its centre of mass to the contact pixel (CompuCell3D's
ContactOrientation plugin).

Per cell (``vec[c]`` float64, CompuCell3D's ContactOrientationData): the orientation vector
o_c (default 0) and α_c (default 0).  f(α, θ) = α·|cos θ| (or the ``<AngularTerm>`` expression
in Alpha and Theta), θ_c(r) = the angle between r and o_c (ROOT's Vector3::Angle: 0 when either
vector is 0, the cosine clamped to [−1, 1]).  For a copy of ``new`` onto pixel p of ``old``,
over the plugin's neighbours q of p (cell n = σq, valid positions only), both cells non-Medium:

    n ≠ old, clusters differ:  ΔE −= f(α_old, θ_old(p − C_old)) [0 if V_old = 1] + f(α_n, θ_n(p − C_n))
    n ≠ new, clusters differ:  ΔE += f(α_new, θ_new(p − C'_new)) + f(α_n, θ_n(p − C''_n))

with C the pre-copy COM (xCM / V), C'_new the new cell's COM after gaining p and C''_n the old
cell's COM after losing p when n is the old cell (else C_n).  The "after" COMs are CompuCell3D's
``precalculateCentroid`` numerators divided by the float V ± 1 (ExternalPotential's helpers),
the old cell of volume 1 keeping its COM.  p − C is the raw difference (no minimum image, as
CompuCell3D).  The plugin's ``<Energy>`` rows are never read by CompuCell3D (its update returns
before them): the parser says so.  Reads the CenterOfMass tracker; a model without
CenterOfMass is refused (CompuCell3D would compute with xCOM = 0).

No ``total``: each pair is priced at the copied pixel with the two cells' current COMs, which
is not the difference of a configuration energy; tests recompute the formula.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import CLUSTER, VOLUME, XCM
from cpm.energy.external_potential import _precalc
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.model.expr import compile_law
from cpm.neighbors import neighbor_index
from cpm.neighbors import offsets as neighbor_offsets

NAME = "ContactOrientation"
OX, OY, OZ, ALPHA = 0, 1, 2, 3               # columns of the per-cell data
ANGULAR_VARIABLES = ("Alpha", "Theta")


@hot
def angle(ax, ay, az, bx, by, bz):
    """ROOT's Vector3::Angle(a, b)."""
    ptot2 = (ax * ax + ay * ay + az * az) * (bx * bx + by * by + bz * bz)
    if ptot2 <= 0:
        return 0.0
    arg = (ax * bx + ay * by + az * bz) / math.sqrt(ptot2)
    if arg > 1.0:
        arg = 1.0
    if arg < -1.0:
        arg = -1.0
    return math.acos(arg)


@hot
def _f(c, rx, ry, rz, data, law):
    """f(α_c, θ_c(r)): α|cos θ| or the AngularTerm expression (law[3][0] != 0)."""
    a = data[c, ALPHA]
    th = angle(rx, ry, rz, data[c, OX], data[c, OY], data[c, OZ])
    if law[3][0] != 0:
        return evaluate(law[0], law[1], law[2], law[2], a, th, 0.0)
    return a * abs(math.cos(th))


@hot
def _com(c, ci, cf):
    V = np.float64(ci[c, VOLUME])
    return cf[c, XCM] / V, cf[c, XCM + 1] / V, cf[c, XCM + 2] / V


@hot
def _com_after(c, inc, x, y, z, ci, cf, dims):
    """CompuCell3D's COM of c after gaining (inc = 1) or losing (inc = −1) (x, y, z)."""
    V = np.float64(ci[c, VOLUME])
    if inc < 0 and ci[c, VOLUME] <= 1:
        return _com(c, ci, cf)
    W = np.float64(np.float32(V + inc))
    return (_precalc(np.float64(x), cf[c, XCM], V, inc, dims[0]) / W,
            _precalc(np.float64(y), cf[c, XCM + 1], V, inc, dims[1]) / W,
            _precalc(np.float64(z), cf[c, XCM + 2], V, inc, dims[2]) / W)


@hot
def delta(idx, x, y, z, new, old, S, P):
    field, dims, per, ci, cf = S[FIELD], S[DIMS], S[PERIODIC], S[CI], S[CF]
    data, off, law = P[0], P[1], P[2]
    px = np.float64(x)
    py = np.float64(y)
    pz = np.float64(z)
    obx = oby = obz = 0.0
    oax = oay = oaz = 0.0
    nax = nay = naz = 0.0
    if old != 0:
        obx, oby, obz = _com(old, ci, cf)
        oax, oay, oaz = _com_after(old, -1, x, y, z, ci, cf, dims)
    if new != 0:
        nax, nay, naz = _com_after(new, 1, x, y, z, ci, cf, dims)
    e = 0.0
    for k in range(off.shape[0]):
        q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], dims[0], dims[1], dims[2],
                           per[0], per[1], per[2])
        if q < 0:
            continue
        n = field[q]
        if n == 0:
            continue
        if n != old and old != 0:
            cx, cy, cz = _com(n, ci, cf)
            t_old = 0.0
            if ci[old, VOLUME] > 1:
                t_old = _f(old, px - obx, py - oby, pz - obz, data, law)
            t_n = _f(n, px - cx, py - cy, pz - cz, data, law)
            if ci[n, CLUSTER] != ci[old, CLUSTER]:
                e -= t_old + t_n
        if n != new and new != 0:
            if n == old:
                cx, cy, cz = oax, oay, oaz
            else:
                cx, cy, cz = _com(n, ci, cf)
            t_new = _f(new, px - nax, py - nay, pz - naz, data, law)
            t_n = _f(n, px - cx, py - cy, pz - cz, data, law)
            if ci[n, CLUSTER] != ci[new, CLUSTER]:
                e += t_new + t_n
    return e


def compile_angular(expression, variables) -> tuple:
    """(code, consts, stack, on) of an AngularTerm expression over Alpha and Theta (on = [1]),
    or a placeholder program with on = [0] for the default α|cos θ|."""
    if expression is None:
        return (np.zeros((1, 2), dtype=np.int64), np.zeros(1, dtype=np.float64), np.zeros(1, dtype=np.float64),
                np.zeros(1, dtype=np.int64))
    prog, consts, depth = compile_law(expression, variables, builtins=ANGULAR_VARIABLES,
                                      where="ContactOrientation AngularTerm", example="Alpha*abs(cos(Theta))")
    return (np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(list(consts) + [0.0], dtype=np.float64),
            np.zeros(depth + 1, dtype=np.float64), np.ones(1, dtype=np.int64))


class ContactOrientationTerm(Term):
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, sim):
        if not sim.model.has("CenterOfMass"):
            raise NotImplementedError(
                'ContactOrientation without the CenterOfMass plugin is not implemented yet (CompuCell3D would '
                'compute with xCOM = 0): add <Plugin Name="CenterOfMass"/> to the model')
        self.params = params
        self.data = np.zeros((max(int(sim.cells.capacity), 2), 4), dtype=np.float64)
        lat = sim.lattice
        self.offsets = neighbor_offsets(params.neighbor_order, lat.dims, lat.periodic_arr).astype(np.int64)
        self.law = compile_angular(params.angular_expression, params.angular_variables)

    def _pack(self):
        self.P = (self.data, self.offsets, self.law)
        return self.P

    def kernel(self, sim) -> TermKernel:
        return TermKernel(NAME, __name__, "delta", self._pack(), trackers=frozenset({"com"}), total=None,
                          owner=self)

    def resize(self, sim):
        """The cell table grew: grow the per-cell data with it (new rows: zeros)."""
        cap = int(sim.cells.capacity)
        if self.data.shape[0] < cap:
            d = np.zeros((cap, 4), dtype=np.float64)
            d[: self.data.shape[0]] = self.data
            self.data = d
        return self._pack()

    def angular(self, alpha: float, theta: float) -> float:
        """f(α, θ) as the kernel evaluates it (tests)."""
        return float(_f_py(alpha, theta, self.law))


def _f_py(alpha, theta, law):
    if law[3][0] != 0:
        return evaluate(law[0], law[1], law[2], law[2], float(alpha), float(theta), 0.0)
    return alpha * abs(math.cos(theta))


# no generic-kernel slot: a model with this term runs on its specialised kernel
GENERIC_SLOTS = ()


def make_term(p, sim) -> ContactOrientationTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactOrientationTerm(p.params, sim)
