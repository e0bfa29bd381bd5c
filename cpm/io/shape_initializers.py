"""CompuCell3D 4.8's TubeInitializer and PolygonInitializer (C++ steppables, §6.6).

Both create cells with ``createCellG(pt)`` and draw each new cell's type from CompuCell3D's
singleton generator (``type_of``: ``getInteger(0, len(types) - 1)``, drawn even for one type;
type 1 without types).  Pixels are written through ``Simulation.set_pixels``, so a cell whose
last pixel a later cell takes dies, as in CompuCell3D.

Tube, cube cells (``<CellShape>Cube</CellShape>``): the grid corners p = (i, j, k) * (width + gap)
whose distance to the axis line lies in [inner, outer] and whose distance to the farther end
point is at most sqrt(outer² + length²) get a width³ box (clipped to the lattice).
Tube, wedge cells (the default): rings along the axis, one cell per angular slice and
``width`` axis steps; points ``round(centre + r cos(θ) a + r sin(θ) b)`` for θ in 1° steps
over the slice, r from inner to outer in 0.5 steps (CompuCell3D's loop, float steps kept).
Polygon: the grid corners inside the polygon (CompuCell3D's ray-crossing test, its vertex
nudge of +1e-5 in y kept) get a width³ box; z layers ``z_min // size .. z_max // size``.
"""
from __future__ import annotations

import math

import numpy as np


def _box(sim, x, y, z, w, cid):
    nx, ny, nz = sim.lattice.dims
    sim.set_pixels(sim.lattice.box_indices(x, min(x + w, nx) - 1, y, min(y + w, ny) - 1, z, min(z + w, nz) - 1),
                   cid)


