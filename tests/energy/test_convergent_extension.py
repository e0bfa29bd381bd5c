"""ConvergentExtension: the kernel's ΔE against a plain recomputation from the cells' pixels and
the stored MomentOfInertia orientations, and those stored orientations against the tensors, in
2D and 3D.

The term has no total energy (it reads each cell's stored eccentricity and orientation, which
depend on the write history: ΔE is not a difference of a state function), so ΔE is checked
against an independent evaluation of CompuCell3D's formula (cpm/energy/convergent_extension.py
doc): the moved cells' tensors from exact pixel sums, the neighbours' levers from the stored
(float32) eccentricity and orientation.  Where an axis is ill-conditioned (Ixy ≈ 0 after the
move, where CompuCell3D's rounding noise picks the branch, or λ− ≈ λ+) attempts are skipped and
counted (at most a quarter); the trace replay checks CompuCell3D's own arithmetic there.
NoFlux lattices (MomentOfInertia does not unwrap periodic coordinates).
"""
import math

import numpy as np
import pytest

from cpm.cells import TYPE, VOLUME, XCM, YCM
from cpm.model.plugins.convergent_extension import ConvergentExtensionParams
from cpm.model.spec import PluginSpec
from cpm.neighbors import offsets
from cpm.simulation import Simulation
from cpm.trackers.inertia import tensor
from tests.energy.reference_walk import Ill, walk
from tests.helpers import fill_random_cells, make_model, volume

GEOMS = [((18, 17, 1), ("NoFlux",) * 3), ((9, 8, 7), ("NoFlux",) * 3)]
ALPHA = {1: 0.9, 2: -0.6}                 # type 3 not listed: takes no part



