"""The generic kernel: one compiled module per (sampler, random stream) for every model.

Why: a specialised kernel (``compose.generate_source``) is a new module for each set of
declared terms, and numba compiles it whole (10-60 s).  The generic kernel is compiled
once per machine (numba's disk cache) and serves any model whose terms are all in
``SLOTS``: its parameter tuple has ONE numba type for every model,

    TPg = (slot 0 params, slot 1 params, ..., slot n-1 params, (order, flags))

where a slot holds the declared term's real params, or same-typed dummy arrays when the
term is not declared.  ``order`` int64[n_terms] lists the slot of each declared term in
registration (XML) order, so ``delta_energy`` sums the same float64 values in the same
order as the specialised kernel (bit-identical results: tests/engine/test_generic_kernel.py).
``flags`` int64[4] = (has a hard constraint, surface tracker, centre-of-mass tracker,
inertia tracker): the trackers and constraints the specialised kernel would compile in,
decided at run time.

A model the generic kernel cannot serve (a term variant not in ``SLOTS``, a term declared
twice, a params tuple of another numba type) gets the specialised kernel: ``pack_plan``
returns None and says why in ``reason``.

Adding a term variant: one ``Slot`` in its term module's ``GENERIC_SLOTS`` (collected here in
plugin-descriptor order, :func:`slots`); ``template`` lists the (dtype, ndim) of each params entry (``tests/engine/test_generic_kernel.py`` checks every slot against a
real model's params where one is at hand; a mismatch only costs the specialised path).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class Slot:
    module: str                 # dotted module of the term's njit functions
    delta: str
    template: tuple             # ((dtype, ndim), ...): numba type of the params tuple
    after: Optional[str] = None
    constraint: Optional[str] = None
    on_mcs: Optional[str] = None
    gate: Optional[int] = None
    source: bool = False
    in_sum: bool = True

    @property
    def key(self) -> str:        # the same key as compose.TermKernel.key
        return f"{self.module}.{self.delta}|{self.after}|{self.constraint}|{self.gate}|{self.source}"


F8, I8, F4, U1, I4, U8 = "float64", "int64", "float32", "uint8", "int32", "uint64"    # Slot.template dtypes


def _collect_slots() -> tuple[Slot, ...]:
    """Every term module's ``GENERIC_SLOTS``, in plugin-descriptor order (cpm/model/plugins/),
    each module once.  The generic module's text follows this order; a new plugin adds its
    slots (and so a new generic module, compiled once) without any edit here."""
    import importlib
    from cpm.model import plugins
    mods = dict.fromkeys(d.term for d in plugins.descriptors() if d.term)
    return tuple(s for m in mods for s in getattr(importlib.import_module(m), "GENERIC_SLOTS", ()))


_SLOTS: Optional[tuple[Slot, ...]] = None
_BY_KEY: dict[str, int] = {}


def slots() -> tuple[Slot, ...]:
    global _SLOTS
    if _SLOTS is None:
        _SLOTS = _collect_slots()
        _BY_KEY.update({s.key: i for i, s in enumerate(_SLOTS)})
    return _SLOTS


def __getattr__(name):            # ``generic.SLOTS``: collected on first use (term modules import this one)
    if name == "SLOTS":
        return slots()
    raise AttributeError(name)


TRACKER_FLAGS = ("surface", "com", "inertia")     # flags[1], flags[2], flags[3]


def dummy_params(slot: Slot) -> tuple:
    """Arrays of the slot's numba type (never read: the slot's term is not declared)."""
    return tuple(np.zeros((1,) * nd, dtype=dt) for dt, nd in slot.template)


def _dummies():
    return tuple(dummy_params(s) for s in slots())


_DUMMY = None


def sample_params() -> tuple:
    """A generic parameter tuple with every slot a dummy and no terms (code generation)."""
    global _DUMMY
    if _DUMMY is None:
        _DUMMY = _dummies()
    return _DUMMY + ((np.zeros(0, dtype=np.int64), np.zeros(4, dtype=np.int64)),)


@dataclass
class Plan:
    """How one model's terms map onto the generic parameter tuple."""
    slots: tuple[int, ...]           # slot of each declared term, registration order
    order: np.ndarray                # the same as int64 (kernel input)
    flags: np.ndarray                # int64[4]


