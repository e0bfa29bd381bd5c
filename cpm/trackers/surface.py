"""SurfaceTracker: the change of two cells' surfaces when one site changes hands (cc3d-semantics §4.2).

S(c) counts the (own site, foreign valid neighbour) pairs of cell c at the tracker's neighbour
order (``S[SURF_OFF]``; Medium's row is never written).  Copying cell ``new`` onto site ``idx``
= (x, y, z), now held by ``old``, changes them by, over the valid neighbours q of idx:

    ΔS_new = Σ (+1 if σ(q) ≠ new else −1),   ΔS_old = Σ (+1 if σ(q) == old else −1)

This one function is the rule for both users: the kernel's write path (the generated
``set_pixel``, cpm/kernels/compose.py) adds it to the cell table, and the Surface energy term
(cpm/energy/surface.py) prices it before the copy.  Integer arithmetic: the order of the sum
cannot change a result.  Inlined at numba-IR level into both callers (no call, no copy of the
state tuple).
"""
from numba import njit

from cpm.kernels.jit import OPTIONS
from cpm.kernels.state import DIMS, FIELD, PERIODIC, SURF_FLAT, SURF_MARGIN, SURF_OFF
from cpm.neighbors import interior, neighbor_index
from cpm.site_offsets import flat_at, offset_at


@njit(inline="always", **OPTIONS)
def surface_change(idx, x, y, z, new, old, S):
    """(ΔS_new, ΔS_old) of copying ``new`` onto site idx = (x, y, z), currently ``old``, read
    before the write (``S[FIELD][idx]`` is still ``old``)."""
    field = S[FIELD]
    dims = S[DIMS]
    per = S[PERIODIC]
    so = S[SURF_OFF]
    sf = S[SURF_FLAT]
    inner = interior(x, y, z, S[SURF_MARGIN], dims)
    dsn = 0
    dso = 0
    for k in range(so.shape[0]):
        if inner:
            q = idx + flat_at(sf, k, y, z)
        else:
            dx, dy, dz = offset_at(so, k, y, z)     # square or hexagonal table (cpm.site_offsets)
            q = neighbor_index(x, y, z, dx, dy, dz, dims[0], dims[1], dims[2], per[0], per[1], per[2])
            if q < 0:
                continue
        s = field[q]
        dsn += 1 if s != new else -1
        dso += 1 if s == old else -1
    return dsn, dso
