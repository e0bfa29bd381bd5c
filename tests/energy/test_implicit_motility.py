"""ImplicitMotility: ΔE = −Σ_c λ_c (d_c/|d_c|)·b_c for the old and the new cell.

The term has no total energy (the unit vector makes ΔE path-dependent: shown below), so ΔE is
checked against a plain recomputation: the centroid step d_c from the cell's pixels (unwrapped
by minimum image on periodic axes), normalised, dotted with the cell's bias vector.  The kernel
uses CompuCell3D's arithmetic (precalculateCentroid, float divisors, the invariant distance);
on these lattices (cells far smaller than half a lattice) the two agree to rounding.  Special
cases: d = 0 (no contribution), CompuCell3D's volume-1 quirk, Medium, by type vs by cell id,
the kernel gate, steering without recompiling.
"""
import math

import numpy as np
import pytest

from cpm.model.spec import ImplicitMotilityParams, PluginSpec
from cpm.cells import BIAS_VEC_X, LAMBDA_MOTILITY, TYPE, VOLUME
from cpm.kernels.compose import state_view
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, volume

GEOMS = [((26, 25, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((26, 25, 1), ("Periodic", "Periodic", "NoFlux")),
         ((12, 13, 11), ("NoFlux", "NoFlux", "NoFlux")),
         ((12, 13, 11), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-Periodic", "3D-NoFlux", "3D-Periodic"]
BY_TYPE = {1: 7.5, 2: -3.0}                 # type 3 is not listed: λ = 0


def motility(mode="by_type", by_type=None):
    return PluginSpec("ImplicitMotility", ImplicitMotilityParams(
        mode=mode, by_type=dict(BY_TYPE if by_type is None else by_type) if mode == "by_type" else {}))


def _sim(dims, bnd, mode="by_type", seed=2, n_types=4, n_cells=9):
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0), contact(n_types=n_types, neighbor_order=2),
                                   motility(mode)], n_types=n_types, neighbor_order=2, temperature=6.0,
                       implicit=("CenterOfMass",))
    sim = Simulation(model, sampler="boundary", seed=seed)
    fill_random_cells(sim, n_cells=n_cells, seed=seed, block=3)
    rs = np.random.RandomState(seed + 10)
    for c in sim.cells.alive_ids():
        sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = rs.uniform(-2, 2, size=3)   # any vector, not unit
        sim.cells.cf[c, LAMBDA_MOTILITY] = rs.uniform(-5, 5)
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "ImplicitMotility")
    col = [tk.name for tk in sim.term_kernels].index("ImplicitMotility")
    return sim, term, col


def _copies(sim, rs, n):
    """(target, new, old) of random copy attempts between different cells."""
    nx, ny, nz = sim.lattice.dims
    field = sim.lattice.field
    per = sim.lattice.periodic_arr
    offs = sim.copy_offsets
    done = 0
    while done < n:
        src = int(rs.randint(sim.lattice.n_sites))
        p = [int(v) for v in sim.lattice.coords(src)]
        o = offs[rs.randint(len(offs))]
        q = []
        for c, d, N, pp in zip(p, o, (nx, ny, nz), per):
            c2 = c + int(d)
            if pp:
                c2 %= N
            elif not 0 <= c2 < N:
                break
            q.append(c2)
        if len(q) < 3:
            continue
        tgt = int(sim.lattice.index(*q))
        new, old = int(field[src]), int(field[tgt])
        if new != old:
            yield tgt, new, old
            done += 1


def _unwrapped(sim, c, gain=None, lose=None):
    """The pixels of c (with ``gain`` added, ``lose`` removed) as float coordinates, periodic
    axes unwrapped around the tracked centroid by minimum image."""
    lat = sim.lattice
    idx = [i for i in np.nonzero(lat.field == c)[0] if i != lose]
    if gain is not None:
        idx.append(gain)
    pts = np.array(lat.coords(np.array(idx, dtype=np.int64)), dtype=float).T
    ref = np.array(sim.com(c))
    dims = np.array(lat.dims, dtype=float)
    for a in range(3):
        if lat.periodic_arr[a]:
            pts[:, a] = ref[a] + (pts[:, a] - ref[a] + dims[a] / 2) % dims[a] - dims[a] / 2
    return pts


