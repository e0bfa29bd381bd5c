"""JIT options in one place.

``hot``: functions called from inside the Metropolis loop (term deltas and hooks, tracker
updates, neighbour lookups, random draws).  Measured: numba-IR inlining
(``inline="always"``) made the sweeps slower than letting LLVM decide (peer scene,
exact sampler 155 vs 206 MCS/s), so hot functions are ordinary jitted functions with
the fast error model.  ``kernel``: entry points called from Python.
"""
from numba import njit

OPTIONS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)

import os as _os
hot = njit(inline="always", **OPTIONS) if _os.environ.get("CPM_INLINE") else njit(**OPTIONS)
kernel = njit(**OPTIONS)
