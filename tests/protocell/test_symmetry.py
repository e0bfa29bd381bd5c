"""Rotation and mirror symmetry of the protocell model (issue 14, item 4).

The model has no preferred direction or handedness, so under every supported semantics:

* the four rotations of the hand-crafted morphology travel alike once their displacements are
  turned back to a common frame (the expected direction as +x): the same mean forward and
  lateral displacement, the same D (and, in the slow test, the same circular σ);
* a mirror image (evolved-4 reflected top <-> bottom, which travels near -90°, off the mirror
  axis) travels in the mirrored direction: its displacements, reflected back (y -> -y), have
  the distribution of the original's.

The engine is not exactly equivariant (site order and the random stream are not), so these are
statistical tests with fixed seeds.  Each compares a group's mean with the others' by
z = Δ / sqrt(se_a² + se_b²), the standard errors from the runs' own spread, and requires
|z| < 3.5: per comparison a two-sided p of 5·10⁻⁴ under a normal and about 4·10⁻³ under
Student's t with the ~14 degrees of freedom of 8-run groups, so over the 15 comparisons of a test
a symmetric model fails with probability at most ~6 % (Bonferroni), while a systematic break of
3.5 standard errors or more (sizes stated per test) fails it.  σ needs many runs (heavy-tailed at small K): it is tested only in the slow
version, by a permutation test of a common value across the four rotations (p > 0.001).
"""
import math

import numpy as np
import pytest

from cpm.protocell import study as S
from cpm.protocell.genome import Genome, named_genomes

Z_MAX = 3.5           # see the module docstring: family-wise false alarm <= ~6 % over 15 comparisons


def _z(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    se = math.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
    return (a.mean() - b.mean()) / se


def _distances(v):
    return np.hypot(v[:, 0], v[:, 1])


def rotation_zs(vectors_by_rotation: dict) -> dict:
    """Per rotation: z of (forward dx, lateral dy, distance) against the other three pooled, in the
    common frame."""
    cf = {n: S.common_frame(n, v) for n, v in vectors_by_rotation.items()}
    out = {}
    for n, v in cf.items():
        rest = np.concatenate([w for m, w in cf.items() if m != n])
        out[n] = (_z(v[:, 0], rest[:, 0]), _z(v[:, 1], rest[:, 1]), _z(_distances(v), _distances(rest)))
    return out


def test_genomes_are_rotations_and_mirror_images():
    g = named_genomes()
    right = g["hand-crafted-right"]["genome"]
    for q, n in enumerate(S.ROTATIONS):
        assert g[n]["genome"] == right.rotate(q)
    assert S.mirror(right) == right                      # every row a palindrome: its own mirror image
    e4 = g["evolved-4"]["genome"]
    assert S.mirror(e4) != e4 and g["evolved-4-mirror"]["genome"] == S.mirror(e4)
    assert S.mirror(S.mirror(e4)) == e4
    # the mirror is a reflection, not a rotation of the original
    assert all(e4.rotate(q) != S.mirror(e4) for q in range(4))


def test_turn_and_reflect():
    v = np.array([[1.0, 0.0], [0.0, 2.0]])
    np.testing.assert_allclose(S.turn(v, 90), [[0.0, 1.0], [-2.0, 0.0]], atol=1e-12)
    np.testing.assert_allclose(S.common_frame("hand-crafted-up", [[0.0, 3.0]]), [[3.0, 0.0]], atol=1e-12)
    np.testing.assert_allclose(S.reflect_y(v), [[1.0, 0.0], [0.0, -2.0]])


def _rotations(version, cycles, zone, runs, seed0):
    settings = [S.Setting(n, version=version, cycles=cycles, zone=zone, runs=runs, seed=seed0 + i)
                for i, n in enumerate(S.ROTATIONS)]
    got = S.run_settings(settings, jobs=1)
    return {s.genome_name: got[s] for s in settings}


def _mirror_pair(version, cycles, zone, runs, seed0):
    o = S.Setting("evolved-4", version=version, cycles=cycles, zone=zone, runs=runs, seed=seed0)
    m = S.Setting("evolved-4-mirror", version=version, cycles=cycles, zone=zone, runs=runs, seed=seed0 + 1)
    got = S.run_settings([o, m], jobs=1)
    return got[o], got[m]


def check_rotations(by_rot):
    zs = rotation_zs(by_rot)
    for n, z in zs.items():
        assert all(abs(x) < Z_MAX for x in z), (n, z)
    return zs


def check_mirror(o, m):
    r = S.reflect_y(m)
    z = (_z(o[:, 0], r[:, 0]), _z(o[:, 1], r[:, 1]), _z(_distances(o), _distances(r)))
    assert all(abs(x) < Z_MAX for x in z), z
    # it travels in the mirrored direction: the original clearly towards -y, the mirror towards +y
    assert _z(o[:, 1], -o[:, 1]) < -Z_MAX and _z(m[:, 1], -m[:, 1]) > Z_MAX
    return z


@pytest.mark.parametrize("version", ["4.2.4", "4.8"])
def test_rotations_and_mirror_small(version):
    """8 runs per rotation and 8 per mirror genome, T = 3, zone 150 (about 15 s of runs per
    version).  Sensitivity (measured): D ≈ 2.1 µm, one standard error of a rotation's mean forward
    displacement ≈ 0.45 µm, of the comparison with the other three ≈ 0.5 µm, so a rotation off by
    ≳ 1.8 µm fails: gross breaks only (a rotation that does not travel, or travels sideways); the
    mirror genome's lateral mean is 6 and 4 standard errors from zero (4.2.4, 4.8), so the
    direction check has room.  The slow test resolves breaks about three times smaller."""
    by_rot = _rotations(version, 3, 150, 8, 51)
    check_rotations(by_rot)
    o, m = _mirror_pair(version, 3, 150, 8, 61)
    check_mirror(o, m)


@pytest.mark.slow
@pytest.mark.parametrize("version", ["4.2.4", "4.4", "4.5", "4.8"])
def test_rotations_and_mirror_large(version):
    """Every semantics breakpoint the protocell runs see (4.2.4; 4.4: Mersenne-Twister era, same
    boundary-sampler stream; 4.5: LengthConstraint in double; 4.8: no MCS-0 sweep, penalty 64):
    24 runs per rotation and per mirror genome at T = 10, zone 200 (about 6 CPU minutes per
    version).  σ_circ of the four rotations must share one value (permutation p > 0.001)."""
    by_rot = _rotations(version, 10, 200, 24, 71)
    check_rotations(by_rot)
    per = [S.common_frame(n, v) for n, v in by_rot.items()]
    assert S.spread_test(per, "sigma_circular_deg", n=1000)["p_permutation"] > 0.001
    assert S.spread_test(per, "D_um", n=1000)["p_permutation"] > 0.001
    o, m = _mirror_pair(version, 10, 200, 24, 81)
    check_mirror(o, m)
