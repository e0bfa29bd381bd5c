"""Neighbour shells: converting a distance (FlipNeighborMaxDistance, Contact Depth,
SurfaceTracker MaxNeighborDistance) to a neighbour order.

CompuCell3D sorts the lattice offsets by length; neighbour order n is the n-th distinct
length (cc3d-semantics §1.2).  Which lengths exist depends on how many axes the lattice
really has: with ``z = 1`` only in-plane offsets are valid (lengths 1, √2, 2, √5, √8, 3 ...),
in 3D there are more (1, √2, √3, 2, √5, √6, √8, 3 ...).  A distance ``d`` selects every
offset of length <= d, i.e. the largest order whose shell length is <= d.
"""
from __future__ import annotations

import math
from functools import lru_cache

_EPS = 1e-9


def lattice_ndim(dim: tuple[int, int, int]) -> int:
    """Number of axes longer than 1 (at least 1)."""
    return max(1, sum(1 for n in dim if n > 1))


@lru_cache(maxsize=None)
def shell_sq_lengths(ndim: int, max_sq: int = 400) -> tuple[int, ...]:
    """Sorted distinct squared lengths of non-zero integer offsets in ``ndim`` dimensions."""
    r = int(math.isqrt(max_sq))
    rng = range(-r, r + 1)
    seen: set[int] = set()
    if ndim == 1:
        seen = {a * a for a in rng}
    elif ndim == 2:
        seen = {a * a + b * b for a in rng for b in rng}
    else:
        seen = {a * a + b * b + c * c for a in rng for b in rng for c in rng}
    return tuple(sorted(s for s in seen if 0 < s <= max_sq))


def shell_distance(order: int, ndim: int) -> float:
    """Length of the offsets of neighbour order ``order`` (1-based)."""
    return math.sqrt(shell_sq_lengths(ndim)[order - 1])


def order_for_distance(d: float, ndim: int) -> int:
    """Largest neighbour order whose shell length is <= d (0 when d < 1)."""
    n = 0
    for s in shell_sq_lengths(ndim):
        if math.sqrt(s) <= d + _EPS:
            n += 1
        else:
            break
    return n