def _grid_dims(dims, size):
    """CompuCell3D's get*Dimensions: ceil(dim / size) per axis."""
    return tuple(-(-d // size) for d in dims)


def _new_cell(sim, pt, type_of, types):
    cid = sim.create_cell(type_of(types))
    sim.set_pixels([sim.lattice.index(*pt)], cid)
    return cid


# ------------------------------------------------------------------------------------- tube
def _distance_to_line(p1, p2, q) -> float:
    """|AB x AC| / |AB| on integer vectors (CompuCell3D's Point3D arithmetic)."""
    ab = [p2[i] - p1[i] for i in range(3)]
    ac = [q[i] - p1[i] for i in range(3)]
    cx = ab[1] * ac[2] - ab[2] * ac[1]
    cy = ab[2] * ac[0] - ab[0] * ac[2]
    cz = ab[0] * ac[1] - ab[1] * ac[0]
    return math.sqrt(cx * cx + cy * cy + cz * cz) / math.sqrt(ab[0] ** 2 + ab[1] ** 2 + ab[2] ** 2)


def _dist(a, b) -> float:
    return math.sqrt(sum((float(a[i]) - float(b[i])) ** 2 for i in range(3)))


def tube_cubes(sim, r, type_of) -> None:
    size, w = r.gap + r.width, r.width
    length = _dist(r.from_point, r.to_point)
    hyp = math.sqrt(r.outer_radius ** 2 + length ** 2)
    gx, gy, gz = _grid_dims(sim.lattice.dims, size)
    for k in range(gz):
        for j in range(gy):
            for i in range(gx):
                pt = (i * size, j * size, k * size)
                d = _distance_to_line(r.from_point, r.to_point, pt)
                if d > r.outer_radius or d < r.inner_radius:
                    continue
                if max(_dist(r.from_point, pt), _dist(r.to_point, pt)) > hyp:
                    continue
                _box(sim, *pt, w, _new_cell(sim, pt, type_of, r.types))


def _cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _short(v: float) -> int:
    """C++ ``short(v)``: truncation toward zero."""
    return int(v)


def tube_wedges(sim, r, type_of) -> None:
    f, t = r.from_point, r.to_point
    length = _dist(f, t)
    direction = [(float(f[i]) - float(t[i])) / length for i in range(3)]
    n_axis = _short(length)
    steps = [float(t[i] - f[i]) / max(n_axis - 1, 1) for i in range(3)]
    steps = [s + r.gap if s != 0.0 else s for s in steps]        # CompuCell3D: d += (d / d) * gap
    mag = math.sqrt(sum(c * c for c in direction))
    nd = [c / mag for c in direction]
    a = _cross(nd, (1.0, 0.0, 0.0))
    if a == (0, 0, 0):
        a = _cross(nd, (0.0, 1.0, 0.0))
    am = math.sqrt(sum(c * c for c in a))
    a = tuple(c / am for c in a)
    b = _cross(nd, a)
    dims = sim.lattice.dims
    approx_radius = int((r.outer_radius - r.inner_radius) / 2) + r.inner_radius      # C++ int arithmetic
    slice_angle = 2 * math.pi / r.num_slices
    gap_angle = (r.gap * approx_radius) * (math.pi / 180.0)
    one_degree = math.pi / 180.0
    for super_axis in range(0, _short(length), _short(r.width)):
        super_angle = 0.0
        while super_angle < 2 * math.pi - gap_angle:
            cid = None
            pixels = []
            angle = super_angle
            while angle < super_angle + slice_angle:
                c, s = math.cos(angle), math.sin(angle)
                radius = float(r.inner_radius)
                while radius < r.outer_radius:
                    for axis_i in range(super_axis, super_axis + r.width):
                        centre = [_short(f[i] + axis_i * steps[i]) for i in range(3)]
                        pt = tuple(_short(_c_round(centre[i] + radius * c * a[i] + radius * s * b[i])) for i in range(3))
                        if not all(0 <= pt[i] < dims[i] for i in range(3)):
                            continue
                        if cid is None:
                            cid = _new_cell(sim, pt, type_of, r.types)
                        pixels.append(sim.lattice.index(*pt))
                    radius += 0.5
                angle += one_degree
            if cid is not None:
                # written in order; a pixel written twice keeps this cell either way
                sim.set_pixels(np.unique(np.array(pixels, dtype=np.int64)), cid)
            super_angle += slice_angle + gap_angle


def _c_round(v: float) -> float:
    """C's round(): halves away from zero (Python's round() rounds halves to even)."""
    return math.floor(v + 0.5) if v >= 0 else math.ceil(v - 0.5)


# ---------------------------------------------------------------------------------- polygon
def _direction(a, b, c) -> int:
    val = (b[1] - a[1]) * (c[0] - b[0]) - (b[0] - a[0]) * (c[1] - b[1])
    return 0 if val == 0 else 2 if val < 0 else 1


def _on_line(s, e, p) -> bool:
    return min(s[0], e[0]) <= p[0] <= max(s[0], e[0]) and min(s[1], e[1]) <= p[1] <= max(s[1], e[1])


def _intersect(s1, e1, s2, e2) -> bool:
    d1, d2, d3, d4 = _direction(s1, e1, s2), _direction(s1, e1, e2), _direction(s2, e2, s1), _direction(s2, e2, e1)
    if d1 != d2 and d3 != d4:
        return True
    return ((d1 == 0 and _on_line(s1, e1, s2)) or (d2 == 0 and _on_line(s1, e1, e2))
            or (d3 == 0 and _on_line(s2, e2, s1)) or (d4 == 0 and _on_line(s2, e2, e1)))


FLT_MAX = float(np.finfo(np.float32).max)        # CompuCell3D's "infinity" of the ray


def inside_polygon(x: float, y: float, edges) -> bool:
    for (x0, y0, x1, y1) in edges:                  # the vertex nudge, cumulative as CompuCell3D's
        if y0 == y or y1 == y:
            y += 0.00001
    p, far = (x, y), (FLT_MAX, y)
    count = 0
    for (x0, y0, x1, y1) in edges:
        s, e = (x0, y0), (x1, y1)
        if _intersect(s, e, p, far):
            if _direction(s, p, e) == 0:
                return _on_line(s, e, p)
            count += 1
    return bool(count & 1)


def polygon(sim, r, type_of) -> None:
    size, w = r.gap + r.width, r.width
    gx, gy, gz = _grid_dims(sim.lattice.dims, size)
    z0, z1 = r.z_min // size, r.z_max // size
    if z1 - z0 > gz:
        z0, z1 = 0, gz
    for k in range(z0, z1):
        for j in range(gy):
            for i in range(gx):
                pt = (i * size, j * size, k * size)
                if not inside_polygon(float(pt[0]), float(pt[1]), r.edges):
                    continue
                if not all(0 <= pt[a] < sim.lattice.dims[a] for a in range(3)):
                    continue
                _box(sim, *pt, w, _new_cell(sim, pt, type_of, r.types))
