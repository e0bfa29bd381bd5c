"""Tests of cpm.neighbors: CompuCell3D's neighbour table and the flat-index helpers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from numba import njit

from cpm import neighbors as nb
from cpm.neighbors import neighbor_index, unravel

# cc3d-semantics §1.2, first 28 entries of the 2D table (dx, dy)
TABLE_2D = [
    (1, 0), (-1, 0), (0, 1), (0, -1),
    (1, 1), (1, -1), (-1, 1), (-1, -1),
    (2, 0), (-2, 0), (0, 2), (0, -2),
    (2, 1), (2, -1), (-2, 1), (-2, -1), (1, 2), (1, -2), (-1, 2), (-1, -2),
    (2, 2), (2, -2), (-2, 2), (-2, -2),
    (3, 0), (-3, 0), (0, 3), (0, -3),
]


def _embed(pairs, axes):
    out = np.zeros((len(pairs), 3), dtype=np.int64)
    for i, (a, b) in enumerate(pairs):
        out[i, axes[0]] = a
        out[i, axes[1]] = b
    return out


# --------------------------------------------------------------------------------------------
# the table
# --------------------------------------------------------------------------------------------
def test_2d_table_equals_spec():
    o = nb.offsets(6, (100, 100, 1))
    assert o.dtype == np.int64 and o.shape == (28, 3)
    np.testing.assert_array_equal(o, _embed(TABLE_2D, (0, 1)))


@pytest.mark.parametrize("dims,axes", [((1, 100, 100), (1, 2)), ((100, 1, 100), (0, 2)),
                                       ((100, 100, 1), (0, 1))])
def test_2d_table_for_each_flat_axis(dims, axes):
    """With x or y flat the offsets along it are dropped; the other two axes take the roles
    of (x, y) in the same order."""
    np.testing.assert_array_equal(nb.offsets(6, dims), _embed(TABLE_2D, axes))


def test_2d_max_neighbor_index():
    dims = (100, 100, 1)
    assert [nb.max_neighbor_index(n, dims) for n in range(1, 7)] == [3, 7, 11, 19, 23, 27]
    for n in range(1, 7):
        assert nb.max_neighbor_index(n, dims) == len(nb.offsets(n, dims)) - 1


# number of integer vectors of squared length d2 in 3D, for d2 = 1, 2, 3, 4, 5, 6, 8, 9, ...
R3 = {1: 6, 2: 12, 3: 8, 4: 6, 5: 24, 6: 24, 8: 12, 9: 30, 10: 24, 11: 24, 12: 8, 13: 24,
      14: 48}


def test_3d_shell_sizes_and_distances():
    dims = (60, 60, 60)
    d2 = sorted(R3)
    np.testing.assert_array_equal(nb.shell_sizes(dims, len(d2)), [R3[k] for k in d2])
    np.testing.assert_allclose(nb.shell_distances(dims, len(d2)) ** 2, d2)
    assert [nb.max_neighbor_index(n, dims) for n in (1, 2, 3)] == [5, 17, 25]


@pytest.mark.parametrize("dims", [(60, 60, 60), (100, 100, 1), (1, 50, 50), (40, 1, 40)])
def test_shells_are_complete_spheres(dims):
    """Each shell holds every (valid) integer offset at its distance exactly once, and the
    shells come in increasing distance."""
    order = 12
    o = nb.offsets(order, dims)
    sizes = nb.shell_sizes(dims, order)
    dist2 = nb.shell_distances(dims, order) ** 2
    start = 0
    rng3 = range(-5, 6)
    flat = [a for a in range(3) if dims[a] == 1]
    for size, d2 in zip(sizes, dist2):
        shell = o[start:start + size]
        start += size
        assert ((shell ** 2).sum(axis=1) == round(d2)).all()
        expect = {v for v in itertools.product(rng3, rng3, rng3)
                  if sum(c * c for c in v) == round(d2) and all(v[a] == 0 for a in flat)}
        assert {tuple(r) for r in shell} == expect
        assert len(expect) == size
    assert np.all(np.diff(dist2) > 0)


def test_3d_first_three_shells_order():
    """Generation order within shells (x outermost, + before -); confirmed against the 3D
    CompuCell3D traces in test_site_selection.py (NeighborOrder 2 and 3)."""
    o = nb.offsets(3, (50, 50, 50)).tolist()
    assert o[:6] == [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    assert o[6:18] == [[1, 1, 0], [1, -1, 0], [-1, 1, 0], [-1, -1, 0],
                       [1, 0, 1], [1, 0, -1], [-1, 0, 1], [-1, 0, -1],
                       [0, 1, 1], [0, 1, -1], [0, -1, 1], [0, -1, -1]]
    assert o[18:] == [list(v) for v in itertools.product((1, -1), repeat=3)]


def test_3d_shell_with_two_triples_keeps_generation_order():
    """d2 = 9 holds (2,2,1)-type offsets (generated first) and (3,0,0)-type ones."""
    dims = (60, 60, 60)
    order = list(sorted(R3)).index(9) + 1
    start = nb.max_neighbor_index(order - 1, dims) + 1
    shell = nb.offsets(order, dims)[start:]
    assert len(shell) == 30
    assert sorted(map(abs, shell[0])) == [1, 2, 2]
    assert shell[:24].max() == 2 and shell[24:].tolist() == [
        [3, 0, 0], [-3, 0, 0], [0, 3, 0], [0, -3, 0], [0, 0, 3], [0, 0, -3]]
    assert shell[0].tolist() == [2, 2, 1]
    assert shell[8].tolist() == [2, 1, 2]
    assert shell[16].tolist() == [1, 2, 2]


def test_generator_offsets_start():
    g = nb.generator_offsets(2)
    assert g.shape == (18, 3)
    np.testing.assert_array_equal(g[:6], nb.offsets(1, (9, 9, 9)))


def test_small_lattice_quirks():
    """A dimension smaller than the offsets: CompuCell3D applies the offsets to the centre of
    the lattice (dim // 2) and drops (NoFlux) or wraps (periodic) what falls outside."""
    o = {tuple(r) for r in nb.offsets(4, (20, 20, 4))}
    assert (0, 0, -2) in o and (0, 0, 2) not in o  # centre z = 2: z + 2 = 4 is outside
    op = nb.offsets(4, (20, 20, 4), periodic=(False, False, True)).tolist()
    assert [0, 0, -2] in op and [0, 0, 2] not in op
    # periodic: (0,0,+2) wraps to (0,0,-2) and takes its place in the order
    i = op.index([0, 0, -2])
    assert op[i - 1] == [0, -2, 0]
    # normal sizes: periodic flags change nothing
    np.testing.assert_array_equal(nb.offsets(5, (50, 50, 50)),
                                  nb.offsets(5, (50, 50, 50), periodic=(True, True, True)))


def test_order_for_distance():
    d3 = (200, 200, 50)
    assert nb.order_for_distance(1.75, d3) == 3  # CompartmentExample: FlipNeighborMaxDistance
    assert nb.max_index_for_distance(1.75, d3) == 25
    assert nb.order_for_distance(1.0, d3) == 1
    assert nb.order_for_distance(0.5, d3) == 0
    assert nb.max_index_for_distance(0.5, d3) == -1
    d2 = (100, 100, 1)
    assert nb.order_for_distance(1.45, d2) == 2  # Connectivity's depth 1.45
    assert nb.order_for_distance(1.75, d2) == 2
    assert nb.order_for_distance(2.0, d2) == 3
    assert nb.order_for_distance(np.sqrt(2.0), d2) == 2
    assert nb.order_for_distance(1.4142135, d2) == 2  # float32 comparison, as CompuCell3D
    assert nb.order_for_distance(1.414, d2) == 1
    assert nb.order_for_distance(3.0, d2) == 6


def test_check_lattice():
    nb.check_lattice(5, (12, 12, 1))
    with pytest.raises(ValueError, match="too large"):
        nb.check_lattice(1, (11, 11, 1))  # the initial table (radius 4) needs a side >= 12
    with pytest.raises(ValueError, match="too large"):
        nb.check_lattice(6, (12, 12, 1))  # order 6 grows the radius to 6: needs 18
    assert nb.cc3d_max_distance(6, (100, 100, 1)) == 6.0
    assert nb.cc3d_max_distance(2, (100, 100, 1)) == 4.0


def test_bad_arguments():
    with pytest.raises(ValueError):
        nb.offsets(0, (10, 10, 1))
    with pytest.raises(ValueError):
        nb.offsets(1, (10, 10, 1), periodic=(False, False, True))
    with pytest.raises(ValueError):
        nb.offsets(1, (10, 10))
    with pytest.raises(ValueError):
        nb.offsets(400, (5, 5, 1))  # that many shells do not exist


def test_results_are_fresh_arrays():
    a = nb.offsets(2, (30, 30, 1))
    a[0] = 99
    assert nb.offsets(2, (30, 30, 1))[0].tolist() == [1, 0, 0]


# --------------------------------------------------------------------------------------------
# special lists
# --------------------------------------------------------------------------------------------
RING = [(0, -1), (-1, -1), (-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1)]


@pytest.mark.parametrize("dims,axes", [((100, 100, 1), (0, 1)), ((100, 1, 100), (0, 2)),
                                       ((1, 100, 100), (1, 2))])
def test_ring8(dims, axes):
    r = nb.ring8_2d(dims)
    np.testing.assert_array_equal(r, _embed(RING, axes))
    # every ring position is in the 2nd-order list (CompuCell3D looks them up there)
    o2 = {tuple(v) for v in nb.offsets(2, dims)}
    assert {tuple(v) for v in r} == o2


def test_ring8_needs_2d():
    with pytest.raises(ValueError):
        nb.ring8_2d((10, 10, 10))
    # several flat axes: CompuCell3D's last test (z) wins
    np.testing.assert_array_equal(nb.ring8_2d((100, 1, 1)), _embed(RING, (0, 1)))


def test_face_offsets():
    f3 = nb.face_offsets((10, 10, 10)).tolist()
    assert f3 == [[-1, 0, 0], [0, -1, 0], [0, 0, -1], [0, 0, 1], [0, 1, 0], [1, 0, 0]]
    assert nb.face_offsets((10, 10, 1)).tolist() == [[-1, 0, 0], [0, -1, 0], [0, 1, 0],
                                                     [1, 0, 0]]
    assert nb.face_offsets((1, 10, 10)).tolist() == [[0, -1, 0], [0, 0, -1], [0, 0, 1],
                                                     [0, 1, 0]]
    c = nb.face_offsets_cc3d((55, 40, 1), periodic=(True, True, False)).tolist()
    assert c == [[-1, 0, 0], [0, -1, 0], [0, 1, 0], [1, 0, 0],
                 [54, 0, 0], [-54, 0, 0], [0, 39, 0], [0, -39, 0]]
    assert nb.face_offsets_cc3d((55, 40, 1)).tolist() == nb.face_offsets((55, 40, 1)).tolist()


# --------------------------------------------------------------------------------------------
# flat indices
# --------------------------------------------------------------------------------------------
def test_neighbor_index_interior_and_wrap():
    nx, ny, nz = 10, 8, 1
    idx = lambda x, y, z: x + nx * (y + ny * z)  # noqa: E731
    assert neighbor_index(3, 4, 0, 1, 0, 0, nx, ny, nz, False, False, False) == idx(4, 4, 0)
    assert neighbor_index(3, 4, 0, -1, -1, 0, nx, ny, nz, False, False, False) == idx(2, 3, 0)
    # NoFlux edges
    assert neighbor_index(9, 4, 0, 1, 0, 0, nx, ny, nz, False, False, False) == -1
    assert neighbor_index(0, 4, 0, -1, 0, 0, nx, ny, nz, False, False, False) == -1
    assert neighbor_index(3, 0, 0, 0, -1, 0, nx, ny, nz, False, False, False) == -1
    assert neighbor_index(3, 4, 0, 0, 0, 1, nx, ny, nz, False, False, False) == -1  # flat z
    # periodic wrap
    assert neighbor_index(9, 4, 0, 1, 0, 0, nx, ny, nz, True, False, False) == idx(0, 4, 0)
    assert neighbor_index(0, 4, 0, -2, 0, 0, nx, ny, nz, True, False, False) == idx(8, 4, 0)
    assert neighbor_index(9, 7, 0, 1, 1, 0, nx, ny, nz, True, True, False) == idx(0, 0, 0)
    assert neighbor_index(9, 7, 0, 1, 1, 0, nx, ny, nz, True, False, False) == -1
    assert neighbor_index(9, 7, 0, 1, 1, 0, nx, ny, nz, False, True, False) == -1
    assert neighbor_index(0, 0, 0, -1, -1, 0, nx, ny, nz, False, True, False) == -1
    # 3D, periodic z
    assert neighbor_index(1, 1, 4, 0, 0, 1, 5, 5, 5, False, False, True) == 1 + 5 * 1
    assert neighbor_index(1, 1, 0, 0, 0, -1, 5, 5, 5, False, False, True) == 1 + 5 * (1 + 5 * 4)


def test_big_index_arithmetic():
    """N = 70000**2 > 2**32: indices stay int64, no lattice allocated."""
    n = 70000
    last = n * n - 1
    assert last > 2**32
    got = neighbor_index(n - 1, n - 1, 0, 0, 0, 0, n, n, 1, False, False, False)
    assert got == last and isinstance(got, (int, np.integer))
    assert neighbor_index(n - 2, n - 1, 0, 1, 0, 0, n, n, 1, False, False, False) == last
    assert neighbor_index(n - 1, n - 1, 0, 1, 1, 0, n, n, 1, True, True, False) == 0
    assert neighbor_index(n - 1, n - 1, 0, 1, 0, 0, n, n, 1, True, False, False) == last - (n - 1)
    assert tuple(unravel(last, n, n)) == (n - 1, n - 1, 0)
    assert tuple(unravel(last - n, n, n)) == (n - 1, n - 2, 0)
    assert nb.flat_index(n - 1, n - 1, 0, n, n) == last
    # int32 inputs must not overflow either
    i32 = np.int32
    assert neighbor_index(i32(n - 1), i32(n - 1), i32(0), i32(0), i32(0), i32(0),
                          i32(n), i32(n), i32(1), False, False, False) == last
    # 3D beyond 2**32
    assert nb.flat_index(1999, 1999, 1999, 2000, 2000) == 2000**3 - 1
    assert tuple(unravel(2000**3 - 1, 2000, 2000)) == (1999, 1999, 1999)


@njit(cache=True)
def _all_neighbors(x, y, z, offs, nx, ny, nz, px, py, pz):
    out = np.empty(offs.shape[0], dtype=np.int64)
    for k in range(offs.shape[0]):
        out[k] = neighbor_index(x, y, z, offs[k, 0], offs[k, 1], offs[k, 2],
                                nx, ny, nz, px, py, pz)
    return out


def test_neighbor_index_inside_numba_and_unravel_roundtrip():
    dims = (7, 6, 5)
    offs = nb.offsets(3, dims)
    got = _all_neighbors(0, 5, 2, offs, *dims, True, False, True)
    for k, (dx, dy, dz) in enumerate(offs):
        y = 5 + dy
        if not 0 <= y < 6:
            assert got[k] == -1
            continue
        x, z = (0 + dx) % 7, (2 + dz) % 5
        assert got[k] == x + 7 * (y + 6 * z)
        assert tuple(unravel(got[k], 7, 6)) == (x, y, z)
