"""OrientedContact: the kernel's ΔE against a plain recomputation from the cells' pixels, and the
term's CompuCell3D-style incremental tensor against the exact one, in 2D and 3D.

The term has no total energy (its orientation factors are evaluated for the copied pixel only,
with the old cell treated as gaining it: ΔE is not a difference of a state function), so ΔE is
checked against an independent evaluation of CompuCell3D's formula (cpm/energy/oriented_contact.py
doc) from exact pixel tensors.  Where an axis is ill-conditioned (|v| tiny, or a cosine at ±1,
whose √(1 − c²) amplifies rounding) the term follows CompuCell3D's rounding noise instead (the
trace replay, tests/conformance/test_orientation_replay.py, checks those rows); such attempts are
skipped here and counted (at most a quarter).  NoFlux lattices only: CompuCell3D's MomentOfInertia
does not unwrap periodic coordinates.
"""
import math

import numpy as np
import pytest

from cpm.cells import TYPE, VOLUME, XCM
from cpm.model.plugins.oriented_contact import OrientedContactParams
from cpm.model.spec import PluginSpec
from cpm.neighbors import offsets
from cpm.simulation import Simulation
from cpm.trackers.inertia import tensor
from tests.energy.reference_walk import Ill, walk
from tests.helpers import _random_table, fill_random_cells, make_model, volume

EPS = np.finfo(float).eps
GEOMS = [((18, 17, 1), ("NoFlux",) * 3), ((9, 8, 7), ("NoFlux",) * 3)]
ALPHA = 0.7



