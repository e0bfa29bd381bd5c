"""CompuCell3D's forward-Euler diffusion bookkeeping that the front end and the solvers share.

DiffusionSolverFE and ReactionDiffusionSolverFE keep per-type coefficient tables of 256 float
entries (CompuCell3D's cell types are unsigned char) and split each MCS into
``max(ceil(maxD / maxStableD), ceil(maxDecay / (1 - FLT_MIN)))`` sub-steps, in float32 as
CompuCell3D computes it.  The front end uses the count to warn about a solver that does nothing;
the solvers (cpm/pde/diffusion_fe.py) divide their rates by it.
"""
from __future__ import annotations

import math

import numpy as np

NTYPES = 256                     # CompuCell3D's per-type tables (unsigned char types)


def type_tables(fs):
    """float32[NTYPES] diffusion and decay coefficients of a field (by type, else the constant)."""
    f32 = np.float32
    diff = np.full(NTYPES, f32(fs.diffusion_constant), dtype=np.float32)
    decay = np.full(NTYPES, f32(fs.decay_constant), dtype=np.float32)
    for t, v in fs.decay_by_type.items():
        decay[t] = f32(v)
    for t, v in fs.diffusion_by_type.items():
        diff[t] = f32(v)
    return diff, decay


def field_substeps(fs, stable) -> int:
    """CompuCell3D's sub-steps per MCS for one field: max(ceil(maxD / maxStableD),
    ceil(maxDecay / (1 - FLT_MIN))) in float, negative maxima counting as 0."""
    f32 = np.float32
    diff, decay = type_tables(fs)
    max_d = max(f32(0.0), diff.max())
    max_k = max(f32(0.0), decay.max())
    return int(max(math.ceil(f32(max_d) / f32(stable)), math.ceil(f32(max_k) / f32(1.0))))
