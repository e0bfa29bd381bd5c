"""Shared helpers for energy terms: plain-numpy lattice sums used by ``total`` energies.

Every term's ``total(sim)`` recomputes its energy from the lattice alone (not from
tracked quantities), so tests of ΔE = E(after) − E(before) check the kernels and
the trackers at once.
"""
from __future__ import annotations

import numpy as np


def neighbor_pairs(field: np.ndarray, dims, periodic, offsets: np.ndarray):
    """For every site p and offset o with a valid neighbour q: (σ(p), σ(q), offset row).

    Ordered pairs: each unordered neighbour pair appears twice (once from each end).
    A hexagonal table (k, 6, 3) is read per site class (cpm.hex_lattice.neighbor_pairs).
    """
    if np.ndim(offsets) == 3:
        from cpm.hex_lattice import neighbor_pairs as hex_neighbor_pairs
        return hex_neighbor_pairs(field, dims, periodic, offsets)
    nx, ny, nz = dims
    idx = np.arange(field.size, dtype=np.int64)
    x, y, z = idx % nx, (idx // nx) % ny, idx // (nx * ny)
    A, B, K = [], [], []
    for k, (dx, dy, dz) in enumerate(offsets):
        qx, qy, qz = x + dx, y + dy, z + dz
        ok = np.ones(field.size, dtype=bool)
        coords = []
        for c, n, per in ((qx, nx, periodic[0]), (qy, ny, periodic[1]), (qz, nz, periodic[2])):
            if per:
                c = c % n
            else:
                ok &= (c >= 0) & (c < n)
            coords.append(c)
        q = coords[0] + nx * (coords[1] + ny * coords[2])
        A.append(field[ok])
        B.append(field[q[ok]])
        K.append(np.full(int(ok.sum()), k))
    return np.concatenate(A), np.concatenate(B), np.concatenate(K)


def surfaces_from_lattice(field, dims, periodic, offsets, n_cells) -> np.ndarray:
    """S(c) = number of (own pixel, foreign valid neighbour) pairs (cc3d-semantics §4.2)."""
    a, b, _ = neighbor_pairs(field, dims, periodic, offsets)
    unlike = a != b
    return np.bincount(a[unlike], minlength=n_cells).astype(np.int64)
