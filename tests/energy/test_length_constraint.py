"""LengthConstraint: ΔE == E(after) − E(before) (E recomputed from the lattice) in every lattice
variant (xy, xz, yz, 3D), per-cell and by-type parameters, both precisions; tracked sums and
CompuCell3D's incremental tensor against recomputation after long runs; plugin API; parser.

Tolerances: the 4.4.1+ double formula is compared at 1e-9 relative.  The ≤ 4.4.0 float32
formula rounds L to float32 (|δL| ≤ a few ulp(L) = 2^-23·L), so E = λ(L − L_T)² is compared
within λ·(2|L − L_T| + δL)·δL per cell and state, with δL = 8·2^-23·L; the 3D formula is
double in every version.
"""
import numpy as np
import pytest

from cpm.model.spec import LengthConstraintParams, PluginSpec
from cpm.cells import SX, SXX, SXY, SXZ, SYZ, VOLUME
from cpm.energy.length_constraint import (axes_3d, cubic_roots_real, inertia_tensor, semiaxes,
                                          _sums_from_lattice)
from cpm.simulation import Simulation
from steppables.facades import of
from tests.helpers import contact, fill_random_cells, make_model, volume

ULP = 2.0 ** -23


def length_plugin(by_type=None):
    return PluginSpec("LengthConstraint", LengthConstraintParams(by_type=by_type or {}))


def _sim(dims, bnd, version, seed=3, n_cells=8, block=3, by_cell=True, sampler="exact"):
    by_type = {1: (7.0, 3.0, 2.0), 2: (4.5, 1.7, 3.0)}
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0), length_plugin(by_type),
                                   contact(neighbor_order=2)], neighbor_order=2, temperature=6.0)
    sim = Simulation(model, sampler=sampler, seed=seed, cc3d_version=version)
    _fill(sim, n_cells, seed, block)
    lc = next(tk.owner for tk in sim.term_kernels if tk.name == "LengthConstraint")
    if by_cell:
        rs = np.random.RandomState(seed)
        for c in sim.cells.alive_ids()[::2]:       # half the cells per cell, the rest by type
            of(lc).setLengthConstraintData(int(c), rs.uniform(0.5, 4), rs.uniform(2, 9), rs.uniform(1, 4))
    return sim, lc


def _fill(sim, n_cells, seed, block):
    """Random boxes (extent 1 along an axis of size 1), then random per-cell volume parameters."""
    if sim.lattice.dims[2] > 1 and 1 not in sim.lattice.dims:
        fill_random_cells(sim, n_cells=n_cells, seed=seed, block=block)
        return
    if sim.lattice.dims[2] == 1:
        fill_random_cells(sim, n_cells=n_cells, seed=seed, block=block)
        return
    rs = np.random.RandomState(seed)
    dims = sim.lattice.dims
    for _ in range(n_cells):
        cid = sim.create_cell(int(rs.randint(1, sim.n_types)))
        lo = [int(rs.randint(0, n - (block if n > 1 else 1) + 1)) for n in dims]
        hi = [l + (block - 1 if n > 1 else 0) for l, n in zip(lo, dims)]
        sim.set_pixels(sim.lattice.box_indices(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]), cid)


def _energy_tol(sim, lc, cells, field_before, field_after):
    if not lc.float32 or lc.variant == 3:
        return 0.0
    tol = 0.0
    for c in cells:
        if c == 0:
            continue
        lam, tgt, _ = lc._params(c)
        for f in (field_before, field_after):
            L, _ = lc._lengths_from_sums(_sums_from_lattice(f, sim.lattice.dims, c))
            dL = 8 * ULP * max(L, 1.0)
            tol += abs(lam) * (2 * abs(L - tgt) + dL) * dL
    return tol


