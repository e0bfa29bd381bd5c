"""Hard cases, part 2: degenerate inertia tensors in LengthConstraint, FocalPointPlasticity links
stretched to the breaking distance and links of vanishing cells, cells wrapping across periodic
boundaries, and float32 versus float64 energy drift.  Each test's docstring states its invariant."""
import numpy as np
import pytest

from cpm.model.spec import LengthConstraintParams, PluginSpec, VolumeParams
from cpm.cells import VOLUME
from cpm.energy import focal_point_plasticity as F
from cpm.simulation import Simulation
from tests.energy.test_fpp_links import adhesive_contact
from tests.energy.test_fpp_support import check_bookkeeping, fpp_model, fpp_plugin, get_plugin, term_of
from tests.engine.test_bookkeeping import check_tracked_state
from tests.helpers import contact, fill_random_cells, make_model, volume
from tests.stability.test_hard_cases import assert_stable

NOFLUX = ("NoFlux",) * 3
PERIODIC2D = ("Periodic", "Periodic", "NoFlux")
EPS32 = 2.0 ** -24


# ------------------------------------------------------------------ LengthConstraint: degenerate tensors
def _lc_sim(dims, version, lam=4.0, target=8.0):
    model = make_model(dims, plugins=[volume("global", target=5, lam=1.0), contact(n_types=2),
                                      PluginSpec("LengthConstraint", LengthConstraintParams(by_type={1: (target, lam, 2.0)}))],
                       n_types=2, temperature=6.0, implicit=["CenterOfMass", "MomentOfInertia"])
    return Simulation(model, sampler="exact", seed=5, cc3d_version=version)


def _all_local_deltas_finite(sim, c):
    """ΔE (total and per term) is finite for every copy that gains or loses a pixel of cell c."""
    lat = sim.lattice
    idx = np.nonzero(lat.field == c)[0]
    nx, ny, nz = lat.dims
    n = 0
    for i in idx:
        x, y, z = (int(v) for v in lat.coords(i))
        dE, per = sim.delta_energy(int(i), 0)                 # lose the pixel (a vanishing copy when V = 1)
        assert np.isfinite(dE) and np.isfinite(per).all()
        n += 1
        for dx, dy, dz in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            q = (x + dx, y + dy, z + dz)
            if all(0 <= q[a] < lat.dims[a] for a in range(3)) and lat.field[lat.index(*q)] == 0:
                dE, per = sim.delta_energy(int(lat.index(*q)), c)   # gain a pixel
                assert np.isfinite(dE) and np.isfinite(per).all()
                n += 1
    return n


@pytest.mark.parametrize("version", ["4.4.0", "4.8.0"])
@pytest.mark.parametrize("dims", [(16, 16, 1), (9, 9, 9)], ids=["2D", "3D"])
@pytest.mark.parametrize("shape", ["pixel", "line"])
def test_length_constraint_degenerate_inertia(shape, dims, version):
    """A one-pixel cell (zero tensor) and a one-line cell (one zero eigenvalue): every local ΔE and its
    per-term shares are finite, and after a run the tracked sums equal recomputation with no NaN in
    any cell array.  The term's energy is finite in 2D; in 3D CompuCell3D's ellipsoid formula takes
    sqrt of a rounding-level negative radicand for a line (NaN length, reproduced on purpose), and the
    NaN guard (``_get_non_nan_energy``) replaces such an attempt's ΔE by exactly 0."""
    sim = _lc_sim(dims, version)
    c = sim.create_cell(1)
    mid = dims[0] // 2
    z = mid if dims[2] > 1 else 0
    pts = [(mid, mid, z)] if shape == "pixel" else [(x, mid, z) for x in range(2, dims[0] - 2)]
    sim.set_pixels([int(sim.lattice.index(*p)) for p in pts], c)
    lc = [tk for tk in sim.term_kernels if tk.name == "LengthConstraint"][0].owner
    e = lc.total(sim)
    assert np.isfinite(e) or (dims[2] > 1 and shape == "line")
    assert _all_local_deltas_finite(sim, c) > 0
    for _ in range(20):
        sim.sweep()
        assert np.isfinite(sim.cells.cf).all() and np.isfinite(sim.cells.cp).all()
        if dims[2] == 1:
            assert np.isfinite(lc.total(sim))
    check_tracked_state(sim)
    for name, e in sim.energy_terms().items():
        assert np.isfinite(e) or (name == "LengthConstraint" and dims[2] > 1), name


