"""JIT options in one place, and unmanaged array views for the hot loop.

``hot``: small leaf functions called from inside the Metropolis loop (neighbour lookups,
random draws, tracker updates).  CPM_INLINE=1 inlines them at numba-IR level: measured
+10-30 % MCS/s on the peer scene but many-fold compile times for large terms (FPP), so
off by default.
``term``: the delta of a term of modest size (Volume, Contact, Surface, LengthConstraint,
Connectivity), IR-inlined into the generated ``delta_energy``: no call, no argument copying
(protocell T = 10 run 0.94 vs 1.01-1.08 CPU s, same cold compile time; CPM_INLINE_TERMS=0
turns it off).  FocalPointPlasticity's delta stays an ordinary call (``hot``): IR-inlining it
multiplied compile times (minutes).
``kernel``: entry points called from Python.

``unmanaged(a)``: a view of array ``a`` that numba never reference-counts
(``cpm.kernels.rawarray.RawArray``: data pointer and shape only).  numba increfs and
decrefs every array a function receives or takes out of a tuple, as real calls, even for a
NULL meminfo; the state tuple holds seventeen arrays and each energy term reads several, so
in the Metropolis loop the reference counting and the by-value array structs cost more than
the physics (a call taking the state tuple: 79 ns with unmanaged numpy views, 6.7 ns with
raw views).  The kernel entry points wrap every state array once per call; the caller
(Python) keeps the real arrays alive for the duration of the call, and kernels never
reallocate them.
"""
from numba import njit

from cpm.kernels.rawarray import raw_view

OPTIONS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)

import os as _os
hot = njit(inline="always", **OPTIONS) if _os.environ.get("CPM_INLINE") == "1" else njit(**OPTIONS)
# small terms' deltas: IR-inlined into the generated delta_energy (see the module doc)
term = njit(**OPTIONS) if _os.environ.get("CPM_INLINE_TERMS") == "0" else njit(inline="always", **OPTIONS)
kernel = njit(**OPTIONS)


@njit(**OPTIONS)
def unmanaged(a):
    """Raw view of C-contiguous array ``a`` (no reference counting; see the module doc)."""
    return raw_view(a)
