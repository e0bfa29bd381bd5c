"""AdhesionFlex, ContactLocalProduct, ContactMultiCad: the kernel's ΔE equals E(after) − E(before)
with E recomputed from the lattice (``total``), on random lattices in 2D and 3D, NoFlux and
periodic, with random per-cell levels (vectors of different lengths included), clusters,
WeightEnergyByDistance and each function variant; and ``total`` itself on a hand-computed
configuration."""
import zlib

import numpy as np
import pytest

from cpm.model.spec import AdhesionFlexParams, ContactLocalProductParams, ContactMultiCadParams, PluginSpec
from cpm.simulation import Simulation
from steppables.facades import of
from tests.energy.test_delta_matches_total import GEOMS, _check
from tests.helpers import fill_random_cells, make_model


def _sym(rs, n, lo=-3.0, hi=3.0):
    m = {}
    for i in range(n):
        for j in range(i, n):
            m[(i, j)] = m[(j, i)] = float(np.round(rs.uniform(lo, hi), 3))
    return m


def adhesion(formula, order=2, weight=False):
    rs = np.random.RandomState(1)
    p = AdhesionFlexParams(molecules=["NCad", "NCam", "Int"],
                           densities={0: [0.5, 0.0, 1.25], 1: [2.0, 1.5, 0.1], 2: [0.3, 3.0, 1.0]},
                           binding=_sym(rs, 3), formula=formula, neighbor_order=order, weight_by_distance=weight)
    return PluginSpec("AdhesionFlex", p)


def local_product(function="linear", medium_local=False, expression=None, order=2, weight=False):
    rs = np.random.RandomState(2)
    p = ContactLocalProductParams(specificity=_sym(rs, 3, -4.0, 4.0), function=function, medium_local=medium_local,
                                  expression=expression, variables=("K1", "K2"), energy_offset=0.3,
                                  neighbor_order=order, weight_by_distance=weight)
    return PluginSpec("ContactLocalProduct", p)


def multi_cad(order=2, weight=False):
    rs = np.random.RandomState(3)
    p = ContactMultiCadParams(energies=_sym(rs, 3, 0.0, 10.0), cadherins=["A", "B", "C"],
                              specificity=_sym(rs, 3, -2.0, 2.0), energy_offset=-0.7, neighbor_order=order,
                              weight_by_distance=weight)
    return PluginSpec("ContactMultiCad", p)


CASES = {
    "adhesion-min-NO2": lambda: adhesion("min(Molecule1,Molecule2)"),
    "adhesion-custom-NO3-weighted": lambda: adhesion("Molecule1*Molecule2+0.5*(Molecule1+Molecule2)^2", 3, True),
    "clp-linear": lambda: local_product(),
    "clp-quadratic-medium-local": lambda: local_product("quadratic", medium_local=True),
    "clp-min-NO1": lambda: local_product("min", order=1),
    "clp-custom-weighted": lambda: local_product("custom", expression="sin(K1*K2)+K1+K2", order=3, weight=True),
    "multicad-NO2-weighted": lambda: multi_cad(weight=True),
}


def _random_levels(sim, rs):
    """Random per-cell vectors through each plugin's API; some shorter than the plugin reads."""
    term, api = sim.terms[0], of(sim.terms[0])
    cells = [int(c) for c in sim.cells.alive_ids()]
    if term.name == "AdhesionFlex":
        api.overrideInitialization()          # keep these instead of the type densities
        for k, c in enumerate(cells):
            n = 1 if k % 4 == 0 else 3
            api.assignNewAdhesionMoleculeDensityVector(c, rs.uniform(0, 4, n))
        api.assignNewMediumAdhesionMoleculeDensityVector(rs.uniform(0, 2, 3))
    elif term.name == "ContactLocalProduct":
        # multiples of 1/8: the float32 products are exact, so J(a, b) == J(b, a) (CompuCell3D's
        # quadratic c·c·c'·c' in float32 is not symmetric in general, and ΔE then is no exact total
        # difference; its rounding is tested against the Python reference in test_pair_energy_*)
        for c in cells:
            api.setCadherinConcentrationVec(c, rs.randint(0, 25, 2) / 8.0)
    else:
        acc = api.getContactMultiCadDataAccessorPtr()
        for k, c in enumerate(cells):
            d = acc.get(c)
            for i in range(1 if k % 3 == 0 else 3):
                d.assignValue(i, float(rs.uniform(0, 3)))


@pytest.mark.parametrize("geom", GEOMS, ids=lambda g: f"{'3D' if g[0][2] > 1 else '2D'}-{'-'.join(b[0] for b in g[1])}")
@pytest.mark.parametrize("case", list(CASES))
def test_delta_energy_equals_total_difference(case, geom):
    dims, bnd = geom
    sim = Simulation(make_model(dims, bnd, [CASES[case]()], neighbor_order=2), sampler="exact", seed=3)
    seed = zlib.crc32(case.encode()) % 1000
    fill_random_cells(sim, n_cells=10, seed=seed, block=3, clusters=case.endswith("weighted"))
    _random_levels(sim, np.random.RandomState(seed))
    _check(sim, np.random.RandomState(7))


def test_adhesion_flex_type_densities_from_the_first_evaluation():
    """Without random levels: the deferred type densities apply to ΔE and total alike."""
    sim = Simulation(make_model((14, 13, 1), plugins=[adhesion("min(Molecule1,Molecule2)")], neighbor_order=2),
                     sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=10, seed=5, block=3)
    term = sim.terms[0]
    before = term.total(sim)
    assert not term.initialized and before != 0.0
    _check(sim, np.random.RandomState(7), n=40)
    assert term.initialized


