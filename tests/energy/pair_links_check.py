"""The ΔE check shared by the Elasticity and Plasticity tests (cpm/energy/pair_links.py).

ΔE is compared with E(after) − E(before) over the links of the two cells listed *before* the copy (Plasticity's
tracker re-links after every copy; the energy of an attempt is that of the pre-copy links), with
E = Σ_pairs λ(L − L0)² (L < maxLength; a vanished cell's links count 0) from the tracked COMs, on
attempts where CompuCell3D's formula is that difference: the two cells are not linked and the
gaining cell has more than one pixel.  Where new lists old: CompuCell3D adds old's entry in new's list
again with the distances left from the previous entry; checked against that rule in double.

Tolerance: the kernel works in float32 as CompuCell3D (COMs, lengths, the sum).  A float32
coordinate below D (the largest lattice side) is off by at most D·2⁻²⁴, so a length or length
change by at most 4·D·2⁻²⁴ ≈ 2.4e-7·D, each link's term by λ(2|L − L0| + |ΔL| + 1)·2.4e-7·D, and
the float32 sum adds 2⁻²³ of the running |sum| per term.  The bound used is 4 times their sum.

A cell spread over more than half an axis (fragments of overwritten boxes) has no well-defined
centre: CompuCell3D's ``precalculateCentroid`` (ΔE; it shifts and wraps on every axis, NoFlux
ones too) and its tracked centre of mass (E after the copy) then disagree; and where a length lies at distInvariantCM's wrap threshold
(points about half a periodic axis apart) the kernel's float32 centre and the test's double one
fall on different sides of it (a jump of about one lattice period).  Such attempts are skipped and
counted (``ill``).
"""
import pytest

from cpm.cells import ALIVE, VOLUME, XCM
from cpm.energy.focal_point_plasticity import _precalc, dist_inv
from cpm.energy.pair_links import C_LOCAL, C_LOCAL_MAX, G_LAM, G_MAX, G_TGT
from tests.helpers import random_copy

import numpy as np


def length(sim, a, b):
    va, vb = float(sim.cells.ci[a, VOLUME]), float(sim.cells.ci[b, VOLUME])
    pa, pb = sim.cells.cf[a, XCM:XCM + 3] / va, sim.cells.cf[b, XCM:XCM + 3] / vb
    return float(dist_inv(pa[0], pa[1], pa[2], pb[0], pb[1], pb[2], sim.lattice.dims_arr, sim.lattice.periodic_arr))


def snapshot(links):
    """{cell: [(neighbour, λ, L0, maxLength), ...]} in list order, as the energy reads them."""
    out = {}
    for a in range(1, links.nb.shape[0]):
        row = []
        for k, n in enumerate(links.entries(a)):
            if links.cfg[C_LOCAL]:
                mx = float(links.mxl[a, k]) if links.cfg[C_LOCAL_MAX] else np.inf
                row.append((n, float(links.lam[a, k]), float(links.tgt[a, k]), mx))
            else:
                row.append((n, float(links.gl[G_LAM]), float(links.gl[G_TGT]), float(links.gl[G_MAX])))
        if row:
            out[a] = row
    return out


def total_over(sim, snap, owners):
    """E of the listed links of ``owners``, each length measured from its owner (CompuCell3D's
    distInvariantCM is not symmetric for points more than about half a periodic axis apart)."""
    ci = sim.cells.ci
    e = 0.0
    for a in owners:
        for n, lam, l0, mx in snap.get(a, []) if a else []:
            if not (ci[a, ALIVE] and ci[n, ALIVE] and ci[a, VOLUME] and ci[n, VOLUME]):
                continue
            d = length(sim, a, n)
            if d < mx:
                e += lam * (d - l0) ** 2
    return e


def quirk_reference(sim, snap, tgt, new, old):
    """CompuCell3D's loop (double) for a copy between two linked cells; (ΔE, tolerance scale)."""
    pairs = [(o, r[0]) for o in (old, new) for r in snap.get(o, [])]
    before = {p: length(sim, *p) for p in pairs}
    if _ill(sim, snap, tgt, new, old):                       # applies the copy
        return None, None
    after = {p: length(sim, *p) for p in pairs}
    e, scale, lb, dl = 0.0, 0.0, 0.0, 0.0
    for owner in (old, new):
        vol = int(sim.cells.ci[owner, VOLUME]) + (1 if owner == old else -1)      # pre-copy volume
        for n, lam, l0, mx in snap.get(owner, []):
            if not (owner == new and n == old):
                lb = before[(owner, n)]
                dl = after[(owner, n)] - lb
            if lb < mx:
                e += lam * dl * (2 * (lb - l0) + dl) if vol > 1 else -lam * (lb - l0) ** 2
                scale += lam * (2 * abs(lb - l0) + abs(dl) + 1) + abs(e)
    return e, scale


