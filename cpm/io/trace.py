"""CompuCell3D's own test mechanism: ``potts_data_output.csv`` (TestOutputGenerate / TestRun).

Format (CompuCell3D 4.8 ``PottsTestData``): header ``change_pixel_x,y,z,
neighbor_change_pixel_x,y,z, motility, pixel_copy_accepted,
acceptance_function_probability`` then one column per energy function in name order
(a ``std::map``), then ``Connectivity`` when a hard connectivity constraint is
declared.  One row per energy-evaluated attempt; target = change pixel, source =
neighbour pixel.  Reals are written with 6 decimals, as CompuCell3D 4.8 does (older
traces used the default stream format; the reader accepts both).

Replay (TestRun) follows the recorded accepted copies, recomputes every row and stops
at the first disagreement beyond CompuCell3D's tolerances (``PottsTestData::
compare_potts_data``: 3e-4 absolute per energy and for the temperature, 1e-4 absolute
for the acceptance probability, exact for the connectivity value).
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from cpm.kernels.state import CF, CI

FIXED = ["change_pixel_x", "change_pixel_y", "change_pixel_z",
         "neighbor_change_pixel_x", "neighbor_change_pixel_y", "neighbor_change_pixel_z",
         "motility", "pixel_copy_accepted", "acceptance_function_probability"]
ENERGY_TOL = 3e-4
MOTILITY_TOL = 3e-4
PROB_TOL = 1e-4
BUFFER_ROWS = 1 << 15


def _columns(sim):
    """(CSV energy column names in CompuCell3D order, index into term_out for each, constraint index)."""
    named = [(tk.name, i) for i, tk in enumerate(sim.term_kernels) if tk.in_sum]
    named.sort(key=lambda t: t[0])
    cons = [i for i, tk in enumerate(sim.term_kernels) if tk.constraint]
    return [n for n, _ in named], [i for _, i in named], (cons[0] if cons else None)


class TraceWriter:
    def __init__(self, path, sim):
        self.path = path
        self.names, self.order, self.cons = _columns(sim)
        self.nterm = len(sim.term_out)
        self.buffer = np.zeros((BUFFER_ROWS, 10 + self.nterm), dtype=np.float64)
        self.f = open(path, "w", newline="\n")
        header = FIXED + self.names + (["Connectivity"] if self.cons is not None else [])
        self.f.write(",".join(header) + "\n")
        self.rows = 0

    def write(self, rows: np.ndarray) -> None:
        out = []
        for r in rows:
            parts = [str(int(r[0])), str(int(r[1])), str(int(r[2])), str(int(r[3])), str(int(r[4])),
                     str(int(r[5])), f"{r[6]:.6f}", str(int(r[7])), f"{r[8]:.6f}"]
            parts += [f"{r[9 + i]:.6f}" for i in self.order]
            if self.cons is not None:
                v = r[9 + self.nterm]
                parts.append(f"{v:g}")
            out.append(",".join(parts))
        if out:
            self.f.write("\n".join(out) + "\n")
        self.rows += len(out)

    def close(self):
        self.f.close()


@dataclass
class Trace:
    path: str
    energy_columns: list[str]
    has_connectivity: bool
    data: np.ndarray          # float64 rows: 9 fixed columns, energies, [connectivity]

    @property
    def n_rows(self) -> int:
        return self.data.shape[0]


class TraceError(ValueError):
    """A potts_data_output.csv that cannot be replayed: missing, unreadable, truncated or not
    CompuCell3D's format.  The message starts with ``file[:line]:``."""


def read_trace(path) -> Trace:
    """Read a recorded trace; :class:`TraceError` (file:line, what is wrong) when it is broken."""
    path = str(path)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if not header:
                raise TraceError(f"{path}:1: empty file, expected CompuCell3D's potts_data_output.csv "
                                 f"header ({','.join(FIXED[:3])},...)")
            if [h.strip() for h in header[:9]] != FIXED:
                got = ",".join(header[:9])
                raise TraceError(f"{path}:1: not a CompuCell3D potts_data_output.csv header: expected "
                                 f"{','.join(FIXED)},<energy columns>; got {got[:120]!r}")
            rows = []
            for r in reader:
                if not r:
                    continue
                line = reader.line_num
                if len(r) != len(header):
                    raise TraceError(f"{path}:{line}: {len(r)} values, the header has {len(header)} columns "
                                     f"(a truncated or edited file?)")
                try:
                    rows.append([float(v) for v in r])
                except ValueError:
                    bad = next(v for v in r if not _is_number(v))
                    raise TraceError(f"{path}:{line}: {bad[:40]!r} is not a number") from None
    except FileNotFoundError:
        raise TraceError(f"{path}: no such file (a <TestRun/> scene replays the potts_data_output.csv "
                         f"beside its project)") from None
    except IsADirectoryError:
        raise TraceError(f"{path}: is a folder, expected CompuCell3D's potts_data_output.csv") from None
    except UnicodeDecodeError:
        raise TraceError(f"{path}: not a text CSV file (not UTF-8)") from None
    except csv.Error as e:
        raise TraceError(f"{path}: not a CSV file ({e})") from None
    except PermissionError:
        raise TraceError(f"{path}: cannot be read (permission denied)") from None
    if not rows:
        raise TraceError(f"{path}: a header but no recorded attempts (a truncated file?)")
    energy = header[9:]
    has_conn = bool(energy) and energy[-1] == "Connectivity"
    if has_conn:
        energy = energy[:-1]
    return Trace(path, energy, has_conn, np.array(rows, dtype=np.float64).reshape(len(rows), len(header)))