def reference(sim, term, tgt, new, old):
    """CompuCell3D's formula from the pixels: −Σ λ (d/|d|)·b, Medium skipped."""
    e = 0.0
    for c, gain in ((old, False), (new, True)):
        if c == 0:
            continue
        before = _unwrapped(sim, c)
        after = _unwrapped(sim, c, gain=tgt) if gain else _unwrapped(sim, c, lose=tgt)
        d = after.mean(axis=0) - before.mean(axis=0)
        n = math.sqrt(float(d @ d))
        u = d / n if n != 0 else d
        e -= term.cell_lambda(sim, c) * float(u @ sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3])
    return e


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
@pytest.mark.parametrize("mode", ["by_type", "by_cell"])
def test_delta_is_the_unit_centroid_step_along_the_bias(mode, geom):
    sim, term, col = _sim(*geom, mode=mode)
    assert "com" in sim.trackers and term.mode == mode
    rs = np.random.RandomState(5)
    checked = nonzero = 0
    for tgt, new, old in _copies(sim, rs, 200):
        if old and sim.cells.ci[old, VOLUME] <= 1:
            continue                                   # CompuCell3D's 1-pixel quirk: tested below
        dE, per_term = sim.delta_energy(tgt, new)
        exp = reference(sim, term, tgt, new, old)
        assert per_term[col] == pytest.approx(exp, rel=1e-9, abs=1e-9), (tgt, new, old)
        checked += 1
        nonzero += exp != 0
        if rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert checked > 150 and nonzero > 50


def _plain(dims=(26, 25, 1), bnd=("NoFlux", "NoFlux", "NoFlux"), mode="by_cell", by_type=None):
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0), contact(n_types=4, neighbor_order=2),
                                   motility(mode, by_type)], n_types=4, neighbor_order=2,
                       implicit=("CenterOfMass",))
    sim = Simulation(model, sampler="boundary", seed=1)
    col = [tk.name for tk in sim.term_kernels].index("ImplicitMotility")
    return sim, col


def _box(sim, t, x0, x1, y0, y1, z0=0, z1=0):
    c = sim.create_cell(t)
    sim.set_pixels(sim.lattice.box_indices(x0, x1, y0, y1, z0, z1), c)
    return c