def pack_plan(term_kernels, trackers) -> tuple[Optional[Plan], str]:
    """(plan, "") when the generic kernel can run these terms, else (None, reason)."""
    import numba
    table = slots()
    used = []
    for tk in term_kernels:
        i = _BY_KEY.get(tk.key)
        if i is None or table[i].on_mcs != tk.on_mcs or table[i].in_sum != tk.in_sum:
            return None, f"term {tk.name} ({tk.key}) has no generic slot"
        if i in used:
            return None, f"term {tk.name} is declared twice"
        if numba.typeof(tk.params) != numba.typeof(dummy_params(table[i])):
            return None, f"term {tk.name}: params type {numba.typeof(tk.params)} differs from its slot's"
        used.append(i)
    has_con = any(table[i].constraint for i in used)
    flags = np.array([int(has_con)] + [int(t in trackers) for t in TRACKER_FLAGS], dtype=np.int64)
    return Plan(tuple(used), np.array(used, dtype=np.int64), flags), ""


def pack(plan: Plan, TP: tuple) -> tuple:
    """The generic parameter tuple of a model's ``TP`` (one tuple per declared term)."""
    global _DUMMY
    if _DUMMY is None:
        _DUMMY = _dummies()
    out = list(_DUMMY)
    for i, p in zip(plan.slots, TP):
        out[i] = p
    return tuple(out) + ((plan.order, plan.flags),)


# Positional index of the TP argument of each kernel function a caller may use with a
# model's own TP (entry points, and the inlined helpers tests call directly).
_TP_ARG = {"run_exact": 6, "run_boundary": 5, "sweep_exact": 3, "sweep_boundary": 2, "sweeps_exact": 4, "sweeps_boundary": 4, "set_pixels": 3,
           "evaluate": 5, "constraint_value": 4, "constraint_energy": 4, "delta_energy": 8, "set_pixel": 3,
           "mcs_hooks": 2}


# Positional index of the random-state argument of the exact sampler's entry points: the
# generic exact kernel takes the pair of stream states (compose.EXACT_STREAMS).
_RNG_ARG = {"run_exact": 8, "sweep_exact": 5, "sweeps_exact": 6}
_NO_MT = np.zeros(0, dtype=np.uint32)
_NO_KNUTH = np.zeros(0, dtype=np.int64)


def stream_pair(state: np.ndarray) -> tuple:
    """The generic exact kernel's ``rng`` argument for a model's own state array (the same
    array, drawn from in place; the other stream's slot empty)."""
    if state.dtype == np.uint32:
        return (state, _NO_KNUTH)
    if state.dtype == np.int64:
        return (_NO_MT, state)
    raise TypeError(f"not an exact-sampler random state: {state.dtype}[{state.shape[0]}]")


class _Bound:
    """A generic-module function that takes the model's TP and passes the packed tuple (and,
    in the exact kernel, its random state as the pair of streams)."""

    def __init__(self, owner, fn, pos, rng_pos=None):
        self._owner, self._fn, self._pos, self._rng = owner, fn, pos, rng_pos

    def __call__(self, *args):
        a = list(args)
        a[self._pos] = self._owner.packed(a[self._pos])
        if self._rng is not None:
            a[self._rng] = stream_pair(a[self._rng])
        return self._fn(*a)

    def __getattr__(self, name):            # dispatcher attributes (signatures, ...)
        return getattr(self._fn, name)


class GenericKernels:
    """The generic kernel module as one model sees it: the same entry points as a specialised
    module (``sim.K.sweep_boundary(n, S, TP, ...)`` with the model's own ``TP``), each call
    packing ``TP`` into the generic tuple (cached while ``TP`` is the same object)."""

    kind = "generic"

    def __init__(self, module, plan: Plan):
        self.module = module
        self.plan = plan
        self.DIGEST = module.DIGEST
        self._src = None
        self._packed = None
        both = getattr(module, "EXACT_STREAMS", False)
        for name, pos in _TP_ARG.items():
            setattr(self, name, _Bound(self, getattr(module, name), pos, _RNG_ARG.get(name) if both else None))

    def packed(self, TP):
        if TP is not self._src:
            self._packed = pack(self.plan, TP)
            self._src = TP
        return self._packed

    def replan(self, plan: Plan):
        self.plan = plan
        self._src = None

    def __getattr__(self, name):            # everything else: the module's own (acceptance, ...)
        return getattr(self.module, name)
