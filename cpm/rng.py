"""Random number streams for the engine.

Every generator is a plain numpy array (its *state*) plus a few ``@njit`` functions that
take the state as first argument and advance it in place.  Nothing here allocates or touches
Python objects per draw, so the draws can be called from inside other numba code.  States
pickle, save into checkpoints (``np.save``) and restore exactly; :func:`rng_state_copy`
copies one.

Three generators, one naming pattern (``<kind>_ratio(state)``, ``<kind>_integer(state, a, b)``)
so the engine can pick the functions of one kind when it generates its kernel:

``mt``    CompuCell3D's default ``MersenneTwister``: ``std::mt19937`` seeded with the
          standard ``init_genrand(seed)``.  Its 32-bit outputs equal
          ``numpy.random.RandomState(seed)._bit_generator.random_raw()``.
          State: ``np.uint32[625]``; words 0..623 are the MT state vector, word 624 is the
          read position (624 = "twist before the next draw").
``knuth`` CompuCell3D's ``Legacy`` generator: Knuth's subtractive method as in Numerical
          Recipes ``ran3`` (MBIG = 1e9, MSEED = 161803398, MZ = 0, FAC = 1e-9).
          State: ``np.int64[60]``; entries 0..55 are ``ma[0..55]`` (``ma[0]`` unused),
          56 = ``inext``, 57 = ``inextp``, 58 = ``idum``, 59 = ``iff`` (1 once initialised).
          Seeding as CompuCell3D does it (``setSeed``): ``idum = -(int)seed`` followed by
          **100 warm-up draws**.  The draw after the warm-up is the first one the Potts
          sweep sees (confirmed by replaying CompuCell3D's recorded traces, see
          tests/unit/test_site_selection.py).  Always create/seed states with
          :func:`knuth_new` / :func:`knuth_seed`: the table initialisation happens there,
          not in the draw (a zero array is not a valid state).
``fast``  xoshiro256** seeded by splitmix64 from a 64-bit seed, for the non-exact
          (boundary) sampler.  State: ``np.uint64[4]``.

CompuCell3D's draws (``RandomNumberGenerators.h``):

* ``getRatio``: MersenneTwister ``u32 / 4294967295.0``, which lies in [0, 1] *inclusive*;
  Legacy ``value * 1e-9`` in [0, 1).
* ``getInteger(a, b) = a + long((b - a + 1) * getRatio())``.  With MersenneTwister a raw value
  of 2**32 - 1 gives ratio 1.0 exactly and CompuCell3D returns ``b + 1`` (out of range,
  probability 2**-32 per draw).  :func:`mt_integer` clamps that case to ``b``; this is the
  only place where our stream can differ from CompuCell3D's, and it does not change how
  many raw values are consumed.

Other facts the engine must honour (cc3d-semantics §2.3, §2.7):

* The Potts stream is a fresh generator seeded with the Potts ``RandomSeed``; nothing drawn
  during initialisation (Uniform/Blob initialisers use a separate singleton) shifts it.
* The Legacy generator's state is ``static`` in CompuCell3D (all instances share it).
  Seeding again with a seed whose ``-(int)seed`` is >= 0 (seeds 2**31+1 .. 2**32-1, or 0)
  does **not** restart the shared stream once it has been initialised; it only makes 100
  more draws.  :func:`knuth_seed` on an existing state reproduces that; :func:`knuth_new`
  gives a process-fresh state.
* Per attempt the draws are x, y, z (z drawn even when Nz == 1), the neighbour index, and the
  acceptance ratio only when P < 1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm.kernels.jit import hot

__all__ = [
    "MT_STATE_SIZE", "KNUTH_STATE_SIZE", "FAST_STATE_SIZE",
    "mt_new", "mt_seed", "mt_next_u32", "mt_ratio", "mt_integer",
    "knuth_new", "knuth_seed", "knuth_next_raw", "knuth_next_ratio", "knuth_ratio",
    "knuth_integer",
    "fast_new", "fast_seed", "fast_u64", "fast_ratio", "fast_integer", "fast_geometric", "fast_geometric_lq",
    "splitmix64", "derive_seed", "rng_state_copy", "new_state", "GENERATORS",
]

# --------------------------------------------------------------------------------------------
# constants (numpy scalars, so numba keeps their unsigned type; mixing uint64 with a plain
# Python int in numba promotes to float64)
_U0 = np.uint64(0)
_U1 = np.uint64(1)
_M32 = np.uint64(0xFFFFFFFF)
_M64 = (1 << 64) - 1

MT_N = 624
MT_M = 397
MT_STATE_SIZE = 625
_MT_MULT = np.uint64(1812433253)
_MT_UPPER = np.uint64(0x80000000)
_MT_LOWER = np.uint64(0x7FFFFFFF)
_MT_MATRIX = np.uint64(0x9908B0DF)
_MT_TB = np.uint64(0x9D2C5680)
_MT_TC = np.uint64(0xEFC60000)
_S1 = np.uint64(1)
_S7 = np.uint64(7)
_S11 = np.uint64(11)
_S15 = np.uint64(15)
_S18 = np.uint64(18)
_S30 = np.uint64(30)
_MT_RANGE = 4294967295.0  # double(mt19937::max() - mt19937::min())

KNUTH_STATE_SIZE = 60
_KN_MBIG = 1000000000
_KN_MSEED = 161803398
_KN_MZ = 0
_KN_FAC = 1.0 / 1000000000.0
_KN_INEXT = 56
_KN_INEXTP = 57
_KN_IDUM = 58
_KN_IFF = 59
KNUTH_WARMUP = 100

FAST_STATE_SIZE = 4
_SM_GAMMA = np.uint64(0x9E3779B97F4A7C15)
_SM_C1 = np.uint64(0xBF58476D1CE4E5B9)
_SM_C2 = np.uint64(0x94D049BB133111EB)
_S17 = np.uint64(17)
_S27 = np.uint64(27)
_S31 = np.uint64(31)
_S32 = np.uint64(32)
_S45 = np.uint64(45)
_S53 = np.uint64(53)
_U5 = np.uint64(5)
_U9 = np.uint64(9)
_TWO_M53 = 1.0 / 9007199254740992.0  # 2**-53
_INT64_MAX = np.int64(9223372036854775807)
_INT64_MAX_F = 9.223372036854775e18


# ============================================================================================
# MT19937
# ============================================================================================
@njit(cache=True)
def mt_seed(state, seed):
    """(Re)seed an MT19937 state in place with ``init_genrand(seed)`` (seed taken mod 2**32)."""
    s = np.uint64(seed) & _M32
    state[0] = np.uint32(s)
    prev = s
    for i in range(1, MT_N):
        prev = (_MT_MULT * (prev ^ (prev >> _S30)) + np.uint64(i)) & _M32
        state[i] = np.uint32(prev)
    state[MT_N] = np.uint32(MT_N)


@njit(cache=True)
def mt_new(seed):
    """A new MT19937 state (``np.uint32[625]``) equal to ``std::mt19937(seed)``."""
    state = np.empty(MT_STATE_SIZE, dtype=np.uint32)
    mt_seed(state, seed)
    return state


@njit(cache=True)
def _mt_twist(state):
    for i in range(MT_N):
        j = i + 1
        if j == MT_N:
            j = 0
        k = i + MT_M
        if k >= MT_N:
            k -= MT_N
        y = (np.uint64(state[i]) & _MT_UPPER) | (np.uint64(state[j]) & _MT_LOWER)
        v = np.uint64(state[k]) ^ (y >> _S1)
        if (y & _U1) != _U0:
            v ^= _MT_MATRIX
        state[i] = np.uint32(v)
    state[MT_N] = np.uint32(0)


@hot
def mt_next_u32(state):
    """Next 32-bit output (``np.uint32``) of the MT19937 stream."""
    if state[MT_N] >= MT_N:
        _mt_twist(state)
    idx = np.int64(state[MT_N])
    y = np.uint64(state[idx])
    state[MT_N] = np.uint32(idx + 1)
    y ^= y >> _S11
    y ^= (y << _S7) & _MT_TB
    y ^= (y << _S15) & _MT_TC
    y ^= y >> _S18
    return np.uint32(y & _M32)


@hot
def mt_ratio(state):
    """CompuCell3D MersenneTwister ``getRatio``: ``u32 / 4294967295.0`` in [0, 1] inclusive."""
    return np.float64(mt_next_u32(state)) / _MT_RANGE


@hot
def mt_integer(state, a, b):
    """CompuCell3D ``getInteger(a, b)`` on the MT stream, clamped to ``b`` (see module doc)."""
    a = np.int64(a)
    b = np.int64(b)
    v = a + np.int64(np.float64(b - a + 1) * mt_ratio(state))
    if v > b:
        v = b
    return v


# ============================================================================================
# Knuth subtractive generator (CompuCell3D "Legacy", Numerical Recipes ran3)
# ============================================================================================
@njit(cache=True)
def _knuth_init(state):
    idum = state[_KN_IDUM]
    mj = abs(_KN_MSEED - abs(idum))
    mj %= _KN_MBIG
    state[55] = mj
    mk = np.int64(1)
    for i in range(1, 55):
        j = (21 * i) % 55
        state[j] = mk
        mk = mj - mk
        if mk < _KN_MZ:
            mk += _KN_MBIG
        mj = state[j]
    for _k in range(4):
        for i in range(1, 56):
            state[i] -= state[1 + (i + 30) % 55]
            if state[i] < _KN_MZ:
                state[i] += _KN_MBIG
    state[_KN_INEXT] = 0
    state[_KN_INEXTP] = 31
    state[_KN_IDUM] = 1
    state[_KN_IFF] = 1


@hot
def knuth_next_raw(state):
    """Next raw value in [0, 1e9) of the subtractive generator.

    The state must come from :func:`knuth_new` / :func:`knuth_seed` (they perform
    CompuCell3D's lazy "initialise on the first draw after seeding" eagerly, which keeps
    this hot path free of the check).
    """
    inext = state[_KN_INEXT] + 1
    if inext == 56:
        inext = 1
    inextp = state[_KN_INEXTP] + 1
    if inextp == 56:
        inextp = 1
    state[_KN_INEXT] = inext
    state[_KN_INEXTP] = inextp
    mj = state[inext] - state[inextp]
    if mj < _KN_MZ:
        mj += _KN_MBIG
    state[inext] = mj
    return mj


@hot
def knuth_next_ratio(state):
    """CompuCell3D Legacy ``getRatio``: ``value * 1e-9`` in [0, 1)."""
    return np.float64(knuth_next_raw(state)) * _KN_FAC


@hot
def knuth_ratio(state):
    """Same as :func:`knuth_next_ratio` (uniform name for code generation)."""
    return np.float64(knuth_next_raw(state)) * _KN_FAC


@hot
def knuth_integer(state, a, b):
    """CompuCell3D ``getInteger(a, b)`` on the Legacy stream (ratio < 1, so never b+1)."""
    a = np.int64(a)
    b = np.int64(b)
    v = a + np.int64(np.float64(b - a + 1) * knuth_ratio(state))
    if v > b:
        v = b
    return v


@njit(cache=True)
def knuth_seed(state, seed, warmup=KNUTH_WARMUP):
    """CompuCell3D ``RandomNumberGeneratorLegacy::setSeed(seed)`` on an existing state.

    ``idum = -(int)seed`` (32-bit wrap), then ``warmup`` (CompuCell3D: 100) draws.  CompuCell3D
    initialises the table on the first draw after seeding when ``idum < 0`` or when the
    (static) table was never initialised; we do that initialisation here, before the
    warm-up, which is equivalent.  So seed 0 or a seed >= 2**31 + 1 (``idum >= 0``) restarts
    the stream only if the state was never initialised, exactly like CompuCell3D's static
    state.  ``warmup`` other than 100 exists for tests only.
    """
    s = np.int64(seed) & np.int64(0xFFFFFFFF)
    if s >= np.int64(2147483648):
        s -= np.int64(4294967296)  # (int)seed
    idum = -s
    if idum == np.int64(2147483648):  # -(INT_MIN) wraps to INT_MIN
        idum = np.int64(-2147483648)
    state[_KN_IDUM] = idum
    if idum < 0 or state[_KN_IFF] == 0:
        _knuth_init(state)
    for _ in range(warmup):
        knuth_next_raw(state)


@njit(cache=True)
def knuth_new(seed):
    """A process-fresh Legacy state seeded like CompuCell3D (includes the 100 warm-up draws)."""
    state = np.zeros(KNUTH_STATE_SIZE, dtype=np.int64)
    knuth_seed(state, seed)
    return state


# ============================================================================================
# xoshiro256** (fast, non-exact sampler)
# ============================================================================================
@njit(cache=True)
def splitmix64(x):
    """One splitmix64 step on a uint64 value; returns (new_x, output)."""
    x = np.uint64(x) + _SM_GAMMA
    z = x
    z = (z ^ (z >> _S30)) * _SM_C1
    z = (z ^ (z >> _S27)) * _SM_C2
    return x, z ^ (z >> _S31)


@njit(cache=True)
def fast_seed(state, seed):
    """Seed a xoshiro256** state in place from a 64-bit seed via splitmix64."""
    x = np.uint64(seed)
    for i in range(FAST_STATE_SIZE):
        x, z = splitmix64(x)
        state[i] = z
    if state[0] == _U0 and state[1] == _U0 and state[2] == _U0 and state[3] == _U0:
        state[0] = _SM_GAMMA  # the all-zero state is a fixed point; unreachable in practice


def fast_new(seed: int) -> np.ndarray:
    """A new xoshiro256** state (``np.uint64[4]``) from an integer seed (taken mod 2**64).

    A Python function (so seeds >= 2**63 dispatch correctly); inside numba code allocate
    ``np.empty(4, np.uint64)`` and call :func:`fast_seed`.
    """
    state = np.empty(FAST_STATE_SIZE, dtype=np.uint64)
    fast_seed(state, np.uint64(int(seed) & _M64))
    return state


@hot
def _rotl(x, k):
    return (x << k) | (x >> (np.uint64(64) - k))


@hot
def fast_u64(state):
    """Next 64-bit output (``np.uint64``) of xoshiro256**."""
    s0 = state[0]
    s1 = state[1]
    s2 = state[2]
    s3 = state[3]
    result = _rotl(s1 * _U5, _S7) * _U9
    t = s1 << _S17
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, _S45)
    state[0] = s0
    state[1] = s1
    state[2] = s2
    state[3] = s3
    return result


@hot
def fast_ratio(state):
    """Uniform double in [0, 1) with 53 random bits."""
    return np.float64(fast_u64(state) >> np.uint64(11)) * _TWO_M53


@hot
def _mul128(a, b):
    """(high, low) 64-bit halves of the 128-bit product of two uint64."""
    a_lo = a & _M32
    a_hi = a >> _S32
    b_lo = b & _M32
    b_hi = b >> _S32
    p0 = a_lo * b_lo
    p1 = a_lo * b_hi
    p2 = a_hi * b_lo
    p3 = a_hi * b_hi
    mid = (p0 >> _S32) + (p1 & _M32) + (p2 & _M32)
    hi = p3 + (p1 >> _S32) + (p2 >> _S32) + (mid >> _S32)
    lo = a * b
    return hi, lo


@hot
def fast_integer(state, a, b):
    """Exactly uniform integer in [a, b] (Lemire's multiply-high with rejection)."""
    a = np.int64(a)
    b = np.int64(b)
    n = np.uint64(b - a) + _U1
    if n == _U0:  # full 64-bit range
        return a + np.int64(fast_u64(state))
    hi, lo = _mul128(fast_u64(state), n)
    if lo < n:
        thresh = (_U0 - n) % n
        while lo < thresh:
            hi, lo = _mul128(fast_u64(state), n)
    return a + np.int64(hi)


@hot
def fast_geometric(state, p):
    """Number of failures before the first success, success probability ``p``.

    Inverse transform ``floor(log(U) / log1p(-p))`` with ``U = 1 - ratio`` in (0, 1], computed
    as ``log1p(-ratio)``.  ``p >= 1`` returns 0 without drawing; ``p <= 0`` (or NaN) and
    results beyond int64 return ``INT64_MAX`` ("never") without/with one draw.
    """
    return fast_geometric_lq(state, p, math.log1p(-p) if p < 1.0 else 0.0)


@hot
def fast_geometric_lq(state, p, lq):
    """``fast_geometric`` with ``lq = log1p(-p)`` supplied by a caller that draws many times
    with one ``p`` (the boundary sampler: p changes only when a copy is accepted)."""
    if p >= 1.0:
        return np.int64(0)
    if not (p > 0.0):
        return _INT64_MAX
    u = fast_ratio(state)
    num = math.log1p(-u)  # log(U), U in (0, 1]; finite since u <= 1 - 2**-53
    if num == 0.0:
        return np.int64(0)
    k = math.floor(num / lq)
    if not (k < _INT64_MAX_F):
        return _INT64_MAX
    return np.int64(k)


# ============================================================================================
# helpers
# ============================================================================================
def _splitmix_py(x: int) -> int:
    """splitmix64 output for state x (pure Python, exact)."""
    x = (x + 0x9E3779B97F4A7C15) & _M64
    z = x
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _M64
    return z ^ (z >> 31)


def derive_seed(master_seed: int, k: int) -> int:
    """Seed in [0, 2**32 - 1] for replicate ``k`` of a batch seeded with ``master_seed``.

    ``splitmix64(splitmix64(master) ^ splitmix64(k ^ C))`` folded to 32 bits (CompuCell3D seeds
    are ``unsigned int``).  Deterministic across processes and platforms.
    """
    master_seed = int(master_seed)
    k = int(k)
    if k < 0:
        raise ValueError(f"replicate index must be >= 0, got {k}")
    h = _splitmix_py(_splitmix_py(master_seed & _M64) ^ _splitmix_py((k ^ 0xD1B54A32D192ED03) & _M64))
    return (h >> 32) ^ (h & 0xFFFFFFFF)


def rng_state_copy(state: np.ndarray) -> np.ndarray:
    """An independent copy of any generator state (same dtype, same stream position)."""
    return np.array(state, copy=True)


#: kind name -> (new(seed), ratio(state), integer(state, a, b)); the CC3DML names are used
#: for the two CompuCell3D generators.
GENERATORS = {
    "MersenneTwister": (mt_new, mt_ratio, mt_integer),
    "Legacy": (knuth_new, knuth_ratio, knuth_integer),
    "Fast": (fast_new, fast_ratio, fast_integer),
}


def new_state(kind: str, seed: int) -> np.ndarray:
    """State for generator ``kind`` (a key of :data:`GENERATORS`) seeded with ``seed``."""
    try:
        make = GENERATORS[kind][0]
    except KeyError:
        raise ValueError(f"unknown random number generator {kind!r}; "
                         f"expected one of {sorted(GENERATORS)}") from None
    return make(int(seed))