def test_hand_computed_2d_and_3d():
    # 2D: a 3x2 cell (x 4..6, y 4..5) gains (7, 4): COM (5, 4.5) -> (37/7, 31/7);
    # d = (2/7, -1/14) (|d| = sqrt(17)/14), b = (0.3, 0.8): ΔE = −λ (4·0.3 − 0.8)/sqrt(17)
    sim, col = _plain()
    c = _box(sim, 1, 4, 6, 4, 5)
    sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.3, 0.8, 0.0)
    sim.cells.cf[c, LAMBDA_MOTILITY] = 2.0
    _, per = sim.delta_energy(int(sim.lattice.index(7, 4, 0)), c)
    assert per[col] == pytest.approx(-2.0 * (4 * 0.3 - 0.8) / math.sqrt(17), rel=1e-12)
    # ... and the same cell losing (6, 5) to Medium: COM -> (4.8, 4.4), d = (-0.2, -0.1):
    # ΔE = −λ (−2·0.3 − 0.8)/sqrt(5)
    _, per = sim.delta_energy(int(sim.lattice.index(6, 5, 0)), 0)
    assert per[col] == pytest.approx(-2.0 * (-2 * 0.3 - 0.8) / math.sqrt(5), rel=1e-12)
    # the bias is used as given (not normalised): doubling it doubles ΔE
    sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.6, 1.6, 0.0)
    _, per2 = sim.delta_energy(int(sim.lattice.index(6, 5, 0)), 0)
    assert per2[col] == pytest.approx(2 * per[col], rel=1e-12)

    # 3D: a 2x2x2 cube (3..4 on each axis) gains (5, 3, 3)
    sim, col = _plain(dims=(12, 13, 11))
    c = _box(sim, 2, 3, 4, 3, 4, 3, 4)
    sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.0, 0.6, -0.8)
    sim.cells.cf[c, LAMBDA_MOTILITY] = -1.5
    # COM (3.5, 3.5, 3.5) -> ((8·3.5 + 5)/9, (8·3.5 + 3)/9, (8·3.5 + 3)/9) = (33, 31, 31)/9
    d = np.array([33, 31, 31]) / 9 - 3.5
    u = d / np.linalg.norm(d)
    _, per = sim.delta_energy(int(sim.lattice.index(5, 3, 3)), c)
    assert per[col] == pytest.approx(1.5 * float(u @ [0.0, 0.6, -0.8]), rel=1e-12)
    # a pixel exchanged between two motile cells: the sum of both shares
    c2 = _box(sim, 1, 5, 6, 3, 4, 3, 4)
    sim.cells.cf[c2, BIAS_VEC_X:BIAS_VEC_X + 3] = (1.0, 0.0, 0.0)
    sim.cells.cf[c2, LAMBDA_MOTILITY] = 4.0
    # c gains (5, 3, 3) from c2 (x 5..6): c2's COM (5.5, 3.5, 3.5) -> (39, 25, 25)/7
    d2 = np.array([(44 - 5) / 7 - 5.5, (28 - 3) / 7 - 3.5, (28 - 3) / 7 - 3.5])
    u2 = d2 / np.linalg.norm(d2)
    _, per = sim.delta_energy(int(sim.lattice.index(5, 3, 3)), c)
    exp = 1.5 * float(u @ [0.0, 0.6, -0.8]) - 4.0 * float(u2 @ [1.0, 0.0, 0.0])
    assert per[col] == pytest.approx(exp, rel=1e-12)


def test_periodic_wrap_uses_the_minimum_image():
    # a cell straddling x = 0 on a periodic axis, gaining a pixel on the far side (x = N-1):
    # it moves in −x (one pixel to the left), not by +N
    sim, col = _plain(bnd=("Periodic", "NoFlux", "NoFlux"))
    nx = sim.lattice.dims[0]
    c = sim.create_cell(1)
    sim.set_pixels([int(sim.lattice.index(x, y, 0)) for x in (0, 1) for y in (5, 6)], c)
    sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (1.0, 0.0, 0.0)
    sim.cells.cf[c, LAMBDA_MOTILITY] = 3.0
    _, per = sim.delta_energy(int(sim.lattice.index(nx - 1, 5, 0)), c)
    # COM (0.5, 5.5) -> ((0+1+0+1-1)/5, (5+6+5+6+5)/5) = (0.2, 5.4): d = (-0.3, -0.1)
    d = np.array([-0.3, -0.1])
    assert per[col] == pytest.approx(-3.0 * float(d[0] / np.linalg.norm(d)), rel=1e-9)


def test_zero_step_contributes_nothing_and_medium_is_skipped():
    sim, col = _plain()
    # a ring of 4 around (10, 10): gaining the centre leaves the centroid where it is
    c = sim.create_cell(1)
    sim.set_pixels([int(sim.lattice.index(10 + dx, 10 + dy, 0)) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))], c)
    sim.cells.cf[c, LAMBDA_MOTILITY] = 5.0
    _, per = sim.delta_energy(int(sim.lattice.index(10, 10, 0)), c)
    assert per[col] == 0.0
    # Medium gaining a pixel has no share: only the old cell's
    _, per = sim.delta_energy(int(sim.lattice.index(11, 10, 0)), 0)
    # COM (10, 10) -> (29/3, 10): d = (-1/3, 0), default bias (1, 0, 0): ΔE = −5·(−1) = 5
    assert per[col] == pytest.approx(5.0, rel=1e-12)


