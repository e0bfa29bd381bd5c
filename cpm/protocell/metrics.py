"""Locomotion metrics of the paper (PROTOCELL-MODEL.md, "Measurement"; paper Sec. 3.2, Eq. 6).

For K runs with displacement vectors p_j (final − initial position of the morphology's
geometric centre) over T actuation cycles:

* ``D = mean_j |p_j|`` (µm; 1 px = 1 µm)
* ``θ_j = atan2(p_j)``; ``σ`` = the plain (population, ddof 0) standard deviation of the θ_j
  in (−180°, 180°], as the paper's formula writes it.  It breaks where the angles straddle
  ±180° (a morphology travelling towards −x gets σ ≈ 180° however straight it goes);
* ``σ_branch`` = min(σ of θ in (−180°, 180°], σ of θ mod 360°): what the authors' analysis
  script (``analyse_data.plot_trajectories``) printed, robust to the ±180° wrap only;
* ``σ_circ`` = the circular standard deviation √(−2 ln R̄), R̄ = |mean of unit vectors|,
  which has no branch cut (equals σ for tightly grouped directions);
* ``F = |mean_j p_j| / T`` (Eq. 6; F ≤ D / T);
* mean direction = atan2 of the mean vector (deg).

Runs that did not move (p = 0) have no direction: they count in D and F and are left out
of the angle statistics.  All functions take arrays of shape (K, 2).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Optional, Sequence

import numpy as np


def _vectors(vectors) -> np.ndarray:
    v = np.asarray(vectors, dtype=np.float64)
    if v.size == 0:
        return v.reshape(0, 2)
    if v.ndim != 2 or v.shape[1] != 2:
        raise ValueError(f"displacement vectors must have shape (K, 2), got {v.shape}")
    return v


def distances(vectors) -> np.ndarray:
    v = _vectors(vectors)
    return np.hypot(v[:, 0], v[:, 1])


def angles_deg(vectors) -> np.ndarray:
    """atan2 directions in (−180°, 180°] of the vectors that moved."""
    v = _vectors(vectors)
    moved = (v[:, 0] != 0) | (v[:, 1] != 0)
    return np.degrees(np.arctan2(v[moved, 1], v[moved, 0]))


def mean_distance(vectors) -> float:
    d = distances(vectors)
    return float(d.mean()) if len(d) else float("nan")


def sigma_plain(vectors) -> float:
    a = angles_deg(vectors)
    return float(np.std(a)) if len(a) else float("nan")


def sigma_branch(vectors) -> float:
    a = angles_deg(vectors)
    if not len(a):
        return float("nan")
    return float(min(np.std(a), np.std(np.mod(a, 360.0))))


def sigma_circular(vectors) -> float:
    a = np.radians(angles_deg(vectors))
    if not len(a):
        return float("nan")
    R = math.hypot(float(np.cos(a).mean()), float(np.sin(a).mean()))
    if R <= 0.0:
        return float("inf")
    return float(math.degrees(math.sqrt(max(0.0, -2.0 * math.log(min(R, 1.0))))))


def fitness(vectors, cycles: int) -> float:
    v = _vectors(vectors)
    if not len(v):
        return float("nan")
    m = v.mean(axis=0)
    return float(math.hypot(m[0], m[1]) / float(cycles))


def mean_direction_deg(vectors) -> float:
    v = _vectors(vectors)
    if not len(v):
        return float("nan")
    m = v.mean(axis=0)
    if m[0] == 0 and m[1] == 0:
        return float("nan")
    return float(math.degrees(math.atan2(m[1], m[0])))


def angular_range_deg(vectors) -> tuple:
    """(start, end) of the smallest arc (deg, counter-clockwise) containing every direction."""
    a = np.sort(np.mod(angles_deg(vectors), 360.0))
    if not len(a):
        return (float("nan"), float("nan"))
    if len(a) == 1:
        return (float(a[0]), float(a[0]))
    gaps = np.diff(np.concatenate([a, [a[0] + 360.0]]))
    k = int(np.argmax(gaps))                   # the largest empty gap is outside the arc
    start = a[(k + 1) % len(a)]
    end = a[k]
    if end < start:
        end += 360.0
    start = float(start if start <= 180.0 else start - 360.0)
    return (start, start + float(end - a[(k + 1) % len(a)]))


@dataclass
class Metrics:
    D_um: float
    sigma_deg: float
    sigma_circular_deg: float
    sigma_branch_deg: float
    F: float
    mean_direction_deg: float
    runs: int
    cycles: int
    min_distance_um: float
    max_distance_um: float

    def to_dict(self) -> dict:
        return asdict(self)


def summarize(vectors, cycles: int) -> Metrics:
    v = _vectors(vectors)
    d = distances(v)
    return Metrics(D_um=mean_distance(v), sigma_deg=sigma_plain(v), sigma_circular_deg=sigma_circular(v),
                   sigma_branch_deg=sigma_branch(v), F=fitness(v, cycles), mean_direction_deg=mean_direction_deg(v),
                   runs=int(len(v)), cycles=int(cycles),
                   min_distance_um=float(d.min()) if len(d) else float("nan"),
                   max_distance_um=float(d.max()) if len(d) else float("nan"))


def fraction_within(vectors, half_width_deg: float = 30.0) -> float:
    """Fraction of the runs that moved whose direction lies within ±``half_width_deg`` of the mean
    direction: a robust measure of straightness beside σ (one run going another way moves it by
    1/K, however far off it goes)."""
    a = angles_deg(vectors)
    m = mean_direction_deg(vectors)
    if not len(a) or not math.isfinite(m):
        return float("nan")
    off = np.abs((a - m + 180.0) % 360.0 - 180.0)
    return float((off <= half_width_deg).mean())


# ---------------------------------------------------------------------- confidence intervals
STATISTICS = {
    "D_um": mean_distance,
    "sigma_deg": sigma_plain,
    "sigma_branch_deg": sigma_branch,
    "sigma_circular_deg": sigma_circular,
    "within_30_deg": fraction_within,
    "mean_direction_deg": mean_direction_deg,
}


def bootstrap_ci(vectors, statistic="D_um", level: float = 0.95, n_boot: int = 4000,
                 seed: int = 0) -> tuple:
    """Percentile bootstrap CI over runs (resampling the K vectors with replacement).

    ``statistic``: a key of :data:`STATISTICS` or a function of a (K, 2) array.  Deterministic
    for a given seed.  With K runs the interval reflects only the runs' spread: for K = 4 it
    is wide and, for σ, biased low (a resample repeats runs)."""
    v = _vectors(vectors)
    f = STATISTICS[statistic] if isinstance(statistic, str) else statistic
    if len(v) < 2:
        x = f(v) if len(v) else float("nan")
        return (x, x)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(v), size=(n_boot, len(v)))
    vals = np.array([f(v[i]) for i in idx], dtype=np.float64)
    vals = vals[np.isfinite(vals)]
    if not len(vals):
        return (float("nan"), float("nan"))
    lo, hi = np.percentile(vals, [100 * (1 - level) / 2, 100 * (1 + level) / 2])
    return (float(lo), float(hi))


def compare_samples(a, b, n_perm: int = 4000, seed: int = 0) -> dict:
    """Two-sample permutation tests (|difference of means|) of distances, x and y displacements:
    do two sets of runs (e.g. one zone per lattice vs four) come from the same distribution?"""
    a = _vectors(a)
    b = _vectors(b)
    rng = np.random.default_rng(seed)
    out = {}
    for name, fa, fb in (("distance", distances(a), distances(b)), ("dx", a[:, 0], b[:, 0]), ("dy", a[:, 1], b[:, 1])):
        obs = abs(fa.mean() - fb.mean())
        pooled = np.concatenate([fa, fb])
        n = len(fa)
        cnt = 0
        for _ in range(n_perm):
            p = rng.permutation(pooled)
            if abs(p[:n].mean() - p[n:].mean()) >= obs - 1e-12:
                cnt += 1
        out[name] = {"mean_a": float(fa.mean()), "mean_b": float(fb.mean()), "diff": float(fa.mean() - fb.mean()),
                     "p_value": (cnt + 1) / (n_perm + 1)}
    return out


# ---------------------------------------------------------------------- sampling distributions
def _stat(statistic):
    return STATISTICS[statistic] if isinstance(statistic, str) else statistic


def resampled(vectors, k: int, statistic="sigma_deg", n: int = 4000, seed: int = 0) -> np.ndarray:
    """The sampling distribution of ``statistic`` over samples of ``k`` runs drawn (with
    replacement) from a pool of runs: what a study of K = ``k`` runs of this model would report.
    Non-finite values (a sample with no moved run) are dropped."""
    v = _vectors(vectors)
    if not len(v):
        return np.zeros(0)
    f = _stat(statistic)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(v), size=(int(n), int(k)))
    vals = np.array([f(v[i]) for i in idx], dtype=np.float64)
    return vals[np.isfinite(vals)]


def where_falls(value: float, distribution) -> dict:
    """Where ``value`` falls in a sampled distribution: its percentile (0-100, ties counted half)
    and the two-sided p = 2·min(P(X <= value), P(X >= value)), capped at 1."""
    d = np.asarray(distribution, dtype=np.float64)
    if not len(d) or not math.isfinite(value):
        return {"percentile": float("nan"), "p_two_sided": float("nan"), "n": int(len(d))}
    below = float((d < value).mean())
    at = float((d == value).mean())
    le, ge = below + at, 1.0 - below
    return {"percentile": 100.0 * (below + 0.5 * at), "p_two_sided": min(1.0, 2.0 * min(le, ge)),
            "n": int(len(d)), "median": float(np.median(d)),
            "central_95": [float(x) for x in np.percentile(d, [2.5, 97.5])]}


def reference_test(vectors, n_ref: int, value_ref: float, statistic="D_um", n: int = 4000, seed: int = 0,
                   alpha: float = 0.05) -> dict:
    """Two-sample test of a reference study known only by its statistic ``value_ref`` over
    ``n_ref`` runs (e.g. CompuCell3D's published figures) against our pool of runs.

    H0: the reference's runs come from our distribution.  The null distribution of
    stat(reference) − stat(ours) is simulated by drawing both samples (sizes ``n_ref`` and the
    pool's) from our pool; p is two-sided.  The reference's spread is thus taken to be ours (its
    runs are not available).  Power: with SE the null's standard deviation (normal
    approximation), ``mdd_80`` = (z_{1-alpha/2} + z_0.8)·SE is the difference detected with 80 %
    probability, ``power_at_observed`` the probability of detecting a true difference the size
    of the observed one."""
    v = _vectors(vectors)
    f = _stat(statistic)
    ours = f(v)
    rng = np.random.default_rng(seed)
    a = rng.integers(0, len(v), size=(int(n), int(n_ref)))
    b = rng.integers(0, len(v), size=(int(n), len(v)))
    null = np.array([f(v[i]) - f(v[j]) for i, j in zip(a, b)], dtype=np.float64)
    null = null[np.isfinite(null)]
    diff = float(value_ref - ours)
    se = float(np.std(null, ddof=1)) if len(null) > 1 else float("nan")
    # the null keeps the small-sample bias of σ (sizes n_ref and the pool's differ): not centred
    p = float(min(1.0, 2.0 * min((null <= diff).mean(), (null >= diff).mean()))) if len(null) else float("nan")
    from statistics import NormalDist
    z = NormalDist().inv_cdf(1 - alpha / 2)
    z80 = NormalDist().inv_cdf(0.8)
    if se > 0:
        r = abs(diff) / se
        power = NormalDist().cdf(r - z) + NormalDist().cdf(-r - z)
    else:
        power = float("nan")
    return {"statistic": statistic if isinstance(statistic, str) else getattr(statistic, "__name__", "stat"),
            "ours": float(ours), "n_ours": int(len(v)), "reference": float(value_ref), "n_ref": int(n_ref),
            "difference": diff, "se": se, "z": diff / se if se > 0 else float("nan"), "p_two_sided": p,
            "mdd_80": (z + z80) * se, "power_at_observed": power, "alpha": alpha}
