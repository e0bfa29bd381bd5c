"""``self.cell_field``: the cell field as CompuCell3D's Python layer shows it.

Reads ``field[x, y, z]`` give the cell (a :class:`~steppables.cells.CellG` view) or
``None`` for Medium; coordinates outside the lattice read as Medium, floats are
rounded (CompuCell3D's ``FIELD3DEXTENDERBASE``).  Writes ``field[x, y, z] = cell``
(``None`` = Medium) take integers, floats or slices on each axis and assign the sites
in CompuCell3D's order (x outermost, z innermost), all through the engine's single
write path (``Simulation.set_pixels``: trackers, boundary set, term hooks, cell death).
Integer write coordinates follow CompuCell3D's C arithmetic: ``x >= dim`` wraps, a
negative integer writes nothing.
"""
from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

from .cells import CellG, cell_id_of


class Dim3D:
    """CompuCell3D's ``Dim3D``: ``.x``, ``.y``, ``.z``."""
    __slots__ = ("x", "y", "z")

    def __init__(self, x=0, y=0, z=0):
        self.x, self.y, self.z = int(x), int(y), int(z)

    def __iter__(self):
        return iter((self.x, self.y, self.z))

    def __getitem__(self, i):
        return (self.x, self.y, self.z)[i]

    def __eq__(self, other):
        try:
            return tuple(self) == tuple(other)
        except TypeError:
            return NotImplemented

    def __hash__(self):
        return hash((self.x, self.y, self.z))

    def __repr__(self):
        return f"{type(self).__name__}({self.x}, {self.y}, {self.z})"

    __str__ = __repr__


class Point3D(Dim3D):
    """CompuCell3D's ``Point3D`` (mutable ``.x``, ``.y``, ``.z``)."""
    __slots__ = ()


def _round(v) -> int:
    # CompuCell3D rounds float coordinates with floor(d + 0.5)
    return int(math.floor(float(v) + 0.5))


def _coord(v, axis):
    if isinstance(v, (bool, np.bool_)):
        raise TypeError(f"cell_field: coordinate {axis} must be an integer or a float, got {v!r}")
    if isinstance(v, Integral):
        return int(v)
    if isinstance(v, Real):
        return _round(v)
    raise TypeError(f"cell_field: coordinate {axis} must be an integer or a float (floats are rounded), "
                    f"got {type(v).__name__} {v!r}")


def _c_mod(a, n):
    """C's % (sign of the dividend)."""
    r = abs(a) % n
    return -r if a < 0 else r


def _axis_range(v, n, axis):
    if isinstance(v, slice):
        norm = lambda s: None if s is None else int(round(s))   # CompuCell3D's normalizeSlice
        s = slice(norm(v.start), norm(v.stop), norm(v.step))
        start, stop, step = s.indices(n)
        if step <= 0:
            raise ValueError(f"cell_field: slice {v} on axis {axis}: only positive steps are supported")
        return range(start, stop, step)
    c = _coord(v, axis)
    start = _c_mod(c, n)
    stop = _c_mod(c, n) + 1
    if start < 0:
        start += n
    if stop < 0:
        stop += n
    return range(start, stop)


class CellField:
    """``self.cell_field`` (CompuCell3D's ``cellfield``)."""

    def __init__(self, session):
        self._session = session

    @property
    def _sim(self):
        return self._session.sim

    def getDim(self) -> Dim3D:
        return Dim3D(*self._sim.lattice.dims)

    get_dim = getDim

    @property
    def dim(self) -> Dim3D:
        return self.getDim()

    # ---------------------------------------------------------------- reads
    def __getitem__(self, key):
        if not isinstance(key, tuple) or len(key) != 3:
            raise TypeError("cell_field: wrong syntax, expected something like field[1, 2, 3]")
        if any(isinstance(k, slice) for k in key):
            raise TypeError("cell_field[...] reads take one site (integer or float coordinates); slices are "
                            "only accepted in writes, as in CompuCell3D")
        x, y, z = (_coord(k, a) for k, a in zip(key, "XYZ"))
        return self.get(x, y, z)

    def get(self, x, y=None, z=0):
        """The cell at (x, y, z), or at a Point3D given alone (CompuCell3D's ``get(pt)``); None for Medium."""
        if y is None:
            x, y, z = int(x.x), int(x.y), int(x.z)
        sim = self._sim
        nx, ny, nz = sim.lattice.dims
        if not (0 <= x < nx and 0 <= y < ny and 0 <= z < nz):
            return None
        cid = int(sim.lattice.field[x + nx * (y + ny * z)])
        return self._session.inventory.view(cid)

    def get_cell_id(self, x, y, z=0) -> int:
        """cpm extension: the cell id at a site (0 = Medium)."""
        nx, ny, nz = self._sim.lattice.dims
        return int(self._sim.lattice.field[x + nx * (y + ny * z)])

    # ---------------------------------------------------------------- writes
    def __setitem__(self, key, value):
        if not isinstance(key, tuple) or len(key) != 3:
            raise TypeError("cell_field: wrong syntax, expected something like field[1, 2, 3] = cell")
        cid = cell_id_of(value, "cell_field[...] = value")
        sim = self._sim
        nx, ny, nz = sim.lattice.dims
        rx, ry, rz = (_axis_range(k, n, a) for k, n, a in zip(key, (nx, ny, nz), "XYZ"))
        if not len(rx) or not len(ry) or not len(rz):
            return
        xs = np.fromiter(rx, dtype=np.int64)
        ys = np.fromiter(ry, dtype=np.int64)
        zs = np.fromiter(rz, dtype=np.int64)
        # x outermost, z innermost (CompuCell3D's setitem loops)
        X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
        idx = (X + nx * (Y + ny * Z)).ravel()
        self.set_indices(idx, cid, value)

    def set_indices(self, idx, cid, cell=None):
        sim = self._sim
        if cid != 0 and not sim.cells.is_alive(cid):
            raise ValueError(f"cell_field: cell {cid} has been destroyed (it lost its last pixel); it cannot be "
                             f"placed again — create a new one with self.new_cell(type)")
        self._session.inventory.writes += 1
        sim.set_pixels(idx, cid)

    def set(self, pt, cell):
        """CompuCell3D's ``field.set(Point3D, cell)``."""
        self[pt.x, pt.y, pt.z] = cell

    def __iter__(self):
        raise TypeError("cell_field is not iterable; use self.every_pixel() and cell_field[x, y, z]")

    def __repr__(self):
        return f"<cell_field dim={tuple(self._sim.lattice.dims)}>"