def _precalc_com(sim, c, tgt, inc):
    """CompuCell3D's precalculateCentroid of cell c gaining (1) / losing (-1) site tgt, / (V + inc)."""
    V = int(sim.cells.ci[c, VOLUME])
    p = [float(v) for v in sim.lattice.coords(tgt)]
    return np.array([_precalc(sim.cells.cf[c, XCM + a], V, p[a], inc, int(sim.lattice.dims[a])) / (V + inc)
                     for a in range(3)])


def _at_threshold(sim, snap, owners):
    """Some link of ``owners`` changes length by more than 1e-3 when its owner's centre is rounded to float32."""
    for a in owners:
        if not a or not sim.cells.ci[a, VOLUME]:
            continue
        pa = sim.cells.cf[a, XCM:XCM + 3] / sim.cells.ci[a, VOLUME]
        p32 = pa.astype(np.float32).astype(np.float64)
        for n, *_ in snap.get(a, []):
            if not sim.cells.ci[n, VOLUME]:
                continue
            pn = sim.cells.cf[n, XCM:XCM + 3] / sim.cells.ci[n, VOLUME]
            d = [float(dist_inv(p[0], p[1], p[2], pn[0], pn[1], pn[2], sim.lattice.dims_arr, sim.lattice.periodic_arr))
                 for p in (pa, p32)]
            if abs(d[0] - d[1]) > 1e-3:
                return True
    return False


def _ill(sim, snap, tgt, new, old):
    """Apply the copy (already decided) and say whether the attempt is ill-conditioned (module doc)."""
    pre = {c: _precalc_com(sim, c, tgt, inc) for c, inc in ((new, 1), (old, -1))
           if c and sim.cells.ci[c, VOLUME] + inc > 0}
    bad = _at_threshold(sim, snap, (old, new))
    sim.set_pixels([tgt], new)
    return bad or _at_threshold(sim, snap, (old, new)) or any(
        np.abs(v - sim.cells.cf[c, XCM:XCM + 3] / sim.cells.ci[c, VOLUME]).max() > 1e-6 for c, v in pre.items())


def check(sim, term, col, n=160, seed=11):
    """Random attempts (about half applied, half of those undone); returns (plain, linked, ill) counts."""
    rs = np.random.RandomState(seed)
    links = term.links
    D = float(max(sim.lattice.dims))
    plain = quirk = ill = 0
    while plain + quirk < n:
        c = random_copy(sim, rs)
        if c is None:
            continue
        src, tgt = c
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old or (new != 0 and sim.cells.ci[new, VOLUME] <= 1):
            continue                     # CompuCell3D's V <= 1 test on the gaining cell (pair_links doc)
        # new lists old: CompuCell3D's quirk in new's loop (Plasticity's lists need not be symmetric)
        linked = new != 0 and old != 0 and links.position(new, old) >= 0
        if linked and sim.cells.ci[old, VOLUME] <= 1:
            continue
        snap = snapshot(links)
        _, per_term = sim.delta_energy(tgt, new)
        got = float(per_term[col])
        if linked:
            expect, scale = quirk_reference(sim, snap, tgt, new, old)
            if expect is None:
                ill += 1
            else:
                assert got == pytest.approx(expect, abs=4 * 2.4e-7 * D * scale), ("linked", tgt, new, old)
                quirk += 1
        else:
            scale = sum(lam * (2 * abs(length(sim, o, r) - l0) + 2)
                        for o in (old, new) if o for r, lam, l0, _ in snap.get(o, []))
            e0 = total_over(sim, snap, (old, new))
            if _ill(sim, snap, tgt, new, old):
                ill += 1
            else:
                e1 = total_over(sim, snap, (old, new))
                tol = 4 * (2.4e-7 * D * scale + 2.0 ** -23 * (abs(e0) + abs(e1)))
                assert got == pytest.approx(e1 - e0, abs=tol), ("plain", tgt, new, old)
                plain += 1
        if rs.rand() < 0.5 and (old == 0 or sim.cells.ci[old, VOLUME] > 0):
            sim.set_pixels([tgt], old)   # undo half of them: the state wanders, cells keep their size
    return plain, quirk, ill
