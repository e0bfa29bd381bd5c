"""The boundary sampler's set of active (site, copy offset) pairs, in memory proportional to the
boundary plus one int per site (not to sites x offsets).

Arrays (slots of the state tuple ``S``, cpm/kernels/state.py), all of one index type ``idx_t``
(int32, int64 once sites x offsets reach 2**31 - 1):

- ``plist[cap]`` (PAIR_LIST): the active pair codes ``e = site * nk + k`` in sampling order,
  ``plist[:count[0]]`` in use.  The order is that of the former dense layout exactly (append on
  insert, swap-with-last on removal), so the random stream picks the same pairs.
- ``rows[R, nk + 2]`` (PAIR_POS): one row per *boundary site* (a site with at least one active
  pair): columns ``0..nk-1`` the position in ``plist`` of (site, k) or -1, column ``nk`` the
  site, column ``nk + 1`` how many of its pairs are active (> 0 while the row is live).  A row
  whose count drops to 0 is freed: column ``nk`` then links the free rows.
- ``site_row[N]`` (PAIR_ROW_OF): the row of each site, -1 where it has none: one int per
  site (the size of the cell field), against 2 nk ints per site of the former dense layout
  (a hash table keyed by site measured 1.3-1.6x slower sweeps on the 2D peer scene).  Size 0:
  no pair set (the exact sampler).
- ``count`` int64[6] (PAIR_COUNT): [0] active pairs, [1] rows handed out so far (high-water
  mark), [2] head of the free-row list (-1), [3] live rows, [4] attempts left in an MCS the
  kernel paused for room (-1: none), [5] 1 in the dense layout.

Dense layout: where one row for every site costs at most ``DENSE_LIMIT`` bytes (2D lattices of
up to ~1.7 million sites), every site has its row from the start (``site_row[s] = s``, rows never
allocated or freed, the list at its full N nk) and no row-number load: the compact layout's
dependent load of ``site_row`` measured 0.70-0.85x the MCS/s of the 2D peer scene (a cache miss
on large lattices).  Same positions, same sampling order in both layouts.

The kernels never reallocate: before each pixel write they check that one more write fits
(``2 nk`` pairs and ``nk + 1`` rows, the most one write can add) and otherwise return to
Python, which grows the arrays (``PairSet.grow``) and calls again; the pause sits before any
random draw, so a paused and resumed sweep draws exactly what an uninterrupted one draws.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.kernels.jit import OPTIONS

FIRST_ROWS = 256            # rows of a fresh compact set (grown by doubling)
DENSE_LIMIT = 128 * 1024 ** 2   # bytes: the dense layout up to this size (2D lattices to ~1700^2)


class PairSet:
    """The arrays above for a lattice of ``n_sites`` and ``nk`` copy offsets; ``active`` False
    (exact sampler): zero-size arrays that no kernel touches."""

    def __init__(self, n_sites: int, nk: int, active: bool = True):
        self.nk = nk
        self.idx_t = np.int32 if n_sites * nk < 2 ** 31 - 1 else np.int64
        isz = np.dtype(self.idx_t).itemsize
        self.dense = active and n_sites * (2 * nk + 3) * isz <= DENSE_LIMIT
        self.count = np.array([0, 0, -1, 0, -1, int(self.dense)], dtype=np.int64)
        if self.dense:
            self.rows = np.full((n_sites, nk + 2), -1, dtype=self.idx_t)
            self.rows[:, nk] = np.arange(n_sites)
            self.rows[:, nk + 1] = 0
            self.plist = np.empty(n_sites * nk, dtype=self.idx_t)
            self.site_row = np.arange(n_sites, dtype=self.idx_t)
            self.count[1] = n_sites
            return
        rows = FIRST_ROWS if active else 0
        self.rows = np.empty((rows, nk + 2), dtype=self.idx_t)
        self.plist = np.empty(rows * nk, dtype=self.idx_t)
        self.site_row = np.full(n_sites if active else 0, -1, dtype=self.idx_t)

    def nbytes(self) -> int:
        return self.rows.nbytes + self.plist.nbytes + self.site_row.nbytes + self.count.nbytes

    def grow(self, pairs: int = 0, rows: int = 0) -> None:
        """Make room for one more pixel write, or for ``pairs`` active pairs and ``rows`` rows."""
        nk, c = self.nk, self.count
        pairs = max(pairs, int(c[0]) + 2 * nk)
        rows = max(rows, int(c[3]) + nk + 1)
        if pairs > self.plist.shape[0]:
            new = np.empty(max(pairs, 2 * self.plist.shape[0]), dtype=self.idx_t)
            new[: c[0]] = self.plist[: c[0]]
            self.plist = new
        if rows > self.rows.shape[0]:
            hw = int(c[1])
            new = np.empty((max(rows, 2 * self.rows.shape[0]), nk + 2), dtype=self.idx_t)
            new[:hw] = self.rows[:hw]
            self.rows = new

    def row_of(self, site: int) -> int:
        """The row of ``site``, -1 if it has none (tests)."""
        return int(self.site_row[site]) if self.site_row.shape[0] else -1

    def positions(self) -> dict:
        """{pair code: position in plist} of every active pair, read from the rows (tests)."""
        nk, hw = self.nk, int(self.count[1])
        out = {}
        for r in range(hw):
            if self.rows[r, nk + 1] > 0:
                site = int(self.rows[r, nk])
                for k in range(nk):
                    p = int(self.rows[r, k])
                    if p >= 0:
                        out[site * nk + k] = p
        return out


# ---------------------------------------------------------------- kernel side (IR-inlined)
@njit(inline="always", **OPTIONS)
def has_room(plist, rows, count, nk):
    """One more pixel write fits (it adds at most 2 nk pairs and nk + 1 rows); always true
    without a pair set (exact sampler)."""
    if rows.shape[0] == 0:
        return True
    if count[5] != 0:                      # dense: every site has its row
        return plist.shape[0] - count[0] >= 2 * nk
    return plist.shape[0] - count[0] >= 2 * nk and rows.shape[0] - count[3] > nk


@njit(inline="always", **OPTIONS)
def set_pair(site, k, nk, active, plist, rows, site_row, count):
    """Make pair (site, k) a member (``active``) or not: O(1), appended on insert, swapped
    with the last member on removal (the sampling order of plist).  Dense: a site's row is the
    site (no dependent load of site_row: a cache miss on large lattices)."""
    dense = count[5] != 0
    r = site if dense else site_row[site]
    if active:
        if r < 0:                          # the site's first active pair: a row for it
            r = count[2]
            if r >= 0:
                count[2] = rows[r, nk]
            else:
                r = count[1]
                count[1] = r + 1
            for j in range(nk):
                rows[r, j] = -1
            rows[r, nk] = site
            rows[r, nk + 1] = 0
            site_row[site] = r
            count[3] += 1
        elif rows[r, k] >= 0:
            return
        n = count[0]
        plist[n] = site * nk + k
        rows[r, k] = n
        rows[r, nk + 1] += 1
        count[0] = n + 1
    elif r >= 0:
        p = rows[r, k]
        if p < 0:
            return
        n = count[0] - 1
        last = plist[n]
        plist[p] = last
        ls = last // nk
        rows[ls if dense else site_row[ls], last - ls * nk] = p
        rows[r, k] = -1
        count[0] = n
        left = rows[r, nk + 1] - 1
        rows[r, nk + 1] = left
        if left == 0 and not dense:        # compact: no active pair left, free the row
            site_row[site] = -1
            rows[r, nk] = count[2]
            count[2] = r
            count[3] -= 1
