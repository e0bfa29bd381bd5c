"""Tests of cpm.rng: exact streams, CompuCell3D draw formulas, the fast generator."""

from __future__ import annotations

import io
import math
import pickle
import time

import numpy as np
import pytest
from numba import njit

from cpm import rng
from cpm.rng import (
    derive_seed, fast_geometric, fast_integer, fast_new, fast_ratio, fast_u64, knuth_integer,
    knuth_new, knuth_next_raw, knuth_ratio, knuth_seed, mt_integer, mt_new, mt_next_u32,
    mt_ratio, rng_state_copy,
)


# --------------------------------------------------------------------------------------------
# njit fill helpers (these also prove the draws work inside numba code)
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def _mt_fill(state, n):
    out = np.empty(n, dtype=np.uint64)
    for i in range(n):
        out[i] = mt_next_u32(state)
    return out


@njit(cache=True)
def _mt_int_fill(state, a, b, n):
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        out[i] = mt_integer(state, a, b)
    return out


@njit(cache=True)
def _knuth_raw_fill(state, n):
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        out[i] = knuth_next_raw(state)
    return out


@njit(cache=True)
def _fast_int_fill(state, a, b, n):
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        out[i] = fast_integer(state, a, b)
    return out


@njit(cache=True)
def _fast_ratio_fill(state, n):
    out = np.empty(n, dtype=np.float64)
    for i in range(n):
        out[i] = fast_ratio(state)
    return out


@njit(cache=True)
def _geom_fill(state, p, n):
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        out[i] = fast_geometric(state, p)
    return out


@njit(cache=True)
def _mt_sum(state, n):
    s = 0.0
    for _ in range(n):
        s += mt_ratio(state)
    return s


@njit(cache=True)
def _knuth_sum(state, n):
    s = 0.0
    for _ in range(n):
        s += knuth_ratio(state)
    return s


@njit(cache=True)
def _fast_sum(state, n):
    s = 0.0
    for _ in range(n):
        s += fast_ratio(state)
    return s


# --------------------------------------------------------------------------------------------
# MT19937
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 1, 5489, 123456789, 2**31, 2**32 - 1])
def test_mt_equals_numpy_randomstate(seed):
    n = 100_000
    ref = np.random.RandomState(seed)._bit_generator.random_raw(n)
    got = _mt_fill(mt_new(seed), n)
    np.testing.assert_array_equal(got, ref)


def test_mt_python_calls_match_njit_calls():
    a = mt_new(7)
    b = mt_new(7)
    got = [int(mt_next_u32(a)) for _ in range(1000)]
    np.testing.assert_array_equal(got, _mt_fill(b, 1000))


def test_mt_state_layout():
    st = mt_new(1)
    assert st.dtype == np.uint32 and st.shape == (625,)
    assert st[624] == 624  # twist before the first draw
    mt_next_u32(st)
    assert st[624] == 1
    assert st.shape == (rng.MT_STATE_SIZE,)


def test_mt_ratio_and_integer_formula():
    seed = 42
    raw = np.random.RandomState(seed)._bit_generator.random_raw(5000).astype(np.float64)
    st = mt_new(seed)
    ratios = np.array([mt_ratio(st) for _ in range(5000)])
    np.testing.assert_array_equal(ratios, raw / 4294967295.0)
    for a, b in [(0, 99), (0, 0), (3, 10), (-5, 5), (0, 7)]:
        raw = np.random.RandomState(seed)._bit_generator.random_raw(2000).astype(np.float64)
        expect = a + np.trunc((b - a + 1) * (raw / 4294967295.0)).astype(np.int64)
        got = _mt_int_fill(mt_new(seed), a, b, 2000)
        np.testing.assert_array_equal(got, np.minimum(expect, b))
        assert got.min() >= a and got.max() <= b


def _untemper(y):
    """Inverse of MT19937 output tempering (for building a state with a chosen output)."""
    y ^= y >> 18
    y ^= (y << 15) & 0xEFC60000
    x = y
    for _ in range(5):
        x = y ^ ((x << 7) & 0x9D2C5680)
    y = x & 0xFFFFFFFF
    x = y
    for _ in range(3):
        x = y ^ (x >> 11)
    return x & 0xFFFFFFFF