def _moved_lever(sim, c, p, q, gain, alpha, radical=None):
    """δ' of cell c after gaining (or losing) p, at point q; CompuCell3D's slips for the losing
    cell (new's radical, centre (x̄', x̄')), and its 2D update: the z spread in Ixx, Iyy stays the
    one before the move.  Returns (δ', radical)."""
    nx, ny, nz = sim.lattice.dims
    idx = np.nonzero(sim.lattice.field == c)[0]
    P3 = np.stack([idx % nx, (idx // nx) % ny, idx // (nx * ny)], 1).astype(float)
    zz = ((P3[:, 2] - P3[:, 2].mean()) ** 2).sum()        # CompuCell3D's update moves x, y only
    P3 = np.vstack([P3, p]) if gain else P3[~np.all(P3 == p, axis=1)]
    m = P3.mean(0)
    d = P3 - m
    ixx = (d[:, 1] ** 2).sum() + zz
    iyy = (d[:, 0] ** 2).sum() + zz
    ixy = -(d[:, 0] * d[:, 1]).sum()
    r = 0.5 * math.sqrt((ixx - iyy) ** 2 + 4 * ixy * ixy)
    if abs(ixy) < 1e-6:
        raise Ill
    rad = r if radical is None else radical
    lmin, lmax = 0.5 * (ixx + iyy) - rad, 0.5 * (ixx + iyy) + rad
    u = 1 - lmin / lmax
    if u < 1e-6:
        raise Ill
    o = (ixy, lmax - ixx)
    centre = m[:2] if gain else np.array([m[0], m[0]])
    rr = np.asarray(q[:2]) - centre
    return alpha * math.sqrt(u) * (o[0] * rr[1] - o[1] * rr[0]) / math.hypot(*o), r


def _stored_lever(sim, term, c, q, alpha):
    e, lx, ly = (float(v) for v in term.O[c, :3])
    if e == 0.0:                         # 3D: MomentOfInertia orients nothing, e stays 0
        return 0.0
    if lx == 0.0 and ly == 0.0:
        raise Ill
    com = np.array([sim.cells.cf[c, XCM], sim.cells.cf[c, YCM]]) / sim.cells.ci[c, VOLUME]
    rr = np.asarray(q[:2]) - com
    return alpha * e * (lx * rr[1] - ly * rr[0]) / math.hypot(lx, ly)


def reference_delta(sim, term, tgt, new):
    lat = sim.lattice
    ci = sim.cells.ci
    old = int(lat.field[tgt])
    p = np.array([float(v) for v in lat.coords(tgt)])
    a_of = lambda c: ALPHA.get(int(ci[c, TYPE]), 0.0) if c else 0.0
    an, ao = a_of(new), a_of(old)
    e = 0.0
    d_new = rad = None
    if an:
        d_new, rad = _moved_lever(sim, new, p, p, True, an)
    for o in offsets(term.params.neighbor_order, lat.dims):
        q = p.astype(int) + o
        if np.any(q < 0) or np.any(q >= lat.dims):
            continue
        n = int(lat.field[lat.index(*q)])
        if n == 0 or not a_of(n):
            continue
        vn, vo, vw = ci[n, VOLUME], ci[old, VOLUME], ci[new, VOLUME]
        if n != old and ao and vn != 1 and vo != 1:
            e += _stored_lever(sim, term, old, p, ao) * _stored_lever(sim, term, n, q, a_of(n))
        if n != new and an:
            if n == old:
                if vw != 1 and vo > 2:
                    e -= _moved_lever(sim, old, p, q, False, ao, radical=rad)[0] * d_new
            elif vn != 1 and vw != 1:
                e -= _stored_lever(sim, term, n, q, a_of(n)) * d_new
    return e


def _sim(dims, version=None):
    model = make_model(dims, ("NoFlux",) * 3, [volume(target=14.0, lam=1.0), PluginSpec(
        "ConvergentExtension", ConvergentExtensionParams(alpha=dict(ALPHA), neighbor_order=2))],
                       n_types=4, neighbor_order=2, temperature=8.0, implicit=("CenterOfMass", "MomentOfInertia"))
    sim = Simulation(model, sampler="exact", seed=6, cc3d_version=version)
    fill_random_cells(sim, n_cells=14, seed=6, block=3)
    sim.sweeps(3)                        # irregular shapes
    term = next(tk.owner for tk in sim.term_kernels if tk.name == "ConvergentExtansion")
    col = [tk.name for tk in sim.term_kernels].index("ConvergentExtansion")
    return sim, term, col


@pytest.mark.parametrize("dims", [g[0] for g in GEOMS], ids=["2D", "3D"])
def test_delta_matches_pixel_recomputation(dims):
    sim, term, col = _sim(dims)
    checked, ill, nonzero = walk(sim, col, lambda t, w: reference_delta(sim, term, t, w), seed=12, tol=1e-6)
    assert ill <= 50, ill
    # not all trivially zero (3D: MomentOfInertia stores no orientation, only old-new pairs count)
    assert nonzero >= (40 if dims[2] == 1 else 10), nonzero


@pytest.mark.parametrize("version,rule", [(None, "own"), ("4.2.4", "gaining cell's")])
def test_stored_orientation_follows_moment_of_inertia(version, rule):
    """2D: o = (Ixy, λ+ − Ixx) of each cell's tensor (float32); e = √(1 − λ−/λ+) of its own
    tensor in 4.2.5+, while ≤ 4.2.4 a cell that last lost a pixel holds another cell's value."""
    sim, term, _ = _sim(GEOMS[0][0], version)
    sim.sweeps(2)
    own = differs = 0
    for c in sim.cells.alive_ids():
        ixx, iyy, _, ixy, _, _ = tensor(sim.cells.ci, c)
        r = 0.5 * math.sqrt((ixx - iyy) ** 2 + 4 * ixy * ixy)
        lmin, lmax = 0.5 * (ixx + iyy) - r, 0.5 * (ixx + iyy) + r
        np.testing.assert_allclose(term.O[c, 1:3], [ixy, lmax - ixx], rtol=1e-5, atol=1e-5)
        e = math.sqrt(1 - lmin / lmax)
        if abs(term.O[c, 0] - e) < 1e-5:
            own += 1
        else:
            differs += 1
    if rule == "own":
        assert differs == 0
    else:
        assert differs > 0 and own > 0
    np.testing.assert_allclose(term.It[sim.cells.alive_ids()],
                               [tensor(sim.cells.ci, c) for c in sim.cells.alive_ids()], atol=1e-8)


def test_parse_convergent_extension(tmp_path):
    from cc3dml import load_model
    xml = tmp_path / "m.xml"
    xml.write_text("""<CompuCell3D><Potts><Dimensions x="10" y="10" z="1"/><Steps>1</Steps></Potts>
<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
<Plugin Name="ConvergentExtension"><Alpha Type="A">0.5</Alpha><Alpha Type="A">0.7</Alpha>
<NeighborOrder>2</NeighborOrder></Plugin></CompuCell3D>""")
    m = load_model(xml)
    p = m.plugin("ConvergentExtension").params
    assert p.alpha == {1: 0.5} and p.neighbor_order == 2           # the first Alpha of a type wins
    assert "MomentOfInertia" in m.implicit
    assert any("Alpha of type A is given again" in w for w in m.warnings)
