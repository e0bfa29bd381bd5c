"""Curvature (cpm/energy/curvature.py): junctions form as CompuCell3D's plugin makes them, and the
bending energy's ΔE equals the change of the chain's total where CompuCell3D's ΔE is one (copies
that move the old cell alone, or the old cell and one of its partners; Medium onto a chain cell's
edge and a cell onto Medium), on the square and the hexagonal lattice.

Tolerance: CompuCell3D rounds the after-copy centres of mass to float32 (relative 6e-8, so
|δr| <= 3e-6 px on these lattices); K = 2 sin θ / |chord| with chords >= 4 px changes by at most
~4 |δr| / chord² per triple, so with λ = 50 and <= 5 triples |δΔE| < 1e-4: abs = 1e-3.
"""
import numpy as np
import pytest

from cpm.model.plugins.curvature import CurvaturePairParams, CurvatureParams, CurvatureTypeParams
from cpm.cells import VOLUME
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from tests.helpers import make_model, volume

LAM, EA = 50.0, -7.0


def _model(lattice):
    internal = {}
    for a, b in ((1, 2), (2, 2)):
        p = CurvaturePairParams(lambda_=LAM, activation_energy=EA)
        internal[(a, b)] = p
        internal[(b, a)] = p
    types = {1: CurvatureTypeParams(max_junctions=1, neighbor_order=1),
             2: CurvatureTypeParams(max_junctions=2, neighbor_order=1)}
    plugins = [volume(target=25.0, lam=2.0), PluginSpec("CenterOfMass"),
               PluginSpec("Curvature", CurvatureParams(internal=internal, types=types))]
    return make_model(dims=(40, 60, 1), plugins=plugins, neighbor_order=2, temperature=5.0, lattice_type=lattice)


def _chain(sim, types=(1, 2, 2, 2, 2, 1), size=5, x0=15, y0=12):
    """Cells stacked along y as CompuCell3D's ElongatedCells tutorial builds them, one cluster."""
    ids = []
    for i, t in enumerate(types):
        c = sim.create_cell(t, cluster_id=1)
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + size - 1, y0 + i * size, y0 + (i + 1) * size - 1, 0, 0), c)
        ids.append(c)
    return ids


@pytest.fixture(scope="module", params=["Square", "Hexagonal"])
def chain_sim(request):
    sim = Simulation(_model(request.param), sampler="boundary", seed=7)
    ids = _chain(sim)
    sim.warm_up()
    return sim, ids


def _term(sim):
    return next(t for t in sim.terms if t.name == "Curvature")


def test_junctions_form_along_the_chain(chain_sim):
    sim, ids = chain_sim
    term = _term(sim)
    assert all(term.partners(c) == [] for c in ids)
    # a copy of cell 2 onto a site touching cell 3 (same cluster, both with room) costs the
    # activation energy, and accepting it makes the junction
    lat = sim.lattice
    c1, c2 = ids[1], ids[2]
    y_edge = 12 + 2 * 5                              # first row of cell 3
    tgt = int(lat.index(17, y_edge, 0))
    assert lat.field[tgt] == c2
    dE, parts = sim.delta_energy(tgt, c1)
    i = [tk.name for tk in sim.term_kernels].index("Curvature")
    assert parts[i] == pytest.approx(np.float32(EA))
    sim.set_pixels([tgt], c1)
    assert term.partners(c1) == [c2] and term.partners(c2) == [c1]
    sim.set_pixels([tgt], c2)                         # restore the shape (no second junction: already partners)
    # the run links the rest: each end (max 1) to one centre, centres (max 2) in a row
    sim.sweeps(30)
    for a, b in zip(ids, ids[1:]):
        assert b in term.partners(a) and a in term.partners(b), (a, b, term.partners(a), term.partners(b))
    assert [len(term.partners(c)) for c in ids] == [1, 2, 2, 2, 2, 1]


def test_curvature_delta_is_the_chain_energy_difference(chain_sim):
    sim, ids = chain_sim
    term = _term(sim)
    assert [len(term.partners(c)) for c in ids] == [1, 2, 2, 2, 2, 1]   # saturated: no junction can form
    rs = np.random.RandomState(3)
    lat = sim.lattice
    i = [tk.name for tk in sim.term_kernels].index("Curvature")
    checked = 0
    tries = 0
    while checked < 120 and tries < 20000:
        tries += 1
        tgt = int(rs.randint(lat.n_sites))
        old = int(lat.field[tgt])
        if old == 0:
            new = int(rs.choice(ids))
        else:
            choices = [0] + term.partners(old)
            new = int(choices[rs.randint(len(choices))])
        if new == old or (old != 0 and sim.cells.ci[old, VOLUME] == 1):   # never empty a cell (other branch)
            continue
        # only boundary copies: the target touches the new cell (or Medium touches the target)
        from cpm.neighbors import neighbor_index
        from cpm.site_offsets import offset_at
        x, y, z = (int(v) for v in lat.coords(tgt))
        near = False
        for k in range(len(sim.copy_offsets)):
            dx, dy, dz = (int(v) for v in offset_at(sim.copy_offsets, k, y, z))
            q = int(neighbor_index(x, y, z, dx, dy, dz, *lat.dims, 0, 0, 0))
            if q >= 0 and lat.field[q] == new:
                near = True
        if not near:
            continue
        e0 = term.total(sim)
        _, parts = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        assert parts[i] == pytest.approx(term.total(sim) - e0, abs=1e-3), (old, new)
        checked += 1
    assert checked == 120
