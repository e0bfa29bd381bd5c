"""CompuCell3D 4.8's FieldBuilder: RandomFieldInitializer and RandomBlobInitializer (§6.6).

Facts from CompuCell3D's RandomInitializers/FieldBuilder.cpp that fix the result:

* Random stream: RandomFieldInitializer draws from a fresh generator seeded with **1**
  (``generateRandomNumberGenerator()``'s default seed; the one it makes from the run's seed in
  ``init`` is replaced in ``setParameters``); RandomBlobInitializer from a fresh generator seeded
  with the run's seed.  Both are of the run's kind (MersenneTwister or Legacy) and separate from
  the Potts stream.
* Type pool (``setTypeVec``): ``floor(n / len(types))`` of each type, inserted at the *front* in
  XML order (so the last type comes first), then types 0, 1, ... appended until ``n`` entries;
  with ``bias`` (as many values as types): a value < 1 (or all values summing to 1) is a share,
  ``floor(n * value)`` entries, else a count, ``floor(value)`` entries.  A new cell takes
  ``pool.pop(getInteger(0, len(pool) - 1))``.
* Seeds (``addCell``): x, y, z drawn with ``getInteger(box_min, box_max - 1)`` (z drawn also in
  2D) until the pixel is empty; the cell is created there, then its type is drawn.
* Eden growth (``growCells``), per step: every empty pixel of the box, in z, y, x order (x
  fastest), draws one neighbour offset; if that neighbour is inside the lattice (no periodic
  wrap) and not Medium the pixel joins its cell after the scan (a synchronous update).
  Offsets: order 1 -x, +x, -y, +y, -z, +z; order 2 the 26 (2D: 8) offsets in z, y, x loop order;
  an axis whose box is one pixel thick has none.
* Border cell (``<borderType>``): one cell at (0, 0, 0) and the pixels (x, 0, 0),
  (x, ny-1, nz-1), (0, y, 0), (nx-1, y, nz-1), (0, 0, z), (nx-1, ny-1, z) (the frame in 2D).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm import rng as rngmod
from cpm.cells import VOLUME
from cpm.model.initializer_specs import type_pool


@njit(cache=False)
def _integers(integer, state, a, b, n):
    """``n`` draws of CompuCell3D's ``getInteger(a, b)`` from ``state`` (advanced in place)."""
    out = np.empty(n, np.int64)
    for i in range(n):
        out[i] = integer(state, a, b)
    return out


class Stream:
    """A CompuCell3D RandomNumberGenerator of the run's kind: ``integer(a, b)``, ``ratio()``,
    ``integers(a, b, n)``."""

    def __init__(self, sim, seed: int):
        kind = sim.semantics.rng_kind(sim.model.potts.rng_name)
        if kind == "mt":
            self.state = rngmod.mt_new(sim.semantics.mt_seed(seed))
            self._int, self._ratio = rngmod.mt_integer, rngmod.mt_ratio
        else:
            self.state = rngmod.knuth_new(seed)
            self._int, self._ratio = rngmod.knuth_integer, rngmod.knuth_ratio

    def integer(self, a: int, b: int) -> int:
        return int(self._int(self.state, a, b))

    def ratio(self) -> float:
        return float(self._ratio(self.state))

    def integers(self, a: int, b: int, n: int) -> np.ndarray:
        return _integers(self._int, self.state, np.int64(a), np.int64(b), np.int64(n))


def neighbour_offsets(order: int, box_min, box_max) -> np.ndarray:
    """(k, 3) Eden growth offsets (module doc)."""
    thick = [hi - lo > 1 for lo, hi in zip(box_min, box_max)]
    if order == 2:
        sub = [(-1, 0, 1) if t else (0,) for t in thick]
        off = [(x, y, z) for z in sub[2] for y in sub[1] for x in sub[0] if (x, y, z) != (0, 0, 0)]
    else:
        off = []
        for axis in range(3):
            if thick[axis]:
                for s in (-1, 1):
                    v = [0, 0, 0]
                    v[axis] = s
                    off.append(tuple(v))
    return np.array(off, dtype=np.int64).reshape(-1, 3)


