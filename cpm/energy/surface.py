"""Surface: E = Σ_cells λ_S (s·S − |S_T|)²  (CompuCell3D's Surface plugin, §4.2).

S(c) is the SurfaceTracker count of (own pixel, foreign valid neighbour) pairs at the
tracker's neighbour order (default 1); s is ScaleSurface.  Modes as Volume.  For the
copy tgt: old → new, (ΔS_new, ΔS_old) = ``cpm.trackers.surface.surface_change`` (the rule the
write path applies, written once), and
ΔE = λ[(s(S+ΔS) − |T|)² − (sS − |T|)²] per side, in double precision.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.kernels.jit import hot, term

from cpm.cells import LAMBDA_SURFACE, SURFACE, TARGET_SURFACE, TYPE
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8
from cpm.kernels.state import CI, CP
from cpm.trackers.surface import surface_change
from cpm.energy.base import surfaces_from_lattice

NAME = "Surface"


@hot
def _side(lam, S0, dS, target, scale):
    d = scale * dS
    return lam * (d * d + 2.0 * d * (scale * S0 - abs(target)))


@term
def delta_global(idx, x, y, z, new, old, S, P):
    ci, g = S[CI], P[0]
    dsn, dso = surface_change(idx, x, y, z, new, old, S)
    e = 0.0
    if new != 0:
        e += _side(g[1], ci[new, SURFACE], dsn, g[0], g[2])
    if old != 0:
        e += _side(g[1], ci[old, SURFACE], dso, g[0], g[2])
    return e


@term
def delta_by_type(idx, x, y, z, new, old, S, P):
    ci, g, ts, ls = S[CI], P[0], P[1], P[2]
    dsn, dso = surface_change(idx, x, y, z, new, old, S)
    e = 0.0
    if new != 0:
        t = ci[new, TYPE]
        e += _side(ls[t], ci[new, SURFACE], dsn, ts[t], g[2])
    if old != 0:
        t = ci[old, TYPE]
        e += _side(ls[t], ci[old, SURFACE], dso, ts[t], g[2])
    return e


@term
def delta_by_cell(idx, x, y, z, new, old, S, P):
    ci, cp, g = S[CI], S[CP], P[0]
    dsn, dso = surface_change(idx, x, y, z, new, old, S)
    e = 0.0
    if new != 0:
        e += _side(np.float64(cp[new, LAMBDA_SURFACE]), ci[new, SURFACE], dsn,
                   np.float64(cp[new, TARGET_SURFACE]), g[2])
    if old != 0:
        e += _side(np.float64(cp[old, LAMBDA_SURFACE]), ci[old, SURFACE], dso,
                   np.float64(cp[old, TARGET_SURFACE]), g[2])
    return e


class SurfaceTerm(Term):
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column

    def kernel(self, sim) -> TermKernel:
        p = self.params
        g = np.array([p.target, p.lambda_, self._scale(sim)], dtype=np.float64)
        if p.mode == "global":
            P, fn = (g,), "delta_global"
        elif p.mode == "by_type":
            ts = np.zeros(self.n_types)
            ls = np.zeros(self.n_types)
            for t, (target, lam) in p.by_type.items():
                ts[t], ls[t] = abs(target), lam
            P, fn = (g, ts, ls), "delta_by_type"
        else:
            P, fn = (g,), "delta_by_cell"
        self.P = P
        return TermKernel(self.column, __name__, fn, P, trackers=frozenset({"surface"}), total=self.total, owner=self)

    @staticmethod
    def _hex_factor(sim) -> float:
        """CompuCell3D's surfaceMF: 1 on the square lattice; on the hexagonal one each neighbour
        pair counts sqrt(2 / (3 sqrt 3)) (2D) or the 3D factor (cpm/hex_lattice.py).  The tracker
        keeps the integer pair count; the term prices count * surfaceMF."""
        if not getattr(sim, "hexagonal", False):
            return 1.0
        from cpm.hex_lattice import multiplicative_factors
        return multiplicative_factors(sim.lattice.dims)["surface"]

    def _scale(self, sim) -> float:
        """ScaleSurface, times surfaceMF on the hexagonal lattice (exactly ScaleSurface on the square one)."""
        f = self._hex_factor(sim)
        return self.params.scale if f == 1.0 else self.params.scale * f

    def total(self, sim) -> float:
        lat = sim.lattice
        ncap = sim.cells.capacity
        Sarr = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets, ncap)
        ids = sim.cells.created_ids()   # dead cells count with V = S = 0 (CompuCell3D's ΔE for a vanishing cell)
        Sv = Sarr[ids].astype(np.float64) * self._scale(sim)
        types = sim.cells.ci[ids, TYPE]
        p = self.params
        if p.mode == "global":
            T, L = np.full(len(ids), abs(p.target)), np.full(len(ids), p.lambda_)
        elif p.mode == "by_type":
            T, L = self.P[1][types], self.P[2][types]
        else:
            T = np.abs(sim.cells.cp[ids, TARGET_SURFACE].astype(np.float64))
            L = sim.cells.cp[ids, LAMBDA_SURFACE].astype(np.float64)
        return float(np.sum(L * (Sv - T) ** 2))


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta_global", ((F8, 1),)),
                 Slot(__name__, "delta_by_type", ((F8, 1), (F8, 1), (F8, 1))),
                 Slot(__name__, "delta_by_cell", ((F8, 1),)))


def make_term(p, sim) -> Term:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/); with a
    SurfaceEnergyExpression, cpm/energy/surface_expression.py's."""
    if p.params.expression is not None:
        if getattr(sim, "hexagonal", False):
            raise NotImplementedError("SurfaceEnergyExpression on the hexagonal lattice is not implemented yet "
                                      "(its surface factor): use the square lattice or the quadratic Surface energy")
        from cpm.energy.surface_expression import make_term as expression_term
        return expression_term(p, sim, p.params.scale)
    return SurfaceTerm(p.params, sim.n_types, column=p.xml_name or "Surface")