# ------------------------------------------------------------------ FPP: breaking distance, vanishing cells
def test_fpp_link_stretched_to_the_breaking_distance():
    """A link pulled past int(MaxDistance) one pixel column at a time: it exists exactly while the
    centre-of-mass distance is <= int(MaxDistance), its length and energy stay finite, and the link
    table stays consistent (both cells alive, no duplicates, per-cell lists = table) at every step."""
    sim = Simulation(fpp_model((40, 12, 1), NOFLUX, fpp_plugin(n=0)), sampler="exact", seed=2)
    a, b = sim.create_cell(1), sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(3, 5, 3, 5, 0, 0), a)
    sim.set_pixels(sim.lattice.box_indices(8, 10, 3, 5, 0, 0), b)
    plugin = get_plugin(sim)
    term = term_of(sim)
    plugin.createFocalPointPlasticityLink(a, b, 50.0, 5.0, 12.0)
    broke = False
    for x in range(11, 30):                         # b grows to the right: its COM moves away from a
        sim.set_pixels(sim.lattice.box_indices(x, x, 3, 5, 0, 0), b)
        d = abs(sim.com(b)[0] - sim.com(a)[0])
        n = plugin.getNumberOfFocalPointPlasticityLinks()
        check_bookkeeping(sim, formed_by_kernel_only=False)
        e = sim.energy_terms()["FocalPointPlasticity"]
        assert np.isfinite(e)
        if n:
            assert not broke and d <= 12.0
            assert np.isfinite(term.link_length(sim, int(term.live_links()[0])))
        else:
            broke = True
            assert d > 12.0 and e == 0.0
    assert broke


@pytest.mark.parametrize("sampler", ["exact", "boundary"])
def test_fpp_links_of_vanishing_cells(sampler):
    """Target volume 0 with strong links (MaxDistance just above contact): cells shrink, vanish and
    their links go with them; after every sweep every live link joins two live cells, there are no
    duplicates, the per-cell lists equal the table, and the FPP energy is finite."""
    fpp = fpp_plugin(n=3, ea=-20.0, maxd=4.5, lam=5.0, target=2.0, internal=True)
    model = fpp_model((30, 30, 1), NOFLUX, fpp, extra=[volume("global", target=0, lam=0.6), adhesive_contact()],
                      neighbor_order=2, temperature=12.0)
    sim = Simulation(model, sampler=sampler, seed=4)
    fill_random_cells(sim, n_cells=40, seed=2, block=3, clusters=True)
    term = term_of(sim)
    n0 = len(sim.cells.alive_ids())
    for mcs in range(40):
        sim.mcs = mcs
        sim.sweep()
        check_bookkeeping(sim)
        assert np.isfinite(sim.energy_terms()["FocalPointPlasticity"])
    assert int(term.st[F.S_SERIAL]) > 10                      # links did form
    assert len(sim.cells.alive_ids()) < n0                     # and cells vanished with theirs
    assert_stable(sim)


# ------------------------------------------------------------------ periodic wrapping
@pytest.mark.parametrize("sampler", ["exact", "boundary"])
def test_cells_wrapping_across_periodic_boundaries(sampler):
    """Cells placed across the x and y seams of a periodic lattice, linked by FPP: after a run every
    centre of mass lies in [0, N] (CompuCell3D's CenterOfMass keeps the closed box, so exactly N
    can occur and means 0) and, mod N, equals the unwrapped (circular-mean, minimum-image)
    recomputation to 1e-9 px (check_tracked_state), every link length is finite and at most half the lattice diagonal, and
    the link table stays consistent."""
    N = 24
    fpp = fpp_plugin(n=2, ea=-20.0, maxd=8.0, lam=2.0, target=4.0)
    model = fpp_model((N, N, 1), PERIODIC2D, fpp, extra=[volume("global", target=12, lam=2.0), adhesive_contact()],
                      neighbor_order=2, temperature=10.0)
    sim = Simulation(model, sampler=sampler, seed=7)
    lat = sim.lattice
    for (x0, y0) in ((N - 2, 5), (5, N - 2), (N - 2, N - 2), (N - 2, 10), (10, N - 2)):
        c = sim.create_cell(1 + (x0 + y0) % 2)
        sim.set_pixels([int(lat.index((x0 + i) % N, (y0 + j) % N, 0)) for i in range(4) for j in range(4)], c)
    term = term_of(sim)
    for mcs in range(60):
        sim.mcs = mcs
        sim.sweep()
        for c in sim.cells.alive_ids():
            com = sim.com(int(c))
            assert 0.0 <= com[0] <= N and 0.0 <= com[1] <= N, (c, com)     # CompuCell3D keeps [0, N]
        for l in term.live_links():
            d = term.link_length(sim, int(l))
            assert np.isfinite(d) and d <= N / np.sqrt(2) + 1e-6
        check_bookkeeping(sim)
    assert int(term.st[F.S_SERIAL]) > 0
    check_tracked_state(sim)
    assert_stable(sim)


