"""Generate, cache and load the kernel module for one set of declared terms.

DESIGN property 2: a scene pays only for what it declares.  For a given
(terms and modes, trackers, sampler, random stream) this writes one Python module
that imports exactly those term functions, defines ``delta_energy`` /
``constraints_ok`` / ``set_pixel`` as straight-line sums and calls, appends the
hand-written Metropolis template (``metropolis.py``) and jits everything with
``cache=True``.  The module's file name is a hash of its text *and* of the sources it
inlines (term modules, trackers, rng, neighbours), so an edit anywhere invalidates
numba's on-disk cache, and a second process with the same scene loads compiled code
instead of compiling.

Parameters are runtime arrays in ``TP`` (one tuple per term) and in the cell table,
so changing a value never recompiles.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import inspect
import io
import os
import re
import sys
import textwrap
import threading
import time
import tokenize
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

from cpm.kernels import metropolis, state
from cpm.kernels.jit import OPTIONS

# cpm.kernels.jit.OPTIONS as the generated modules' decorator arguments
JIT_OPTIONS = ", ".join(f"{k}={v!r}" for k, v in OPTIONS.items())

_RNG_FUNCS = {
    # kind: (module, integer, ratio, geometric or None)
    "mt": ("cpm.rng", "mt_integer", "mt_ratio", None),
    "knuth": ("cpm.rng", "knuth_integer", "knuth_ratio", None),
    "fast": ("cpm.rng", "fast_integer", "fast_ratio", "fast_geometric_lq"),
}

_lock = threading.Lock()
_loaded: dict[str, Any] = {}


@dataclass
class TermKernel:
    """What one energy term contributes to a kernel.

    name        column name in potts_data_output.csv (CompuCell3D plugin name)
    module      dotted module holding the njit functions
    delta       njit ``f(idx, x, y, z, new, old, S, P) -> float64``
    params      runtime parameter tuple ``P`` (numba-typable; arrays for anything a
                steppable may change)
    after       optional njit hook ``f(idx, x, y, z, new, old, S, P)`` run on every
                write after the trackers (FPP link creation/breaking)
    constraint  optional njit ``f(idx, new, old, S, P) -> float``: 0.0 allows the copy,
                anything else vetoes it (ConnectivityGlobal); such a term's ``delta``
                is not summed into ΔE (``in_sum`` False)
    source      True when ``delta`` takes the source pixel: ``f(idx, x, y, z, src, new, old, S, P)``
                (Chemotaxis reads the concentration at CompuCell3D's flip neighbour)
    gate        optional index into ``params`` of an int64[1] array: while it holds 0 the
                kernel skips the term's ``delta`` (its share is exactly 0) without calling
                it; the owner keeps it current in ``before_sweep`` (a declared term whose
                parameters are all zero then costs one load and a branch per attempt)
    on_mcs      optional njit ``f(mcs, S, P)`` run at the start of every MCS inside a
                multi-MCS kernel call (``sweeps_*``): per-MCS term state such as the MCS a
                new FPP link records (``before_sweep`` runs once per call, in Python)
    trackers    trackers the term reads: "surface", "com", "inertia"
    total       plain-numpy ``f(sim) -> float`` total energy (tests: ΔE = E_after − E_before)
    acceptance  optional njit ``f(dE, T, P) -> float``: the acceptance probability replacing
                CompuCell3D's (CustomAcceptanceFunction; at most one term has it)
    """
    name: str
    module: str
    delta: str
    params: tuple
    after: Optional[str] = None
    constraint: Optional[str] = None
    gate: Optional[int] = None
    on_mcs: Optional[str] = None
    trackers: frozenset = frozenset()
    total: Optional[Callable] = None
    owner: Any = None            # the Python-side term object (for refresh / plugin API)
    in_sum: bool = True          # False for pure constraints: no ΔE column of their own
    source: bool = False         # delta takes the source pixel after z
    acceptance: Optional[str] = None

    @property
    def key(self) -> str:
        acc = f"|{self.acceptance}" if self.acceptance else ""
        return f"{self.module}.{self.delta}|{self.after}|{self.constraint}|{self.gate}|{self.source}{acc}"


@dataclass(frozen=True)
class KernelKey:
    terms: tuple[str, ...]
    trackers: frozenset
    sampler: str          # "exact" | "boundary"
    rng: str              # "mt" | "knuth" | "fast"


def _cache_dir() -> Path:
    d = os.environ.get("CPM_CACHE_DIR")
    base = Path(d) if d else Path.home() / ".cache" / "cpm"
    p = base / "kernels"
    p.mkdir(parents=True, exist_ok=True)
    return p


def _module_source(dotted: str) -> str:
    spec = importlib.util.find_spec(dotted)
    if spec is None or spec.origin is None:
        return ""
    return Path(spec.origin).read_text()


_SLOT = re.compile(r"\bS \[ ([A-Za-z_]\w*|\d+) \]")   # S[NAME] (cpm.kernels.state) or S[int], tokens spaced
_ANY_S = re.compile(r"\bS \[")
_SLOT_NAME = {v: k for k, v in state.NAMES.items()}
_NOT_CODE = {tokenize.COMMENT, tokenize.STRING, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
             tokenize.ENCODING, tokenize.ENDMARKER} | {getattr(tokenize, n) for n in ("FSTRING_START", "FSTRING_MIDDLE",
                                                                                   "FSTRING_END") if hasattr(tokenize, n)}


def _code_tokens(src: str) -> str:
    """``src`` without comments and string literals (docstrings), one space between tokens."""
    toks = tokenize.generate_tokens(io.StringIO(textwrap.dedent(src)).readline)
    return " ".join(t.string for t in toks if t.type not in _NOT_CODE)


def _slots_in(src: str) -> Optional[set]:
    """Positions of ``S`` read in the code of ``src`` (``S[CI]``, or an integer literal); None when
    ``S`` is indexed by anything else (a variable, a slice, a name that is not a slot)."""
    code = _code_tokens(src)
    found = _SLOT.findall(code)
    if len(found) != len(_ANY_S.findall(code)):
        return None
    out = set()
    for tok in found:
        if tok.isdigit():
            out.add(int(tok))
        elif tok in state.NAMES:
            out.add(state.NAMES[tok])
        else:
            return None
    return out


def _callee_slots(fn, module: str, seen: set) -> Optional[set]:
    """Slots read by the jitted function ``fn`` of another module and by the jitted functions
    it calls (its globals, ``mod.fn`` attributes included), transitively; None as _slots_in."""
    py = getattr(fn, "py_func", None)
    if py is None or id(py) in seen:
        return set()
    seen.add(id(py))
    out = set()
    if py.__module__ != module:          # the term module's own source is scanned whole
        try:
            got = _slots_in(inspect.getsource(py))
        except (OSError, TypeError):
            return None
        if got is None:
            return None
        out |= got
    g = py.__globals__
    names = py.__code__.co_names
    for name in names:
        obj = g.get(name)
        callees = [obj]
        if inspect.ismodule(obj):
            callees = [getattr(obj, n, None) for n in names]
        for c in callees:
            if getattr(c, "py_func", None) is not None:
                got = _callee_slots(c, module, seen)
                if got is None:
                    return None
                out |= got
    return out


def slots_read(module: str) -> Optional[set]:
    """Positions of ``S`` that a term module's functions can read: ``S[NAME]`` in its source,
    and in the source of every jitted function of another module they call (a helper such as
    ``cpm.trackers.surface.surface_change``); None when some code indexes ``S`` otherwise."""
    used = _slots_in(_module_source(module))
    if used is None:
        return None
    mod = importlib.import_module(module)
    seen: set = set()
    for v in list(vars(mod).values()):
        if getattr(v, "py_func", None) is not None:
            got = _callee_slots(v, module, seen)
            if got is None:
                return None
            used |= got
    return used


@functools.lru_cache(maxsize=None)    # tokenising the sources costs ~0.3 s per term set: once per process
def state_view(module: str) -> str:
    """The state tuple a term module's functions are called with: ``S`` itself, or a tuple of
    the same positions holding only the slots the module reads (``slots_read``) and ``()``
    elsewhere, written with the slot names (``(S[FIELD], (), (), S[CI],)``).  numba passes tuples
    by value, so every call would otherwise copy all seventeen array structs (about 40 machine
    words) onto the stack: measured as the largest single cost of the sweep loop.  A slot read
    but not passed is an indexing error at compile time, never a wrong value: the view has
    ``()`` or nothing at every other position."""
    used = slots_read(module)
    if used is None:
        return "S"                      # S indexed by a variable somewhere: pass it whole
    if not used:
        return "()"                     # reads no slot (CellOrientation)
    top = max(used)
    return "(" + ", ".join(f"S[{_SLOT_NAME[j]}]" if j in used else "()" for j in range(top + 1)) + ",)"


def _header(rng: str) -> list[str]:
    lines = [
        "# Generated by cpm.kernels.compose: do not edit (regenerated from its inputs).",
        "import numba",
        "from math import exp, inf, log1p, sqrt",
        "from numpy import int64",
        "from cpm.cells import *",
        "from cpm.neighbors import neighbor_index, interior",
        "from cpm.site_offsets import offset_at, flat_at, rev_at, hex_position",
        "from cpm.trackers.center_of_mass import com_gain, com_lose",
        "from cpm.trackers.inertia import inertia_change",
        "from cpm.trackers.surface import surface_change",
        "from cpm.kernels.jit import unmanaged",
        "from cpm.kernels.pairset import has_room, set_pair",
        "from cpm.kernels.state import " + ", ".join(state.NAMES),
    ]
    if rng == EXACT_STREAMS:
        return lines + _both_exact_streams()
    mod, fint, fratio, fgeo = _RNG_FUNCS[rng]
    lines.append(f"from {mod} import {fint} as rng_integer, {fratio} as rng_ratio")
    if fgeo:
        lines.append(f"from {mod} import {fgeo} as rng_geometric_lq")
    else:
        lines.append("def rng_geometric_lq(state, p, lq):\n    return 0")
    return lines


# The generic exact kernel serves both exact streams (MersenneTwister: CompuCell3D >= 4.3; Knuth's
# Legacy generator: older versions), so a fresh machine compiles two generic kernels, not three.
# Its ``rng`` argument is the pair (MT state uint32[625], Knuth state int64[60]) with the unused one
# empty (``generic.GenericKernels`` builds it from the model's own state array); each draw calls
# the same cpm.rng function as the one-stream kernel, so the draws are the same numbers.
EXACT_STREAMS = "mt|knuth"


def generic_stream(sampler: str, rng: str) -> str:
    """The random-stream kind of the generic kernel that serves (sampler, rng)."""
    return EXACT_STREAMS if sampler == "exact" and rng in ("mt", "knuth") else rng


def _both_exact_streams() -> list[str]:
    return ["from cpm.rng import mt_integer, mt_ratio, knuth_integer, knuth_ratio",
            "def rng_integer(state, a, b):",
            "    if state[0].shape[0] != 0:",
            "        return mt_integer(state[0], a, b)",
            "    return knuth_integer(state[1], a, b)",
            "def rng_ratio(state):",
            "    if state[0].shape[0] != 0:",
            "        return mt_ratio(state[0])",
            "    return knuth_ratio(state[1])",
            "def rng_geometric_lq(state, p, lq):",
            "    return 0"]


def _imports(terms, prefix: str) -> list[str]:
    """``from <module> import <fn> as <prefix><i>_delta, ...`` for each term (or slot)."""
    lines = []
    for i, t in enumerate(terms):
        names = [f"{t.delta} as {prefix}{i}_delta"] if t.in_sum else []
        if t.after:
            names.append(f"{t.after} as {prefix}{i}_after")
        if t.constraint:
            names.append(f"{t.constraint} as {prefix}{i}_constraint")
        if t.on_mcs:
            names.append(f"{t.on_mcs} as {prefix}{i}_on_mcs")
        if getattr(t, "acceptance", None):
            names.append(f"{t.acceptance} as {prefix}{i}_accept")
        if names:
            lines.append(f"from {t.module} import {', '.join(names)}")
    return lines


def _delta_call(t, i: int, prefix: str, ind: str) -> list[str]:
    """Lines computing ``d<i>`` (term/slot i's ΔE, gated if the term has a gate)."""
    src = "src, " if t.source else ""
    call = f"{prefix}{i}_delta(idx, x, y, z, {src}new, old, {state_view(t.module)}, TP[{i}])"
    if t.gate is not None:
        return [f"{ind}if TP[{i}][{t.gate}][0] != 0:", f"{ind}    d{i} = {call}", f"{ind}else:",
                f"{ind}    d{i} = 0.0"]
    return [f"{ind}d{i} = {call}"]


def _set_pixel_lines(trackers, sampler: str, after_lines: list[str]) -> list[str]:
    """The single write path.  ``trackers``: the compiled-in set (specialised kernel), or None
    for the generic kernel, where each tracker block runs iff its runtime flag is set
    (``generic.TRACKER_FLAGS``: the same blocks, the same arithmetic)."""
    def block(name, lines, ind="    "):
        if trackers is not None:
            return [ind + ln for ln in lines] if name in trackers else []
        return [f"{ind}if t_{name}:"] + [ind + "    " + ln for ln in lines]

    b = ["def set_pixel(idx, new, S, TP):",
         "    nx = S[DIMS][0]",
         "    ny = S[DIMS][1]",
         "    set_pixel_at(idx, idx % nx, (idx // nx) % ny, idx // (nx * ny), new, S, TP)",
         "",
         "def set_pixel_at(idx, x, y, z, new, S, TP):",
         "    field = S[FIELD]",
         "    old = field[idx]",
         "    if old == new:",
         "        return",
         "    dims = S[DIMS]",
         "    per = S[PERIODIC]",
         "    ci = S[CI]",
         "    cf = S[CF]",
         "    nx = dims[0]",
         "    ny = dims[1]",
         "    nz = dims[2]"]
    if trackers is None:
        b += ["    flags = TP[-1][1]",
              "    t_surface = flags[1] != 0",
              "    t_com = flags[2] != 0",
              "    t_inertia = flags[3] != 0",
              "    dsn = 0",
              "    dso = 0"]
    b += block("surface", ["dsn, dso = surface_change(idx, x, y, z, new, old, S)"])
    px, py, pz = "x", "y", "z"
    if trackers is not None and "hex" in trackers:     # hexagonal lattice: CompuCell3D's site positions
        b += block("com", ["hx, hy, hz = hex_position(x, y, z)"])
        px, py, pz = "hx", "hy", "hz"
    b += ["    field[idx] = new",
          "    if new != 0:",
          "        ci[new, VOLUME] += 1"]
    b += block("surface", ["ci[new, SURFACE] += dsn"], "        ")
    b += block("com", ["vn = ci[new, VOLUME]",
                       f"com_gain(cf, new, XCM, {px}, vn, nx, per[0])",
                       f"com_gain(cf, new, YCM, {py}, vn, ny, per[1])",
                       f"com_gain(cf, new, ZCM, {pz}, vn, nz, per[2])"], "        ")
    b += block("inertia", ["inertia_change(ci, new, x, y, z, 1)"], "        ")
    b += ["    if old != 0:",
          "        ci[old, VOLUME] -= 1"]
    b += block("surface", ["ci[old, SURFACE] += dso"], "        ")
    b += block("com", ["vo = ci[old, VOLUME]",
                       f"com_lose(cf, old, XCM, {px}, vo, nx, per[0])",
                       f"com_lose(cf, old, YCM, {py}, vo, ny, per[1])",
                       f"com_lose(cf, old, ZCM, {pz}, vo, nz, per[2])"], "        ")
    b += block("inertia", ["inertia_change(ci, old, x, y, z, -1)"], "        ")
    if sampler == "boundary":
        b += ["    boundary_update(idx, x, y, z, S)"]
    b += after_lines
    b += ["    if old != 0 and ci[old, VOLUME] == 0:",
          "        ci[old, ALIVE] = 0"]
    return b


def _template_and_jit(sample_tp, rng: str, overrides=()) -> list[str]:
    """The template, then ``overrides`` (template functions redefined for this kernel), then the
    jit wrapping of every function by name (so an override is what the others call)."""
    lines = _detach_source(sample_tp)
    lines.append("# ---- hand-written Metropolis template (cpm/kernels/metropolis.py) ----")
    lines.append(inspect.getsource(metropolis))
    lines.append("")
    lines += list(overrides)
    lines.append(f"_jit = numba.njit({JIT_OPTIONS})")
    lines.append(f"_inl = numba.njit({JIT_OPTIONS}, inline='always')")
    # The template's helpers are IR-inlined into the entry points (CPM_INLINE_TEMPLATE=0: not), in the
    # generic kernel too: there, as calls, each would copy the generic parameter tuple (every slot's
    # arrays) by value: measured 1.7-3x slower sweeps (docs/engine-internals.md, compile model).
    inl = "_inl" if os.environ.get("CPM_INLINE_TEMPLATE", "1") == "1" else "_jit"
    for fn in ("cell_temperature", "effective_temperature", "acceptance", "copy_target", "evaluate_at",
               "delta_energy", "constraint_energy", "has_constraint", "set_pixel_at", "set_pixel",
               "boundary_update", "pair_membership", "pair_active", "mcs_hooks"):
        lines.append(f"{fn} = {inl}({fn})")
    # One compiled entry point per sampler (run_exact / run_boundary) with its MCS loop
    # (_sweeps_*) IR-inlined and the sweep a call: every separately compiled function that links
    # the sweep re-runs LLVM's module optimisation over all it links, so the sweep is optimised
    # twice per kernel, not four times (docs/engine-internals.md, compile model).  IR-inlining the
    # sweep into the entry point too compiled slower.
    lines.append("_sweeps_exact = _inl(_sweeps_exact)")
    lines.append("_sweeps_boundary = _inl(_sweeps_boundary)")
    for fn in ("_evaluate", "_sweep_exact", "_sweep_boundary",
               "_set_pixels", "_rebuild_boundary",
               "_detach_S", "_detach_TP", "_detach_A"):
        lines.append(f"{fn} = _jit({fn})")
    lines.append(_ENTRY_POINTS)
    if rng == EXACT_STREAMS:
        lines += ["rng_integer = _inl(rng_integer)", "rng_ratio = _inl(rng_ratio)",
                  "rng_geometric_lq = _jit(rng_geometric_lq)"]
    elif not _RNG_FUNCS[rng][3]:
        lines.append("rng_geometric_lq = _jit(rng_geometric_lq)")
    return lines


def generate_source(terms: list[TermKernel], trackers: frozenset, sampler: str, rng: str) -> str:
    """The specialised kernel: exactly these terms (straight-line sums), trackers and sampler."""
    lines = _header(rng) + _imports(terms, "term") + [""]

    # delta_energy: terms summed in registration order
    body = ["def delta_energy(idx, x, y, z, src, new, old, S, TP, out):", "    e = 0.0"]
    for i, t in enumerate(terms):
        if not t.in_sum:
            body.append(f"    out[{i}] = 0.0")
            continue
        body += _delta_call(t, i, "term", "    ")
        body += [f"    out[{i}] = d{i}", f"    e += d{i}"]
    body.append("    return e")
    lines += body + [""]

    # constraint_energy: hard constraints, checked only for copies about to be accepted
    body = ["def constraint_energy(idx, new, old, S, TP):"]
    cons = [i for i, t in enumerate(terms) if t.constraint]
    for i in cons:
        body.append(f"    c = term{i}_constraint(idx, new, old, {state_view(terms[i].module)}, TP[{i}])")
        body.append("    if c != 0.0:\n        return c")
    body.append("    return 0.0")
    lines += body + ["", "def has_constraint(TP):", f"    return {bool(cons)}", ""]

    # mcs_hooks: per-MCS term state inside multi-MCS kernel calls
    body = ["def mcs_hooks(mcs, S, TP):"]
    hooks = [i for i, t in enumerate(terms) if t.on_mcs]
    for i in hooks:
        body.append(f"    term{i}_on_mcs(mcs, {state_view(terms[i].module)}, TP[{i}])")
    if not hooks:
        body.append("    return")
    lines += body + [""]

    after = [f"    term{i}_after(idx, x, y, z, new, old, {state_view(t.module)}, TP[{i}])"
             for i, t in enumerate(terms) if t.after]
    lines += _set_pixel_lines(trackers, sampler, after) + [""]
    lines += _template_and_jit(tuple(t.params for t in terms), rng, _acceptance_override(terms))
    return "\n".join(lines) + "\n"


def _acceptance_override(terms) -> list[str]:
    """``evaluate_at`` with a term's acceptance function instead of the template's ``acceptance``
    (CustomAcceptanceFunction): the same ΔE and temperature, the term's probability."""
    own = [i for i, t in enumerate(terms) if t.acceptance]
    if not own:
        return []
    if len(own) > 1:
        raise ValueError("more than one term declares an acceptance function: "
                         + ", ".join(terms[i].name for i in own))
    i = own[0]
    return ["# ---- this kernel's acceptance function (a term's; cpm/kernels/compose.py) ----",
            "def evaluate_at(tgt, x, y, z, src, new, old, S, TP, A, out):",
            "    dE = delta_energy(tgt, x, y, z, src, new, old, S, TP, out)",
            "    T = effective_temperature(new, old, S[CI], S[CF], A)",
            f"    return dE, T, term{i}_accept(dE, T, TP[{i}])",
            ""]


def generate_generic_source(sampler: str, rng: str) -> str:
    """The generic kernel (cpm/kernels/generic.py): every slot compiled in, the declared terms
    and their order read from ``TP[-1]`` = (order, flags) at run time.  Each branch computes
    and sums exactly what the specialised kernel's line for that term does."""
    from cpm.kernels import generic
    slots = generic.SLOTS
    lines = _header(rng) + _imports(slots, "slot") + [""]

    body = ["def delta_energy(idx, x, y, z, src, new, old, S, TP, out):",
            "    order = TP[-1][0]",
            "    e = 0.0",
            "    for i in range(order.shape[0]):",
            "        s = order[i]"]
    for j, t in enumerate(slots):
        body.append(f"        {'if' if j == 0 else 'elif'} s == {j}:")
        if not t.in_sum:
            body.append("            out[i] = 0.0")
            continue
        body += _delta_call(t, j, "slot", "            ")
        body += [f"            out[i] = d{j}", f"            e += d{j}"]
    body.append("    return e")
    lines += body + [""]

    body = ["def constraint_energy(idx, new, old, S, TP):",
            "    order = TP[-1][0]",
            "    for i in range(order.shape[0]):",
            "        s = order[i]"]
    for j, t in enumerate(slots):
        if t.constraint:
            body += [f"        if s == {j}:",
                     f"            c = slot{j}_constraint(idx, new, old, {state_view(t.module)}, TP[{j}])",
                     "            if c != 0.0:",
                     "                return c"]
    body.append("    return 0.0")
    lines += body + ["", "def has_constraint(TP):", "    return TP[-1][1][0] != 0", ""]

    body = ["def mcs_hooks(mcs, S, TP):",
            "    order = TP[-1][0]",
            "    for i in range(order.shape[0]):",
            "        s = order[i]"]
    for j, t in enumerate(slots):
        if t.on_mcs:
            body += [f"        if s == {j}:", f"            slot{j}_on_mcs(mcs, {state_view(t.module)}, TP[{j}])"]
    lines += body + [""]

    after = ["    order = TP[-1][0]",
             "    for i in range(order.shape[0]):",
             "        s = order[i]"]
    for j, t in enumerate(slots):
        if t.after:
            after += [f"        if s == {j}:",
                      f"            slot{j}_after(idx, x, y, z, new, old, {state_view(t.module)}, TP[{j}])"]
    lines += _set_pixel_lines(None, sampler, after) + [""]
    lines += _template_and_jit(generic.sample_params(), rng)
    src = "\n".join(lines).replace("TP[-1]", f"TP[{len(slots)}]") + "\n"
    if rng == EXACT_STREAMS:             # the entry points' rng argument is the pair of states
        src = src.replace("unmanaged(rng)", "(unmanaged(rng[0]), unmanaged(rng[1]))") + "EXACT_STREAMS = True\n"
    return src


_ENTRY_POINTS = """
# ---- entry points: every array replaced by an unmanaged view (cpm.kernels.jit) ----
@_jit
def run_exact(n_mcs, mcs0, hooks, start, n_attempts, S, TP, A, rng, out, trace, stats):
    return _sweeps_exact(n_mcs, mcs0, hooks, start, n_attempts, _detach_S(S), _detach_TP(TP), _detach_A(A),
                         unmanaged(rng), unmanaged(out), unmanaged(trace), unmanaged(stats))

# plain Python, one call of run_exact each (nothing compiled twice): sweep_exact = one MCS from
# attempt ``start``, no per-MCS hooks; sweeps_exact = n_mcs MCS with them
def sweep_exact(n_attempts, start, S, TP, A, rng, out, trace, stats):
    return run_exact(1, 0, False, start, n_attempts, S, TP, A, rng, out, trace, stats)

def sweeps_exact(n_mcs, mcs0, n_attempts, S, TP, A, rng, out, trace, stats):
    run_exact(n_mcs, mcs0, True, 0, n_attempts, S, TP, A, rng, out, trace, stats)

@_jit
def run_boundary(n_mcs, mcs0, hooks, n_attempts, S, TP, A, rng, out, stats):
    return _sweeps_boundary(n_mcs, mcs0, hooks, n_attempts, _detach_S(S), _detach_TP(TP), _detach_A(A),
                            unmanaged(rng), unmanaged(out), unmanaged(stats))

# plain Python, one call of run_boundary each: sweep_boundary = ``n_attempts`` attempts of one MCS,
# no per-MCS hooks, returning -1 when done or the attempts left when the pair set needs room (the
# caller grows it and calls again with them); sweeps_boundary = n_mcs MCS with hooks, returning
# the MCS completed (the MCS in progress resumes from PAIR_COUNT[4] on the next call)
def sweep_boundary(n_attempts, S, TP, A, rng, out, stats):
    cnt = S[PAIR_COUNT]
    pending = cnt[4]
    cnt[4] = -1
    done = run_boundary(1, 0, False, n_attempts, S, TP, A, rng, out, stats)
    left = -1 if done == 1 else int(cnt[4])
    cnt[4] = pending
    return left

def sweeps_boundary(n_mcs, mcs0, n_attempts, S, TP, A, rng, out, stats):
    return run_boundary(n_mcs, mcs0, True, n_attempts, S, TP, A, rng, out, stats)

@_jit
def set_pixels(indices, new, S, TP):
    return _set_pixels(unmanaged(indices), new, _detach_S(S), _detach_TP(TP))

@_jit
def rebuild_boundary(S):
    return _rebuild_boundary(_detach_S(S))

@_jit
def evaluate(tgt, src, new, old, S, TP, A, out):
    return _evaluate(tgt, src, new, old, _detach_S(S), _detach_TP(TP), _detach_A(A), unmanaged(out))

@_jit
def constraint_value(tgt, new, old, S, TP):
    return constraint_energy(tgt, new, old, _detach_S(S), _detach_TP(TP))
"""


def _detach_expr(obj, expr: str) -> str:
    """Source rebuilding ``obj`` (reached as ``expr``) with every array unmanaged."""
    import numpy as np
    if isinstance(obj, np.ndarray):
        if not obj.flags.c_contiguous:
            raise ValueError(f"kernel parameter {expr} must be a C-contiguous array")
        return f"unmanaged({expr})"
    if isinstance(obj, tuple):
        items = [_detach_expr(o, f"{expr}[{i}]") for i, o in enumerate(obj)]
        return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"
    return expr


def _detach_source(tp) -> list[str]:
    return [
        "def _detach_S(S):",
        "    return (" + ", ".join(f"unmanaged(S[{_SLOT_NAME[i]}])" for i in range(state.N_SLOTS)) + ")",
        "",
        "def _detach_TP(TP):",
        f"    return {_detach_expr(tp, 'TP')}",
        "",
        "def _detach_A(A):",
        "    return (unmanaged(A[0]), unmanaged(A[1]))",
        "",
    ]


def check_params_layout(terms) -> None:
    """Raise if a parameter array is not C-contiguous (the unmanaged views assume it)."""
    _detach_expr(tuple(t.params for t in terms), "TP")


def _jit_deps(module: str, seen: set) -> None:
    """Add ``module`` and, transitively, every cpm module whose jitted functions it holds
    (a term calling another module's helper, e.g. cpm.kernels.expr's ``evaluate``): the kernel cache
    key must change when any code the kernel can call changes."""
    if module in seen:
        return
    seen.add(module)
    mod = importlib.import_module(module)
    for v in list(vars(mod).values()):
        py = getattr(v, "py_func", None)               # numba dispatchers
        m = getattr(py, "__module__", None)
        if isinstance(m, str) and m.startswith("cpm.") and m != module:
            _jit_deps(m, seen)


def _fingerprint(modules) -> str:
    """Hash of the sources every kernel of these term modules (or TermKernels) can run."""
    h = hashlib.sha256()
    h.update(os.environ.get("CPM_INLINE", "").encode())
    h.update(os.environ.get("CPM_INLINE_TERMS", "").encode())
    deps = {"cpm.cells", "cpm.neighbors", "cpm.rng", "cpm.trackers.center_of_mass", "cpm.kernels.jit",
            "cpm.trackers.inertia", "cpm.trackers.surface", "cpm.kernels.metropolis", "cpm.kernels.compose",
            "cpm.kernels.rawarray", "cpm.kernels.state", "cpm.kernels.pairset", "cpm.site_offsets"}
    for m in modules:
        _jit_deps(getattr(m, "module", m), deps)
    for d in sorted(deps):
        h.update(d.encode())
        h.update(_module_source(d).encode())
    return h.hexdigest()


def kernel_digest(terms: list[TermKernel], trackers: frozenset, sampler: str, rng: str) -> tuple[str, str]:
    """(digest, source) of the specialised kernel module for this combination."""
    src = generate_source(terms, trackers, sampler, rng)
    return hashlib.sha256((src + _fingerprint([t.module for t in terms])).encode()).hexdigest()[:20], src


def generic_digest(sampler: str, rng: str) -> tuple[str, str]:
    """(digest, source) of the generic kernel module for (sampler, rng) (once per process)."""
    rng = generic_stream(sampler, rng)
    key = (sampler, rng, os.environ.get("CPM_INLINE", ""), os.environ.get("CPM_INLINE_TERMS", ""),
           os.environ.get("CPM_INLINE_TEMPLATE", "1"))
    if key not in _generic_digests:
        _generic_digests[key] = _generic_digest(sampler, rng)
    return _generic_digests[key]


_generic_digests: dict = {}


def _generic_digest(sampler: str, rng: str) -> tuple[str, str]:
    from cpm.kernels.generic import SLOTS
    src = generate_generic_source(sampler, rng)
    return hashlib.sha256((src + _fingerprint([s.module for s in SLOTS])).encode()).hexdigest()[:20], src


def write_source(digest: str, src: str) -> Path:
    """The module's file in the cache folder (written atomically if missing or different)."""
    path = _cache_dir() / f"k_{digest}.py"
    if not path.exists() or path.read_text() != src:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)        # atomic: concurrent processes never see half a file
    return path


def import_path(digest: str, path) -> Any:
    """Import a generated kernel module from its file (once per process)."""
    with _lock:
        mod = _loaded.get(digest)
        if mod is not None:
            return mod
        name = f"cpm_kernel_{digest}"
        spec = importlib.util.spec_from_file_location(name, path)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod
        spec.loader.exec_module(mod)
        mod.DIGEST = digest
        _loaded[digest] = mod
        return mod


def _load(digest: str, src: str):
    mod = _loaded.get(digest)
    return mod if mod is not None else import_path(digest, write_source(digest, src))


def load_kernels(terms: list[TermKernel], trackers: frozenset, sampler: str, rng: str):
    """The specialised kernel module for this combination (generated and imported once per process)."""
    return _load(*kernel_digest(terms, trackers, sampler, rng))


def load_generic(sampler: str, rng: str):
    """The generic kernel module for (sampler, rng) (cpm/kernels/generic.py).  While another
    process compiles it (``cpm warmup``, a background compile), wait for that compile: its
    entry points then load from the disk cache (seconds) instead of compiling here again."""
    digest, src = generic_digest(sampler, rng)
    if digest not in _loaded and not is_compiled(digest):
        wait_unlocked(digest)
    return _load(digest, src)


# ---- "compiled" markers: a kernel module whose entry points some process has compiled into
# numba's disk cache (written after the compile; their absence only means "may compile").
def is_compiled(digest: str) -> bool:
    return (_cache_dir() / f"k_{digest}.compiled").exists()


def mark_compiled(digest: str) -> None:
    p = _cache_dir() / f"k_{digest}.compiled"
    if not p.exists():
        tmp = p.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text("")
        os.replace(tmp, p)


# ---- "compiling" locks: one process compiles a kernel module at a time; the others wait for it
# and then load its entry points from numba's disk cache instead of compiling them again.
# ``k_<digest>.compiling`` holds the compiling process's id; a lock whose process is gone, or
# older than STALE_S, is stale (a compile that died) and is taken over.
STALE_S = 1800.0


def _lock_path(digest: str) -> Path:
    return _cache_dir() / f"k_{digest}.compiling"


def _lock_alive(path: Path) -> bool:
    try:
        pid = int(path.read_text() or "0")
        age = time.time() - path.stat().st_mtime
    except (OSError, ValueError):
        return path.exists()             # being written, or gone: retry
    if age > STALE_S:
        return False
    if pid <= 0:
        return True                      # written by an older cpm: trust it until STALE_S
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def try_lock(digest: str, pid: Optional[int] = None) -> bool:
    """Take ``digest``'s compile lock for process ``pid`` (default: this one); False while a live
    process holds it.  A stale lock is removed and taken."""
    path = _lock_path(digest)
    for _ in range(3):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            if _lock_alive(path):
                return False
            path.unlink(missing_ok=True)
            continue
        with os.fdopen(fd, "w") as f:
            f.write(str(pid or os.getpid()))
        return True
    return False


def set_lock_owner(digest: str, pid: int) -> None:
    """Hand a lock taken with ``try_lock`` to process ``pid`` (a background compile)."""
    tmp = _lock_path(digest).with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(str(pid))
    os.replace(tmp, _lock_path(digest))


def unlock(digest: str) -> None:
    _lock_path(digest).unlink(missing_ok=True)


def wait_unlocked(digest: str, timeout: float = STALE_S) -> float:
    """Seconds waited until no live process holds ``digest``'s compile lock (at most ``timeout``)."""
    t0 = time.perf_counter()
    path = _lock_path(digest)
    while path.exists() and _lock_alive(path) and time.perf_counter() - t0 < timeout:
        time.sleep(0.2)
    return time.perf_counter() - t0


@contextlib.contextmanager
def compiling(digest: str):
    """Hold ``digest``'s compile lock for the block, first waiting while another process compiles
    it (the block then loads what that process compiled).  Yields the seconds waited."""
    waited = 0.0
    while not try_lock(digest):
        waited += wait_unlocked(digest)
    try:
        yield waited
    finally:
        unlock(digest)