def test_volume_one_quirk():
    # CompuCell3D: a 1-pixel old cell's "after" centroid is (xCM, zCM, zCM)/V, so in 2D its step
    # is (0, −y, 0) taken by the invariant distance: unit (0, −1, 0) for 0 < y < ny/2
    sim, col = _plain()
    c = _box(sim, 1, 8, 8, 5, 5)
    sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.3, 0.8, 0.0)
    sim.cells.cf[c, LAMBDA_MOTILITY] = 2.0
    _, per = sim.delta_energy(int(sim.lattice.index(8, 5, 0)), 0)
    assert per[col] == pytest.approx(-2.0 * (-0.8), rel=1e-12)


def test_by_type_equals_by_cell_with_the_same_lambdas():
    rs = np.random.RandomState(3)
    a, col_a = _plain(mode="by_type")
    b, col_b = _plain(mode="by_cell")
    for sim in (a, b):
        fill_random_cells(sim, n_cells=8, seed=4, block=3)
    ids = a.cells.alive_ids()
    assert np.array_equal(ids, b.cells.alive_ids())
    for c in ids:
        v = rs.uniform(-1, 1, size=3)
        for sim in (a, b):
            sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = v
            sim.cells.cf[c, LAMBDA_MOTILITY] = 99.0           # read only by_cell
        b.cells.cf[c, LAMBDA_MOTILITY] = BY_TYPE.get(int(b.cells.ci[c, TYPE]), 0.0)
    assert {int(a.cells.ci[c, TYPE]) for c in ids} >= {1, 2, 3}
    n = 0
    for tgt, new, old in _copies(a, rs, 80):
        ea = a.delta_energy(tgt, new)[1][col_a]
        eb = b.delta_energy(tgt, new)[1][col_b]
        assert ea == eb
        n += ea != 0
    assert n > 30


def test_no_total_energy_exists():
    """Two paths to the same lattice: under a potential the ΔE sums would be equal."""
    sums = []
    for order in ((7, 4), (7, 5)), ((7, 5), (7, 4)):
        sim, col = _plain()
        c = _box(sim, 1, 4, 6, 4, 5)
        sim.cells.cf[c, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.3, 0.8, 0.0)
        sim.cells.cf[c, LAMBDA_MOTILITY] = 2.0
        s = 0.0
        for x, y in order:
            tgt = int(sim.lattice.index(x, y, 0))
            s += sim.delta_energy(tgt, c)[1][col]
            sim.set_pixels([tgt], c)
        sums.append(s)
    assert abs(sums[0] - sums[1]) > 0.1
    assert next(tk for tk in sim.term_kernels if tk.name == "ImplicitMotility").total is None


def test_gate_and_steering_reuse_the_kernel():
    sim, col = _plain(mode="by_cell")
    fill_random_cells(sim, n_cells=6, seed=2, block=3)
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "ImplicitMotility")
    K = sim.K
    tgt, new, old = next(_copies(sim, np.random.RandomState(1), 1))
    assert sim.delta_energy(tgt, new)[1][col] == 0.0 and term.active[0] == 0     # all λ 0: gate closed
    c = new or old
    sim.cells.cf[c, LAMBDA_MOTILITY] = 1.0
    assert sim.delta_energy(tgt, new)[1][col] != 0.0 and term.active[0] == 1
    sim.cells.cf[c, LAMBDA_MOTILITY] = 0.0
    sim.cells.cf[c, BIAS_VEC_X] = np.inf          # λ·inf is NaN in CompuCell3D: the gate stays open
    sim.delta_energy(tgt, new)
    assert term.active[0] == 1
    sim.cells.cf[c, BIAS_VEC_X] = 1.0
    # steering to by type (CompuCell3D's update): same arrays, same kernel
    term.steer(motility("by_type", {int(sim.cells.ci[c, TYPE]): 2.0}), sim)
    sim.refresh_params()
    assert term.mode == "by_type" and sim.K is K
    assert sim.delta_energy(tgt, new)[1][col] != 0.0


def test_state_view_passes_the_slots_com_shift_reads():
    view = state_view("cpm.energy.implicit_motility")
    for slot in ("S[DIMS]", "S[CI]", "S[CF]"):
        assert slot in view
