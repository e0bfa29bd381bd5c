"""Viscosity: the kernel's ΔE against a plain recomputation (neighbours and centres from the
lattice, COMPrev from CompuCell3D's rule checked separately), 0 before MCS 100, and the term's
tracked state (NeighborTracker sets, COMPrev) against the lattice, in 2D and 3D.

No total energy exists (velocities are COM − COMPrev, history), so ΔE is compared with an
independent evaluation of CompuCell3D's formula (cpm/energy/viscosity.py doc).  NoFlux lattices
with cells far smaller than half the lattice, where CompuCell3D's minimum-image differences and
``precalculateCentroid`` are plain differences and means (an attempt whose pixel, cell velocities or
neighbour centres lie near half a lattice apart - fragments of overwritten boxes - where
CompuCell3D takes differences modulo the lattice even on a NoFlux lattice, is skipped and
counted).
"""
import math

import numpy as np
import pytest

from cpm.cells import VOLUME, XCM
from cpm.model.plugins.viscosity import ViscosityParams
from cpm.model.spec import PluginSpec
from cpm.neighbors import offsets
from cpm.simulation import Simulation
from cpm.trackers.neighbor import neighbor_table
from tests.energy.reference_walk import Ill, walk
from tests.helpers import contact, fill_random_cells, make_model, volume

GEOMS = [((18, 17, 1), ("NoFlux",) * 3), ((13, 12, 12), ("NoFlux",) * 3)]
LAM = 3.5