def test_mt_integer_clamps_ratio_one():
    """u32 = 2**32-1 gives ratio 1.0; CompuCell3D would return b+1, we return b."""
    st = mt_new(1)
    mt_next_u32(st)  # now twisted, read position 1
    st[1] = np.uint32(_untemper(0xFFFFFFFF))
    st[2] = np.uint32(_untemper(0xFFFFFFFF))
    probe = rng_state_copy(st)
    assert int(mt_next_u32(probe)) == 0xFFFFFFFF
    probe = rng_state_copy(st)
    assert mt_ratio(probe) == 1.0
    assert mt_integer(st, 0, 9) == 9
    assert mt_integer(st, 5, 5) == 5
    assert st[624] == 3  # exactly one raw value consumed per call


# --------------------------------------------------------------------------------------------
# Knuth subtractive (CompuCell3D Legacy)
# --------------------------------------------------------------------------------------------
class _Ran3:
    """Straightforward Numerical Recipes ran3 with CompuCell3D's seeding (independent
    reference: plain Python ints, 1-based ma[1..55])."""
    MBIG, MSEED, MZ = 1000000000, 161803398, 0

    def __init__(self, seed):
        s = seed & 0xFFFFFFFF
        if s >= 2**31:
            s -= 2**32
        self.idum = -s if s != -2**31 else -2**31
        self.iff = 0
        self.ma = [0] * 56
        for _ in range(100):
            self.next()

    def next(self):
        if self.idum < 0 or self.iff == 0:
            self.iff = 1
            mj = abs(self.MSEED - abs(self.idum)) % self.MBIG
            self.ma[55] = mj
            mk = 1
            for i in range(1, 55):
                ii = (21 * i) % 55
                self.ma[ii] = mk
                mk = mj - mk
                if mk < self.MZ:
                    mk += self.MBIG
                mj = self.ma[ii]
            for _ in range(4):
                for i in range(1, 56):
                    self.ma[i] -= self.ma[1 + (i + 30) % 55]
                    if self.ma[i] < self.MZ:
                        self.ma[i] += self.MBIG
            self.inext, self.inextp, self.idum = 0, 31, 1
        self.inext = 1 if self.inext == 55 else self.inext + 1
        self.inextp = 1 if self.inextp == 55 else self.inextp + 1
        mj = self.ma[self.inext] - self.ma[self.inextp]
        if mj < self.MZ:
            mj += self.MBIG
        self.ma[self.inext] = mj
        return mj


def test_knuth_first_values_seed_1():
    """First draws of the Potts stream for RandomSeed 1 (after the 100 warm-up draws).

    Pinned values; test_site_selection.py shows this stream reproduces CompuCell3D's traces.
    """
    st = knuth_new(1)
    assert [int(v) for v in _knuth_raw_fill(st, 5)] == [
        699524945, 490831550, 49026156, 142850277, 197736403]
    st = knuth_new(1)
    assert knuth_ratio(st) == 699524945 * (1.0 / 1e9)
    assert knuth_integer(st, 0, 99) == int(100 * 0.490831550)


@pytest.mark.parametrize("seed", [1, 0, 7, 161803398, 2**31 - 1, 2**31, 2**31 + 5, 2**32 - 1])
def test_knuth_matches_reference(seed):
    ref = _Ran3(seed)
    expect = [ref.next() for _ in range(3000)]
    got = _knuth_raw_fill(knuth_new(seed), 3000)
    np.testing.assert_array_equal(got, expect)


def test_knuth_state_layout_and_range():
    st = knuth_new(3)
    assert st.dtype == np.int64 and st.shape == (rng.KNUTH_STATE_SIZE,)
    assert st[59] == 1 and st[58] == 1  # initialised; idum set to 1 after initialisation
    raw = _knuth_raw_fill(st, 20000)
    assert raw.min() >= 0 and raw.max() < 10**9
    vals = [knuth_integer(st, 2, 4) for _ in range(3000)]
    assert set(vals) == {2, 3, 4}


