"""PIF ("Potts Initial File") reading and writing, pure Python (cc3d-semantics §6.5).

Two formats, one box per line, ranges inclusive on both ends:

* plain:    ``cellId typeName xLow xHigh yLow yHigh zLow zHigh``
* clusters: the first line's second token is ``Clusters`` (e.g. ``Include Clusters``);
  that header is skipped and every other line is
  ``clusterId cellId typeName xLow xHigh yLow yHigh zLow zHigh``.

Blank lines and comment lines (first non-blank character ``#``) are skipped.  The
reader checks syntax only (field count, integers); checking boxes against the lattice
and type names against the model is the caller's job (``cc3dml`` does it).  Messages
quote at most one line of the file (truncated, ``cpm.model.excerpt``): a PIFName may point
at any file.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from typing import Iterable, Optional, Union

from cpm.model.excerpt import Excerpt, looks_binary

_INT = re.compile(r"[+-]?\d+\Z")


@dataclass(frozen=True)
class PifBox:
    cell_id: int
    cluster_id: Optional[int]          # None in the plain format
    type_name: str
    x0: int
    x1: int
    y0: int
    y1: int
    z0: int
    z1: int
    line: int = 0                      # 1-based line in the file (0 if not from a file)

    @property
    def low(self) -> tuple[int, int, int]:
        return (self.x0, self.y0, self.z0)

    @property
    def high(self) -> tuple[int, int, int]:
        return (self.x1, self.y1, self.z1)

    @property
    def n_pixels(self) -> int:
        return (max(0, self.x1 - self.x0 + 1) * max(0, self.y1 - self.y0 + 1)
                * max(0, self.z1 - self.z0 + 1))


class PifError(ValueError):
    """Malformed PIF lines; ``problems`` is a list of ``(line, message)``."""

    def __init__(self, path: str, problems: list[tuple[int, str]], binary: bool = False):
        self.path = path
        self.problems = problems
        self.binary = binary               # the file is not text at all (one problem, nothing quoted)
        shown = problems[:20]
        text = "\n".join(f"{path}:{ln}: {msg}" for ln, msg in shown)
        if len(problems) > len(shown):
            text += f"\n... and {len(problems) - len(shown)} more"
        super().__init__(text)


def _is_skipped(line: str) -> bool:
    s = line.strip()
    return not s or s.startswith("#")


def parse_pif_text(text: str, source: str = "<pif>", quote: bool = True) -> list[PifBox]:
    """Boxes of a PIF text; PifError lists every malformed line (``quote``: the first one's
    content may be quoted, truncated; False: no content at all)."""
    excerpt = Excerpt(quote)
    lines = text.splitlines()
    problems: list[tuple[int, str]] = []
    boxes: list[PifBox] = []
    clusters = False
    first = True
    for ln, raw in enumerate(lines, start=1):
        if _is_skipped(raw):
            continue
        tok = raw.split()
        if first:
            first = False
            if len(tok) >= 2 and tok[1] == "Clusters":
                clusters = True
                continue
        want = 9 if clusters else 8
        layout = ("clusterId cellId typeName xLow xHigh yLow yHigh zLow zHigh" if clusters
                  else "cellId typeName xLow xHigh yLow yHigh zLow zHigh")
        if len(tok) != want:
            problems.append((ln, f"expected {want} fields ({layout}), found {len(tok)}" + excerpt.suffix(raw)))
            continue
        if clusters:
            int_fields = [tok[0], tok[1]] + tok[3:]
            names = ["clusterId", "cellId", "xLow", "xHigh", "yLow", "yHigh", "zLow", "zHigh"]
            type_name = tok[2]
        else:
            int_fields = [tok[0]] + tok[2:]
            names = ["cellId", "xLow", "xHigh", "yLow", "yHigh", "zLow", "zHigh"]
            type_name = tok[1]
        bad = [n for n, v in zip(names, int_fields) if not _INT.match(v)]
        if bad:
            problems.append((ln, "not an integer: " + ", ".join(bad) + excerpt.suffix(raw, " in ")))
            continue
        vals = [int(v) for v in int_fields]
        if clusters:
            cluster_id, cell_id, coords = vals[0], vals[1], vals[2:]
        else:
            cluster_id, cell_id, coords = None, vals[0], vals[1:]
        boxes.append(PifBox(cell_id, cluster_id, type_name, *coords, line=ln))
    if problems:
        raise PifError(source, problems)
    return boxes


def read_pif(path: Union[str, os.PathLike], quote: bool = True) -> list[PifBox]:
    """Read a PIF file; raises :class:`PifError` (all malformed lines; a binary file is one
    problem, its content never quoted) or OSError."""
    path = os.fspath(path)
    with open(path, "rb") as f:
        data = f.read()
    if looks_binary(data):
        raise PifError(path, [(1, "this is a binary file, not a PIF text file "
                                  "(lines 'cellId typeName xLow xHigh yLow yHigh zLow zHigh')")], binary=True)
    return parse_pif_text(data.decode("utf-8", errors="replace"), path, quote)


def write_pif(path: Union[str, os.PathLike], boxes: Iterable[PifBox], clusters: Optional[bool] = None) -> None:
    """Write boxes; the cluster format is used when ``clusters`` is True, or (by default)
    when any box has a cluster id."""
    boxes = list(boxes)
    if clusters is None:
        clusters = any(b.cluster_id is not None for b in boxes)
    with open(os.fspath(path), "w", encoding="utf-8") as f:
        if clusters:
            f.write("Include Clusters\n")
        for b in boxes:
            coords = f"{b.x0} {b.x1} {b.y0} {b.y1} {b.z0} {b.z1}"
            if clusters:
                cid = b.cluster_id if b.cluster_id is not None else b.cell_id
                f.write(f"{cid} {b.cell_id} {b.type_name} {coords}\n")
            else:
                f.write(f"{b.cell_id} {b.type_name} {coords}\n")
