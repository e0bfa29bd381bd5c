"""BiasVectorSteppable: the distribution of its vectors, its schedule and its random stream.

Sampling tolerances (N independent cells, fixed seeds, so each check is deterministic; the
bounds are what an unbiased generator passes except with probability < 1e-3 each):

* uniform angle / uniform z: Kolmogorov–Smirnov distance D < 1.95/√N (the 0.1 % critical value);
* means of the components: |mean| < 4·σ/√N with σ² = 1/2 (2D unit vector) or 1/3 (3D);
* persistence b' = α b + (1 − α) n: the regression slope α̂ = Σ b·b' / Σ |b|² differs from α by
  Σ b·r / Σ|b|² with r = (1 − α) n independent of b, so its standard error is
  (1 − α) σ_n / √Σ|b|² (σ_n² = 1/2 or 1/3 per component); |α̂ − α| < 5 SE;
* stationary E|b|² = (1 − α)/(1 + α) (from E|b|² = α² E|b|² + (1 − α)²): |mean − that| < 5
  sample std/√N.
"""
import math

import numpy as np
import pytest

from cpm.model.spec import BiasVectorSteppableSpec, ImplicitMotilityParams, PluginSpec
from cpm.bias_vector import BiasVectorSteppable, flat_axis
from cpm.cells import BIAS_VEC_X, TYPE
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, volume

N = 20000


def _many(dims, spec, seed=7, n=N, n_types=4, sampler="boundary"):
    sim = Simulation(make_model(dims, plugins=[volume()], n_types=n_types), sampler=sampler, seed=seed)
    for i in range(n):
        sim.create_cell(1 + i % (n_types - 1))      # empty cells: alive, in the inventory
    return sim, BiasVectorSteppable(spec, sim)


def _bias(sim):
    ids = sim.cells.alive_ids()
    return ids, sim.cells.cf[ids, BIAS_VEC_X:BIAS_VEC_X + 3].copy()


def _ks_uniform(u):
    u = np.sort(u)
    n = len(u)
    i = np.arange(1, n + 1)
    return max(np.max(i / n - u), np.max(u - (i - 1) / n))


@pytest.mark.parametrize("dims,flat", [((9, 8, 1), 2), ((9, 1, 7), 1), ((1, 8, 7), 0)],
                         ids=["z-flat", "y-flat", "x-flat"])
def test_white_2d_unit_vectors_uniform_on_the_circle(dims, flat):
    sim, st = _many(dims, BiasVectorSteppableSpec())
    assert flat_axis(dims) == flat
    _, b0 = _bias(sim)
    assert np.all(b0 == [1.0, 0.0, 0.0])                 # CellG's default until the first step
    st.step(0)
    _, b = _bias(sim)
    assert np.all(b[:, flat] == 0.0)
    p, q = [a for a in range(3) if a != flat]
    assert np.allclose(b[:, p] ** 2 + b[:, q] ** 2, 1.0, rtol=0, atol=1e-12)
    theta = (np.arctan2(b[:, q], b[:, p]) / (2 * math.pi)) % 1.0
    assert _ks_uniform(theta) < 1.95 / math.sqrt(N)
    for a in (p, q):
        assert abs(b[:, a].mean()) < 4 * math.sqrt(0.5 / N)


def test_white_3d_unit_vectors_uniform_on_the_sphere():
    sim, st = _many((6, 5, 4), BiasVectorSteppableSpec())
    st.step(0)
    _, b = _bias(sim)
    assert np.allclose((b ** 2).sum(axis=1), 1.0, rtol=0, atol=1e-12)
    # uniform on the sphere: z uniform on [-1, 1] (Archimedes), azimuth uniform, independent
    assert _ks_uniform((b[:, 2] + 1) / 2) < 1.95 / math.sqrt(N)
    assert _ks_uniform((np.arctan2(b[:, 1], b[:, 0]) / (2 * math.pi)) % 1.0) < 1.95 / math.sqrt(N)
    for a in range(3):
        assert abs(b[:, a].mean()) < 4 * math.sqrt(1 / 3 / N)
    # a second step draws new vectors (white: no memory)
    st.step(1)
    _, b2 = _bias(sim)
    assert abs(float((b * b2).sum(axis=1).mean())) < 4 * math.sqrt(1 / 3 / N)


