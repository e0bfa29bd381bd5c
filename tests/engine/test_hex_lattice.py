"""CompuCell3D's hexagonal lattice: neighbour tables, lattice factors, and tracked sums on a hex cellsort.

The expected values are derived here from CompuCell3D's definitions, independently of
cpm/hex_lattice.py: the site positions of ``BoundaryStrategy::HexCoord`` (written out below),
the neighbour order = n-th distinct distance, the index order within a row = the generator order
(CompuCell3D's NeighborFinder: d2 = 1, 2, ..., offsets (1,0,0), (-1,0,0), (0,1,0), ... ) kept by a
stable sort, and the lattice factors from the geometry of the Voronoi cells (a unit-area hexagon
in 2D, a unit-volume rhombic dodecahedron in 3D).
"""
import math

import numpy as np
import pytest

from cpm import hex_lattice as hx
from cpm.cells import SURFACE, VOLUME, XCM, YCM, ZCM
from cpm.energy.base import surfaces_from_lattice
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from tests.helpers import contact, make_model, surface, volume

R3 = math.sqrt(3.0)


def position(x, y, z):
    """HexCoord: unit nearest-neighbour distance, layers ABC-stacked (z % 3 selects the shift)."""
    if z % 3 == 0:
        return (x + (0.0 if y % 2 else 0.5), R3 / 2 * y, z * math.sqrt(6.0) / 3)
    shift_y = 1.0 / 3.0 if z % 3 == 1 else -1.0 / 3.0
    return (x + (0.5 if y % 2 else 0.0), R3 / 2 * (y + shift_y), z * math.sqrt(6.0) / 3)


def brute_shells(y, z, three_d, n_shells, reach=4):
    """The neighbour shells of a site in row y, layer z: sets of integer offsets by distance."""
    x = 20
    p = np.array(position(x, y, z))
    found = {}
    zs = range(-reach, reach + 1) if three_d else (0,)
    for dz in zs:
        for dy in range(-reach, reach + 1):
            for dx in range(-reach, reach + 1):
                if dx == dy == dz == 0:
                    continue
                d = float(np.linalg.norm(np.array(position(x + dx, y + dy, z + dz)) - p))
                found.setdefault(round(d, 6), set()).add((dx, dy, dz))
    keys = sorted(found)[:n_shells]
    return keys, [found[k] for k in keys]


DIMS_2D = (40, 40, 1)
DIMS_3D = (20, 20, 21)


def test_first_shells_2d_in_compucell3d_order():
    # even row: the generator's d2=1 offsets (±1,0), (0,±1) all have length 1, then of d2=2
    # (1,±1) are at length 1 and (-1,±1) at sqrt 3; odd rows mirror it.
    off = hx.offsets(1, DIMS_2D)
    assert off[:, 0].tolist() == [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [1, 1, 0], [1, -1, 0]]
    assert off[:, 1].tolist() == [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [-1, 1, 0], [-1, -1, 0]]
    # in 2D classes 2, 4 repeat class 0 and 3, 5 class 1 (CompuCell3D copies them)
    assert np.array_equal(off[:, 2], off[:, 0]) and np.array_equal(off[:, 4], off[:, 0])
    assert np.array_equal(off[:, 3], off[:, 1]) and np.array_equal(off[:, 5], off[:, 1])