# ------------------------------------------------------------------ float32 versus float64 drift
def _drift(n_evaluated, seed=3):
    """Σ ΔE of the accepted copies (per-term shares written by the kernel's trace rows) against the
    float64 recomputation E_end − E_start; also the rounding bound Σ |ΔE_Volume| · 2^-24."""
    model = make_model((48, 48, 1), PERIODIC2D, [PluginSpec("Volume", VolumeParams(mode="by_cell")), contact()],
                       temperature=8.0, neighbor_order=2, implicit=["CenterOfMass"])
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=60, seed=seed, block=5)
    for c in sim.cells.alive_ids():                           # awkward float32 parameters
        sim.cells.cp[c, 0] = np.float32(25.0 + np.pi * (c % 7))
        sim.cells.cp[c, 1] = np.float32(0.1 + np.e * (c % 3) / 7)
    vol = [i for i, tk in enumerate(sim.term_kernels) if tk.name == "Volume"][0]
    nterm = len(sim.term_out)
    buf = np.zeros((1 << 16, 10 + nterm))
    e0 = sim.total_energy()
    total, bound, evaluated, accepted = 0.0, 0.0, 0, 0
    S, TP, A = sim.S, sim.TP, sim.A
    while evaluated < n_evaluated:
        a = 0
        while True:
            st = np.zeros(4, dtype=np.int64)
            a = sim.K.sweep_exact(sim.n_attempts, a, S, TP, A, sim.rng_state, sim.term_out, buf, st)
            rows = buf[: st[2]]
            ok = rows[:, 7] == 1.0
            total += float(rows[ok, 9:9 + nterm].sum())
            bound += float(np.abs(rows[ok, 9 + vol]).sum()) * EPS32
            evaluated += int(st[1])
            accepted += int(st[0])
            if a >= sim.n_attempts:
                break
    e1 = sim.total_energy()
    V = np.bincount(sim.lattice.field, minlength=sim.cells.capacity)     # cells grow and may fragment:
    assert np.array_equal(sim.cells.ci[1:sim.cells.next_id, VOLUME], V[1:sim.cells.next_id])   # volumes only
    return total, e1 - e0, bound, evaluated, accepted


def _check_drift(n):
    """Invariant: |Σ ΔE − (E_end − E_start)| <= Σ_accepted |ΔE_Volume| · 2^-24 + 1e-9·(1 + |E|).
    Volume by_cell evaluates λ(1 + 2(V − V_T)) in float32 (as CompuCell3D); V − V_T and 1 + 2(·) are
    exact for these magnitudes, so each copy carries at most one float32 rounding of the product
    (relative 2^-24); Contact's shares are exact; the float64 sums add ~1e-16 relative per step."""
    total, diff, bound, evaluated, accepted = _drift(n)
    assert evaluated >= n and accepted > n // 20
    err = abs(total - diff)
    assert err <= bound + 1e-9 * (1 + abs(diff)), (err, bound, total, diff)
    print(f"n={n} evaluated={evaluated} accepted={accepted} sum dE={total:.9g} E_end-E_start={diff:.9g} "
          f"|error|={err:.3g} float32 bound={bound:.3g}")
    return err, bound


def test_float32_energy_drift_1e6_copies():
    _check_drift(10 ** 6)


@pytest.mark.slow
def test_float32_energy_drift_1e7_copies():
    _check_drift(10 ** 7)
