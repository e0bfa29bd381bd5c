"""ExternalPotential (§4.4).

PixelBased is a local proxy that is not the difference of any total energy (building one shape
in two orders gives two sums), so its ΔE is checked against a literal re-implementation of
CompuCell3D's loop (face neighbours plus the periodic ±(N−1) entries, the wrap conversion,
float32 λ·Δ); on interior pixels it must also equal λ_new·Σ_{σq=new}(t − q) +
λ_old·Σ_{σq=old}(q − t).  CenterOfMassBased is a potential: ΔE == Σ_c λ_c·COM_c(after) −
(before) with COMs recomputed from the lattice (NoFlux), and == λ·(minimum-image COM shift)
from the tracked COMs on periodic lattices.
"""
import numpy as np
import pytest

from cpm.model.spec import ExternalPotentialParams, PluginSpec
from cpm.cells import LAMBDA_VEC_X, TYPE, VOLUME, XCM
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, volume

GEOMS = [((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((14, 13, 1), ("Periodic", "Periodic", "NoFlux")),
         ((7, 8, 6), ("NoFlux", "NoFlux", "NoFlux")),
         ((7, 8, 6), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-Periodic", "3D-NoFlux", "3D-Periodic"]

MODES = {
    "global": dict(mode="global", lambda_=(-1.3, 0.7, 0.1)),
    "by_type": dict(mode="by_type", by_type={1: (-10.0, 0.3, 2.0)}),
    "by_cell": dict(mode="by_cell"),
}


def _sim(dims, bnd, mode, algorithm, seed=2):
    params = ExternalPotentialParams(algorithm=algorithm, **MODES[mode])
    model = make_model(dims, bnd, [volume(target=12.0, lam=1.0), contact(neighbor_order=2),
                                   PluginSpec("ExternalPotential", params)],
                       neighbor_order=2, temperature=6.0, implicit=("CenterOfMass",))
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=9, seed=seed, block=3)
    rs = np.random.RandomState(seed)
    for c in sim.cells.alive_ids():
        sim.cells.cp[c, LAMBDA_VEC_X:LAMBDA_VEC_X + 3] = rs.uniform(-3, 3, size=3)
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "ExternalPotential")
    return sim, term


def _copies(sim, rs, n):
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


def _c_rem(a, b):
    r = abs(a) % b
    return -r if a < 0 else r


def reference_pixel(sim, term, tgt, new, old):
    """CompuCell3D's changeEnergy{Global,ByCellType,ByCellId}, written out plainly."""
    dims = sim.lattice.dims
    per = sim.lattice.periodic_arr
    grid = sim.lattice.grid
    t = [int(v) for v in sim.lattice.coords(tgt)]
    offs = [(-1, 0, 0), (0, -1, 0), (0, 0, -1), (0, 0, 1), (0, 1, 0), (1, 0, 0)]
    for a in range(3):
        if per[a]:
            for s in (1, -1):
                o = [0, 0, 0]
                o[a] = s * (dims[a] - 1)
                offs.append(tuple(o))

    def lam(c):
        if term.mode == 0:
            return np.array(term.params.lambda_, dtype=np.float32), True
        if term.mode == 1:
            ty = int(sim.cells.ci[c, TYPE])
            v = term.params.by_type.get(ty)
            return (np.array(v, dtype=np.float32), True) if v else (np.zeros(3, np.float32), False)
        return sim.cells.cp[c, LAMBDA_VEC_X:LAMBDA_VEC_X + 3].copy(), True

    e_new = e_old = 0.0
    for o in offs:
        q = [t[i] + o[i] for i in range(3)]
        if any(not 0 <= q[i] < dims[i] for i in range(3)):
            continue
        s = int(grid[tuple(q)])
        d = []
        for i in range(3):
            di = o[i]
            if abs(di) > 1:
                di = _c_rem(-(di + 1), dims[i] - 1) if di > 0 else _c_rem(-(di - 1), dims[i] - 1)
            d.append(np.float32(di))
        if old and s != old:
            l, feels = lam(old)
            if feels:
                e_old += float(d[0] * l[0] + d[1] * l[1] + d[2] * l[2])
        if new and s != new:
            l, feels = lam(new)
            if feels:
                e_new += float(d[0] * l[0] + d[1] * l[1] + d[2] * l[2])
    return e_new - e_old


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
@pytest.mark.parametrize("mode", list(MODES))
def test_pixel_based_matches_reference(mode, geom):
    sim, term = _sim(*geom, mode, "PixelBased")
    i = [tk.name for tk in sim.term_kernels].index("ExternalPotential")
    rs = np.random.RandomState(4)
    interior = 0
    for tgt, new, old in _copies(sim, rs, 150):
        dE, per_term = sim.delta_energy(tgt, new)
        assert per_term[i] == reference_pixel(sim, term, tgt, new, old)       # bit for bit
        t = np.array([int(v) for v in sim.lattice.coords(tgt)])
        dims = np.array(sim.lattice.dims)
        flat = dims == 1
        if np.all((t > 0) | flat) and np.all((t < dims - 1) | flat):
            # interior: ΔE = λ_new·Σ_{σq=new}(t − q) + λ_old·Σ_{σq=old}(q − t)
            exp = 0.0
            for axis in range(3):
                if flat[axis]:
                    continue
                for s in (-1, 1):
                    q = t.copy()
                    q[axis] += s
                    sq = int(sim.lattice.grid[tuple(q)])
                    for c, sign in ((new, -1), (old, 1)):
                        if c and sq == c:
                            lamv, feels = _lam(sim, term, c)
                            if feels:
                                exp += sign * s * float(lamv[axis])
            assert per_term[i] == pytest.approx(exp, abs=1e-5)
            interior += 1
        if rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert interior > 20


def _lam(sim, term, c):
    if term.mode == 0:
        return np.array(term.params.lambda_, dtype=np.float32), True
    if term.mode == 1:
        v = term.params.by_type.get(int(sim.cells.ci[c, TYPE]))
        return (np.array(v, np.float32), True) if v else (np.zeros(3, np.float32), False)
    return sim.cells.cp[c, LAMBDA_VEC_X:LAMBDA_VEC_X + 3], True


# CompuCell3D's precalculateCentroid wraps the pixel into [COM − (N−1)/2, ...] on every axis,
# NoFlux ones included, so a cell spanning about half the lattice gets a wrong "after" COM;
# these lattices are large enough for the cells used here.
COM_GEOMS = [((26, 25, 1), ("NoFlux", "NoFlux", "NoFlux")),
             ((26, 25, 1), ("Periodic", "Periodic", "NoFlux")),
             ((12, 13, 11), ("NoFlux", "NoFlux", "NoFlux")),
             ((12, 13, 11), ("Periodic", "NoFlux", "Periodic"))]


@pytest.mark.parametrize("geom", COM_GEOMS, ids=GEOM_IDS)
@pytest.mark.parametrize("mode", list(MODES))
def test_com_based_is_the_com_shift(mode, geom):
    sim, term = _sim(*geom, mode, "CenterOfMassBased")
    assert "com" in sim.trackers
    i = [tk.name for tk in sim.term_kernels].index("ExternalPotential")
    rs = np.random.RandomState(6)
    periodic = bool(sim.lattice.periodic_arr.any())
    dims = np.array(sim.lattice.dims, dtype=float)
    checked = 0
    for tgt, new, old in _copies(sim, rs, 150):
        if old and sim.cells.ci[old, VOLUME] <= 1:
            continue                          # CompuCell3D's 1-pixel quirk, tested below
        before = {c: sim.com(c) for c in (new, old) if c}
        e0 = term.total_com(sim)
        dE, per_term = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        if periodic:
            exp = 0.0
            for c in before:
                d = np.array(sim.com(c)) - np.array(before[c])
                d -= dims * np.round(d / dims)            # minimum image
                exp += float(_lam(sim, term, c)[0].astype(float) @ d) if _lam(sim, term, c)[1] else 0.0
        else:
            exp = term.total_com(sim) - e0
        assert per_term[i] == pytest.approx(exp, abs=1e-9, rel=1e-9), (tgt, new, old)
        checked += 1
    assert checked > 100


def test_com_based_one_pixel_old_cell_quirk():
    sim, term = _sim((14, 13, 1), ("NoFlux",) * 3, "global", "CenterOfMassBased")
    c = sim.create_cell(1)
    tgt = int(sim.lattice.index(5, 6, 0))
    sim.set_pixels([tgt], c)
    new = 0
    dE, per_term = sim.delta_energy(tgt, new)
    i = [tk.name for tk in sim.term_kernels].index("ExternalPotential")
    lam = np.array(term.params.lambda_, dtype=np.float32).astype(float)
    # after = (xCM, zCM, zCM)/V for a vanishing 1-pixel cell: Δ = (0, z − y, 0)
    assert per_term[i] == pytest.approx(lam[1] * (0.0 - 6.0))


def test_parser_modes_and_algorithm():
    from tests.frontend.fe_helpers import model_xml, parse
    def params(body):
        return parse(model_xml(body=f'<Plugin Name="ExternalPotential">{body}</Plugin>')).plugin("ExternalPotential").params
    p = params("")
    assert (p.mode, p.algorithm) == ("by_cell", "PixelBased")
    p = params("<Algorithm>centerOfMassBased</Algorithm>")
    assert (p.mode, p.algorithm) == ("by_cell", "CenterOfMassBased")
    p = params('<Lambda x="-1" y="2" z="0"/>')
    assert (p.mode, p.lambda_) == ("global", (-1.0, 2.0, 0.0))
    p = params('<ExternalPotentialParameters CellType="Body" x="-10" y="0" z="0"/><Lambda x="1" y="0" z="0"/>')
    assert (p.mode, p.by_type) == ("by_type", {1: (-10.0, 0.0, 0.0)})
    m = parse(model_xml(body='<Plugin Name="ExternalPotential"/>'))
    assert "CenterOfMass" in m.implicit


@pytest.mark.parametrize("algorithm", ["PixelBased", "CenterOfMassBased"])
def test_zero_potential_is_gated_and_wakes_when_a_lambda_is_set(algorithm):
    """An all-zero per-cell λ closes the kernel gate (the term is skipped, its share exactly 0,
    the run identical to one without the gate); setting one cell's λ between sweeps reopens it
    before the next evaluation."""
    sim, term = _sim((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux"), "by_cell", algorithm)
    sim.cells.cp[:, LAMBDA_VEC_X:LAMBDA_VEC_X + 3] = 0.0
    sim.sweep()
    assert term.active[0] == 0
    col = [tk.name for tk in sim.term_kernels].index("ExternalPotential")
    c = int(sim.cells.alive_ids()[0])
    sites = np.nonzero(sim.lattice.field == c)[0]
    # a site next to cell c that c could take
    nx = sim.lattice.dims[0]
    tgt = next(int(s + d) for s in sites for d in (1, -1, nx, -nx)
               if 0 <= s + d < sim.lattice.n_sites and sim.lattice.field[s + d] != c)
    _, shares = sim.delta_energy(tgt, c)
    assert shares[col] == 0.0
    sim.cells.cp[c, LAMBDA_VEC_X] = -2.5                     # a steppable's write
    dE, shares = sim.delta_energy(tgt, c)
    assert term.active[0] == 1 and shares[col] != 0.0
    sim.sweep()
    assert term.active[0] == 1
