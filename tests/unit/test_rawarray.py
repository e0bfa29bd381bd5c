"""RawArray (cpm/kernels/rawarray.py): the kernels' reference-count-free array views index,
assign, wrap negative indices, give sub-views and fill exactly as numpy arrays do."""
import numpy as np
from numba import njit

from cpm.kernels.rawarray import raw_view


@njit(cache=True)
def _reads(a1, a2, a4):
    r1, r2, r4 = raw_view(a1), raw_view(a2), raw_view(a4)
    row = r2[1]                                   # sub-view of a row
    sub = r4[1, 0]                                # 2-d sub-view of a 4-d array
    return (r1[0], r1[-1], r2[1, 2], r2[-1, -1], row[3], row.shape[0], r4[1, 0, 2, 1], sub[2, 1],
            sub.shape[0], sub.shape[1], len(r2), r2.size, r4.ndim)


@njit(cache=True)
def _writes(a1, a2, b):
    r1, r2, rb = raw_view(a1), raw_view(a2), raw_view(b)
    r1[2] = 7.9                                   # float into int64: truncated like numpy
    r1[-1] += 5
    r2[0, 1] = -3
    row = r2[2]
    row[0] = 11                                   # writes through the sub-view
    rb[:] = 9                                     # fill
    return 0


def test_reads_match_numpy():
    a1 = np.arange(10, dtype=np.int64)
    a2 = np.arange(12, dtype=np.float64).reshape(3, 4)
    a4 = np.arange(2 * 3 * 4 * 2, dtype=np.float32).reshape(2, 3, 4, 2)
    got = _reads(a1, a2, a4)
    want = (a1[0], a1[-1], a2[1, 2], a2[-1, -1], a2[1][3], 4, a4[1, 0, 2, 1], a4[1, 0][2, 1], 4, 2, 3, 12, 4)
    assert got == want


def test_writes_land_in_the_numpy_array():
    a1 = np.zeros(5, dtype=np.int64)
    a2 = np.zeros((3, 2), dtype=np.int32)
    b = np.zeros((2, 3), dtype=np.uint8)
    _writes(a1, a2, b)
    assert a1.tolist() == [0, 0, 7, 0, 5]
    assert a2.tolist() == [[0, -3], [0, 0], [11, 0]]
    assert (b == 9).all()