@pytest.mark.parametrize("dims, sizes, lengths", [
    (DIMS_2D, (6, 6, 6, 12), (1.0, R3, 2.0, math.sqrt(7.0))),
    (DIMS_3D, (12, 6, 24, 12), (1.0, math.sqrt(2.0), R3, 2.0)),
])
def test_shells_match_the_geometry(dims, sizes, lengths):
    three_d = dims[2] > 1
    n = len(sizes)
    assert [hx.max_neighbor_index(o, dims) for o in range(1, n + 1)] == list(np.cumsum(sizes) - 1)
    np.testing.assert_allclose(hx.shell_distances(dims, n), lengths, rtol=1e-6)
    off = hx.offsets(n, dims)
    d = hx.distances(n, dims)
    ends = np.cumsum((0,) + sizes)
    classes = range(6) if three_d else (0, 1)
    for p in classes:
        y, z = 10 + p % 2, (9 + p // 2) if three_d else 0
        keys, shells = brute_shells(y, z, three_d, n)
        np.testing.assert_allclose(keys, lengths, rtol=1e-6)
        for o in range(n):
            rows = {tuple(r) for r in off[ends[o]:ends[o + 1], p]}
            assert rows == shells[o], (p, o)
            np.testing.assert_allclose(d[ends[o]:ends[o + 1], p], lengths[o], rtol=1e-6)
        # within a shell, CompuCell3D's order is the generator's (length^2 of the integer
        # offset, then the triple/permutation/sign order): check the first shell is sorted by
        # the integer length, the property the stable sort keeps
        first = off[:sizes[0], p]
        assert list((first ** 2).sum(axis=1)) == sorted((first ** 2).sum(axis=1))


def test_reverse_rows_point_back():
    for dims in (DIMS_2D, DIMS_3D):
        off = hx.offsets(3, dims)
        rev = hx.reverse_offsets(off)
        for p in range(6):
            y, z = 10 + p % 2, 12 + p // 2
            for k in range(len(off)):
                dx, dy, dz = off[k, p]
                q = hx.parity_class(y + dy, z + dz)
                assert tuple(off[rev[k, p], q]) == (-dx, -dy, -dz)


def test_lattice_factors_from_the_voronoi_cells():
    # 2D: each site owns a unit-area regular hexagon: (3 sqrt3 / 2) l^2 = 1; surfaceMF = its edge l,
    # lengthMF = l sqrt 3 (the distance between neighbouring centres in that unit)
    l = math.sqrt(1.0 / (1.5 * R3))
    f = hx.multiplicative_factors(DIMS_2D)
    assert f["volume"] == 1.0
    assert f["surface"] == pytest.approx(l, rel=1e-14)
    assert f["length"] == pytest.approx(l * R3, rel=1e-14)
    # 3D: a unit-volume rhombic dodecahedron of edge b: (16 / (3 sqrt 3)) b^3 = 1; each of its 12
    # rhombic faces has area (2 sqrt 2 / 3) b^2 = surfaceMF; lengthMF = centre distance 2 sqrt(2/3) b
    b = (3.0 * R3 / 16.0) ** (1.0 / 3.0)
    f = hx.multiplicative_factors(DIMS_3D)
    assert f["surface"] == pytest.approx(2.0 * math.sqrt(2.0) / 3.0 * b * b, rel=1e-12)
    assert f["length"] == pytest.approx(2.0 * math.sqrt(2.0 / 3.0) * b, rel=1e-12)


def test_hex_coordinates_are_compucell3d_positions():
    for (x, y, z) in [(0, 0, 0), (3, 1, 0), (2, 2, 1), (5, 3, 1), (1, 4, 2), (7, 7, 2), (4, 6, 3)]:
        np.testing.assert_allclose(hx.hex_coord(x, y, z), position(x, y, z), rtol=0, atol=1e-12)
    xs, ys, zs = np.meshgrid(np.arange(5), np.arange(6), np.arange(7), indexing="ij")
    got = np.stack(hx.hex_coords(xs.ravel(), ys.ravel(), zs.ravel()), axis=1)
    ref = np.array([hx.hex_coord(*t) for t in zip(xs.ravel(), ys.ravel(), zs.ravel())])
    assert np.array_equal(got, ref)


def test_periodic_axes_that_break_the_parity_are_refused():
    with pytest.raises(NotImplementedError, match="even ny"):
        hx.check_lattice((20, 21, 1), (True, True, False))
    with pytest.raises(NotImplementedError, match="multiple of 3"):
        hx.check_lattice((20, 20, 20), (False, False, True))
    hx.check_lattice((20, 20, 21), (True, True, True))


# ----------------------------------------------------------------------------------------------
# a cellsort on the hexagonal lattice: tracked sums == recomputation, ΔE == total difference
# ----------------------------------------------------------------------------------------------
def _hex_sim(dims, order):
    m = make_model(dims=dims, plugins=[volume(target=20.0, lam=2.0), surface(target=14.0, lam=0.7),
                                       contact(neighbor_order=order)], neighbor_order=order,
                   lattice_type="Hexagonal")
    m.plugins.append(PluginSpec("CenterOfMass"))
    sim = Simulation(m, sampler="boundary", seed=11)
    rs = np.random.RandomState(4)
    nx, ny, nz = dims
    b = 4
    for i in range(14):
        c = sim.create_cell(int(rs.randint(1, 3)))
        x0, y0 = rs.randint(0, nx - b), rs.randint(0, ny - b)
        z0, bz = (rs.randint(0, nz - b), b) if nz > 1 else (0, 1)
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + b - 1, y0, y0 + b - 1, z0, z0 + bz - 1), c)
    return sim


