"""Vectorised bodies of the protocell steppables, over cpm's cell and link arrays.

The project's steppables (models/protocell/Simulation/protocellSteppables.py) are written
against CompuCell3D's API, one cell at a time.  When the engine is cpm they hand their
work to these classes, which do the same arithmetic for all cells at once with numpy on
the engine's arrays (``sim.cells.ci/cf/cp`` and the FocalPointPlasticity term's link
table), in the same precision: targetVolume, targetSurface, lambdas and link parameters
are stored as float32, lengths as double, exactly as the per-cell path stores them
through ``CellG`` and the plugins.  The two paths give bit-identical runs
(tests/protocell/test_protocell_physics.py::test_fast_path_is_bit_identical).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm.cells import (ALIVE, LAMBDA_SURFACE, LAMBDA_VOLUME, LEN_LAMBDA, LEN_MINOR, LEN_TARGET, TARGET_SURFACE,
                       TARGET_VOLUME, TYPE, VOLUME, XCM, YCM)


def engine():
    """The running cpm Simulation (None outside a cpm run)."""
    try:
        from steppables import compucellsetup
        s = compucellsetup.persistent_globals.session
    except Exception:                                   # pragma: no cover
        return None
    return None if s is None else s.sim


def fpp_term(sim):
    from cpm.energy.focal_point_plasticity import FocalPointPlasticityTerm
    for t in sim.terms:
        if isinstance(t, FocalPointPlasticityTerm):
            return t
    return None


class Actuation:
    """ActuationSteppable.step for every active cell at once."""

    def __init__(self, sim, steppable, cells):
        self.sim = sim
        code = {"Active1": 1, "Active2": 2}
        ids, act = [], []
        for cell in cells:
            a = code.get(cell.dict.get("Phenotype"), 0)
            if a:
                ids.append(cell.id)
                act.append(a)
        self.ids = np.array(ids, dtype=np.int64)
        self.act = np.array(act, dtype=np.int64)
        self.period = steppable.my_period
        self.num_act = steppable.my_num_act
        self.step_vol = steppable.my_rate_per_vol * steppable.neutral_volume
        self.vmin = float(steppable.neutral_volume)
        self.vmax = float(steppable.my_max_vol)
        self.lam_v = np.float32(steppable.params["lambda_volume_actuated"])
        self.lam_s = np.float32(steppable.params["lambda_surface_actuated"])

    def step(self, mcs):
        if not len(self.ids):
            return
        cells = self.sim.cells
        ci, cf, cp = cells.ci, cells.cf, cells.cp
        ids = self.ids
        alive = ci[ids, ALIVE] != 0
        if not alive.all():
            ids = ids[alive]
            act = self.act[alive]
        else:
            act = self.act
        stage = int(np.mod(np.floor(mcs / self.period), self.num_act + 2))
        coeff = np.where((act <= stage) & (stage <= act + self.num_act - 1), 1.0, -1.0)
        tv = cp[ids, TARGET_VOLUME].astype(np.float64) + coeff * self.step_vol
        tv = np.minimum(np.maximum(tv, self.vmin), self.vmax)
        cp[ids, TARGET_VOLUME] = tv                         # stored as float32, as cell.targetVolume
        # d = 2 √(V_T / π) with Python's float power, as the per-cell path (numpy's ** 0.5 is a
        # sqrt, which may differ from C pow in the last bit); V_T takes only a few values
        u, inv = np.unique(tv, return_inverse=True)
        d = np.array([2 * (v / math.pi) ** 0.5 for v in u.tolist()])[inv]
        cf[ids, LEN_TARGET] = d                             # setLengthConstraintData(cell, λ, d, d)
        cf[ids, LEN_MINOR] = d
        cp[ids, TARGET_SURFACE] = 4 * d
        cp[ids, LAMBDA_VOLUME] = self.lam_v
        cp[ids, LAMBDA_SURFACE] = self.lam_s


class LinkUpdater:
    """LinkUpdaterSteppable.step for every FPP link at once."""

    def __init__(self, sim, protocell_type, params):
        from cpm.energy import focal_point_plasticity as F
        self.F = F
        self.sim = sim
        self.term = fpp_term(sim)
        self.ptype = int(protocell_type)
        self.gap = float(params["link_gap"])
        self.max_d = np.float32(params["link_max_distance"])

    def step(self, mcs):
        t = self.term
        if t is None:
            return
        F = self.F
        li, lf = t.li, t.lf
        live = np.flatnonzero((li[:, F.L_ALIVE] != 0) & (li[:, F.L_KIND] == F.K_REG))
        if not len(live):
            return
        cells = self.sim.cells
        ci, cf = cells.ci, cells.cf
        a = li[live, F.L_A]
        b = li[live, F.L_B]
        ok = (ci[a, TYPE] == self.ptype) & (ci[b, TYPE] == self.ptype)
        if not ok.all():
            live, a, b = live[ok], a[ok], b[ok]
        lf[live, F.F_L0] = (cf[a, LEN_TARGET] + cf[b, LEN_TARGET]) / 2 + self.gap
        lf[live, F.F_MAXD] = self.max_d
        # λ is written back unchanged by the CompuCell3D path (lambdaDistance → float32): nothing to do


class Recorder:
    """Per-zone mean centre of mass of the Protocells."""

    def __init__(self, sim, protocell_type, zone, grid, n_zones):
        self.sim = sim
        self.ptype = int(protocell_type)
        self.zone = int(zone)
        self.grid = int(grid)
        self.n_zones = int(n_zones)
        self.zone_ids = None            # zone of each id in self.ids (fixed at the initial record)
        self.ids = None

    def _cells(self):
        cells = self.sim.cells
        ci = cells.ci
        n = cells.next_id
        ids = np.flatnonzero((ci[:n, ALIVE] != 0) & (ci[:n, TYPE] == self.ptype))
        return ids

    def _com(self, ids):
        cells = self.sim.cells
        V = cells.ci[ids, VOLUME].astype(np.float64)
        return cells.cf[ids, XCM] / V, cells.cf[ids, YCM] / V

    def _zone_index(self, x, y):
        zx = np.minimum((x // self.zone).astype(np.int64), self.grid - 1)
        zy = np.minimum((y // self.zone).astype(np.int64), self.grid - 1)
        return zx * self.grid + zy

    def assign_zones(self) -> dict:
        ids = self._cells()
        x, y = self._com(ids)
        z = self._zone_index(x, y)
        self.ids, self.zone_ids = ids, z
        return dict(zip(ids.tolist(), z.tolist()))

    def positions(self, zone_of=None):
        ids = self._cells()
        x, y = self._com(ids)
        if self.zone_ids is not None:
            lut = np.full(int(max(ids.max(initial=0), self.ids.max(initial=0))) + 1, -1, dtype=np.int64)
            lut[self.ids] = self.zone_ids
            z = lut[ids]
            new = z < 0
            if new.any():
                z[new] = self._zone_index(x[new], y[new])
        else:
            z = self._zone_index(x, y)
        counts = np.bincount(z, minlength=self.n_zones).astype(np.float64)
        sx = np.bincount(z, weights=x, minlength=self.n_zones)
        sy = np.bincount(z, weights=y, minlength=self.n_zones)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.stack([sx / counts, sy / counts], axis=1)


@njit(cache=True)
def _components(field, nx, ny, ids_mask, n_cap):
    """Number of 4-connected components of each cell id (ids_mask[id] == 1) on a 2D field."""
    lab = np.zeros(nx * ny, dtype=np.int8)
    comps = np.zeros(n_cap, dtype=np.int64)
    stack = np.empty(nx * ny, dtype=np.int64)
    for s in range(nx * ny):
        c = field[s]
        if c <= 0 or c >= n_cap or ids_mask[c] == 0 or lab[s] != 0:
            continue
        comps[c] += 1
        top = 0
        stack[top] = s
        top += 1
        lab[s] = 1
        while top > 0:
            top -= 1
            p = stack[top]
            x = p % nx
            y = p // nx
            for k in range(4):
                qx = x + (1 if k == 0 else (-1 if k == 1 else 0))
                qy = y + (1 if k == 2 else (-1 if k == 3 else 0))
                if qx < 0 or qx >= nx or qy < 0 or qy >= ny:
                    continue
                q = qx + nx * qy
                if lab[q] == 0 and field[q] == c:
                    lab[q] = 1
                    stack[top] = q
                    top += 1
    return comps


def count_disconnected(sim, protocell_type) -> int:
    """Protocells whose pixels form more than one 4-connected piece right now."""
    cells = sim.cells
    n = cells.next_id
    mask = ((cells.ci[:n, ALIVE] != 0) & (cells.ci[:n, TYPE] == int(protocell_type))).astype(np.uint8)
    nx, ny, _ = sim.lattice.dims
    comps = _components(sim.lattice.field, nx, ny, mask, n)
    return int((comps > 1).sum())
