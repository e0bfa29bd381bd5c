"""NeighborTracker / PixelTracker / BoundaryPixelTracker answered on demand from the lattice
equal a brute-force recomputation after random runs (2D and 3D, NoFlux and periodic)."""
import itertools

import numpy as np
import pytest

from cpm.simulation import Simulation
from cpm.trackers.neighbor import neighbor_data, neighbor_table
from cpm.trackers.pixel import PixelIndex, boundary_pixels, cell_pixels
from tests.helpers import contact, fill_random_cells, make_model, volume

GEOMS = [((15, 13, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((15, 13, 1), ("Periodic", "Periodic", "NoFlux")),
         ((8, 7, 6), ("NoFlux", "Periodic", "NoFlux"))]


def _offsets(order, ndim):
    r = range(-3, 4)
    offs = [(dx, dy, dz) for dx, dy, dz in itertools.product(r, r, r if ndim == 3 else [0])
            if (dx, dy, dz) != (0, 0, 0)]
    d2 = sorted({dx * dx + dy * dy + dz * dz for dx, dy, dz in offs})[:order]
    return [o for o in offs if o[0] ** 2 + o[1] ** 2 + o[2] ** 2 in d2]


def _neighbor(p, o, dims, periodic):
    q = []
    for c, d, n, per in zip(p, o, dims, periodic):
        c2 = c + d
        if per:
            c2 %= n
        elif not 0 <= c2 < n:
            return None
        q.append(c2)
    return tuple(q)


def _brute(sim):
    dims = sim.lattice.dims
    per = [b == "Periodic" for b in sim.lattice.boundary]
    grid = sim.lattice.grid
    ndim = 3 if dims[2] > 1 else 2
    pixels, nbrs, bnd = {}, {}, {}
    first = _offsets(1, ndim)
    second = _offsets(2, ndim)
    for p in itertools.product(*(range(n) for n in dims)):
        c = int(grid[p])
        if c == 0:
            continue
        pixels.setdefault(c, []).append(p)
        for order, offs in ((1, first), (2, second)):
            for o in offs:
                q = _neighbor(p, o, dims, per)
                if q is not None and int(grid[q]) != c:
                    bnd.setdefault((c, order), set()).add(p)
                    break
        for o in first:
            q = _neighbor(p, o, dims, per)
            if q is not None and int(grid[q]) != c:
                d = nbrs.setdefault(c, {})
                d[int(grid[q])] = d.get(int(grid[q]), 0) + 1
    return pixels, nbrs, bnd


@pytest.mark.parametrize("geom", GEOMS, ids=lambda g: f"{g[0]}-{g[1][0]}")
def test_on_demand_queries_equal_brute_force(geom):
    dims, bnd = geom
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0), contact(neighbor_order=2)],
                       neighbor_order=2, temperature=8.0)
    sim = Simulation(model, sampler="boundary", seed=11)
    fill_random_cells(sim, n_cells=9, seed=4, block=3)
    for _ in range(15):
        sim.sweep()
    pixels, nbrs, border = _brute(sim)
    index = PixelIndex(sim)
    table = neighbor_table(sim)
    for c in sim.cells.alive_ids():
        c = int(c)
        expect = sorted(pixels.get(c, []))          # CompuCell3D's Point3D order: x, y, z
        assert [tuple(p) for p in cell_pixels(sim, c)] == expect
        assert [tuple(p) for p in index.pixels(c)] == expect
        for order in (1, 2):
            want = sorted(border.get((c, order), set()))
            assert [tuple(p) for p in boundary_pixels(sim, c, order)] == want
            assert [tuple(p) for p in index.boundary(c, order)] == want
        want_n = sorted(nbrs.get(c, {}).items())
        assert neighbor_data(sim, c) == want_n
        assert table.get(c, []) == want_n
    # the common surface area is symmetric between two real cells
    for c, lst in table.items():
        for n, a in lst:
            if n:
                assert (c, a) in table[n]


def test_declaring_trackers_adds_nothing_to_the_kernel(specialised_kernels):
    from cpm.model.spec import PluginSpec
    base = make_model((12, 12, 1), plugins=[volume()])
    with_trackers = make_model((12, 12, 1), plugins=[volume(), PluginSpec("NeighborTracker"),
                                                     PluginSpec("PixelTracker"),
                                                     PluginSpec("BoundaryPixelTracker")])
    a = Simulation(base, sampler="exact", seed=1)
    b = Simulation(with_trackers, sampler="exact", seed=1)
    assert a.trackers == b.trackers and a.K is b.K


def test_boundary_order_defaults_to_the_tracker_xml():
    from cpm.model.spec import BoundaryPixelTrackerParams, PluginSpec
    model = make_model((12, 12, 1), plugins=[volume(),
                                             PluginSpec("BoundaryPixelTracker", BoundaryPixelTrackerParams(2))])
    sim = Simulation(model, sampler="exact", seed=1)
    c = sim.create_cell(1)
    sim.set_pixels(sim.lattice.box_indices(3, 7, 3, 7, 0, 0), c)
    assert len(boundary_pixels(sim, c)) == len(boundary_pixels(sim, c, 2)) == 16
    assert len(boundary_pixels(sim, c, 1)) == 16
    assert len(boundary_pixels(sim, c, 3)) == 24           # order 3 reaches 2 pixels in