def test_knuth_reseed_shared_state_semantics():
    """CompuCell3D's Legacy state is static: a seed with -(int)seed >= 0 does not restart an
    initialised stream (it only draws 100 more), a negative one does."""
    st = knuth_new(1)
    _knuth_raw_fill(st, 5)
    cont = rng_state_copy(st)
    knuth_seed(st, 0)  # idum = 0: no restart
    _knuth_raw_fill(cont, 100)
    assert st[58] == 0  # idum stays as set (CompuCell3D: per instance); same stream position
    np.testing.assert_array_equal(st[:58], cont[:58])
    np.testing.assert_array_equal(_knuth_raw_fill(st, 200), _knuth_raw_fill(cont, 200))
    knuth_seed(st, 1)  # idum = -1: restart
    np.testing.assert_array_equal(st, knuth_new(1))


# --------------------------------------------------------------------------------------------
# fast generator
# --------------------------------------------------------------------------------------------
def test_splitmix64_reference_vector():
    x = np.uint64(1234567)
    out = []
    for _ in range(5):
        x, z = rng.splitmix64(np.uint64(x))
        out.append(int(z))
    assert out == [6457827717110365317, 3203168211198807973, 9817491932198370423,
                   4593380528125082431, 16408922859458223821]


def test_xoshiro256starstar_reference_vector():
    st = np.array([1, 2, 3, 4], dtype=np.uint64)
    got = [int(fast_u64(st)) for _ in range(10)]
    assert got == [11520, 0, 1509978240, 1215971899390074240, 1216172134540287360,
                   607988272756665600, 16172922978634559625, 8476171486693032832,
                   10595114339597558777, 2904607092377533576]


def test_fast_seeding():
    a = fast_new(2**64 - 1)
    b = fast_new(-1)
    np.testing.assert_array_equal(a, b)  # seeds are taken mod 2**64
    assert a.dtype == np.uint64 and a.shape == (4,)
    assert not np.array_equal(fast_new(0), fast_new(1))
    st = np.empty(4, dtype=np.uint64)
    rng.fast_seed(st, 99)
    np.testing.assert_array_equal(st, fast_new(99))


def test_fast_ratio_range_and_mean():
    n = 400_000
    u = _fast_ratio_fill(fast_new(5), n)
    assert u.min() >= 0.0 and u.max() < 1.0
    # mean of U(0,1): sd 1/sqrt(12 n); allow 5 standard errors
    assert abs(u.mean() - 0.5) < 5 / math.sqrt(12 * n)


@pytest.mark.parametrize("a,b", [(0, 5), (10, 10), (-3, 3), (0, 99)])
def test_fast_integer_uniform(a, b):
    """Chi-square over the b-a+1 values; with a fixed seed the statistic is deterministic,
    the bound (mean + 6 sd of chi2(k-1)) only guards against a broken generator."""
    n = 120_000
    v = _fast_int_fill(fast_new(11), a, b, n)
    assert v.min() >= a and v.max() <= b
    k = b - a + 1
    if k == 1:
        return
    counts = np.bincount(v - a, minlength=k)
    e = n / k
    chi2 = ((counts - e) ** 2 / e).sum()
    dof = k - 1
    assert chi2 < dof + 6 * math.sqrt(2 * dof)


def test_fast_integer_wide_ranges():
    st = fast_new(3)
    big = 70000 * 70000  # > 2**32
    v = _fast_int_fill(st, 0, big - 1, 20000)
    assert v.min() >= 0 and v.max() < big
    assert v.max() > 2**32  # the high part of the range is reachable
    lo, hi = -(2**62), 2**62
    v = _fast_int_fill(st, lo, hi, 1000)
    assert v.min() >= lo and v.max() <= hi