@pytest.mark.parametrize("case", list(CASES))
def test_pair_energy_kernel_equals_python_reference(case):
    """The compiled pair energy J(a, b) equals the term's Python reference bit for bit (float32
    products in CompuCell3D's order, the formula program against the Python evaluator)."""
    from cpm.energy import adhesion_flex, contact_local_product, contact_multi_cad
    sim = Simulation(make_model((14, 13, 1), plugins=[CASES[case]()], neighbor_order=2), sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=8, seed=11, block=3)
    t = sim.terms[0]
    rs = np.random.RandomState(5)
    if t.name == "AdhesionFlex":
        t.initialize_densities(sim)
    cells = [0] + [int(c) for c in sim.cells.alive_ids()]
    for c in cells:
        t.vec.values[c, :] = rs.uniform(0, 3.5, t.vec.width).astype(np.float32)
    ci, v = sim.cells.ci, t.vec.values
    for a in cells:
        for b in cells:
            if a == b == 0:
                continue
            if t.name == "AdhesionFlex":
                k = adhesion_flex.pair_energy(a, b, v, t.B, t.nmol, t.code, t.consts, t.stack)
            elif t.name == "ContactLocalProduct":
                k = contact_local_product.pair_energy(a, b, ci, v, t.K, t.cfg, t.offset[0], t.code, t.consts,
                                                      t.stack)
            else:
                k = contact_multi_cad.pair_energy(a, b, ci, v, t.E, t.Sp, t.ncad, t.offset[0])
            assert k == t.pair_energy(a, b, v), (a, b)


# ------------------------------------------------------------------------ hand-computed totals
def _line(plugin):
    """A 4×1 NoFlux lattice, NeighborOrder 1: cell 1 (type 1) at x = 0, 1; cell 2 (type 2) at
    x = 2; Medium at x = 3.  Pairs with energy: (1, 2) once, (2, Medium) once."""
    sim = Simulation(make_model((4, 1, 1), plugins=[plugin], neighbor_order=1), sampler="exact", seed=1)
    a = sim.create_cell(1)
    b = sim.create_cell(2)
    sim.set_pixels([0, 1], a)
    sim.set_pixels([2], b)
    return sim, a, b


def test_total_adhesion_flex_by_hand():
    p = AdhesionFlexParams(molecules=["X", "Y"], densities={0: [0.0, 4.0], 1: [1.0, 2.0], 2: [3.0, 0.5]},
                           binding={(0, 0): 2.0, (0, 1): -1.0, (1, 0): -1.0, (1, 1): 0.5},
                           formula="min(Molecule1,Molecule2)", neighbor_order=1)
    sim, a, b = _line(PluginSpec("AdhesionFlex", p))
    m = min
    # J = −Σ_ij min(d_a[i], d_b[j]) B[i][j]
    j12 = -(m(1, 3) * 2.0 + m(1, 0.5) * -1.0 + m(2, 3) * -1.0 + m(2, 0.5) * 0.5)
    j2m = -(m(3, 0) * 2.0 + m(3, 4) * -1.0 + m(0.5, 0) * -1.0 + m(0.5, 4) * 0.5)
    assert sim.terms[0].total(sim) == pytest.approx(j12 + j2m, abs=1e-12)


def test_total_contact_local_product_by_hand():
    spec = {(0, 0): 0.0, (0, 1): -16.0, (1, 0): -16.0, (0, 2): -5.0, (2, 0): -5.0,
            (1, 1): -2.0, (1, 2): -2.75, (2, 1): -2.75, (2, 2): -1.0}
    for fn, g, medium_local in (("linear", 2.0 * 3.0, False), ("quadratic", 4.0 * 9.0, False),
                                ("min", 2.0, True)):
        p = ContactLocalProductParams(specificity=spec, function=fn, medium_local=medium_local,
                                      energy_offset=0.5, neighbor_order=1)
        sim, a, b = _line(PluginSpec("ContactLocalProduct", p))
        pl = of(sim.terms[0])
        pl.setCadherinConcentrationVec(a, [2.0, 7.0])
        pl.setCadherinConcentrationVec(b, [3.0, 9.0])
        cell_medium = 0.5 - (9.0 if medium_local else -5.0)
        assert sim.terms[0].total(sim) == pytest.approx(0.5 - g * -2.75 + cell_medium, abs=1e-12), fn


def test_total_contact_multi_cad_by_hand():
    p = ContactMultiCadParams(energies={(1, 2): 4.0, (2, 1): 4.0, (0, 2): 1.5, (2, 0): 1.5}, cadherins=["A", "B"],
                              specificity={(0, 0): -1.0, (0, 1): 0.5, (1, 0): 0.5, (1, 1): 2.0},
                              energy_offset=0.25, neighbor_order=1)
    sim, a, b = _line(PluginSpec("ContactMultiCad", p))
    acc = of(sim.terms[0]).getContactMultiCadDataAccessorPtr()
    acc.get(a).assignValue(0, 2.0)            # cell a: [2, 0] (B beyond its vector reads 0)
    d = acc.get(b)
    d.assignValue(0, 1.0)
    d.assignValue(1, 3.0)
    binding = 2.0 * 1.0 * -1.0 + 2.0 * 3.0 * 0.5
    assert sim.terms[0].total(sim) == pytest.approx((0.25 + 4.0 - binding) + (0.25 + 1.5), abs=1e-12)