def _check_sums(sim):
    lat, ci, cf = sim.lattice, sim.cells.ci, sim.cells.cf
    ids = sim.cells.alive_ids()
    V = np.bincount(lat.field, minlength=sim.cells.capacity)
    assert np.array_equal(ci[ids, VOLUME], V[ids])
    S = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets, sim.cells.capacity)
    assert np.array_equal(ci[ids, SURFACE], S[ids])
    x, y, z = lat.coords(np.arange(lat.n_sites))
    pos = np.array([position(*t) for t in zip(x.tolist(), y.tolist(), z.tolist())])
    for c in ids:
        m = lat.field == c
        # the tracker adds CompuCell3D's doubles site by site: equal to the sum up to rounding
        np.testing.assert_allclose([cf[c, XCM], cf[c, YCM], cf[c, ZCM]], pos[m].sum(axis=0), rtol=1e-12, atol=1e-9)


def _check_delta_energies(sim, n=150, seed=2):
    """ΔE of random copies (a site, one of its own class's copy neighbours) == E(after) − E(before)."""
    from cpm.site_offsets import offset_at
    from cpm.neighbors import neighbor_index
    rs = np.random.RandomState(seed)
    lat = sim.lattice
    nx, ny, nz = lat.dims
    per = lat.periodic_arr
    done = 0
    while done < n:
        src = int(rs.randint(lat.n_sites))
        x, y, z = (int(v) for v in lat.coords(src))
        dx, dy, dz = (int(v) for v in offset_at(sim.copy_offsets, int(rs.randint(len(sim.copy_offsets))), y, z))
        tgt = int(neighbor_index(x, y, z, dx, dy, dz, nx, ny, nz, per[0], per[1], per[2]))
        if tgt < 0:
            continue
        new, old = int(lat.field[src]), int(lat.field[tgt])
        if new == old:
            continue
        e0 = sim.total_energy()
        dE, _ = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        assert dE == pytest.approx(sim.total_energy() - e0, rel=1e-9, abs=1e-7)
        done += 1


@pytest.fixture(scope="module", params=[((36, 36, 1), 2), ((14, 14, 15), 1)], ids=["2D", "3D"])
def hex_cellsort(request):
    dims, order = request.param
    sim = _hex_sim(dims, order)
    sim.warm_up()
    return sim


def test_hex_cellsort_keeps_tracked_sums_exact(hex_cellsort):
    sim = hex_cellsort
    assert sim.hexagonal and sim.copy_offsets.ndim == 3
    _check_sums(sim)
    for _ in range(3):
        sim.sweeps(5)
        _check_sums(sim)
    assert sim.stats.accepted > 100


def test_hex_cellsort_delta_energy_is_the_total_difference(hex_cellsort):
    sim = hex_cellsort
    _check_delta_energies(sim)
    _check_sums(sim)


def test_surface_counts_surface_factor_per_pair(hex_cellsort):
    sim = hex_cellsort
    f = hx.multiplicative_factors(sim.lattice.dims)["surface"]
    term = next(t for t in sim.terms if t.name == "Surface")
    p = term.params
    ids = sim.cells.created_ids()           # cells that died count with S = 0, as CompuCell3D's
    s = sim.cells.ci[ids, SURFACE].astype(float) * f * p.scale
    assert sim.energy_terms()["Surface"] == pytest.approx(float((p.lambda_ * (s - abs(p.target)) ** 2).sum()), rel=1e-12)


def test_unsupported_plugins_are_refused_on_hex():
    from cpm.model.spec import PluginSpec
    m = make_model(dims=(20, 20, 1), plugins=[volume(), PluginSpec("NeighborTracker", None)], lattice_type="Hexagonal")
    with pytest.raises(NotImplementedError, match="NeighborTracker on the hexagonal lattice is not implemented yet"):
        Simulation(m, sampler="boundary", seed=1)
