"""The paper's metrics on synthetic displacement vectors (cpm.protocell.metrics)."""
import math

import numpy as np
import pytest

from cpm.protocell import metrics as M


def polar(r, deg):
    a = np.radians(np.asarray(deg, dtype=float))
    return np.stack([np.asarray(r) * np.cos(a), np.asarray(r) * np.sin(a)], axis=1)


def test_D_F_and_direction():
    v = polar([10, 20, 30, 40], [0, 0, 0, 0])
    m = M.summarize(v, cycles=10)
    assert m.D_um == pytest.approx(25.0)
    assert m.F == pytest.approx(2.5)                 # |mean p| / T
    assert m.sigma_deg == pytest.approx(0.0) and m.sigma_circular_deg == pytest.approx(0.0, abs=1e-6)
    assert m.mean_direction_deg == pytest.approx(0.0)
    assert (m.min_distance_um, m.max_distance_um) == (pytest.approx(10), pytest.approx(40))


def test_F_is_bounded_by_D_over_T_and_penalises_scatter():
    rng = np.random.default_rng(3)
    for _ in range(50):
        v = rng.normal(size=(7, 2)) * 10
        m = M.summarize(v, cycles=5)
        assert m.F <= m.D_um / 5 + 1e-12
    opposite = np.array([[10.0, 0.0], [-10.0, 0.0]])
    assert M.fitness(opposite, 1) == pytest.approx(0.0)
    assert M.mean_distance(opposite) == pytest.approx(10.0)


def test_plain_sigma_is_the_population_sd_of_atan2_angles():
    deg = [10, 20, 30, 60]
    v = polar([5, 5, 5, 5], deg)
    assert M.sigma_plain(v) == pytest.approx(np.std(deg))          # ddof 0, as the paper's formula
    assert M.sigma_branch(v) == pytest.approx(np.std(deg))


def test_sigma_wraps_at_180_but_circular_and_branch_do_not():
    deg = [170, 175, -175, -170]                                    # a tight group around 180°
    v = polar([5] * 4, deg)
    assert M.sigma_plain(v) > 170                                   # the plain sd breaks
    assert M.sigma_branch(v) == pytest.approx(np.std([170, 175, 185, 190]))
    assert M.sigma_circular(v) == pytest.approx(7.9, abs=0.1)
    assert abs(abs(M.mean_direction_deg(v)) - 180) < 1e-9


def test_circular_sigma_matches_plain_for_small_spread():
    rng = np.random.default_rng(1)
    deg = rng.normal(40, 5, size=200)
    v = polar(np.ones(200), deg)
    assert M.sigma_circular(v) == pytest.approx(M.sigma_plain(v), rel=0.02)


def test_runs_that_did_not_move_have_no_direction():
    v = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    assert M.mean_distance(v) == pytest.approx(2.0)
    assert M.sigma_plain(v) == pytest.approx(45.0)
    assert len(M.angles_deg(v)) == 2
    assert math.isnan(M.summarize(np.zeros((0, 2)), 1).D_um)
    with pytest.raises(ValueError):
        M.summarize(np.zeros((3, 3)), 1)


def test_angular_range_is_the_smallest_arc_containing_all_directions():
    assert M.angular_range_deg(polar([1, 1, 1], [10, 50, 30])) == (pytest.approx(10), pytest.approx(50))
    lo, hi = M.angular_range_deg(polar([1, 1, 1], [170, -170, 175]))
    assert lo == pytest.approx(170) and hi == pytest.approx(190)


def test_bootstrap_ci_is_deterministic_and_brackets_the_estimate():
    rng = np.random.default_rng(0)
    v = polar(rng.uniform(20, 40, 10), rng.normal(0, 10, 10))
    lo, hi = M.bootstrap_ci(v, "D_um", seed=5)
    assert (lo, hi) == M.bootstrap_ci(v, "D_um", seed=5)
    assert lo <= M.mean_distance(v) <= hi
    slo, shi = M.bootstrap_ci(v, "sigma_deg", seed=5)
    assert 0 <= slo <= shi
    assert M.bootstrap_ci(v[:1], "D_um") == (M.mean_distance(v[:1]),) * 2


def test_compare_samples_detects_a_shift_and_accepts_equal_samples():
    rng = np.random.default_rng(2)
    a = rng.normal([10, 0], 2, size=(40, 2))
    b = rng.normal([10, 0], 2, size=(40, 2))
    c = rng.normal([14, 0], 2, size=(40, 2))
    assert M.compare_samples(a, b, n_perm=500)["dx"]["p_value"] > 0.01
    assert M.compare_samples(a, c, n_perm=500)["dx"]["p_value"] < 0.01
