"""CompuCell3D's concentration files (``<ConcentrationFileName>`` of the PDE solvers).

Format (``DiffusionSolverFE::readConcentrationField``): whitespace-separated
``x y z value`` records, one per line in practice; the field is zeroed first, then every
record sets its site (a later record for the same site wins).  CompuCell3D reads the
coordinates as ``short`` and the value as ``float`` with ``operator>>``; a malformed
record makes its reader loop forever, and a coordinate outside the lattice writes
outside the field.  Here every line must hold exactly four numbers (integer
coordinates inside the lattice, a finite value); blank lines are skipped; every
problem is reported with its line, quoting at most one (truncated) line of the file
(``cpm.model.excerpt``: the file name may point anywhere).  Pure Python/numpy (the front end reads the file
when it parses the model, so ``cpm validate`` shows the problems).
"""
from __future__ import annotations

import math
import re
from typing import Optional

import numpy as np

from cpm.model.excerpt import Excerpt, looks_binary

_INT = re.compile(r"[+-]?\d+\Z")
MAX_PROBLEMS = 20


class ConcentrationFileError(ValueError):
    """Problems of a concentration file: ``problems`` is a list of ``(line, message, hint)``."""

    def __init__(self, path: str, problems: list, binary: bool = False):
        self.path = path
        self.problems = problems
        self.binary = binary               # the file is not text at all (one problem, nothing quoted)
        text = "\n".join(f"{path}:{ln}: {msg}" for ln, msg, _ in problems[:MAX_PROBLEMS])
        if len(problems) > MAX_PROBLEMS:
            text += f"\n... and {len(problems) - MAX_PROBLEMS} more"
        super().__init__(text)


def _value(tok: str) -> Optional[float]:
    try:
        v = float(tok)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def read_concentration_file(path: str, dims: Optional[tuple[int, int, int]] = None, quote: bool = True):
    """``(xyz int64[n, 3], values float32[n])`` in file order; raises ConcentrationFileError.
    ``quote``: the first problem may quote its line (truncated); False: no content at all."""
    with open(path, "rb") as f:
        data = f.read()
    if looks_binary(data):
        raise ConcentrationFileError(path, [(1, "this is a binary file, not a concentration text file",
                                             "one site per line: integer x y z, then the concentration")],
                                     binary=True)
    lines = data.decode("utf-8", errors="replace").splitlines()
    excerpt = Excerpt(quote)
    problems: list = []
    xyz: list = []
    vals: list = []
    for ln, raw in enumerate(lines, start=1):
        toks = raw.split()
        if not toks:
            continue
        if len(toks) != 4:
            problems.append((ln, f"expected 4 numbers 'x y z value', found {len(toks)} field"
                                 f"{'s' if len(toks) != 1 else ''}" + excerpt.suffix(raw),
                             "one site per line: integer x y z, then the concentration"))
            continue
        bad = [a for a, t in zip("xyz", toks[:3]) if not _INT.match(t)]
        if bad:
            problems.append((ln, f"coordinate {bad[0]} is not an integer" + excerpt.suffix(raw, " in "),
                             "CompuCell3D reads x y z as integers"))
            continue
        v = _value(toks[3])
        if v is None:
            problems.append((ln, "the concentration is not a finite number" + excerpt.suffix(raw, " in "), None))
            continue
        p = (int(toks[0]), int(toks[1]), int(toks[2]))
        if dims is not None:
            outside = [f"{a}={c} (0..{n - 1})" for a, c, n in zip("xyz", p, dims) if not 0 <= c < n]
            if outside:
                problems.append((ln, "site outside the lattice: " + ", ".join(outside), None))
                continue
        xyz.append(p)
        vals.append(v)
        if len(problems) > 10 * MAX_PROBLEMS:
            break
    if problems:
        raise ConcentrationFileError(path, problems)
    return (np.array(xyz, dtype=np.int64).reshape(len(xyz), 3), np.array(vals, dtype=np.float32))


def write_concentration_file(path: str, conc: np.ndarray) -> None:
    """Write an (nx, ny, nz) array in CompuCell3D's order (z, then y, then x outermost to innermost:
    x fastest), as its ``outputField`` does."""
    nx, ny, nz = conc.shape
    with open(path, "w") as f:
        for z in range(nz):
            for y in range(ny):
                for x in range(nx):
                    f.write(f"{x} {y} {z} {float(conc[x, y, z]):g}\n")
