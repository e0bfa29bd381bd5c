"""Simulation: state, kernels and the CompuCell3D run schedule.

Built from a ``cpm.model.spec.ModelSpec``.  Holds the lattice, the cell table, one term
object per declared energy term and the jitted kernel module for exactly those
terms (``cpm.kernels.compose``).  Every pixel write — sampler, initializers,
steppables — goes through the kernel's ``set_pixel``.
"""
from __future__ import annotations

import math
import os
import time
import warnings
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from cpm import rng as rngmod
from cpm.cells import (ALIVE, CLUSTER, FLUCT, SURFACE, TYPE, VOLUME, XCM, YCM, ZCM, CellTable)
from cpm.energy import make_term
from cpm.kernels.compose import TermKernel, load_kernels
from cpm.lattice import Lattice
from cpm.neighbors import flat_table, offsets as neighbor_offsets
from cpm.model.versions import Semantics

SAMPLERS = ("exact", "boundary")


@dataclass
class SweepStats:
    accepted: int = 0
    evaluated: int = 0        # attempts for which an energy was computed
    attempts: int = 0         # attempts represented (lattice sites × Flip2DimRatio per MCS)
    boundary_hits: int = 0    # boundary sampler: attempts whose source was on the boundary


class Simulation:
    def __init__(self, model, sampler: str = "boundary", seed: Optional[int] = None,
                 cc3d_version: Optional[str] = None, output_dir: Optional[str] = None,
                 length_constraint_float32: Optional[bool] = None):
        """``length_constraint_float32``: None follows the version; True/False forces
        LengthConstraint's float32 / double arithmetic (everything else of the version kept)."""
        if sampler not in SAMPLERS:
            raise ValueError(f"unknown sampler {sampler!r}; choose one of {', '.join(SAMPLERS)}")
        from cpm.model.memory import require as require_memory
        require_memory(model, sampler)       # ModelErrors with the estimate, before allocating
        self.model = model
        self.sampler = sampler
        self.output_dir = output_dir
        potts = model.potts
        self.semantics = Semantics.for_version(cc3d_version or model.cc3d_version)
        if length_constraint_float32 is not None:
            import dataclasses
            self.semantics = dataclasses.replace(self.semantics,
                                                 length_constraint_precision_override=bool(length_constraint_float32))
        self.lattice = Lattice(potts.dim, potts.boundary)
        # CompuCell3D's hexagonal lattice: per-parity-class offset tables (cpm/hex_lattice.py)
        self.hexagonal = getattr(potts, "lattice_type", "Square") == "Hexagonal"
        if self.hexagonal:
            from cpm.hex_lattice import check_lattice
            check_lattice(self.lattice.dims, self.lattice.periodic_arr)
        self.n_types = max(t.id for t in model.cell_types) + 1
        self.type_names = {t.id: t.name for t in model.cell_types}
        self.type_ids = {t.name: t.id for t in model.cell_types}
        self.frozen = np.zeros(self.n_types, dtype=np.uint8)
        for t in model.cell_types:
            if t.frozen:
                self.frozen[t.id] = 1
        self.cells = CellTable()
        self.copy_offsets = self.neighbor_offsets(potts.neighbor_order)
        surf_order = 1
        st = model.plugin("SurfaceTracker")
        if st is not None and st.params is not None:
            surf_order = st.params.neighbor_order
        sp = model.plugin("Surface")
        if sp is not None and sp.params.neighbor_order is not None and st is None:
            surf_order = sp.params.neighbor_order
        self.surface_offsets = self.neighbor_offsets(surf_order)
        self._flat = flat_table(self.copy_offsets, self.lattice.dims) + flat_table(self.surface_offsets,
                                                                                   self.lattice.dims)

        # ---- random stream
        self.seed = self._choose_seed(seed)
        if sampler == "exact":
            self.rng_kind = self.semantics.rng_kind(potts.rng_name)
            if self.rng_kind == "mt":
                self.rng_state = rngmod.mt_new(self.semantics.mt_seed(self.seed))
            else:
                self.rng_state = rngmod.knuth_new(self.seed)
        else:
            self.rng_kind = "fast"
            self.rng_state = rngmod.fast_new(self.seed)

        # ---- acceptance parameters (A tuple)
        fluct_fn = {"Min": 0, "Max": 1, "ArithmeticAverage": 2}.get(potts.fluctuation_function, 0)
        acc_fn = 1 if potts.acceptance_function == "FirstOrderExpansion" else 0
        self.acc = np.array([potts.temperature, potts.offset, potts.k_boltzmann, acc_fn, fluct_fn],
                            dtype=np.float64)
        self.temp_by_type = np.full(self.n_types, -1.0)
        for t, v in potts.fluctuation_by_type.items():
            self.temp_by_type[t] = v

        # ---- chemical fields and the PDE solvers owning them (C++ steppables: after each sweep)
        from cpm.pde import build as build_pde
        self.fields, self.solvers = build_pde(self)
        self._add_bias_steppers()

        # ---- terms, in registration (XML) order
        self.shared_fields: dict[str, np.ndarray] = {}   # arrays a plugin creates for Python (self.field.NAME)
        self.terms = []
        for p in model.plugins:
            term = make_term(p, self)
            if term is not None:
                self.terms.append(term)
        from cpm.energy.custom_acceptance import custom_acceptance_term
        if (acc_term := custom_acceptance_term(potts)) is not None:
            self.terms.append(acc_term)          # <Potts><CustomAcceptanceFunction>: the kernel's acceptance
        if self.hexagonal:
            from cpm.hex_support import check_simulation
            check_simulation(self)
        self._build_kernels()
        # terms with per-MCS work (e.g. FPP records the MCS of link creation)
        self._before_sweep = [t for t in self.terms if "before_sweep" in t.hooks]
        self.n_attempts = int(self.lattice.n_sites * potts.flip2dim_ratio)
        self.mcs = 0
        self.stats = SweepStats()
        self.sweep_seconds = 0.0
        self._trace = None

    def neighbor_offsets(self, order: int) -> np.ndarray:
        """Offsets of neighbour orders 1..order on this lattice, CompuCell3D's index order: int64
        (k, 3), or (k, 6, 3) per parity class on the hexagonal lattice (cpm/hex_lattice.py)."""
        if self.hexagonal:
            from cpm import hex_lattice
            return hex_lattice.offsets(order, self.lattice.dims, tuple(bool(p) for p in self.lattice.periodic_arr))
        return neighbor_offsets(order, self.lattice.dims).astype(np.int64)

    # ------------------------------------------------------------------ setup
    def _add_bias_steppers(self):
        """BiasVectorSteppable (declared, or loaded by ImplicitMotility) and BoxWatcher
        (cpm/box_watcher.py) join the C++ steppables run after each sweep, in CompuCell3D's
        ClassRegistry order: XML steppables in XML order, the one ImplicitMotility loads after them."""
        from cpm.bias_vector import BiasVectorSteppable, steppable_specs
        from cpm.box_watcher import box_watchers
        specs = steppable_specs(self.model)
        made = box_watchers(self)
        self.box_watcher = next(iter(made.values()), None)
        if not specs and not made:
            return
        made.update({id(s): BiasVectorSteppable(s, self) for s in specs})
        by_spec = {id(getattr(s, "spec", None)): s for s in self.solvers}
        ordered = []
        for spec in self.model.steppables:
            if id(spec) in made:
                ordered.append(made.pop(id(spec)))
            elif id(spec) in by_spec:
                ordered.append(by_spec.pop(id(spec)))
        self.solvers = ordered + list(by_spec.values()) + list(made.values())

    def _choose_seed(self, seed):
        if seed is None:
            seed = self.model.potts.random_seed
        if seed is None:
            seed = int.from_bytes(os.urandom(4), "little")
        return int(seed) & 0xFFFFFFFF

    def _build_kernels(self):
        m = self.model
        t0 = time.perf_counter()
        self.term_kernels: list[TermKernel] = [t.kernel(self) for t in self.terms]
        trackers = set()
        for tk in self.term_kernels:
            trackers |= set(tk.trackers)
        if m.has("SurfaceTracker"):
            trackers.add("surface")
        if m.has("CenterOfMass"):
            trackers.add("com")
        if m.has("MomentOfInertia"):
            trackers.add("inertia")
        if "inertia" in trackers:
            trackers.add("com")
        if self.hexagonal:
            trackers.add("hex")          # compose: the centre of mass in CompuCell3D's hex coordinates
        self.trackers = frozenset(trackers)
        self.TP = tuple(tk.params for tk in self.term_kernels)
        self._choose_kernels()
        self.TP = tuple(tk.params for tk in self.term_kernels)
        self.term_out = np.zeros(max(len(self.term_kernels), 1), dtype=np.float64)
        # boundary sampler: the set of active (site, neighbour) pairs, in memory proportional to
        # the boundary (cpm/kernels/pairset.py).  Empty is exact for an all-Medium lattice; from
        # then on set_pixel keeps it (rebuild after loading a state or changing which cells are
        # frozen).  Kernels that run out of room return; the callers below grow it and resume.
        from cpm.kernels.pairset import PairSet
        self._rev_k = _reverse_offsets(self.copy_offsets)     # (k,) square, (k, 6) hexagonal
        self._bnd = PairSet(self.lattice.n_sites, len(self.copy_offsets), self.sampler == "boundary")
        self.setup_seconds = time.perf_counter() - t0
        self.compile_seconds = 0.0
        self._warm = False

    def _choose_kernels(self):
        """``self.K``: the specialised kernel module for exactly these terms, or the generic one
        (cpm/kernels/generic.py), by ``$CPM_KERNEL``:

        - ``specialised``: always the specialised module (compiled here if not cached);
        - ``generic``: the generic module whenever it can run these terms (tests use it: one
          compile per sampler for the whole suite);
        - ``auto`` (default): the specialised module if some process has compiled it; else the
          generic one if that is compiled, while a background process compiles the specialised
          one for the next run; else the specialised one here (a first run on a fresh machine),
          while a background process compiles the generic one for the next new term set.

        ``self.kernel_kind`` says which; ``self.generic_reason`` why the generic kernel cannot
        run these terms ("" when it can)."""
        from cpm.kernels import compose, generic
        mode = os.environ.get("CPM_KERNEL", "auto")
        if mode not in ("auto", "generic", "specialised"):
            raise ValueError(f"CPM_KERNEL={mode!r}: expected auto, generic or specialised")
        plan, self.generic_reason = generic.pack_plan(self.term_kernels, self.trackers)
        if self.hexagonal:               # other array layouts (k, 6, 3): a generic module of their own
            plan, self.generic_reason = None, "the hexagonal lattice runs on the specialised kernel"
        self._background = None
        use_generic = False
        if plan is not None and mode == "generic":
            use_generic = True
        elif plan is not None and mode == "auto":
            digest, _ = compose.kernel_digest(self.term_kernels, self.trackers, self.sampler, self.rng_kind)
            if not compose.is_compiled(digest):
                gdigest, _ = compose.generic_digest(self.sampler, self.rng_kind)
                use_generic = compose.is_compiled(gdigest)
                self._background = "specialised" if use_generic else "generic"
        if use_generic:
            self.K = generic.GenericKernels(compose.load_generic(self.sampler, self.rng_kind), plan)
            self.kernel_kind = "generic"
        else:
            self.K = load_kernels(self.term_kernels, self.trackers, self.sampler, self.rng_kind)
            self.kernel_kind = "specialised"

    def _compile_in_background(self):
        """After this run's kernels are ready: compile the other kind for the next run (auto mode)."""
        from cpm.kernels import compose, warm
        kind, self._background = self._background, None
        args = (self.S, self.TP, self.A, self.rng_state, self.term_out)
        if kind == "specialised":
            digest, src = compose.kernel_digest(self.term_kernels, self.trackers, self.sampler, self.rng_kind)
            warm.spawn(digest, compose.write_source(digest, src), self.sampler, *args)
        elif kind == "generic":          # every generic kernel, both samplers: a later exact run starts at once too
            warm.spawn_warmup()

    @property
    def S(self):
        lat = self.lattice
        ci, cf, cp = self.cells.arrays()
        b = self._bnd
        return (lat.field, lat.dims_arr, lat.periodic_arr, ci, cf, cp, self.copy_offsets, self.frozen,
                self._rev_k, b.rows, b.plist, b.count, self.surface_offsets) + self._flat + (b.site_row,)

    @property
    def A(self):
        return (self.acc, self.temp_by_type)

    def set_cell_type(self, cell_id: int, type_id: int) -> None:
        """Change a cell's type (as CompuCell3D, no plugin is notified).  If that changes
        whether the cell is frozen, the boundary sampler's active pairs are rebuilt."""
        ci = self.cells.ci
        old = int(ci[cell_id, TYPE])
        ci[cell_id, TYPE] = type_id
        if self.frozen[old] != self.frozen[type_id]:
            self.rebuild_boundary()

    def rebuild_boundary(self):
        """Recompute the boundary sampler's active pairs (after a change of cell types that
        changes which cells are frozen, or after loading a lattice by other means)."""
        if self.sampler == "boundary":
            pairs, sites = self.K.rebuild_boundary(self.S)
            if pairs > self._bnd.plist.shape[0] or sites > self._bnd.rows.shape[0]:
                self._bnd.grow(pairs, sites)
                self.K.rebuild_boundary(self.S)

    def refresh_params(self):
        """Re-read term parameter tuples (after a term replaced one of its arrays).  The
        tuple's structure (types, nesting) must stay as at kernel generation."""
        from cpm.kernels.compose import check_params_layout
        check_params_layout(self.term_kernels)
        self.TP = tuple(tk.params for tk in self.term_kernels)
        if self.kernel_kind == "generic":           # a term may have switched variant (steering)
            from cpm.kernels import generic
            plan, self.generic_reason = generic.pack_plan(self.term_kernels, self.trackers)
            if plan is not None:
                self.K.replan(plan)
            else:                                     # no slot for the new variant: specialise
                self.K = load_kernels(self.term_kernels, self.trackers, self.sampler, self.rng_kind)
                self.kernel_kind = "specialised"
                if self._warm:
                    self._warm = False
                    self.warm_up()

    def warm_up(self):
        """Compile (or load from the on-disk cache) every kernel entry point the run loop and the
        write path will call (``set_pixels``, ``sweep_*``, ``sweeps_*``), so that no later call
        compiles lazily; the time goes to ``compile_seconds``, never to the sweep time.  In auto
        mode it then starts the background compile ``_choose_kernels`` planned."""
        from cpm.kernels import compose
        from cpm.kernels.warm import compile_entry_points
        t0 = time.perf_counter()
        compile_entry_points(self.K, self.sampler, self.S, self.TP, self.A, self.rng_state, self.term_out)
        compose.mark_compiled(self.K.DIGEST)
        self._warm = True
        self.compile_seconds += time.perf_counter() - t0
        if self._background:
            self._compile_in_background()

    # ------------------------------------------------------------------ writes
    def create_cell(self, type_id: int, cell_id: Optional[int] = None, cluster_id: Optional[int] = None) -> int:
        """A new empty cell (volume 0 until pixels are assigned).  Terms holding per-cell
        arrays are told when the cell table grows (``term.resize(sim)`` → new params)."""
        cap = self.cells.capacity
        cid = self.cells.create(type_id, cell_id, cluster_id)
        if self.cells.capacity != cap:
            self._on_cells_grown()
        return cid

    def _on_cells_grown(self):
        changed = False
        for tk in self.term_kernels:
            if tk.owner is not None and "resize" in tk.owner.hooks:
                tk.params = tk.owner.resize(self)
                changed = True
        if changed:
            self.refresh_params()

    def set_pixels(self, indices, cell_id: int):
        """Assign ``cell_id`` (0 = Medium) to the flat ``indices`` through the single write path."""
        idx = np.ascontiguousarray(np.asarray(indices, dtype=np.int64).ravel())
        if cell_id != 0 and not self.cells.is_alive(cell_id):
            raise ValueError(f"cell {cell_id} does not exist")
        done = self.K.set_pixels(idx, np.int32(cell_id), self.S, self.TP)
        while done < len(idx):                   # the boundary sampler's pair set needs room
            self._bnd.grow()
            done += self.K.set_pixels(idx[done:], np.int32(cell_id), self.S, self.TP)

    # ------------------------------------------------------------------ initializers
    def initialize(self):
        """CompuCell3D's C++ steppables' start(): the initializers' cells, the PDE solvers'
        initial concentrations."""
        from cpm.io.initializers import apply_initializers
        apply_initializers(self)
        for s in self.solvers:
            s.start()

    def run_steppers(self, mcs: Optional[int] = None) -> None:
        """The C++ steppables that follow a sweep in CompuCell3D's ``Simulator::step``: every PDE
        solver whose frequency divides ``mcs`` (default ``self.mcs``).  ``sweep()`` calls it."""
        mcs = self.mcs if mcs is None else int(mcs)
        for s in self.solvers:
            if mcs % s.frequency == 0:
                s.step(mcs)

    # ------------------------------------------------------------------ sweeps
    def sweep(self) -> SweepStats:
        """One MCS: ``n_attempts`` copy attempts with the chosen sampler."""
        for t in self._before_sweep:
            t.before_sweep(self)
        S, TP, A = self.S, self.TP, self.A
        st = np.zeros(4, dtype=np.int64)
        t0 = time.perf_counter()
        if self.fixed_steppers:          # PDESolverCaller, Secretion fields: act between attempts
            from cpm.pde.fixed import sweep as sweep_fixed
            sweep_fixed(self, lambda a, b: self._sweep_attempts(a, b, st))
        elif self.sampler == "exact":
            if self._trace is not None:
                self._sweep_traced(S, TP, A, st)
            else:
                self.K.sweep_exact(self.n_attempts, 0, S, TP, A, self.rng_state, self.term_out,
                                   _NO_TRACE, st)
        else:
            left = self.K.sweep_boundary(self.n_attempts, S, TP, A, self.rng_state, self.term_out, st)
            while left >= 0:                     # paused: the pair set needs room
                self._bnd.grow()
                left = self.K.sweep_boundary(left, self.S, TP, A, self.rng_state, self.term_out, st)
        self.sweep_seconds += time.perf_counter() - t0
        out = SweepStats(int(st[0]), int(st[1]), self.n_attempts, int(st[3]))
        self.stats.accepted += out.accepted
        self.stats.evaluated += out.evaluated
        self.stats.attempts += out.attempts
        self.stats.boundary_hits += out.boundary_hits
        if self.solvers:
            self.run_steppers(self.mcs)
        return out

    def sweeps(self, n_mcs: int) -> SweepStats:
        """``n_mcs`` consecutive MCS (``self.mcs`` … ``self.mcs + n_mcs − 1``) in one kernel call:
        the same chain as ``n_mcs`` calls of ``sweep()`` with nothing in between (the run loop
        uses it where no steppable, snapshot or trace needs the MCS in between).  Leaves
        ``self.mcs`` at the last MCS swept."""
        if n_mcs <= 0:
            return SweepStats()
        if n_mcs == 1 or self._trace is not None or self.solvers or self.fixed_steppers:
            out = SweepStats()
            for k in range(n_mcs):
                if k:
                    self.mcs += 1
                o = self.sweep()
                out = SweepStats(out.accepted + o.accepted, out.evaluated + o.evaluated,
                                 out.attempts + o.attempts, out.boundary_hits + o.boundary_hits)
            return out
        for t in self._before_sweep:
            t.before_sweep(self)
        S, TP, A = self.S, self.TP, self.A
        st = np.zeros(4, dtype=np.int64)
        t0 = time.perf_counter()
        mcs0 = int(self.mcs)
        if self.sampler == "exact":
            self.K.sweeps_exact(n_mcs, mcs0, self.n_attempts, S, TP, A, self.rng_state, self.term_out,
                                _NO_TRACE, st)
        else:
            done = self.K.sweeps_boundary(n_mcs, mcs0, self.n_attempts, S, TP, A, self.rng_state, self.term_out, st)
            while done < n_mcs:                  # paused mid-MCS: the pair set needs room
                self._bnd.grow()
                done += self.K.sweeps_boundary(n_mcs - done, mcs0 + done, self.n_attempts, self.S, TP, A,
                                               self.rng_state, self.term_out, st)
        self.sweep_seconds += time.perf_counter() - t0
        self.mcs = mcs0 + n_mcs - 1
        out = SweepStats(int(st[0]), int(st[1]), self.n_attempts * n_mcs, int(st[3]))
        self.stats.accepted += out.accepted
        self.stats.evaluated += out.evaluated
        self.stats.attempts += out.attempts
        self.stats.boundary_hits += out.boundary_hits
        return out

    def _sweep_traced(self, S, TP, A, st, start=0, stop=None):
        buf = self._trace.buffer
        stop = self.n_attempts if stop is None else stop
        a = start
        while True:
            before = st[2]
            a = self.K.sweep_exact(stop, a, S, TP, A, self.rng_state, self.term_out, buf, st)
            self._trace.write(buf[: st[2] - before])
            if a >= stop:
                break

    def _sweep_attempts(self, start, stop, st):
        """Copy attempts ``start .. stop-1`` of this MCS (the fixed steppers act in between; the
        boundary sampler is memoryless, so a segment is its share of the attempts)."""
        S, TP, A = self.S, self.TP, self.A
        if self.sampler == "exact":
            if self._trace is not None:
                self._sweep_traced(S, TP, A, st, start, stop)
            else:
                self.K.sweep_exact(stop, start, S, TP, A, self.rng_state, self.term_out, _NO_TRACE, st)
            return
        left = self.K.sweep_boundary(stop - start, S, TP, A, self.rng_state, self.term_out, st)
        while left >= 0:                     # paused: the pair set needs room
            self._bnd.grow()
            left = self.K.sweep_boundary(left, self.S, TP, A, self.rng_state, self.term_out, st)

    # ------------------------------------------------------------------ trace output
    def start_trace(self, path):
        from cpm.io.trace import TraceWriter
        if self.sampler != "exact":
            raise ValueError("TestOutputGenerate records CompuCell3D's attempt stream: use --sampler exact")
        self._trace = TraceWriter(path, self)

    def stop_trace(self):
        if self._trace is not None:
            self._trace.close()
            self._trace = None

    # ------------------------------------------------------------------ queries
    def energy_terms(self) -> dict[str, float]:
        return {tk.name: tk.total(self) for tk in self.term_kernels if tk.total}

    def total_energy(self) -> float:
        return float(sum(self.energy_terms().values()))

    def delta_energy(self, tgt: int, new: int, src: Optional[int] = None) -> tuple[float, np.ndarray]:
        """ΔE of copying cell ``new`` onto flat site ``tgt`` (not applied) and per-term shares.

        ``src``: the source pixel (flat index), which terms such as Chemotaxis read; by default
        the first copy neighbour of ``tgt`` (CompuCell3D's order) that ``new`` owns."""
        old = int(self.lattice.field[tgt])
        if src is None:
            src = self._source_for(int(tgt), int(new))
        out = np.zeros_like(self.term_out)
        for t in self._before_sweep:          # parameters may have changed since the last sweep
            t.before_sweep(self)
        dE, T, P = self.K.evaluate(np.int64(tgt), np.int64(src), np.int32(new), np.int32(old), self.S, self.TP,
                                   self.A, out)
        return dE, out[: len(self.term_kernels)]

    def _source_for(self, tgt: int, new: int) -> int:
        """A source pixel for ``delta_energy``: the first copy neighbour of ``tgt`` owned by ``new``
        (-1 when none is; only terms declared with ``source`` read it)."""
        if not any(tk.source for tk in self.term_kernels):
            return -1
        from cpm.neighbors import neighbor_index
        lat = self.lattice
        x, y, z = (int(v) for v in lat.coords(tgt))
        per = lat.periodic_arr
        from cpm.site_offsets import offset_at
        for k in range(len(self.copy_offsets)):
            dx, dy, dz = (int(v) for v in offset_at(self.copy_offsets, k, y, z))
            q = int(neighbor_index(x, y, z, dx, dy, dz, *lat.dims, per[0], per[1], per[2]))
            if q >= 0 and int(lat.field[q]) == new:
                return q
        raise ValueError(f"delta_energy: no copy neighbour of site {tgt} belongs to cell {new}; the energy "
                         f"of a source-dependent term (Chemotaxis) needs one: pass src=")

    def com(self, cell_id: int) -> tuple[float, float, float]:
        ci, cf = self.cells.ci, self.cells.cf
        V = ci[cell_id, VOLUME]
        if V <= 0:
            return 0.0, 0.0, 0.0
        if "com" in self.trackers:
            return cf[cell_id, XCM] / V, cf[cell_id, YCM] / V, cf[cell_id, ZCM] / V
        x, y, z = self.lattice.coords(np.nonzero(self.lattice.field == cell_id)[0])
        if self.hexagonal:                     # CompuCell3D's positions of the sites
            from cpm.hex_lattice import hex_coords
            x, y, z = hex_coords(x, y, z)
        return float(x.mean()), float(y.mean()), float(z.mean())

    def cell_table_rows(self):
        """(id, type name, volume, surface, xCOM, yCOM, zCOM) per live cell; surface from the
        tracker when compiled in, else counted from the lattice."""
        from cpm.energy.base import surfaces_from_lattice
        ids = self.cells.alive_ids()
        ci = self.cells.ci
        if "surface" in self.trackers:
            surf = ci[:, SURFACE]
        else:
            lat = self.lattice
            surf = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, self.surface_offsets,
                                         self.cells.capacity)
        rows = []
        for c in ids:
            x, y, z = self.com(int(c))
            rows.append((int(c), self.type_names.get(int(ci[c, TYPE]), str(ci[c, TYPE])),
                         int(ci[c, VOLUME]), int(surf[c]), x, y, z))
        return rows


_NO_TRACE = np.zeros((0, 10), dtype=np.float64)


def _reverse_offsets(off: np.ndarray) -> np.ndarray:
    if off.ndim == 3:
        from cpm.hex_lattice import reverse_offsets
        return reverse_offsets(off)
    return _reverse_square(off)


def _reverse_square(off: np.ndarray) -> np.ndarray:
    """rev[k] = index of the offset −off[k] (neighbour shells are symmetric)."""
    rev = np.empty(len(off), dtype=np.int64)
    for k, o in enumerate(off):
        m = np.nonzero((off == -o).all(axis=1))[0]
        rev[k] = m[0]
    return rev
