"""BiasVectorSteppable: CompuCell3D's C++ steppable that renews the cells' bias vectors.

Every MCS it is due (after the sweep, with the other C++ steppables, before the Python
steppables' step(): CompuCell3D's ``Simulator::step`` → ``ClassRegistry::step``), every live
cell in ascending id order (CompuCell3D's cell inventory) draws a noise vector n and gets

* white (also "manual" and "custom", CompuCell3D's placeholders): b = n;
* persistent: b = Alpha·b + (1 − Alpha)·n per component, Alpha of the cell's type (0 when the
  type has no <BiasChangeParameters>).

The noise and the lattice shape (CompuCell3D's ``determine_noise_generator`` /
``determine_field_type``):

* 3D (no dimension of size 1): a unit vector uniform on the sphere by Marsaglia's method
  (1972): (tx, ty) = 2·(ratio, ratio) − 1 redrawn until tx² + ty² < 1, then
  (2 tx √(1 − tx² − ty²), 2 ty √(1 − tx² − ty²), 1 − 2 (tx² + ty²));
* 2D (some dimension of size 1, the first of x, y, z): angle = ratio · 2π, (cos, sin) put on
  the other two axes in order; the flat axis' component is set to 0 (persistent too).

Initial vectors: none are drawn at start (CompuCell3D's ``randomize_initial_bias`` is never
called), so the first sweep sees each cell's CellG default (1, 0, 0) or what Python set.  A
vector set from Python survives only until this steppable's next step: set it in a Python
step() (which runs after this steppable) for it to act in the next sweep.

Random numbers: CompuCell3D draws from the simulator's singleton generator (its kind, seeded
with the run's seed).  Here: a generator of the run's kind seeded with the run's seed, separate
from the Metropolis stream, made when the simulation is built: with the exact sampler
MersenneTwister (``mt_seed`` of the version semantics) or Legacy as the run uses; with the
boundary sampler the fast generator (xoshiro256**) seeded with ``derive_seed(seed, salt)``.
The singleton CompuCell3D shares with the Blob/Uniform initialisers' type draws (and, for
Legacy, its static state with every generator) is not reproduced, so the stream is not
CompuCell3D's draw for draw; the distribution is.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm import rng as rngmod
from cpm.cells import ALIVE, BIAS_VEC_X, TYPE
from cpm.kernels.jit import OPTIONS

NAME = "BiasVectorSteppable"
KIND_MT, KIND_KNUTH, KIND_FAST = 0, 1, 2
_FAST_SALT = 0xB1A5                       # derive_seed index for the fast generator's seed
_DUMMY = {KIND_MT: rngmod.mt_new(1), KIND_KNUTH: rngmod.knuth_new(1), KIND_FAST: rngmod.fast_new(1)}


@njit(**OPTIONS)
def _ratio(kind, s_mt, s_kn, s_fast):
    """CompuCell3D's getRatio() of the generator of this kind (the others' states are unused)."""
    if kind == KIND_MT:
        return rngmod.mt_ratio(s_mt)
    if kind == KIND_KNUTH:
        return rngmod.knuth_ratio(s_kn)
    return rngmod.fast_ratio(s_fast)


@njit(**OPTIONS)
def _noise(flat, kind, s_mt, s_kn, s_fast):
    """One noise vector (x, y, z): 2D on the two axes other than ``flat`` (0/1/2), 3D when
    ``flat`` < 0."""
    if flat >= 0:
        angle = _ratio(kind, s_mt, s_kn, s_fast) * 2 * math.pi
        a = math.cos(angle)
        b = math.sin(angle)
        if flat == 0:
            return 0.0, a, b
        if flat == 1:
            return a, 0.0, b
        return a, b, 0.0
    tx = 2 * _ratio(kind, s_mt, s_kn, s_fast) - 1
    ty = 2 * _ratio(kind, s_mt, s_kn, s_fast) - 1
    d2 = tx * tx + ty * ty
    while d2 >= 1:
        tx = 2 * _ratio(kind, s_mt, s_kn, s_fast) - 1
        ty = 2 * _ratio(kind, s_mt, s_kn, s_fast) - 1
        d2 = tx * tx + ty * ty
    s = math.sqrt(1 - tx * tx - ty * ty)
    return 2 * tx * s, 2 * ty * s, 1 - 2 * (tx * tx + ty * ty)


@njit(**OPTIONS)
def bias_step(ci, cf, n, flat, persistent, alpha, kind, s_mt, s_kn, s_fast):
    """One step over the live cells 1 .. n−1 (ascending id)."""
    for c in range(1, n):
        if ci[c, ALIVE] == 0:
            continue
        nx, ny, nz = _noise(flat, kind, s_mt, s_kn, s_fast)
        if not persistent:
            cf[c, BIAS_VEC_X] = nx
            cf[c, BIAS_VEC_X + 1] = ny
            cf[c, BIAS_VEC_X + 2] = nz
            continue
        a = alpha[ci[c, TYPE]]
        for j in range(3):
            v = nx if j == 0 else (ny if j == 1 else nz)
            if j == flat:
                cf[c, BIAS_VEC_X + j] = 0.0
            else:
                cf[c, BIAS_VEC_X + j] = a * cf[c, BIAS_VEC_X + j] + (1 - a) * v


def flat_axis(dims) -> int:
    """CompuCell3D's field type: the first axis of size 1 (x, y, z order), −1 for 3D."""
    for axis in range(3):
        if int(dims[axis]) == 1:
            return axis
    return -1