def _random_copies(sim, lc, rs, n=120):
    nx, ny, nz = sim.lattice.dims
    field = sim.lattice.field
    offs = sim.copy_offsets
    per = sim.lattice.periodic_arr
    done = 0
    while done < n:
        src = int(rs.randint(sim.lattice.n_sites))
        p = sim.lattice.coords(src)
        o = offs[rs.randint(len(offs))]
        q = []
        for c, d, N, pp in zip(p, o, (nx, ny, nz), per):
            c2 = int(c) + int(d)
            if pp:
                c2 %= N
            elif not 0 <= c2 < N:
                break
            q.append(c2)
        if len(q) < 3:
            continue
        tgt = int(sim.lattice.index(*q))
        new, old = int(field[src]), int(field[tgt])
        if new == old:
            continue
        yield tgt, new, old
        done += 1


CASES = [
    ((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux"), "4.8.0"),
    ((14, 13, 1), ("Periodic", "Periodic", "NoFlux"), "4.8.0"),
    ((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux"), "4.4.0"),
    ((13, 1, 14), ("NoFlux", "NoFlux", "NoFlux"), "4.2.0"),
    ((1, 14, 13), ("NoFlux", "NoFlux", "NoFlux"), "4.8.0"),
    ((1, 14, 13), ("NoFlux", "NoFlux", "NoFlux"), "3.6.1"),
    ((8, 9, 7), ("NoFlux", "NoFlux", "NoFlux"), "4.8.0"),
    ((8, 9, 7), ("Periodic", "NoFlux", "Periodic"), "4.4.0"),
]


@pytest.mark.parametrize("dims,bnd,version", CASES,
                         ids=[f"{'x'.join(map(str, d))}-{b[0]}-{v}" for d, b, v in CASES])
def test_delta_equals_total_difference(dims, bnd, version):
    sim, lc = _sim(dims, bnd, version, block=3)
    assert lc.float32 == (version <= "4.4.0")
    rs = np.random.RandomState(5)
    i = [tk.name for tk in sim.term_kernels].index("LengthConstraint")
    checked = 0
    for tgt, new, old in _random_copies(sim, lc, rs):
        before_f = sim.lattice.field.copy()
        e0 = lc.total(sim)
        dE, per_term = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        e1 = lc.total(sim)
        if not (np.isfinite(e0) and np.isfinite(e1)):
            continue                      # a degenerate 3D shape: ΔE is 0 by the NaN rule
        tol = 1e-9 * max(1.0, abs(e0), abs(e1)) + _energy_tol(sim, lc, (new, old), before_f, sim.lattice.field)
        assert per_term[i] == pytest.approx(e1 - e0, abs=tol), (tgt, new, old)
        checked += 1
    assert checked > 80


@pytest.mark.parametrize("dims,bnd", [((16, 15, 1), ("Periodic", "NoFlux", "NoFlux")),
                                      ((9, 8, 7), ("Periodic", "Periodic", "Periodic"))])
@pytest.mark.parametrize("version", ["4.8.0", "4.4.0"])
def test_tracked_sums_and_cc3d_tensor_after_long_runs(dims, bnd, version):
    sim, lc = _sim(dims, bnd, version, seed=9, n_cells=10, block=3,
                   sampler="boundary" if version == "4.8.0" else "exact")
    for _ in range(40):
        sim.sweep()
    ci = sim.cells.ci
    for c in sim.cells.alive_ids():
        s = _sums_from_lattice(sim.lattice.field, sim.lattice.dims, int(c))
        assert s[0] == ci[c, VOLUME]
        assert tuple(int(v) for v in s[1:]) == (ci[c, SX], ci[c, SX + 1], ci[c, SX + 2], ci[c, SXX],
                                                ci[c, SXX + 1], ci[c, SXX + 2], ci[c, SXY], ci[c, SXZ],
                                                ci[c, SYZ])
        if lc.cc3d_tensor and not sim.lattice.periodic_arr.any():
            np.testing.assert_allclose(lc.It[c], inertia_tensor(sim, int(c)), rtol=1e-9, atol=1e-7)


def test_cc3d_tensor_matches_exact_tensor_on_noflux():
    sim, lc = _sim((20, 18, 1), ("NoFlux",) * 3, "4.4.0", seed=2, n_cells=10, block=4)
    assert lc.cc3d_tensor
    for _ in range(60):
        sim.sweep()
    for c in sim.cells.alive_ids():
        np.testing.assert_allclose(lc.It[c], inertia_tensor(sim, int(c)), rtol=1e-9, atol=1e-8)


def test_plugin_api_and_by_type_fallback():
    sim, lc = _sim((14, 13, 1), ("NoFlux",) * 3, "4.8.0", by_cell=False)
    c = int(sim.cells.alive_ids()[0])

    class Cell:
        id = c
    api = of(lc)                                             # steppables/facades/length_constraint.py
    assert api.getLambdaLength(Cell) == 0.0 and api.getTargetLength(c) == 0.0
    api.setLengthConstraintData(Cell, 2.5, 11.0)
    assert (api.getLambdaLength(c), api.getTargetLength(c), api.getMinorTargetLength(c)) == (2.5, 11.0, 0.0)
    api.setLengthConstraintData(c, 3.0, 12.0, 4.0)
    assert api.getMinorTargetLength(Cell) == 4.0
    assert lc._params(c) == (3.0, 12.0, 4.0)
    api.setLengthConstraintData(c, 0.0, 12.0, 4.0)            # λ 0: the type's row is used
    t = int(sim.cells.ci[c, 0])
    lam_t = {1: 3.0, 2: 1.7}[t]
    assert lc._params(c)[0] == np.float32(lam_t)             # float32 in the by-type table


def test_3d_degenerate_shape_gives_zero_not_nan():
    model = make_model((9, 9, 9), plugins=[length_plugin({1: (5.0, 10.0, 1.0)})], n_types=2)
    sim = Simulation(model, sampler="exact", seed=1)
    c = sim.create_cell(1)
    sim.set_pixels([sim.lattice.index(x, 4, 4) for x in (3, 4, 5)], c)    # a line: a zero axis
    for tgt in (sim.lattice.index(6, 4, 4), sim.lattice.index(4, 5, 4), sim.lattice.index(3, 4, 4)):
        new = c if sim.lattice.field[tgt] == 0 else 0
        dE, per = sim.delta_energy(int(tgt), new)
        assert np.isfinite(dE)


def test_cubic_solver_and_semiaxes():
    rs = np.random.RandomState(0)
    for _ in range(20):
        A = rs.normal(size=(3, 3))
        M = A @ A.T + 0.1 * np.eye(3)
        Ixx, Iyy, Izz = M[0, 0], M[1, 1], M[2, 2]
        Ixy, Ixz, Iyz = M[0, 1], M[0, 2], M[1, 2]
        a1 = Ixx + Iyy + Izz
        a2 = Ixy ** 2 + Ixz ** 2 + Iyz ** 2 - Ixx * Iyy - Ixx * Izz - Iyy * Izz
        a3 = np.linalg.det(M)
        r = sorted(cubic_roots_real(-1.0, a1, a2, a3))
        np.testing.assert_allclose(r, np.linalg.eigvalsh(M), rtol=1e-9, atol=1e-9)
    # a uniform ellipse with semi-axes 6 and 3: L = 2a (sampled on the lattice, so roughly)
    model = make_model((30, 30, 1), plugins=[length_plugin()], n_types=2)
    sim = Simulation(model, sampler="exact", seed=1)
    c = sim.create_cell(1)
    xs, ys = np.meshgrid(np.arange(30), np.arange(30), indexing="ij")
    inside = ((xs - 15) / 6.0) ** 2 + ((ys - 15) / 3.0) ** 2 <= 1
    sim.set_pixels(sim.lattice.index(xs[inside], ys[inside], 0), c)
    lc = sim.term_kernels[0].owner
    L, _ = lc.lengths(sim, c)
    assert L == pytest.approx(12.0, rel=0.05)
    minor, zero, major = semiaxes(sim, c)
    assert zero == 0.0 and major == pytest.approx(6.0, rel=0.05) and minor == pytest.approx(3.0, rel=0.08)
    L3, m3 = axes_3d(*inertia_tensor(sim, c), float(sim.cells.ci[c, VOLUME]))
    assert np.isfinite(L3)


def test_parser(tmp_path):
    from tests.frontend.fe_helpers import model_xml, parse
    m = parse(model_xml(body='<Plugin Name="LengthConstraint">'
                             '<LengthEnergyParameters CellType="Body" TargetLength="20" LambdaLength="5"/>'
                             '</Plugin>'))
    p = m.plugin("LengthConstraint")
    assert p.params.by_type == {1: (20.0, 5.0, 0.0)}
    assert m.implicit[:3] == ["VolumeTracker", "CenterOfMass", "MomentOfInertia"]
    m = parse(model_xml(body='<Plugin Name="LengthConstraint"><LengthEnergyParameters CellType="Body" '
                             'TargetLength="20" LambdaLength="5" MinorTargetLength="3"/></Plugin>'))
    assert m.plugin("LengthConstraint").params.by_type[1] == (20.0, 5.0, 3.0)
    assert any("MinorTargetLength has no effect on a 2D lattice" in w for w in m.warnings)


@pytest.mark.parametrize("version", ["4.4.0", "4.8.0"])
def test_vanishing_one_pixel_cell(version):
    """The old cell's after-length is 0 (CompuCell3D divides 0 by 0 there and then sets 0)."""
    model = make_model((12, 12, 1), plugins=[length_plugin({1: (6.0, 2.0, 0.0)})], n_types=2)
    sim = Simulation(model, sampler="exact", seed=1, cc3d_version=version)
    lc = sim.term_kernels[0].owner
    c = sim.create_cell(1)
    tgt = int(sim.lattice.index(4, 4))
    sim.set_pixels([tgt], c)
    e0 = lc.total(sim)
    dE, per = sim.delta_energy(tgt, 0)
    sim.set_pixels([tgt], 0)
    assert per[0] == pytest.approx(lc.total(sim) - e0) == 0.0      # L = 0 before and after
    # a 2-pixel cell losing one: L goes from 4·sqrt(0.25/2)·... to 0
    d = sim.create_cell(1)
    sim.set_pixels([tgt, tgt + 1], d)
    e0 = lc.total(sim)
    dE, per = sim.delta_energy(tgt, 0)
    sim.set_pixels([tgt], 0)
    assert per[0] == pytest.approx(lc.total(sim) - e0, abs=1e-6) and per[0] != 0.0


def test_precision_override_keeps_the_rest_of_the_version():
    """length_constraint_float32 forces the float32 or double path; the version's other
    semantics (here 4.2.4's MCS-0 sweep and Legacy stream) stay."""
    by_type = {1: (7.0, 3.0, 2.0), 2: (4.5, 1.7, 3.0)}
    model = make_model((14, 13, 1), ("NoFlux",) * 3, [volume(target=12.0, lam=1.0), length_plugin(by_type)])
    for forced, want in ((None, True), (False, False), (True, True)):
        sim = Simulation(model, sampler="exact", seed=1, cc3d_version="4.2.4", length_constraint_float32=forced)
        lc = next(tk.owner for tk in sim.term_kernels if tk.name == "LengthConstraint")
        assert lc.float32 is want and sim.semantics.length_constraint_float32 is want
        assert sim.semantics.sweep_at_mcs0 and sim.rng_kind == "knuth"
    sim = Simulation(model, sampler="exact", seed=1, cc3d_version="4.8", length_constraint_float32=True)
    assert next(tk.owner for tk in sim.term_kernels if tk.name == "LengthConstraint").float32
    assert not sim.semantics.sweep_at_mcs0
