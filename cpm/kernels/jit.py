"""JIT options in one place, and unmanaged array views for the hot loop.

``hot``: small leaf functions called from inside the Metropolis loop (neighbour lookups,
random draws, tracker updates).  CPM_INLINE=1 inlines them at numba-IR level: measured
+10-30 % MCS/s on the peer scene but many-fold compile times for large terms (FPP), so
off by default.
``term``: a term's delta and hooks: ordinary jitted functions (IR-inlining them into
every call site multiplied compile times: FPP took minutes).
``kernel``: entry points called from Python.

``unmanaged(a)``: a view of array ``a`` without a numba reference-counted meminfo.
Every array numba extracts from a tuple or passes across a call costs an atomic
incref/decref pair; the state tuple holds a dozen arrays and each energy term reads
several, so in the Metropolis loop the reference counting cost more than the physics
(peer scene: about half the time).  The kernel entry points wrap every state array in
an unmanaged view once per call; the caller (Python) keeps the real arrays alive for
the duration of the call, and kernels never reallocate them.
"""
from numba import njit, types
from numba.extending import intrinsic
import numba

OPTIONS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)

import os as _os
hot = njit(inline="always", **OPTIONS) if _os.environ.get("CPM_INLINE") == "1" else njit(**OPTIONS)
# term-level functions (a term's delta, hooks): ordinary calls; IR-inlining them into every
# call site of the generated kernel multiplied compile times (FPP: minutes)
term = njit(**OPTIONS)
kernel = njit(**OPTIONS)


@intrinsic
def _address_as_pointer(typingctx, address, dtype):
    """uintp address → CPointer(dtype) (no ownership)."""
    ptr = types.CPointer(dtype.dtype)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(ptr))
    return ptr(address, dtype), codegen


@njit(**OPTIONS)
def unmanaged(a):
    """View of C-contiguous array ``a`` that numba does not reference-count."""
    return numba.carray(_address_as_pointer(a.ctypes.data, a.dtype), a.shape)