def _pixels(sim, c):
    nx, ny, _ = sim.lattice.dims
    idx = np.nonzero(sim.lattice.field == c)[0]
    return np.stack([idx % nx, (idx // nx) % ny, idx // (nx * ny)], 1).astype(float)


def _tensor_of_sums(V, s, s2, sxy):
    """(Ixx, Iyy, Ixy) from V, first sums s, second sums s2 (x², y², z²) and Σxy."""
    m = s / V
    return ((s2[1] - V * m[1] ** 2) + (s2[2] - V * m[2] ** 2), (s2[0] - V * m[0] ** 2) + (s2[2] - V * m[2] ** 2),
            -(sxy - V * m[0] * m[1]))


def _sums(P):
    return len(P), P.sum(0), (P ** 2).sum(0), (P[:, 0] * P[:, 1]).sum()


def _axes(t):
    ixx, iyy, ixy = t
    R = math.sqrt((ixx - iyy) ** 2 + 4 * ixy * ixy)
    v = (ixy, 0.5 * (ixx - iyy - R))
    if math.hypot(*v) < 1e-6:
        raise Ill
    return 0.5 * (ixx + iyy + R), 0.5 * (ixx + iyy - R), v


def _ecc(t, absolute=True):
    l1, l2, _ = _axes(t)
    u = 1 - l2 / (l1 + EPS)
    if not absolute and u < 0:
        raise Ill
    return math.sqrt(abs(u))


def _sine(r, t):
    v = _axes(t)[2]
    c = (r[0] * v[0] + r[1] * v[1]) / math.sqrt((r[0] ** 2 + r[1] ** 2) * (v[0] ** 2 + v[1] ** 2))
    if 1 - c * c < 1e-6:
        raise Ill
    return math.sqrt(1 - c * c)


def _f(sim, a, n, p, J):
    """f(a, n) of cpm/energy/oriented_contact.py from pixel lists."""
    ci, cf = sim.cells.ci, sim.cells.cf
    j = J[ci[a, TYPE], ci[n, TYPE]]
    if a == 0:
        return j
    Pa = _pixels(sim, a)
    ra = p[:2] - cf[a, XCM:XCM + 2] / ci[a, VOLUME]
    t0 = _tensor_of_sums(*_sums(Pa))
    V, s, s2, sxy = _sums(Pa)
    t1 = _tensor_of_sums(V + 1, s + p, s2 + p ** 2, sxy + p[0] * p[1])
    if n == 0:
        return j * ALPHA * (_ecc(t1, False) * math.sqrt(1 - _sine(ra, t1) ** 2)
                            - _ecc(t0) * math.sqrt(1 - _sine(ra, t0) ** 2))
    Pn = _pixels(sim, n)
    if len(Pn) == 1:
        return j
    rn = p[:2] - cf[n, XCM:XCM + 2] / ci[n, VOLUME]
    V, s, s2, sxy = _sums(Pn)
    n1 = _tensor_of_sums(V - 1, s - p, s2 + p ** 2, sxy + p[0] * p[1])   # CompuCell3D's "lost" sums
    n0 = _tensor_of_sums(V, s, s2, sxy)
    rr = math.sqrt((ra @ ra) * (rn @ rn))
    return j + rr * (_ecc(t1) * _ecc(n1) * _sine(ra, t1) ** 2 - _ecc(t0) * _ecc(n0) * _sine(ra, t0) ** 2)


def reference_delta(sim, tgt, new, J, order):
    lat = sim.lattice
    old = int(lat.field[tgt])
    p = np.array([float(v) for v in lat.coords(tgt)])
    e = 0.0
    for o in offsets(order, lat.dims):
        q = p.astype(int) + o
        if np.any(q < 0) or np.any(q >= lat.dims):
            continue
        n = int(lat.field[lat.index(*q)])
        if n != old:
            e -= _f(sim, old, n, p, J)
        if n != new:
            e += _f(sim, new, n, p, J)
    return e


def _sim(dims, bnd, order=2):
    n_types = 3
    J = _random_table(n_types, 5, 1, 30)
    oc = PluginSpec("OrientedContact", OrientedContactParams(energies=J, neighbor_order=order, alpha=ALPHA))
    model = make_model(dims, bnd, [volume(target=14.0, lam=1.0), oc], n_types=n_types, neighbor_order=2,
                       temperature=8.0, implicit=("CenterOfMass", "MomentOfInertia"))
    sim = Simulation(model, sampler="exact", seed=4)
    fill_random_cells(sim, n_cells=7, seed=4, block=3)
    sim.sweeps(3)                        # irregular shapes: generic tensors
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "OrientedContact")
    col = [tk.name for tk in sim.term_kernels].index("OrientedContact")
    return sim, term, col, term.P[0]


@pytest.mark.parametrize("geom", GEOMS, ids=["2D", "3D"])
def test_delta_matches_pixel_recomputation(geom):
    sim, term, col, J = _sim(*geom)
    order = term.params.neighbor_order
    checked, ill, nonzero = walk(sim, col, lambda t, w: reference_delta(sim, t, w, J, order), seed=11, tol=1e-7)
    assert ill <= 50, ill


@pytest.mark.parametrize("geom", GEOMS, ids=["2D", "3D"])
def test_incremental_tensor_equals_exact_tensor(geom):
    sim, term, _, _ = _sim(*geom)
    sim.sweeps(2)
    ids = sim.cells.alive_ids()
    assert len(ids) >= 4
    for c in ids:
        ixx, iyy, izz, ixy, ixz, iyz = tensor(sim.cells.ci, c)
        np.testing.assert_allclose(term.It[c], [ixx, iyy, izz, ixy, ixz, iyz], rtol=0, atol=1e-8)


def test_parse_oriented_contact(tmp_path):
    from cc3dml import load_model
    xml = tmp_path / "m.xml"
    xml.write_text("""<CompuCell3D><Potts><Dimensions x="10" y="10" z="1"/><Steps>1</Steps></Potts>
<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
<Plugin Name="OrientedContact"><Energy Type1="Medium" Type2="Medium">0</Energy>
<Energy Type1="A" Type2="Medium">16</Energy><Energy Type1="A" Type2="A">2</Energy>
<NeighborOrder>2</NeighborOrder><Alpha>0.5</Alpha></Plugin></CompuCell3D>""")
    p = load_model(xml).plugin("OrientedContact").params
    assert p.energies[(0, 1)] == p.energies[(1, 0)] == 16.0 and p.energies[(1, 1)] == 2.0
    assert (p.neighbor_order, p.alpha) == (2, 0.5)
