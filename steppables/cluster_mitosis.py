"""Division of a compartmental cell (a cluster: the cells sharing a cluster id), CompuCell3D's
``MitosisSteppable::doDirectionalMitosisOrientationVectorBasedCompartments`` (4.8).

The cluster's pixels (all compartments, in CompuCell3D's pixel-set order: x, then y, then z) are
split by the plane through the cluster's centre with normal n (the component of a flat axis
zeroed), exactly as a single cell is (steppables/mitosis.py: the same parent/child position flag
and random draw).  Each compartment i then gets one "kernel" point in each half: the half's
centre plus the compartment's offset from the old cluster centre with its component along n
halved, moved by one pixel along ±x, ±y, ±z (in that order) when it rounds to a pixel outside the
half (no such pixel: the division is abandoned, False).  The kernel pixel is the point truncated
toward zero (CompuCell3D's Point3D from doubles).  The parent half is rebuilt from the old
compartments, the child half from new cells (one per compartment, same type, in compartment
order, all in one new cluster: the next cluster id):

* kernel pixel i -> compartment i;
* every pixel of the half (in pixel-set order) goes to the nearest kernel within the attraction
  radius whose compartment holds fewer than half of its old volume (integer halving), else to
  the nearest kernel; the radius is sqrt(V_i / 2π) in 2D, ½·(3V_i/π)^(1/3) in 3D for the parent
  half and 0 for the child half (CompuCell3D never sets the child's).  Distances are keyed as in
  CompuCell3D's std::map: of equal distances the lower compartment index wins and the others are
  not considered.

``parentCell`` is the cell on parent kernel 0 after the parent half is written, ``childCell`` the
cell on child kernel 0 after the child half.  On periodic axes the pixels are first shifted so the
cluster's first pixel sits at the lattice centre and shifted back when written (the cluster centre
is then the plain mean, which is what CompuCell3D's periodic centroid gives for a cluster much
smaller than the lattice).  Pixels are written in batches that give the same final lattice as
CompuCell3D's pixel-by-pixel writes, ordered so that no compartment loses its last pixel before it
receives its new ones (CompuCell3D destroys an emptied cell only at the next copy attempt).
"""
from __future__ import annotations

import math

import numpy as np


def _c_round(v: float) -> int:
    """C's round(): halves away from zero."""
    return int(math.floor(abs(v) + 0.5)) * (1 if v >= 0 else -1)


def _mean(pixels) -> np.ndarray:
    """CompuCell3D's ``sum * (1.0 / size)`` over a pixel set (coordinates are exact integers)."""
    return np.asarray(pixels, dtype=np.float64).sum(axis=0) * (1.0 / float(len(pixels)))


def _adjust(com: np.ndarray, members: set) -> bool:
    """CompuCell3D's tryAdjustingCompartmentCOM: ``com`` rounds into ``members`` (possibly after one
    pixel along -x, +x, -y, +y, -z, +z); ``com`` is moved by that pixel."""
    pt = tuple(_c_round(v) for v in com)
    if pt in members:
        return True
    for axis in range(3):
        for step in (-1, 1):
            q = list(pt)
            q[axis] += step
            if tuple(q) in members:
                com[axis] += step
                return True
    return False


def _assign(half, kernels, radius, volumes, dims, periodic):
    """Compartment index per pixel of ``half`` (list of (x, y, z) in pixel-set order)."""
    filled = [0] * len(kernels)
    out = []
    dims_f = np.asarray(dims, dtype=np.float64)
    for p in half:
        nearest = {}                # distance -> first compartment at that distance (std::map::insert)
        within = {}
        for i, k in enumerate(kernels):
            d = np.asarray(p, dtype=np.float64) - np.asarray(k, dtype=np.float64)
            d = np.where(periodic, d - dims_f * np.round(d / dims_f), d)
            dist = math.sqrt(float(d @ d))
            nearest.setdefault(dist, i)
            if dist < radius[i]:
                within.setdefault(dist, i)
        chosen = None
        for dist in sorted(within):
            i = within[dist]
            if filled[i] < volumes[i] // 2:
                chosen = i
                break
        if chosen is None:
            chosen = nearest[min(nearest)]
        filled[chosen] += 1
        out.append(chosen)
    return out


