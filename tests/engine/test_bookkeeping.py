"""After long random runs every tracked quantity equals a recomputation from the lattice,
exactly (volumes, surfaces, NoFlux centre-of-mass sums, inertia sums, boundary set);
on periodic axes CompuCell3D's shifted centre of mass agrees with an unwrapped
recomputation to 1e-9 px (cells much smaller than the lattice)."""
import numpy as np
import pytest

from cpm.cells import ALIVE, SURFACE, SX, SXX, SXY, SXZ, SY, SYY, SYZ, SZ, SZZ, VOLUME, XCM, YCM, ZCM
from cpm.energy.base import surfaces_from_lattice
from cpm.neighbors import neighbor_index
from cpm.simulation import Simulation
from cpm.trackers.inertia import recompute_sums
from tests.helpers import contact, fill_random_cells, make_model, surface, volume


def check_tracked_state(sim):
    lat, cells = sim.lattice, sim.cells
    ci, cf = cells.ci, cells.cf
    n = cells.next_id
    V = np.bincount(lat.field, minlength=cells.capacity)
    assert np.array_equal(ci[1:n, VOLUME], V[1:n])
    assert np.array_equal(ci[1:n, ALIVE].astype(bool), V[1:n] > 0)
    if "surface" in sim.trackers:
        S = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets, cells.capacity)
        assert np.array_equal(ci[1:n, SURFACE], S[1:n])
    nx, ny, nz = lat.dims
    for c in cells.alive_ids():
        idx = np.nonzero(lat.field == c)[0]
        xyz = lat.coords(idx)
        if "inertia" in sim.trackers:
            assert tuple(ci[c, [SX, SY, SZ, SXX, SYY, SZZ, SXY, SXZ, SYZ]]) == recompute_sums(lat.field, lat.dims, c)
        if "com" in sim.trackers:
            for axis, col in enumerate((XCM, YCM, ZCM)):
                N = lat.dims[axis]
                if lat.periodic_arr[axis]:
                    # unwrapped recomputation: circular mean position, then the minimum images
                    p = xyz[axis].astype(float)
                    ang = np.angle(np.exp(2j * np.pi * p / N).mean())
                    ref = (ang / (2 * np.pi) * N) % N
                    unwrapped = ref + ((p - ref + N / 2) % N - N / 2)
                    com = unwrapped.mean() % N
                    got = (cf[c, col] / ci[c, VOLUME]) % N
                    d = min(abs(got - com), N - abs(got - com))
                    assert d < 1e-9, (c, axis, got, com)
                else:
                    assert cf[c, col] == float(xyz[axis].sum())
    if sim.sampler == "boundary":
        check_active_pairs(sim)


def check_active_pairs(sim):
    """The boundary sampler's set equals every (site, k) whose copy could change the lattice."""
    lat = sim.lattice
    ps = sim._bnd                        # cpm/kernels/pairset.py
    nk = len(sim.copy_offsets)
    nb, live = int(ps.count[0]), int(ps.count[3])
    members = ps.plist[:nb].astype(np.int64)
    assert len(set(members.tolist())) == nb
    assert ps.positions() == {int(e): i for i, e in enumerate(members)}    # rows hold each position
    sites = sorted(set((members // nk).tolist()))
    if not ps.dense:
        assert len(sites) == live                                         # one live row per boundary site
    for s in sites:                                                       # found from the site
        r = ps.row_of(s)
        assert r >= 0 and ps.rows[r, nk] == s and ps.rows[r, nk + 1] == np.count_nonzero(members // nk == s)
    expect = set()
    ci = sim.cells.ci
    frozen = lambda c: c != 0 and sim.frozen[ci[c, 0]]
    nx, ny, nz = lat.dims
    per = lat.periodic_arr
    off = sim.copy_offsets
    for idx in range(lat.n_sites):
        x, y, z = (int(v) for v in lat.coords(idx))
        for k in range(nk):
            q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], nx, ny, nz, per[0], per[1], per[2])
            a, b = lat.field[idx], lat.field[q] if q >= 0 else -1
            if q >= 0 and a != b and not frozen(a) and not frozen(b):
                expect.add(idx * nk + k)
    assert set(members.tolist()) == expect


GEOMS = [((30, 28, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((30, 28, 1), ("Periodic", "Periodic", "NoFlux")),
         ((12, 11, 10), ("Periodic", "NoFlux", "Periodic"))]


@pytest.mark.parametrize("sampler", ["exact", "boundary"])
@pytest.mark.parametrize("geom", GEOMS, ids=["2D-noflux", "2D-periodic", "3D-mixed"])
def test_tracked_sums_equal_recomputation_after_long_runs(geom, sampler):
    dims, bnd = geom
    tv, ts = (16, 16) if dims[2] == 1 else (27, 54)
    model = make_model(dims, bnd, [volume("global", target=tv, lam=3.0), surface("global", target=ts, lam=0.3),
                                   contact(neighbor_order=2)], neighbor_order=2, temperature=8.0,
                       implicit=["CenterOfMass", "MomentOfInertia"])
    sim = Simulation(model, sampler=sampler, seed=11)
    fill_random_cells(sim, n_cells=14, seed=4, block=4)
    check_tracked_state(sim)
    for _ in range(100):
        sim.sweep()
    assert sim.stats.accepted > 500    # the run really moved pixels
    assert len(sim.cells) >= 8         # ... and cells survived to be checked
    check_tracked_state(sim)


def test_cells_that_lose_every_pixel_are_destroyed():
    model = make_model((20, 20, 1), plugins=[volume("global", target=0, lam=5.0), contact()], temperature=5.0,
                       implicit=["CenterOfMass"])
    sim = Simulation(model, sampler="boundary", seed=2)
    fill_random_cells(sim, n_cells=6, seed=1, block=2)
    for _ in range(200):
        sim.sweep()
    assert len(sim.cells) == 0          # target volume 0 wins: every cell vanished
    assert not sim.lattice.field.any()
    check_tracked_state(sim)


def test_type_change_to_frozen_updates_the_active_pairs():
    model = make_model((20, 20, 1), plugins=[volume("global", target=9, lam=2.0), contact()], frozen=(2,),
                       temperature=5.0)
    sim = Simulation(model, sampler="boundary", seed=2)
    fill_random_cells(sim, n_cells=6, seed=3, block=3)
    c = int(sim.cells.alive_ids()[0])
    sim.set_cell_type(c, 2)
    check_active_pairs(sim)
    sim.set_cell_type(c, 1)
    check_active_pairs(sim)
    for _ in range(20):
        sim.sweep()
    check_tracked_state(sim)