class FieldBuilder:
    def __init__(self, sim, params, stream: Stream, n_cells: int):
        self.sim, self.p, self.rs = sim, params, stream
        self.pool = type_pool(n_cells, params.types, params.bias)
        self.offsets = neighbour_offsets(params.order, params.box_min, params.box_max)

    def draw_type(self) -> int:
        if not self.pool:
            raise ValueError("RandomInitializer: more cells than entries of its type list")
        return self.pool.pop(self.rs.integer(0, len(self.pool) - 1))

    def new_cell(self, x: int, y: int, z: int) -> int:
        """``createCellG(pt)`` then the type draw (nothing else draws in between)."""
        cid = self.sim.create_cell(self.draw_type())
        self.sim.set_pixels([self.sim.lattice.index(x, y, z)], cid)
        return cid

    def add_random_cell(self) -> None:
        lo, hi = self.p.box_min, self.p.box_max
        field = self.sim.lattice.field
        while True:
            x, y, z = (self.rs.integer(lo[a], hi[a] - 1) for a in range(3))
            if field[self.sim.lattice.index(x, y, z)] == 0:
                self.new_cell(x, y, z)
                return

    def add_box_cell(self, pos, size) -> int:
        """One cell at ``pos`` filling ``size`` pixels from there (``addCell(pos, size)``)."""
        cid = self.new_cell(*pos)
        sx, sy, sz = size
        if sx * sy * sz > 1:
            lat = self.sim.lattice
            if any(p + s > d for p, s, d in zip(pos, size, lat.dims)):
                raise ValueError(f"RandomBlobInitializer: the blob of size {tuple(size)} at {tuple(pos)} "
                                 f"leaves the lattice {lat.dims} (CompuCell3D: 'set() point out of range')")
            self.sim.set_pixels(lat.box_indices(pos[0], pos[0] + sx - 1, pos[1], pos[1] + sy - 1,
                                                pos[2], pos[2] + sz - 1), cid)
        return cid

    def grow(self, steps: int) -> None:
        lat = self.sim.lattice
        dims = np.array(lat.dims, dtype=np.int64)
        lo, hi = self.p.box_min, self.p.box_max
        if min(h - l for l, h in zip(lo, hi)) <= 0 or len(self.offsets) == 0:
            return
        box = lat.box_indices(lo[0], hi[0] - 1, lo[1], hi[1] - 1, lo[2], hi[2] - 1)   # z, y, x order
        bx, by, bz = lat.coords(box)
        bxyz = np.stack([bx, by, bz], axis=1)
        for _ in range(steps):
            empty = lat.field[box] == 0
            r = self.rs.integers(0, len(self.offsets) - 1, int(empty.sum()))
            q = bxyz[empty] + self.offsets[r]
            inside = np.all((q >= 0) & (q < dims), axis=1)
            src = np.zeros(len(q), dtype=np.int32)
            src[inside] = lat.field[lat.index(q[inside, 0], q[inside, 1], q[inside, 2])]
            targets = box[empty]
            for cid in np.unique(src[src != 0]):
                self.sim.set_pixels(targets[src == cid], int(cid))

    def add_border_cell(self, type_id: int) -> None:
        lat = self.sim.lattice
        nx, ny, nz = lat.dims
        cid = self.sim.create_cell(type_id)
        pts = [(0, 0, 0)]
        for x in range(1, nx):
            pts += [(x, 0, 0), (x, ny - 1, nz - 1)]
        for y in range(1, ny):
            pts += [(0, y, 0), (nx - 1, y, nz - 1)]
        for z in range(1, nz):
            pts += [(0, 0, z), (nx - 1, ny - 1, z)]
        p = np.array(pts, dtype=np.int64)
        self.sim.set_pixels(np.unique(lat.index(p[:, 0], p[:, 1], p[:, 2])), cid)


def apply_random_field(sim, spec) -> None:
    p = spec.builder
    b = FieldBuilder(sim, p, Stream(sim, 1), spec.ncells)
    ncells, steps = spec.ncells, p.growsteps
    box_vol = p.box_max[0] * p.box_max[1] * p.box_max[2]      # CompuCell3D's test (not the box's size)
    if ncells > box_vol:
        ncells, steps = box_vol, 1
    for _ in range(ncells):
        b.add_random_cell()
    b.grow(steps)
    if p.border_type is not None:
        b.add_border_cell(p.border_type)


def apply_random_blob(sim, spec) -> None:
    from cpm.io.division import divide_along_minor_axis, division_stream
    p = spec.builder
    b = FieldBuilder(sim, p, Stream(sim, sim.seed), 2 ** spec.ndiv)
    size, c = spec.blob_size, spec.blob_pos
    if size[0] * size[1] * size[2] == 1:
        pos = c
    else:
        pos = tuple(c[a] - size[a] // 2 if c[a] > size[a] // 2 else 0 for a in range(3))
    b.add_box_cell(pos, size)
    b.grow(p.growsteps)
    mitosis = division_stream(sim)
    for _ in range(spec.ndiv):
        big = [int(c) for c in sim.cells.alive_ids() if c > 0 and sim.cells.ci[c, VOLUME] > 2]
        for cid in big:                     # CompuCell3D's inventory order (cell id)
            child = divide_along_minor_axis(sim, cid, mitosis)
            if child is not None:
                sim.set_cell_type(child, b.draw_type())
    if p.border_type is not None:
        b.add_border_cell(p.border_type)