def steppable_specs(model) -> list:
    """The model's BiasVectorSteppable specs; with ImplicitMotility and none declared, the one
    CompuCell3D's ImplicitMotility extraInit loads (no XML: white, frequency 1, added after the
    XML steppables)."""
    from cpm.model.spec import BiasVectorSteppableSpec
    declared = [s for s in model.steppables if isinstance(s, BiasVectorSteppableSpec)]
    if declared or model.plugin("ImplicitMotility") is None:
        return declared
    src = model.plugin("ImplicitMotility").source
    return [BiasVectorSteppableSpec(source=src, implicit=True)]


class BiasVectorSteppable:
    """The engine side of one BiasVectorSteppable (in ``Simulation.solvers``: run after sweeps)."""
    name = NAME

    def __init__(self, spec, sim):
        self.sim = sim
        self.flat = flat_axis(sim.lattice.dims)
        self.alpha = np.zeros(sim.n_types, dtype=np.float64)
        self._set(spec)
        kind = sim.rng_kind
        if kind == "mt":
            self.kind = KIND_MT
            self.state = rngmod.mt_new(sim.semantics.mt_seed(sim.seed))
        elif kind == "fast":
            self.kind = KIND_FAST
            self.state = rngmod.fast_new(rngmod.derive_seed(sim.seed, _FAST_SALT))
        else:
            self.kind = KIND_KNUTH
            self.state = rngmod.knuth_new(sim.seed)
        self.steps = 0

    def _set(self, spec):
        self.spec = spec
        self.frequency = max(int(spec.frequency), 1)
        self.persistent = spec.bias_type == "persistent"
        self.alpha[:] = 0.0
        for t, a in spec.alpha.items():
            self.alpha[t] = a

    def steer(self, spec):
        """CompuCell3D's ``update``: bias type and Alpha re-read; the vectors and the stream stay."""
        self._set(spec)

    def start(self):
        """CompuCell3D's start() does nothing (no initial randomisation)."""

    def _states(self):
        return tuple(self.state if k == self.kind else _DUMMY[k] for k in (KIND_MT, KIND_KNUTH, KIND_FAST))

    def step(self, mcs: int = 0):
        cells = self.sim.cells
        s_mt, s_kn, s_fast = self._states()
        bias_step(cells.ci, cells.cf, cells.next_id, self.flat, self.persistent, self.alpha, self.kind,
                  s_mt, s_kn, s_fast)
        self.steps += 1
