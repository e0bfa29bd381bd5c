"""CompuCell3D's FieldSecretor: ``self.get_field_secretor("F")`` in a steppable.

What ``FieldSecretor.cpp`` (CompuCell3D 4.8) does, on the float32 field ``F`` (a numpy view of
the solver's storage, so the next solver step and Chemotaxis see every change):

* ``secreteInsideCell(cell, s)``: every pixel of the cell (PixelTracker) gets ``+s``; total
  ``n·s``.  ``...ConstantConcentration``: every pixel set to ``s``; total Σ(s − c_before).
* ``...AtBoundary``: the cell's BoundaryPixelTracker pixels (its NeighborOrder) get ``+s``.
* ``...InsideCellAtBoundaryOnContactWith(cell, s, types)``: a boundary pixel with a first-order
  neighbour (Potts boundary conditions) of another cell of one of ``types`` (Medium: 0) gets
  ``+s`` once.
* ``secreteOutsideCellAtBoundary``: every first-order neighbour of a boundary pixel outside the
  cell gets ``+s`` once; ``...OnContactWith``: only those of the listed types.
* ``...AtCOM``: the pixel (round(xCM/V), round(yCM/V), round(zCM/V)), round = floor(d + ½).
* ``uptake...(cell, max, rel)``: the same pixel sets, each losing ``min(max, c·rel)`` (as
  ``c·rel > max ? max : c·rel``); the outside variants visit a pixel once.
* ``amountSeenByCell``: Σ c over the cell's pixels; ``totalFieldIntegral``: Σ c over the
  lattice (x, y, z loops); float sums in CompuCell3D's order.

The ``...TotalCount`` forms return a result with ``tot_amount`` (float, uptake negative) and
``success_flag`` (False when the tracker the method needs is disabled, as CompuCell3D).
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import TYPE
from .cells import cell_id_of


class FieldSecretorResult:
    def __init__(self, tot_amount=0.0, success_flag=True):
        self.tot_amount = float(np.float32(tot_amount))
        self.success_flag = bool(success_flag)

    def __repr__(self):
        return f"FieldSecretorResult(tot_amount={self.tot_amount}, success_flag={self.success_flag})"


def _fsum(values) -> np.float32:
    """float32 sum in order (CompuCell3D's ``float += ...`` loop)."""
    v = np.asarray(values, dtype=np.float32)
    return np.float32(0.0) if v.size == 0 else np.add.accumulate(v, dtype=np.float32)[-1]


class FieldSecretor:
    def __init__(self, sim, field_name, params):
        if field_name not in sim.fields:
            raise KeyError(f"get_field_secretor: no chemical field {field_name!r} (fields: {', '.join(sim.fields.names)})")
        self.sim = sim
        self.f = sim.fields.view(field_name)
        self.pixel_tracker = not params.disable_pixel_tracker
        self.boundary_tracker = not params.disable_boundary_pixel_tracker
        from cpm.neighbors import offsets
        self.per = tuple(b == "Periodic" for b in sim.lattice.boundary)
        self.off = offsets(1, sim.lattice.dims, self.per)

    # ---------------------------------------------------------------- pixel sets
    def _pixels(self, cell):
        from cpm.trackers.pixel import cell_pixels
        return cell_pixels(self.sim, cell_id_of(cell))

    def _boundary(self, cell):
        from cpm.trackers.pixel import boundary_pixels
        return boundary_pixels(self.sim, cell_id_of(cell))

    def _neighbors(self, p):
        nx, ny, nz = self.sim.lattice.dims
        out = []
        for dx, dy, dz in self.off:
            q = [p[0] + dx, p[1] + dy, p[2] + dz]
            ok = True
            for a, n in enumerate((nx, ny, nz)):
                if not 0 <= q[a] < n:
                    if self.per[a]:
                        q[a] %= n
                    else:
                        ok = False
            if ok:
                out.append(tuple(int(v) for v in q))
        return out

    def _owner(self, q):
        lat = self.sim.lattice
        nx, ny, _ = lat.dims
        return int(lat.field[q[0] + nx * (q[1] + ny * q[2])])

    def _type(self, cid):
        return 0 if cid == 0 else int(self.sim.cells.ci[cid, TYPE])

    def _outside(self, cell, types=None, always_visit=True):
        """Outside neighbours of the boundary pixels, once each, in CompuCell3D's visiting order
        (``types``: only those owned by these types; visited marks a pixel when ``always_visit``)."""
        cid = cell_id_of(cell)
        seen, out = set(), []
        for p in self._boundary(cell):
            for q in self._neighbors(p):
                owner = self._owner(q)
                if owner == cid or q in seen:
                    continue
                match = types is None or self._type(owner) in types
                if match:
                    out.append(q)
                if match or always_visit:
                    seen.add(q)
        return out

    def _inside_on_contact(self, cell, types):
        cid = cell_id_of(cell)
        out = []
        for p in self._boundary(cell):
            for q in self._neighbors(p):
                owner = self._owner(q)
                if owner != cid and self._type(owner) in types:
                    out.append(tuple(int(v) for v in p))
                    break
        return out

    # ---------------------------------------------------------------- operations
    def _add(self, pts, amount, need) -> FieldSecretorResult:
        if not need:
            return FieldSecretorResult(0.0, False)
        a = np.float32(amount)
        for p in pts:
            self.f[tuple(p)] = np.float32(self.f[tuple(p)] + a)
        return FieldSecretorResult(_fsum([a] * len(pts)), True)

    def _uptake(self, pts, max_uptake, rel, need) -> FieldSecretorResult:
        if not need:
            return FieldSecretorResult(0.0, False)
        mx, r = np.float32(max_uptake), np.float32(rel)
        taken = []
        for p in pts:
            c = self.f[tuple(p)]
            u = -mx if np.float32(c * r) > mx else -np.float32(c * r)
            self.f[tuple(p)] = np.float32(c + u)
            taken.append(u)
        return FieldSecretorResult(_fsum(taken), True)

    def _com(self, cell):
        v = float(cell.volume)
        return tuple(int(math.floor(c / v + 0.5)) for c in (cell.xCM, cell.yCM, cell.zCM))

    def secreteInsideCellTotalCount(self, cell, amount):
        return self._add(self._pixels(cell), amount, self.pixel_tracker)

    def secreteInsideCellConstantConcentrationTotalCount(self, cell, amount):
        if not self.pixel_tracker:
            return FieldSecretorResult(0.0, False)
        a = np.float32(amount)
        diffs = []
        for p in self._pixels(cell):
            diffs.append(np.float32(a - self.f[tuple(p)]))
            self.f[tuple(p)] = a
        return FieldSecretorResult(_fsum(diffs), True)

    def secreteInsideCellAtBoundaryTotalCount(self, cell, amount):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._add(self._boundary(cell), amount, True)

    def secreteInsideCellAtBoundaryOnContactWithTotalCount(self, cell, amount, types):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._add(self._inside_on_contact(cell, set(int(t) for t in types)), amount, True)

    def secreteOutsideCellAtBoundaryTotalCount(self, cell, amount):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._add(self._outside(cell), amount, True)

    def secreteOutsideCellAtBoundaryOnContactWithTotalCount(self, cell, amount, types):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._add(self._outside(cell, set(int(t) for t in types), always_visit=False), amount, True)

    def secreteInsideCellAtCOMTotalCount(self, cell, amount):
        return self._add([self._com(cell)], amount, True)

    def uptakeInsideCellTotalCount(self, cell, max_uptake, relative_uptake):
        return self._uptake(self._pixels(cell), max_uptake, relative_uptake, self.pixel_tracker)

    def uptakeInsideCellAtBoundaryTotalCount(self, cell, max_uptake, relative_uptake):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._uptake(self._boundary(cell), max_uptake, relative_uptake, True)

    def uptakeInsideCellAtBoundaryOnContactWithTotalCount(self, cell, max_uptake, relative_uptake, types):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._uptake(self._inside_on_contact(cell, set(int(t) for t in types)), max_uptake, relative_uptake,
                            True)

    def uptakeOutsideCellAtBoundaryTotalCount(self, cell, max_uptake, relative_uptake):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._uptake(self._outside(cell), max_uptake, relative_uptake, True)

    def uptakeOutsideCellAtBoundaryOnContactWithTotalCount(self, cell, max_uptake, relative_uptake, types):
        if not self.boundary_tracker:
            return FieldSecretorResult(0.0, False)
        return self._uptake(self._outside(cell, set(int(t) for t in types), always_visit=True), max_uptake,
                            relative_uptake, True)

    def uptakeInsideCellAtCOMTotalCount(self, cell, max_uptake, relative_uptake):
        return self._uptake([self._com(cell)], max_uptake, relative_uptake, True)

    def amountSeenByCell(self, cell):
        if not self.pixel_tracker:
            return -1.0
        return float(_fsum([self.f[tuple(p)] for p in self._pixels(cell)]))

    def totalFieldIntegral(self):
        return float(_fsum(self.f.ravel(order="C")))


def _plain(name):
    def f(self, *args):
        return getattr(self, name + "TotalCount")(*args).success_flag
    f.__name__ = name
    return f


for _n in [n[:-len("TotalCount")] for n in dir(FieldSecretor) if n.endswith("TotalCount")]:
    setattr(FieldSecretor, _n, _plain(_n))
    setattr(FieldSecretor, "_" + _n, getattr(FieldSecretor, _n))       # CompuCell3D's C++ names
del _n
FieldSecretor._amountSeenByCell = FieldSecretor.amountSeenByCell


def get_field_secretor(self, field_name):
    """SteppableBasePy.get_field_secretor: needs the Secretion plugin (as CompuCell3D)."""
    sim = self._need_session("get_field_secretor").sim
    p = sim.model.plugin("Secretion")
    if p is None:
        raise RuntimeError("Please define Secretion Plugin in the XML before requesting secretor object")
    return FieldSecretor(sim, field_name, p.params)