@pytest.mark.parametrize("dims", [(9, 8, 1), (6, 5, 4)], ids=["2D", "3D"])
def test_persistent_bias_has_the_alpha_correlation(dims):
    alpha = {1: 0.6, 2: 0.9}                            # type 3 not listed: Alpha 0
    sim, st = _many(dims, BiasVectorSteppableSpec(bias_type="persistent", alpha=alpha))
    sigma2 = 0.5 if 1 in dims else 1 / 3
    for m in range(80):                                 # 0.9^80 ~ 2e-4 of the start remains
        st.step(m)
    ids, b = _bias(sim)
    st.step(80)
    _, b1 = _bias(sim)
    types = sim.cells.ci[ids, TYPE]
    if 1 in dims:
        assert np.all(b1[:, 2] == 0.0)
    for t, a in alpha.items():
        x, y = b[types == t], b1[types == t]
        s = float((x * x).sum())
        slope = float((x * y).sum()) / s
        se = (1 - a) * math.sqrt(sigma2) / math.sqrt(s)
        assert abs(slope - a) < 5 * se, (t, slope, a, se)
        r2 = (y * y).sum(axis=1)
        assert abs(r2.mean() - (1 - a) / (1 + a)) < 5 * r2.std() / math.sqrt(len(r2)), (t, r2.mean())
    # Alpha 0: plain white noise, unit vectors
    assert np.allclose((b1[types == 3] ** 2).sum(axis=1), 1.0, rtol=0, atol=1e-12)


def test_alpha_one_keeps_a_vector_and_manual_is_white():
    sim, st = _many((9, 8, 1), BiasVectorSteppableSpec(bias_type="persistent", alpha={1: 1.0, 2: 1.0, 3: 1.0}),
                    n=50)
    sim.cells.cf[1:51, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.6, -0.8, 0.5)
    st.step(0)
    _, b = _bias(sim)
    assert np.all(b == [0.6, -0.8, 0.0])                # the flat axis is zeroed, the rest kept
    sim, st = _many((9, 8, 1), BiasVectorSteppableSpec(bias_type="manual"), n=50)
    sim.cells.cf[1:51, BIAS_VEC_X:BIAS_VEC_X + 3] = (0.6, -0.8, 0.0)
    st.step(0)
    _, b = _bias(sim)                                   # CompuCell3D's placeholder: white noise
    assert np.allclose((b ** 2).sum(axis=1), 1.0) and not np.any(np.all(b == [0.6, -0.8, 0.0], axis=1))


@pytest.mark.parametrize("sampler", ["boundary", "exact"])
def test_stream_is_seeded_from_the_run_and_separate_from_the_metropolis_one(sampler):
    runs = []
    for seed in (3, 3, 4):
        sim, st = _many((6, 5, 4), BiasVectorSteppableSpec(), seed=seed, n=100, sampler=sampler)
        before = sim.rng_state.copy()
        st.step(0)
        assert np.array_equal(sim.rng_state, before)    # the Metropolis stream is not touched
        runs.append(_bias(sim)[1])
    assert np.array_equal(runs[0], runs[1]) and not np.array_equal(runs[0], runs[2])
    assert st.kind == {"boundary": 2, "exact": 0}[sampler]   # fast; exact 4.8: MersenneTwister


def _motility_model(steppables=(), dims=(24, 24, 1)):
    m = make_model(dims, plugins=[volume(), contact(),
                                  PluginSpec("ImplicitMotility", ImplicitMotilityParams(mode="by_cell"))],
                   implicit=("CenterOfMass",))
    m.steppables = list(steppables)
    return m


def test_implicitly_loaded_by_implicit_motility_and_run_after_each_sweep():
    sim = Simulation(_motility_model(), sampler="boundary", seed=1)
    fill_random_cells(sim, 6, seed=1)
    bv = [s for s in sim.solvers if s.name == "BiasVectorSteppable"]
    assert len(bv) == 1 and bv[0].spec.implicit and bv[0].spec.bias_type == "white" and bv[0].frequency == 1
    ids = sim.cells.alive_ids()
    assert np.all(sim.cells.cf[ids, BIAS_VEC_X:BIAS_VEC_X + 3] == [1.0, 0.0, 0.0])
    sim.sweep()
    b = sim.cells.cf[ids, BIAS_VEC_X:BIAS_VEC_X + 3]
    assert bv[0].steps == 1 and np.allclose((b ** 2).sum(axis=1), 1.0) and np.all(b[:, 2] == 0)
    # declared in the XML: that one (with its parameters and frequency), no second one
    spec = BiasVectorSteppableSpec(bias_type="persistent", alpha={1: 0.5}, frequency=2)
    sim = Simulation(_motility_model([spec]), sampler="boundary", seed=1)
    bv = [s for s in sim.solvers if s.name == "BiasVectorSteppable"]
    assert len(bv) == 1 and bv[0].spec is spec and bv[0].persistent
    for m in range(5):
        sim.mcs = m
        sim.sweep()
    assert bv[0].steps == 3                              # MCS 0, 2, 4
    # without ImplicitMotility nothing is added
    sim = Simulation(make_model((24, 24, 1), plugins=[volume()]), sampler="boundary", seed=1)
    assert sim.solvers == []