def _is_number(v: str) -> bool:
    try:
        float(v)
        return True
    except ValueError:
        return False


@dataclass
class ReplayResult:
    rows: int = 0
    checked: int = 0
    mismatch: Optional[str] = None
    missing_terms: list[str] = field(default_factory=list)      # in the trace, not implemented here
    extra_terms: list[str] = field(default_factory=list)        # declared here, absent from the trace
    max_abs_err: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.mismatch is None


def replay(sim, trace: Trace, energy_tol: dict[str, float] | None = None,
           stop_at_first: bool = True) -> ReplayResult:
    """Replay ``trace`` on ``sim`` (already initialised and started).

    Terms the trace records but this engine does not implement are reported in
    ``missing_terms``; their recorded ΔE is added to ours so the acceptance
    probability can still be checked.
    """
    energy_tol = energy_tol or {}
    ours = {tk.name: i for i, tk in enumerate(sim.term_kernels) if tk.in_sum}
    cons = [i for i, tk in enumerate(sim.term_kernels) if tk.constraint]
    res = ReplayResult()
    res.missing_terms = [c for c in trace.energy_columns if c not in ours]
    res.extra_terms = [n for n in ours if n not in trace.energy_columns]
    col = {c: 9 + j for j, c in enumerate(trace.energy_columns)}
    missing_cols = [col[c] for c in res.missing_terms]
    nx, ny, _ = sim.lattice.dims
    K, A = sim.K, sim.A
    out = np.zeros_like(sim.term_out)
    field_ = sim.lattice.field
    conn_col = 9 + len(trace.energy_columns) if trace.has_connectivity else None
    for name in ours:
        res.max_abs_err[name] = 0.0
    for t in sim._before_sweep:          # as before a sweep: parameters set since the last one
        t.before_sweep(sim)
    for r, row in enumerate(trace.data):
        res.rows += 1
        tx, ty, tz, sx, sy, sz = (int(v) for v in row[:6])
        tgt = tx + nx * (ty + ny * tz)
        src = sx + nx * (sy + ny * sz)
        new = int(field_[src])
        old = int(field_[tgt])
        S, TP = sim.S, sim.TP
        dE, T, P = K.evaluate(np.int64(tgt), np.int64(src), np.int32(new), np.int32(old), S, TP, A, out)
        problems = []
        if missing_cols:
            dE += float(sum(row[c] for c in missing_cols))
            T = K.effective_temperature(np.int32(new), np.int32(old), S[CI], S[CF], A)
            P = K.acceptance(dE, T, A)
        for name, i in ours.items():
            if name not in col:
                continue
            rec = row[col[name]]
            err = abs(out[i] - rec)
            res.max_abs_err[name] = max(res.max_abs_err[name], err)
            if err > energy_tol.get(name, ENERGY_TOL):
                problems.append(f"{name}: recorded {rec:.6f}, computed {out[i]:.6f} (|diff| {err:.3g})")
        if abs(T - row[6]) >= MOTILITY_TOL:
            problems.append(f"motility: recorded {row[6]:g}, computed {T:g}")
        if abs(P - row[8]) >= PROB_TOL:
            problems.append(f"acceptance_function_probability: recorded {row[8]:.6g}, computed {P:.6g}")
        if conn_col is not None and cons:
            c = K.constraint_value(np.int64(tgt), np.int32(new), np.int32(old), S, TP)
            if c != row[conn_col]:
                problems.append(f"Connectivity: recorded {row[conn_col]:g}, computed {c:g}")
        res.checked += 1
        if problems and res.mismatch is None:
            res.mismatch = (f"{trace.path}: row {r + 1} (CSV line {r + 2}; target ({tx},{ty},{tz}) "
                            f"source ({sx},{sy},{sz})): " + "; ".join(problems))
            if stop_at_first:
                return res
        if row[7] != 0.0:
            sim.set_pixels([tgt], new)       # grows the boundary sampler's pair set when needed
    return res