@pytest.mark.parametrize("p", [0.9, 0.5, 0.1, 0.01])
def test_fast_geometric_moments(p):
    """Failures before the first success: mean (1-p)/p, variance (1-p)/p^2.

    Tolerance 5 standard errors: SE(mean) = sqrt(var/n); SE(var) = sqrt((mu4 - var^2)/n)
    with mu4 = (1-p)(p^2 - 9p + 9)/p^4 (the geometric fourth central moment).
    """
    n = 200_000
    k = _geom_fill(fast_new(17), p, n)
    assert k.min() >= 0
    mean = (1 - p) / p
    var = (1 - p) / p**2
    mu4 = (1 - p) * (p * p - 9 * p + 9) / p**4
    assert abs(k.mean() - mean) < 5 * math.sqrt(var / n)
    assert abs(k.var() - var) < 5 * math.sqrt((mu4 - var**2) / n)
    # P(K = 0) = p, binomial SE
    assert abs((k == 0).mean() - p) < 5 * math.sqrt(p * (1 - p) / n)


def test_fast_geometric_edges():
    st = fast_new(1)
    before = st.copy()
    assert fast_geometric(st, 1.0) == 0
    assert fast_geometric(st, 1.5) == 0
    np.testing.assert_array_equal(st, before)  # p >= 1 draws nothing
    big = np.iinfo(np.int64).max
    assert fast_geometric(st, 0.0) == big
    assert fast_geometric(st, -1.0) == big
    assert fast_geometric(st, float("nan")) == big
    v = _geom_fill(st, 1e-300, 1000)  # tiny p: huge but valid counts, no overflow
    assert (v >= 0).all() and (v > 10**15).mean() > 0.99
    v = _geom_fill(st, 1e-12, 1000)
    assert (v >= 0).all()
    assert abs(np.log(v[v > 0].astype(float)).mean() - (np.log(1e12) - 0.5772)) < 0.3


# --------------------------------------------------------------------------------------------
# seeds, states, registry
# --------------------------------------------------------------------------------------------
def test_derive_seed():
    assert derive_seed(1, 0) == derive_seed(1, 0)  # deterministic
    assert [derive_seed(1, k) for k in range(3)] == [332649124, 3663181778,
                                                     derive_seed(1, 2)]
    seeds = [derive_seed(12345, k) for k in range(10000)]
    assert all(0 <= s <= 2**32 - 1 for s in seeds)
    assert len(set(seeds)) == len(seeds)
    assert derive_seed(1, 5) != derive_seed(2, 5)
    # well mixed: neighbouring replicates differ in about half of their 32 bits
    flips = [bin(derive_seed(7, k) ^ derive_seed(7, k + 1)).count("1") for k in range(2000)]
    assert abs(np.mean(flips) - 16) < 0.5
    with pytest.raises(ValueError):
        derive_seed(1, -1)


@pytest.mark.parametrize("kind", sorted(rng.GENERATORS))
def test_state_pickle_and_copy(kind):
    new, ratio, integer = rng.GENERATORS[kind]
    st = rng.new_state(kind, 2024)
    for _ in range(700):  # past an MT twist boundary
        ratio(st)
    saved = pickle.loads(pickle.dumps(st))
    copy = rng_state_copy(st)
    assert copy.dtype == st.dtype and copy is not st
    a = [ratio(st) for _ in range(50)] + [integer(st, 0, 1000) for _ in range(50)]
    b = [ratio(saved) for _ in range(50)] + [integer(saved, 0, 1000) for _ in range(50)]
    c = [ratio(copy) for _ in range(50)] + [integer(copy, 0, 1000) for _ in range(50)]
    assert a == b == c
    buf = io.BytesIO()  # plain arrays: np.save / np.load restore the exact position
    np.save(buf, st)
    buf.seek(0)
    loaded = np.load(buf)
    assert loaded.dtype == st.dtype
    assert [ratio(loaded) for _ in range(20)] == [ratio(st) for _ in range(20)]


def test_new_state_unknown_kind():
    with pytest.raises(ValueError):
        rng.new_state("Nope", 1)


def test_draws_are_cheap_inside_numba():
    """Loose bound (machines differ): 10^7 draws of each kind well under a second each."""
    for fn, st in ((_mt_sum, mt_new(1)), (_knuth_sum, knuth_new(1)), (_fast_sum, fast_new(1))):
        fn(st, 10)  # compile / load
        t0 = time.perf_counter()
        s = fn(st, 10_000_000)
        dt = time.perf_counter() - t0
        assert 0.49e7 < s < 0.51e7
        assert dt < 2.0, f"{fn.__name__}: {dt:.2f}s for 1e7 draws"
