"""FocalPointPlasticity ΔE equals E(after) − E(before) for elastic attempts (no link forms),
with E = Σ law(length) recomputed from the centres of mass, in 2D and 3D, NoFlux and
periodic, type mode, <Local/> mode and a custom LinkConstituentLaw, with regular links,
internal links and anchors.

Tolerance (float32, as CompuCell3D): the kernel rounds COMs to float32 (error ≤ N·ε/2 per
coordinate, ε = 2⁻²⁴), distances and the law to float32; for one link the energy error is
below ≈ 7.5·ε·λ(d + L0 + N)², before and after, so each attempt is checked to
32·ε·Σ_links λ(d + L0 + N)² over the links of the two cells (plus 1e-9 for the double sums).
"""
import zlib

import numpy as np
import pytest

from cpm.cells import VOLUME
from cpm.energy import focal_point_plasticity as F
from cpm.simulation import Simulation
from tests.energy.test_fpp_support import EPS32, fpp_model, fpp_plugin, get_plugin, term_of, well_inside_half_box
from tests.helpers import fill_random_cells, volume

GEOMS = [((24, 22, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((24, 22, 1), ("Periodic", "Periodic", "NoFlux")),
         ((14, 13, 12), ("NoFlux", "NoFlux", "NoFlux")),
         ((14, 13, 12), ("Periodic", "NoFlux", "Periodic"))]

MODES = {
    "type": dict(),
    "local": dict(local=True),
    "custom-law": dict(law="k*Lambda*(Length-TargetLength)^2 + 0.5*Lambda*abs(Length-TargetLength)",
                       law_vars={"k": 0.7}),
    "local-custom": dict(local=True, law="Lambda*sqrt(1+(Length-TargetLength)^2)"),
}


def _link_randomly(sim, rs, n_links=14):
    """Regular links between cells of different clusters, internal links inside clusters,
    anchors near cells; only pairs well inside half the periodic box (distInvariantCM is
    an approximate minimum image)."""
    plugin = get_plugin(sim)
    ids = [int(c) for c in sim.cells.alive_ids()]
    ci = sim.cells.ci
    made = 0
    for _ in range(200):
        a, b = (int(v) for v in rs.choice(ids, 2, replace=False))
        if not well_inside_half_box(sim, a, b):
            continue
        lam, L0 = rs.uniform(0.5, 5), rs.uniform(0, 6)
        if ci[a, 1] == ci[b, 1]:
            plugin.createInternalFocalPointPlasticityLink(a, b, lam, L0, 1e5)
        else:
            plugin.createFocalPointPlasticityLink(a, b, lam, L0, 1e5)
        made += 1
        if made == n_links:
            break
    for c in ids[::3]:
        x, y, z = sim.com(c)
        plugin.createAnchor(c, rs.uniform(0.5, 3), rs.uniform(0, 3), 1e5, x + rs.uniform(-2, 2),
                            y + rs.uniform(-2, 2), z)


def _tolerance(sim, cells):
    t = term_of(sim)
    n = max(sim.lattice.dims)
    s = 0.0
    for c in cells:
        if c == 0:
            continue
        for kind in range(3):
            l = int(t.head[c, kind])
            while l >= 0:
                lam = max(abs(float(t.lf[l, F.F_LAM])), float(np.abs(t.tabf[..., F.T_LAM]).max()))
                s += lam * (t.link_length(sim, l) + abs(float(t.lf[l, F.F_L0])) + 10 + n) ** 2
                l = int(F._next(t.li, l, c))
    return 32 * EPS32 * s


def _attempts(sim, rs, n=150, include_one_pixel_new=False):
    nx, ny, nz = sim.lattice.dims
    field = sim.lattice.field
    offs = sim.copy_offsets
    done = 0
    while done < n:
        src = int(rs.randint(sim.lattice.n_sites))
        x, y, z = (int(v) for v in sim.lattice.coords(src))
        dx, dy, dz = offs[rs.randint(len(offs))]
        q = []
        for c, d, N, per in ((x, dx, nx, sim.lattice.periodic_arr[0]), (y, dy, ny, sim.lattice.periodic_arr[1]),
                             (z, dz, nz, sim.lattice.periodic_arr[2])):
            c2 = c + d
            if per:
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
        if new != 0 and sim.cells.ci[new, VOLUME] == 1 and not include_one_pixel_new:
            continue          # CompuCell3D's V <= 1 rule on the gaining cell: tested separately
        yield tgt, new, old
        done += 1


def _check(sim, rs, n=150):
    fpp = [i for i, tk in enumerate(sim.term_kernels) if tk.name == "FocalPointPlasticity"][0]
    checked = 0
    for tgt, new, old in _attempts(sim, rs, n):
        before = sim.energy_terms()
        tol = _tolerance(sim, (new, old)) + 1e-9 * (1 + abs(before["FocalPointPlasticity"]))
        dE, per_term = sim.delta_energy(tgt, new)
        assert term_of(sim).st[F.S_JKIND] == -1, "no link may form in these models"
        sim.set_pixels([tgt], new)
        after = sim.energy_terms()
        for i, tk in enumerate(sim.term_kernels):
            expect = after[tk.name] - before[tk.name]
            t = tol if i == fpp else 1e-9 * max(1.0, abs(before[tk.name]))
            assert per_term[i] == pytest.approx(expect, abs=t), (tk.name, tgt, new, old, per_term[i], expect)
        checked += 1
    return checked


@pytest.mark.parametrize("geom", GEOMS, ids=lambda g: f"{'3D' if g[0][2] > 1 else '2D'}-{'-'.join(b[0] for b in g[1])}")
@pytest.mark.parametrize("mode", list(MODES))
def test_fpp_delta_equals_total_difference(mode, geom):
    dims, bnd = geom
    fpp = fpp_plugin(internal=True, **MODES[mode])           # n = 0: links come only from Python
    model = fpp_model(dims, bnd, fpp, extra=[volume("global", target=12, lam=0.5)], neighbor_order=2)
    sim = Simulation(model, sampler="exact", seed=5)
    rs = np.random.RandomState(zlib.crc32(f"{mode}{geom}".encode()) % 10000)
    fill_random_cells(sim, n_cells=12, seed=int(rs.randint(1000)), block=3, clusters=True)
    _link_randomly(sim, rs)
    assert term_of(sim).st[F.S_LIVE] > 8
    assert _check(sim, rs) == 150


def test_one_pixel_gaining_cell_counts_minus_law_before():
    """CompuCell3D applies the 'volume <= 1' rule to the gaining cell too: its links give −law(d_before)."""
    fpp = fpp_plugin(lam=4.0, target=2.0)
    sim = Simulation(fpp_model((20, 20, 1), ("NoFlux",) * 3, fpp), sampler="exact", seed=1)
    a = sim.create_cell(1)
    b = sim.create_cell(2)
    sim.set_pixels([sim.lattice.index(5, 5)], a)
    sim.set_pixels(sim.lattice.box_indices(10, 11, 5, 6, 0, 0), b)
    plugin = get_plugin(sim)
    plugin.createFocalPointPlasticityLink(a, b, 4.0, 2.0, 1e5)
    dE, per = sim.delta_energy(int(sim.lattice.index(6, 5)), a)
    d = np.float32(np.hypot(10.5 - 5, 5.5 - 5))
    L = np.float32(d - np.float32(2.0))
    assert per[0] == -float(np.float32(4.0) * L * L)


def test_type_mode_reads_the_table_local_mode_the_link():
    fpp_t = fpp_plugin(lam=3.0, target=1.0)
    fpp_l = fpp_plugin(lam=3.0, target=1.0, local=True)
    out = {}
    for name, fpp in (("type", fpp_t), ("local", fpp_l)):
        sim = Simulation(fpp_model((20, 20, 1), ("NoFlux",) * 3, fpp), sampler="exact", seed=1)
        a, b = sim.create_cell(1), sim.create_cell(1)
        sim.set_pixels(sim.lattice.box_indices(3, 5, 3, 5, 0, 0), a)
        sim.set_pixels(sim.lattice.box_indices(12, 14, 3, 5, 0, 0), b)
        plugin = get_plugin(sim)
        plugin.createFocalPointPlasticityLink(a, b, 3.0, 1.0, 1e5)
        tgt = int(sim.lattice.index(6, 4))
        e1 = sim.delta_energy(tgt, a)[1][0]
        plugin.setFocalPointPlasticityParameters(a, b, 30.0)      # λ only; L0, maxD unchanged (0 = keep)
        assert plugin.getPlasticityParametersLambdaDistance(b, a) == 30.0
        assert plugin.getPlasticityParametersTargetDistance(a, b) == 1.0
        e2 = sim.delta_energy(tgt, a)[1][0]
        out[name] = (e1, e2)
    assert out["type"][0] == out["type"][1] == out["local"][0]
    assert out["local"][1] == pytest.approx(10 * out["local"][0], abs=1e-3)   # float32 laws of ~1e3
