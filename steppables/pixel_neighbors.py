"""``self.get_pixel_neighbors_based_on_neighbor_order(pixel, neighbor_order=1)``: CompuCell3D's
generator over a pixel's neighbours up to a neighbour order (``BoundaryStrategy::getNeighborDirect``
for indices 0 … maxNeighborIndex, skipping the invalid ones: off a NoFlux lattice), each a
:class:`Neighbor` with ``pt`` (Point3D, wrapped on periodic axes as CompuCell3D wraps) and
``distance``.  Square lattice (the offsets in CompuCell3D's order: cpm.neighbors)."""
from __future__ import annotations

import math

from cpm.neighbors import neighbor_index, offsets

from .field import Point3D


class Neighbor:
    """CompuCell3D's ``Neighbor``: the neighbouring point and its distance."""
    __slots__ = ("pt", "distance")

    def __init__(self, pt, distance):
        self.pt = pt
        self.distance = distance

    def __repr__(self):
        return f"Neighbor(pt={self.pt!r}, distance={self.distance:g})"


def get_pixel_neighbors_based_on_neighbor_order(self, pixel, neighbor_order=1):
    from . import compucellsetup as _setup
    sim = _setup.current_session().sim
    if getattr(sim, "hexagonal", False):
        raise NotImplementedError("get_pixel_neighbors_based_on_neighbor_order on the hexagonal lattice is not "
                                  "supported yet")
    nx, ny, nz = (int(v) for v in sim.lattice.dims)
    px, py, pz = (int(v) for v in sim.lattice.periodic_arr)
    x, y, z = int(pixel.x), int(pixel.y), int(pixel.z)
    for dx, dy, dz in offsets(int(neighbor_order), sim.lattice.dims, sim.lattice.periodic_arr):
        q = int(neighbor_index(x, y, z, int(dx), int(dy), int(dz), nx, ny, nz, px, py, pz))
        if q < 0:
            continue
        yield Neighbor(Point3D(q % nx, (q // nx) % ny, q // (nx * ny)), math.sqrt(dx * dx + dy * dy + dz * dz))