def _pixels(sim, c):
    nx, ny, _ = sim.lattice.dims
    idx = np.nonzero(sim.lattice.field == c)[0]
    return np.stack([idx % nx, (idx // nx) % ny, idx // (nx * ny)], 1).astype(float)


def _e(A, w, d):
    r = math.sqrt(d @ d)
    return A * (w[0] ** 2 * math.hypot(d[1], d[2]) + w[1] ** 2 * math.hypot(d[2], d[0])
                + w[2] ** 2 * math.hypot(d[0], d[1])) / r ** 3


def reference_delta(sim, term, tgt, new):
    lat = sim.lattice
    old = int(lat.field[tgt])
    p = np.array([float(v) for v in lat.coords(tgt)])
    table = neighbor_table(sim)
    C = {c: _pixels(sim, c).mean(0) for c in table}
    half = np.where(np.asarray(lat.dims) > 1, np.asarray(lat.dims) / 2.0 - 1.5, np.inf)
    u = {c: C[c] - term.prev[c] for c in table}
    involved = {old, new} | {n for c in (old, new) if c for n, _ in table.get(c, [])}
    far = lambda d: np.any(np.abs(d) > half)
    if any(far(u[c]) for c in involved if c) or any(far(C[c] - C[n]) for c in (old, new) if c
                                                    for n, _ in table.get(c, []) if n):
        raise Ill                        # a fragmented cell's jump or span: taken modulo the lattice
    L = {}
    for o in offsets(1, lat.dims):
        q = p.astype(int) + o
        if np.all(q >= 0) and np.all(q < lat.dims):
            n = int(lat.field[lat.index(*q)])
            L[n] = L.get(n, 0) + 1
    for c in (old, new):                 # precalculateCentroid moves a pixel this far to the other side
        if c and np.any(np.abs(p - C[c]) > half):
            raise Ill
    Ca = {}
    if old:
        P = _pixels(sim, old)
        Ca[old] = (P.sum(0) - p) / max(len(P) - 1, 1)      # CompuCell3D: / V for V = 1
    if new:
        Ca[new] = np.vstack([_pixels(sim, new), p]).mean(0)
    e = 0.0
    for c in (old, new):
        for n, A in table.get(c, []) if c else []:
            if n == 0 or (c == new and n == old):
                continue
            e -= _e(A, u[c] - u[n], C[c] - C[n])
    for n, A in table.get(old, []) if old else []:
        if n == 0:
            continue
        A2 = A - L.get(n, 0) + (L.get(old, 0) if n == new and n in L else 0)
        un, cn = (u[n], C[n]) if n != new else (Ca[new] - C[new], Ca[new])
        e += _e(max(A2, 0), (Ca[old] - C[old]) - un, Ca[old] - cn)
    for n, A in table.get(new, []) if new else []:
        if n == 0 or n == old:
            continue
        e += _e(A + L.get(n, 0), (Ca[new] - C[new]) - u[n], Ca[new] - C[n])
    return LAM * e


def _sim(dims):
    model = make_model(dims, ("NoFlux",) * 3, [volume(target=14.0, lam=1.0), contact(n_types=3, neighbor_order=2),
                                               PluginSpec("Viscosity", ViscosityParams(lambda_=LAM))],
                       n_types=3, neighbor_order=2, temperature=6.0, implicit=("CenterOfMass", "NeighborTracker"))
    sim = Simulation(model, sampler="exact", seed=8)
    fill_random_cells(sim, n_cells=12 if dims[2] == 1 else 30, seed=8, block=3)
    sim.sweeps(2)                        # cells have moved: COMPrev ≠ COM
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "Viscosity")
    col = [tk.name for tk in sim.term_kernels].index("Viscosity")
    return sim, term, col


@pytest.mark.parametrize("dims", [g[0] for g in GEOMS], ids=["2D", "3D"])
def test_delta_matches_recomputation_from_mcs_100(dims):
    sim, term, col = _sim(dims)
    sim.mcs = 100
    checked, ill, nonzero = walk(sim, col, lambda t, w: reference_delta(sim, term, t, w), seed=13, tol=1e-9)
    assert ill <= 40 and nonzero >= 100, (checked, ill, nonzero)


def test_zero_before_mcs_100():
    sim, term, col = _sim(GEOMS[0][0])
    rs = np.random.RandomState(3)
    field = sim.lattice.field
    pairs = [(t, int(field[s])) for s, t in ((int(rs.randint(field.size)), int(rs.randint(field.size)))
                                            for _ in range(400)) if field[s] != field[t]]
    sim.mcs = 99
    assert all(sim.delta_energy(t, n)[1][col] == 0.0 for t, n in pairs)
    sim.mcs = 100
    assert sum(sim.delta_energy(t, n)[1][col] != 0.0 for t, n in pairs) > len(pairs) // 4


@pytest.mark.parametrize("dims", [g[0] for g in GEOMS], ids=["2D", "3D"])
def test_tracked_neighbours_and_com_prev(dims):
    """NeighborTracker's sets equal the lattice's after a run (and its multi-MCS kernel calls);
    COMPrev of both cells of a copy is their COM before it (no frozen types here)."""
    sim, term, _ = _sim(dims)
    sim.sweeps(3)
    table = neighbor_table(sim)
    for c in sim.cells.alive_ids():
        assert term.neighbors(int(c)) == sorted(table.get(int(c), [])), c
    rs = np.random.RandomState(5)
    field = sim.lattice.field
    done = 0
    while done < 20:
        s, t = int(rs.randint(field.size)), int(rs.randint(field.size))
        new, old = int(field[s]), int(field[t])
        if new == old or new == 0 or old == 0 or sim.cells.ci[old, VOLUME] < 2:
            continue
        before = {c: _pixels(sim, c).mean(0) for c in (new, old)}
        sim.set_pixels([t], new)
        for c in (new, old):
            np.testing.assert_allclose(term.prev[c], before[c], rtol=0, atol=1e-12)
            np.testing.assert_allclose(term.last[c], sim.cells.cf[c, XCM:XCM + 3])
        done += 1


def test_parse_viscosity(tmp_path):
    from cc3dml import ModelErrors, load_model
    body = """<CompuCell3D><Potts><Dimensions x="10" y="10" z="1"/><Steps>1</Steps></Potts>
<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
<Plugin Name="Viscosity">%s</Plugin></CompuCell3D>"""
    xml = tmp_path / "m.xml"
    xml.write_text(body % "<LambdaViscosity>250</LambdaViscosity>")
    m = load_model(xml)
    assert m.plugin("Viscosity").params.lambda_ == 250.0
    assert {"CenterOfMass", "NeighborTracker"} <= set(m.implicit)
    xml.write_text(body % "")
    with pytest.raises(ModelErrors, match="LambdaViscosity"):
        load_model(xml)
