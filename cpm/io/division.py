"""CompuCell3D's C++ MitosisSteppable as RandomBlobInitializer uses it: ``doDirectionalMitosisAlongMinorAxis``.

Engine-side (no session, no steppable objects): the cell's pixels are split by the plane through
its centre of mass that contains its minor axis (normal = the inertia tensor's semimajor vector);
with parentChildPositionFlag 0 (the C++ default) one ratio draw of the division generator (a
fresh generator seeded with the run's seed) picks which side becomes the child: ratio < 0.5 →
pixels with n·p + d <= 0, else those with n·p + d > 0.  The child is a new cell of type 0 made
from its first pixel in x, y, z order.  On periodic axes the pixels are shifted so the first one
sits at the lattice centre before the split (CompuCell3D's getShiftVector/shiftCellPixels).

The orientation vectors follow CompuCell3D's getOrientationVectorsMitosis2D_xy/xz/yz and 3D (the
same rules as steppables/mitosis.py, which documents the quirks kept: a diagonal 2D tensor takes
its special branch; a 3D tensor with zero xz and yz products gives NaN and no division).
"""
from __future__ import annotations

import numpy as np

from cpm.io.field_builder import Stream
from cpm.trackers.pixel import cell_pixels


def division_stream(sim) -> Stream:
    return Stream(sim, sim.seed)


def _plane(dims):
    """2D: the lattice plane (0: xy, 1: xz, 2: yz) by the first flat axis in x, y, z order."""
    return 2 if dims[0] == 1 else 1 if dims[1] == 1 else 0 if dims[2] == 1 else None


def orientation(p: np.ndarray, plane):
    """(semiminor, semimajor) vectors of pixels ``p`` ((n, 3) float) as CompuCell3D's
    MitosisSteppable computes them (``plane``: the 2D lattice plane 0 xy / 1 xz / 2 yz, None in 3D),
    or None where CompuCell3D gets none (a NaN component of a 3D eigenvector)."""
    r = p - p.sum(axis=0) * (1.0 / len(p))
    if plane is not None:
        # the lattice plane's two axes (a, b) and the 2x2 tensor [[Σb², −Σab], [−Σab, Σa²]]
        a_ax, b_ax = {0: (0, 1), 1: (0, 2), 2: (1, 2)}[plane]
        a, b = r[:, a_ax], r[:, b_ax]
        i00, i01, i11 = (b * b).sum(), -(a * b).sum(), (a * a).sum()
        lmax = 0.5 * (i00 + i11) + 0.5 * np.sqrt((i00 - i11) ** 2 + 4.0 * i01 * i01)
        v = np.zeros(3)
        if i01 != 0.0:
            v[a_ax], v[b_ax] = i01, lmax - i00
            v /= np.sqrt(v @ v)
        elif i00 > i11:
            v[b_ax] = 1.0
        else:
            v[a_ax] = 1.0
        major = np.zeros(3)
        major[a_ax], major[b_ax] = -v[b_ax], v[a_ax]
        return v, major
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    inertia = np.array([[(y * y + z * z).sum(), -(x * y).sum(), -(x * z).sum()],
                        [-(x * y).sum(), (x * x + z * z).sum(), -(y * z).sum()],
                        [-(x * z).sum(), -(y * z).sum(), (x * x + y * y).sum()]])
    roots = np.linalg.eigvalsh(inertia)
    vecs = []
    with np.errstate(all="ignore"):
        for lam in roots:
            i = inertia
            vx = (i[0, 2] * (i[1, 1] - lam) - i[1, 2] * i[0, 1]) / (i[1, 2] * (i[0, 0] - lam) - i[0, 1] * i[0, 2])
            vz = (i[0, 2] * vx + i[1, 2]) / (lam - i[2, 2])
            if np.isnan(vx) or np.isnan(vz):
                return None
            vecs.append((vx, 1.0, vz))
        s = roots.sum()
        axes = [np.sqrt((2.5 / len(p)) * (s - 2.0 * roots[k])) for k in range(3)]
    order = sorted(range(3), key=lambda k: (axes[k], k))
    return np.array(vecs[order[0]], dtype=np.float64), np.array(vecs[order[2]], dtype=np.float64)


def semimajor_vector(p: np.ndarray, plane) -> np.ndarray:
    """The semimajor vector of pixels ``p`` ((n, 3) float), or zeros where CompuCell3D gets none."""
    o = orientation(p, plane)
    return np.zeros(3) if o is None else o[1]


def divide_along_minor_axis(sim, cid: int, stream: Stream):
    """Split cell ``cid``; returns the child's id or None (no orientation, or an empty side)."""
    dims = np.array(sim.lattice.dims, dtype=np.int64)
    periodic = np.array([bool(p) for p in sim.lattice.periodic_arr])
    xyz = np.asarray(cell_pixels(sim, cid), dtype=np.int64).reshape(-1, 3)       # x, y, z order
    if len(xyz) == 0:
        return None
    shift = None
    work = xyz
    if periodic.any():
        shift = (xyz[0] - dims // 2) * periodic
        work = (xyz - shift) % dims
        work = work[np.lexsort((work[:, 2], work[:, 1], work[:, 0]))]
    p = work.astype(np.float64)
    n = semimajor_vector(p, _plane(tuple(dims)))
    if not n.any():
        return None
    with np.errstate(all="ignore"):                 # an infinite component: NaN sides, no child (as CompuCell3D)
        n = n / np.sqrt(n @ n)
    com = p.sum(axis=0) * (1.0 / len(p)) if shift is not None else p.sum(axis=0) / float(np.float32(len(p)))
    d = -(com[0] * n[0] + com[1] * n[1] + com[2] * n[2])             # CompuCell3D's sums, in its order
    with np.errstate(all="ignore"):
        side = p[:, 0] * n[0] + p[:, 1] * n[1] + p[:, 2] * n[2] + d
        less_than = stream.ratio() < 0.5
        child = work[side <= 0.0] if less_than else work[side > 0.0]
    if len(child) == 0:
        return None
    if shift is not None:
        child = (child + shift) % dims
    child = child[np.lexsort((child[:, 2], child[:, 1], child[:, 0]))]
    new = sim.create_cell(0)
    sim.set_pixels(sim.lattice.index(child[:, 0], child[:, 1], child[:, 2]), new)
    return new
