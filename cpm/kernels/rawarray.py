"""``RawArray``: a C-contiguous array view that numba never reference-counts.

Why: numba increfs every array a function receives (or pulls out of a tuple) on entry and
decrefs it on exit, as calls to ``NRT_incref`` / ``NRT_decref``, even when the meminfo is
NULL.  An energy term that takes the state tuple pays two calls per array it touches, and
every non-inlined helper pays them again: measured on this machine, a call passing the
17-array state tuple cost 79 ns with unmanaged ``Array`` views and 6.7 ns with ``RawArray``
(same code, same result).  A ``RawArray`` holds only a data pointer and the shape, so its
data model has no meminfo and numba emits no reference counting for it at all.

Supported (what kernel code uses): ``a[i]``, ``a[i, j, ...]`` with integers (negative
indices wrap as numpy's), fewer indices than dimensions give a sub-view (``row = a[i]``),
``a[...] = v`` for a full integer index (the value is cast to the dtype as numpy would),
``a[:] = v`` (fill), ``a.shape``, ``a.size``, ``a.ndim``, ``len(a)``.  Anything else
(slices, ufuncs, methods) fails at compile time with numba's usual typing error.

Lifetime: a view does not own its memory.  The entry points (``cpm.kernels.compose``) make
views of arrays the caller keeps alive for the whole call, and kernels never reallocate them.
"""
from __future__ import annotations

import operator

from numba import types
from numba.core import cgutils
from numba.extending import (intrinsic, make_attribute_wrapper, models, overload, overload_attribute,
                             register_model)
from llvmlite import ir


class RawArrayType(types.Type):
    """numba type of a raw view: element dtype and number of dimensions (C order)."""

    def __init__(self, dtype, ndim):
        self.dtype = dtype
        self.ndim = ndim
        super().__init__(name=f"RawArray({dtype}, {ndim}d)")

    @property
    def key(self):
        return (self.dtype, self.ndim)


@register_model(RawArrayType)
class _RawArrayModel(models.StructModel):
    def __init__(self, dmm, fe_type):
        members = [("data", types.CPointer(fe_type.dtype)),
                   ("shape", types.UniTuple(types.intp, fe_type.ndim))]
        super().__init__(dmm, fe_type, members)


make_attribute_wrapper(RawArrayType, "data", "data")
make_attribute_wrapper(RawArrayType, "shape", "shape")


def _is_int_index(idx) -> bool:
    if isinstance(idx, types.Integer):
        return True
    return isinstance(idx, types.BaseTuple) and len(idx) > 0 and all(isinstance(t, types.Integer) for t in idx)


def _index_types(idx):
    return [idx] if isinstance(idx, types.Integer) else list(idx)


def _element_pointer(context, builder, rawty, raw, idxty, idx):
    """Pointer to the element (or first element of the sub-view) at integer index ``idx``."""
    r = cgutils.create_struct_proxy(rawty)(context, builder, value=raw)
    shape = cgutils.unpack_tuple(builder, r.shape, rawty.ndim)
    tys = _index_types(idxty)
    vals = [idx] if isinstance(idxty, types.Integer) else cgutils.unpack_tuple(builder, idx, len(tys))
    intp = context.get_value_type(types.intp)
    zero = ir.Constant(intp, 0)
    off = zero
    for d in range(rawty.ndim):
        if d < len(vals):
            v = context.cast(builder, vals[d], tys[d], types.intp)
            if tys[d].signed:
                v = builder.select(builder.icmp_signed("<", v, zero), builder.add(v, shape[d]), v)
        else:
            v = zero
        off = builder.add(builder.mul(off, shape[d]), v) if d else v
    return builder.gep(r.data, [off]), shape


@intrinsic
def raw_view(typingctx, arr):
    """RawArray view of a C-contiguous numba array (no ownership taken)."""
    if not isinstance(arr, types.Array):
        return None
    rt = RawArrayType(arr.dtype, arr.ndim)

    def codegen(context, builder, sig, args):
        a = context.make_array(sig.args[0])(context, builder, args[0])
        r = cgutils.create_struct_proxy(rt)(context, builder)
        r.data = a.data
        r.shape = a.shape
        return r._getvalue()
    return rt(arr), codegen


@intrinsic
def _get(typingctx, a, idx):
    k = len(_index_types(idx))
    if k == a.ndim:
        ret = a.dtype
    else:
        ret = RawArrayType(a.dtype, a.ndim - k)

    def codegen(context, builder, sig, args):
        ptr, shape = _element_pointer(context, builder, sig.args[0], args[0], sig.args[1], args[1])
        if k == a.ndim:
            return builder.load(ptr)
        sub = cgutils.create_struct_proxy(ret)(context, builder)
        sub.data = ptr
        sub.shape = context.make_tuple(builder, types.UniTuple(types.intp, ret.ndim), shape[k:])
        return sub._getvalue()
    return ret(a, idx), codegen


@intrinsic
def _set(typingctx, a, idx, v):
    def codegen(context, builder, sig, args):
        ptr, _ = _element_pointer(context, builder, sig.args[0], args[0], sig.args[1], args[1])
        builder.store(context.cast(builder, args[2], sig.args[2], sig.args[0].dtype), ptr)
        return context.get_dummy_value()
    return types.none(a, idx, v), codegen


@intrinsic
def _fill(typingctx, a, v):
    def codegen(context, builder, sig, args):
        rawty = sig.args[0]
        r = cgutils.create_struct_proxy(rawty)(context, builder, value=args[0])
        shape = cgutils.unpack_tuple(builder, r.shape, rawty.ndim)
        n = shape[0]
        for s in shape[1:]:
            n = builder.mul(n, s)
        val = context.cast(builder, args[1], sig.args[1], rawty.dtype)
        with cgutils.for_range(builder, n) as loop:
            builder.store(val, builder.gep(r.data, [loop.index]))
        return context.get_dummy_value()
    return types.none(a, v), codegen


@overload(operator.getitem)
def _getitem(a, idx):
    if isinstance(a, RawArrayType) and _is_int_index(idx) and len(_index_types(idx)) <= a.ndim:
        return lambda a, idx: _get(a, idx)
    return None


@overload(operator.setitem)
def _setitem(a, idx, v):
    if not isinstance(a, RawArrayType):
        return None
    if _is_int_index(idx) and len(_index_types(idx)) == a.ndim:
        return lambda a, idx, v: _set(a, idx, v)
    if isinstance(idx, types.SliceType) and isinstance(v, (types.Number, types.Boolean)):
        def impl(a, idx, v):
            if idx.start != 0 or idx.stop < a.shape[0] or idx.step != 1:
                raise IndexError("RawArray supports only a[:] = scalar")
            _fill(a, v)
        return impl
    return None


@overload(len)
def _len(a):
    if isinstance(a, RawArrayType):
        return lambda a: a.shape[0]
    return None


@overload_attribute(RawArrayType, "ndim")
def _ndim(a):
    n = a.ndim
    return lambda a: n


@overload_attribute(RawArrayType, "size")
def _size(a):
    def impl(a):
        n = 1
        for s in a.shape:
            n *= s
        return n
    return impl