def divide_cluster(ms, cluster_id: int, nx: float, ny: float, nz: float) -> bool:
    """Divide cluster ``cluster_id`` by the plane of normal (nx, ny, nz); ``ms`` is the
    steppables' MitosisSteppable (its run, random stream and position flag).  True when divided."""
    session, sim = ms._session, ms._sim
    if sim.hexagonal:
        raise NotImplementedError("cluster division on the hexagonal lattice is not implemented yet")
    ms.parentCell = None
    ms.childCell = None
    from cpm.cells import TYPE, VOLUME
    from cpm.trackers.pixel import cell_pixels
    ci = sim.cells.ci
    ids = sim.cells.alive_ids()
    comps = [int(c) for c in ids[ci[ids, 1] == int(cluster_id)]] if len(ids) else []
    dims = np.array([int(d) for d in sim.lattice.dims], dtype=np.int64)
    periodic = ms._periodic
    v = np.array([nx, ny, nz], dtype=np.float64) * (dims != 1)
    if not comps:
        return False
    volumes = [int(ci[c, VOLUME]) for c in comps]
    own = [np.asarray(cell_pixels(sim, c), dtype=np.int64).reshape(-1, 3) for c in comps]
    shift = (np.zeros(3, dtype=np.int64))
    allpix = np.concatenate(own)
    allpix = allpix[np.lexsort((allpix[:, 2], allpix[:, 1], allpix[:, 0]))]
    if periodic.any():
        shift = (allpix[0] - dims // 2) * periodic
        own = [(p - shift) % dims for p in own]
        allpix = (allpix - shift) % dims
        allpix = allpix[np.lexsort((allpix[:, 2], allpix[:, 1], allpix[:, 0]))]
        before = [_mean(p) for p in own]
    else:
        before = [p.sum(axis=0).astype(np.float64) / float(len(p)) for p in own]    # xCM / (double) volume
    if not v.any():
        return False
    n = v / math.sqrt(float(v @ v))
    com = _mean(allpix)
    d = -float(com @ n)
    flag = ms.parentChildPositionFlag
    less_than = False if flag < 0 else (ms._ratio(ms._rng) < 0.5) if flag == 0 else True
    xyz = allpix.astype(np.float64)
    side = n[0] * xyz[:, 0] + n[1] * xyz[:, 1] + n[2] * xyz[:, 2] + d
    to_child = side <= 0.0 if less_than else side > 0.0
    parent_half = [tuple(int(c) for c in p) for p in allpix[~to_child]]
    child_half = [tuple(int(c) for c in p) for p in allpix[to_child]]
    if not parent_half or not child_half:
        return False                # CompuCell3D: a NaN centre of the empty half, no kernel fits
    parent_com, child_com = _mean(parent_half), _mean(child_half)
    offsets = [(b - com) + ((b - com) @ n) * n * (0.5 - 1) for b in before]
    flat3d = bool((dims > 1).all())
    radius_parent = [0.5 * (3 * V / math.pi) ** (1 / 3.0) if flat3d else math.sqrt(V / (2 * math.pi))
                     for V in volumes]
    parent_after = [parent_com + o for o in offsets]
    child_after = [child_com + o for o in offsets]
    pset, cset = set(parent_half), set(child_half)
    for i in range(len(comps)):
        if not _adjust(parent_after[i], pset) or not _adjust(child_after[i], cset):
            return False
    trunc = lambda c: tuple(int(math.trunc(v)) for v in c)          # noqa: E731  Point3D(double, ...)
    pk = [trunc(c) for c in parent_after]
    ck = [trunc(c) for c in child_after]
    # the writes, in CompuCell3D's order: parent kernels, parent half, child kernels, child half
    p_of = _assign(parent_half, pk, radius_parent, volumes, dims, periodic)
    c_of = _assign(child_half, ck, [0.0] * len(comps), volumes, dims, periodic)
    child_cluster = sim.cells.next_cluster
    children = []
    for i, c in enumerate(comps):
        cid = sim.create_cell(int(ci[c, TYPE]), cluster_id=child_cluster)
        session.inventory.created(cid)
        children.append(cid)
        ci = sim.cells.ci                                            # the table may have grown
    phase1 = {}
    for i, k in enumerate(pk):
        phase1[k] = comps[i]
    for p, i in zip(parent_half, p_of):
        phase1[p] = comps[i]
    phase2 = {}
    for i, k in enumerate(ck):
        phase2[k] = children[i]
    for p, i in zip(child_half, c_of):
        phase2[p] = children[i]
    final = dict(phase1)
    final.update(phase2)
    _write(session, sim, final, shift, dims)
    ms.parentCell = session.inventory.view(phase1[pk[0]])
    ms.childCell = session.inventory.view(phase2[ck[0]])
    return True


def _write(session, sim, final: dict, shift, dims) -> None:
    """Apply ``final`` ({shifted pixel: cell id}) in per-cell batches, each batch only when it
    leaves every cell still waiting for pixels at least one pixel."""
    nx, ny = int(dims[0]), int(dims[1])
    field = sim.lattice.field
    batches: dict[int, list[int]] = {}
    for p, cid in final.items():
        q = (np.asarray(p, dtype=np.int64) + shift) % dims
        batches.setdefault(cid, []).append(int(q[0] + nx * (q[1] + ny * q[2])))
    pending = {cid: np.array(sorted(idx), dtype=np.int64) for cid, idx in batches.items()}
    pending = {cid: idx[field[idx] != cid] for cid, idx in pending.items()}
    pending = {cid: idx for cid, idx in pending.items() if len(idx)}
    from cpm.cells import VOLUME
    while pending:
        progressed = False
        for cid in list(pending):
            idx = pending[cid]
            owners, lost = np.unique(field[idx], return_counts=True)
            unsafe = any(o != 0 and o != cid and o in pending and int(sim.cells.ci[o, VOLUME]) == int(n)
                         for o, n in zip(owners.tolist(), lost.tolist()))
            if unsafe:
                continue
            session.cell_field.set_indices(idx, cid)
            del pending[cid]
            progressed = True
        if not progressed:
            raise RuntimeError("cluster division: the compartments' new pixels form a cycle in which each "
                               "would lose its last pixel before receiving new ones (not implemented yet)")
