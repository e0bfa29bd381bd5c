"""JIT options in one place, and unmanaged array views for the hot loop.

``hot``: functions called from inside the Metropolis loop (term deltas and hooks,
tracker updates, neighbour lookups, random draws): ordinary jitted functions with the
fast error model (measured: numba-IR inlining of these gave no gain).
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

hot = njit(**OPTIONS)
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
