"""Sampling distributions behind cpm reproduce's verdicts and the directionality study (issue 14):
synthetic pools with known distributions, fixed seeds."""
import math

import numpy as np

from cpm.cli import reproduce as R
from cpm.protocell import metrics as M
from cpm.protocell import study as S


def _pool(n, sigma_deg, d=10.0, seed=0, mean_deg=0.0):
    rng = np.random.default_rng(seed)
    a = np.radians(mean_deg + rng.normal(0.0, sigma_deg, n))
    r = rng.normal(d, 1.0, n)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


def test_where_falls():
    d = np.arange(100.0)
    w = M.where_falls(2.5, d)
    assert w["percentile"] == 3.0 and abs(w["p_two_sided"] - 0.06) < 1e-12
    assert M.where_falls(50.0, d)["p_two_sided"] == 1.0
    assert M.where_falls(-1.0, d)["p_two_sided"] == 0.0


def test_resampled_sigma_is_the_k10_statistic():
    pool = _pool(4000, 20.0)
    dist = M.resampled(pool, 10, "sigma_branch_deg", n=3000, seed=1)
    # σ of 10 normal draws (ddof 0): its median is ~0.93 of the true value, its spread ~0.23 σ
    assert 17.0 < np.median(dist) < 19.5
    assert 3.0 < np.std(dist) < 6.0
    assert len(M.resampled(pool, 10, "D_um", n=50)) == 50


def test_fraction_within():
    v = np.array([[1.0, 0.0]] * 7 + [[0.0, 1.0]] * 3)       # 7 along +x, 3 at +90° from it
    m = M.mean_direction_deg(v)
    assert abs(m - math.degrees(math.atan2(3, 7))) < 1e-9
    assert M.fraction_within(v, 30.0) == 0.7                   # the +x runs lie 23° off the mean
    assert M.fraction_within(np.zeros((3, 2))) != M.fraction_within(np.zeros((3, 2)))  # nan: nothing moved


def test_reference_test_power_and_size():
    pool = _pool(96, 25.0, d=40.0, seed=3)
    ours = M.mean_distance(pool)
    same = M.reference_test(pool, 48, ours, "D_um", n=2000, seed=2)
    assert same["p_two_sided"] > 0.5
    se = same["se"]                                            # ≈ sqrt(1/48 + 1/96) · sd(|p|) ≈ 0.18 µm
    assert 0.12 < se < 0.26
    assert abs(same["mdd_80"] - 2.80 * se) < 0.01 * se
    far = M.reference_test(pool, 48, ours + 4 * se, "D_um", n=2000, seed=2)
    assert far["p_two_sided"] < 0.01 and far["power_at_observed"] > 0.9


def test_sampling_check_rule():
    pool = _pool(200, 25.0, d=40.0, seed=4)
    # a point value in the bulk of the K = 10 distribution: consistent
    c = R.sampling_check(pool, {"sigma_deg": 24.0}, "sigma")
    assert c["ok"] and c["p"] > 0.1
    # far below every K = 10 σ: not consistent
    c = R.sampling_check(pool, {"sigma_deg": 5.0}, "sigma")
    assert not c["ok"] and c["p"] < R.IMPROBABLE
    # a bound: P(K = 10 D >= x)
    assert R.sampling_check(pool, {"D_um_min": 39.0}, "D")["p"] > 0.9
    assert not R.sampling_check(pool, {"D_um_min": 45.0}, "D")["ok"]
    # a range: the probability of a value inside it
    assert R.sampling_check(pool, {"D_um_range": (35.0, 45.0)}, "D")["p"] > 0.99


def test_pool_for_turns_rotations_to_the_row():
    v = _pool(12, 10.0, seed=5).tolist()
    settings = [{"genome_name": n, "version": "4.2.4", "cycles": 50, "zone": 400, "switches": [],
                 "vectors": S.turn(v, S.expected_direction(n)).tolist()} for n in S.ROTATIONS]
    row = next(r for r in R.ROWS if r.key == "hand-up")
    got, what = R.pool_for(row, "4.2.4", 50, 400, settings)
    assert len(got) == 48 and "48 runs" in what
    np.testing.assert_allclose(got[:12], S.turn(v, 90.0), atol=1e-9)   # each rotation's runs, turned to 90°
    assert R.pool_for(row, "4.2.4", 50, 200, settings) is None         # no runs at that zone
    assert R.pool_for(row, "4.8", 50, 400, settings) is None
    small = [dict(s, vectors=s["vectors"][:9]) for s in settings]      # 36 runs < MIN_POOL
    assert R.pool_for(row, "4.2.4", 50, 400, small) is None
    scaled = next(r for r in R.ROWS if r.key == "right-10")
    assert R.pool_for(scaled, "4.2.4", 50, 400, settings) is None      # pools are of 5×5 morphologies


def test_compare_and_spread():
    a, b = _pool(60, 20.0, seed=6), _pool(60, 20.0, seed=7)
    c = S.compare(a, b, "sigma_circular_deg", n=500)
    assert c["p_permutation"] > 0.05 and c["se"] > 0
    wide = _pool(60, 45.0, seed=8)
    assert S.compare(a, wide, "sigma_circular_deg", n=500)["p_permutation"] < 0.01
    assert S.spread_test([a, b, _pool(60, 20.0, seed=9)], "D_um", n=300)["p_permutation"] > 0.05
