"""Protocell morphologies: genome strings, layouts, scaling, walled zones and the PIF.

A genome lists a square grid of cell states row by row from the top (the paper's Fig. 3;
25 symbols for the 5×5 grid).  Symbols, either spelling, case-insensitive:

======  ======  ======================  ==========================================
code    letter  state                   CompuCell3D type in the PIF
======  ======  ======================  ==========================================
``0``   ``N``   no cell                 —
``3``   ``P``   passive                 ``ProtocellPassive``
``4``   ``E``   early actuating         ``ProtocellActiveA`` (phenotype ``Active1``)
``5``   ``L``   late actuating          ``ProtocellActiveB`` (phenotype ``Active2``)
======  ======  ======================  ==========================================

Whitespace and the separators ``/ | , _ -`` are ignored, so ``"44444/44444/54445/55555/55555"``
is the right-facing hand-crafted genome.

Placement follows the authors' ``setup_cells.py`` (PROTOCELL-MODEL.md, "Genome"): the
genome is reshaped to ``a[i][j]`` (i = listing row, j = position in the row) and the cell
of ``(i, j)`` covers lattice ``x ∈ [x0 + 10 i, x0 + 10 i + 10]``, ``y ∈ [y0 + 10 j, y0 + 10 j + 10]``
— inclusive ranges (11 pixels) as the authors wrote them, so neighbouring boxes overlap by
one pixel and later lines overwrite earlier ones (boxes are written i-major, then j).

* layout ``cartesian``; ``hex`` shifts the cells of every odd j by half a (scaled) cell
  along x (the authors' ``hexH`` mode);
* ``scale`` s ∈ {1, 2, 3}: every gene becomes an s×s block of cells (the authors' ``exp``
  mode), so 5×5 genomes give 10×10 and 15×15 cell grids;
* zones: each replicate sits in a square zone of side ``zone`` whose outermost pixels are a
  hollow box of four frozen ``Wall`` cells; the morphology's corner is at offset
  ``int((zone − 2 − 10·n·s)/2) + 1`` from the zone's corner (n = grid side).  Several zones
  can share one lattice (a g×g grid of zones, the authors' "work nodes").

Rotations (:meth:`Genome.rotate`) turn the morphology by multiples of +90° in the lattice's
x–y plane (y up): the right-facing hand-crafted genome rotated once is the "up" genome.
"""
from __future__ import annotations

import difflib
import math
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Iterable, Optional, Sequence, Union

import numpy as np

from cpm.resources import protocell_file, require

CELL_DIAMETER = 10                      # µm = pixels; side of one cell's initial square
CODES = (0, 3, 4, 5)
LETTER_OF_CODE = {0: "N", 3: "P", 4: "E", 5: "L"}
CODE_OF_SYMBOL = {"0": 0, "3": 3, "4": 4, "5": 5, "N": 0, "P": 3, "E": 4, "L": 5}
TYPE_OF_CODE = {3: "ProtocellPassive", 4: "ProtocellActiveA", 5: "ProtocellActiveB"}
PHENOTYPE_OF_CODE = {3: "Passive", 4: "Active1", 5: "Active2"}
STATE_OF_CODE = {0: "no cell", 3: "passive", 4: "early", 5: "late"}
LAYOUTS = ("cartesian", "hex")
SCALES = (1, 2, 3)
DEFAULT_ZONE = 400                      # the authors' last zone side (px)
_SEPARATORS = re.compile(r"[\s/|,_\-]+")

GenomeLike = Union[str, "Genome", Sequence[int], np.ndarray]


class GenomeError(ValueError):
    """A genome string, layout, scale or zone that cannot be used (message says why and how to fix it)."""


@dataclass(frozen=True)
class Genome:
    """An immutable, hashable, picklable genome: ``codes`` row by row, ``side`` × ``side``."""
    codes: tuple
    side: int = 5

    # ------------------------------------------------------------------ construction
    @classmethod
    def parse(cls, value: GenomeLike, side: Optional[int] = None) -> "Genome":
        """A genome from a string (codes and/or letters), a sequence of codes or a Genome.

        ``side`` (optional) requires that grid side; without it any perfect-square length
        is accepted.  Raises :class:`GenomeError` naming every bad symbol and its position."""
        if isinstance(value, Genome):
            g = value
        elif isinstance(value, str):
            g = cls._from_text(value)
        elif isinstance(value, (list, tuple, np.ndarray)):
            g = cls._from_codes(list(np.asarray(value).ravel().tolist()))
        else:
            raise GenomeError(f"a genome is a string such as '4000050000000000000000000' or a sequence of "
                              f"codes, got {type(value).__name__}")
        if side is not None and g.side != side:
            raise GenomeError(f"genome {g} is a {g.side}×{g.side} grid; a {side}×{side} grid "
                              f"({side * side} symbols) is required here")
        return g

    @classmethod
    def _from_text(cls, text: str) -> "Genome":
        s = _SEPARATORS.sub("", text)
        if not s:
            raise GenomeError(f"empty genome {text!r}: give the grid's states row by row from the top, e.g. "
                              f"'4000050000000000000000000' (codes 0/3/4/5) or 'ENNNNLNNNN...' (letters N/P/E/L)")
        bad = [(i + 1, ch) for i, ch in enumerate(s) if ch.upper() not in CODE_OF_SYMBOL]
        if bad:
            shown = ", ".join(f"{ch!r} at position {p}" for p, ch in bad[:8])
            more = f" and {len(bad) - 8} more" if len(bad) > 8 else ""
            raise GenomeError(f"genome {text!r}: invalid symbol(s) {shown}{more}; use the codes 0 (no cell), "
                              f"3 (passive), 4 (early), 5 (late) or the letters N, P, E, L")
        return cls._from_codes([CODE_OF_SYMBOL[ch.upper()] for ch in s], text)

    @classmethod
    def _from_codes(cls, codes: list, text: Optional[str] = None) -> "Genome":
        shown = text if text is not None else "".join(str(c) for c in codes)
        try:
            codes = [int(c) for c in codes]
        except (TypeError, ValueError):
            raise GenomeError(f"genome {shown!r}: codes must be integers 0, 3, 4 or 5") from None
        bad = [(i + 1, c) for i, c in enumerate(codes) if c not in CODES]
        if bad:
            raise GenomeError(f"genome {shown!r}: invalid code(s) "
                              + ", ".join(f"{c} at position {p}" for p, c in bad[:8])
                              + "; use 0 (no cell), 3 (passive), 4 (early), 5 (late)")
        n = len(codes)
        side = math.isqrt(n)
        if n == 0 or side * side != n:
            near = min((side * side, (side + 1) * (side + 1)), key=lambda q: (abs(q - n), -q)) if n else 25
            raise GenomeError(f"genome {shown!r} has {n} symbols: it must list a square grid row by row "
                              f"(25 symbols for the paper's 5×5 grid; nearest square {near})")
        return cls(tuple(codes), side)

    # ------------------------------------------------------------------ views
    def __str__(self) -> str:
        return "".join(str(c) for c in self.codes)

    @property
    def letters(self) -> str:
        return "".join(LETTER_OF_CODE[c] for c in self.codes)

    def rows(self, sep: str = "/") -> str:
        s = str(self)
        return sep.join(s[i:i + self.side] for i in range(0, len(s), self.side))

    def grid(self) -> np.ndarray:
        """``a[i][j]``: i = listing row (lattice x), j = position in the row (lattice y)."""
        return np.array(self.codes, dtype=np.int64).reshape(self.side, self.side)

    @property
    def n_cells(self) -> int:
        return sum(1 for c in self.codes if c != 0)

    def counts(self) -> dict:
        return {STATE_OF_CODE[c]: sum(1 for v in self.codes if v == c) for c in CODES}

    def rotate(self, quarter_turns: int = 1) -> "Genome":
        """The morphology turned by ``quarter_turns`` × 90° counter-clockwise in the x–y plane
        (y up): (x, y) → (−y, x), i.e. ``new[n−1−j][i] = old[i][j]``."""
        a = self.grid()
        n = self.side
        for _ in range(int(quarter_turns) % 4):
            b = np.empty_like(a)
            for i in range(n):
                for j in range(n):
                    b[n - 1 - j, i] = a[i, j]
            a = b
        return Genome(tuple(int(v) for v in a.ravel()), n)


def parse_genome(value: GenomeLike, side: Optional[int] = None) -> Genome:
    return Genome.parse(value, side)


# ---------------------------------------------------------------------- named genomes
GENOMES_YAML = str(protocell_file("genomes.yaml"))     # packaged with cpm (cpm.examples/protocell/)


@lru_cache(maxsize=4)
def _load_named(path: str) -> dict:
    import yaml
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    out = {}
    for name, entry in (data.get("genomes") or {}).items():
        if isinstance(entry, str):
            entry = {"genome": entry}
        entry = dict(entry)
        entry["genome"] = Genome.parse(str(entry["genome"]))
        entry["name"] = name
        out[name] = entry
    return out


def named_genomes(path: Optional[str] = None) -> dict:
    """{name: {"genome": Genome, "description": ..., "paper": {...}, ...}} from genomes.yaml."""
    return _load_named(os.path.abspath(path or GENOMES_YAML))


def _norm(name: str) -> str:
    return re.sub(r"[\s_]+", "-", name.strip().lower())


def resolve_genome(value: GenomeLike, path: Optional[str] = None) -> tuple:
    """(Genome, name or None) for a genome string/sequence or a name from genomes.yaml."""
    if isinstance(value, str):
        names = named_genomes(path) if os.path.exists(path or GENOMES_YAML) else {}
        key = _norm(value)
        if not names and path is None and re.search(r"[a-z]{3,}", value, re.I):
            require(GENOMES_YAML, f"the named genomes, e.g. {value!r}")      # ResourceError
        for n, e in names.items():
            if _norm(n) == key:
                return e["genome"], n
        try:
            return Genome.parse(value), None
        except GenomeError as e:
            if re.search(r"[a-z]{3,}", value, re.I) and names:
                close = difflib.get_close_matches(key, [_norm(n) for n in names], n=3, cutoff=0.5)
                hint = f"; did you mean {', '.join(close)}?" if close else ""
                raise GenomeError(f"{value!r} is neither a genome nor a named genome{hint} "
                                  f"(names: {', '.join(names)})") from None
            raise e
    return Genome.parse(value), None


# ---------------------------------------------------------------------- placement
def check_layout(layout: str) -> str:
    lay = str(layout).lower()
    if lay in ("car", "cartesian"):
        return "cartesian"
    if lay in ("hex", "hexh", "hexagonal"):
        return "hex"
    raise GenomeError(f"layout {layout!r}: choose cartesian or hex")


def check_scale(scale) -> int:
    try:
        s = int(scale)
    except (TypeError, ValueError):
        raise GenomeError(f"scale {scale!r}: choose 1, 2 or 3") from None
    if s != scale and not isinstance(scale, str) or s not in SCALES:
        raise GenomeError(f"scale {scale!r}: choose 1 (5×5 cells), 2 (10×10) or 3 (15×15)")
    return s


def morphology_extent(genome: Genome, scale: int = 1, layout: str = "cartesian", resolution: int = 1) -> int:
    """Side in pixels of the morphology's initial bounding box (inclusive boxes: +1);
    ``resolution``: pixels per µm (cpm.protocell.resolution)."""
    d = CELL_DIAMETER * resolution
    ext = d * genome.side * scale + 1
    if check_layout(layout) == "hex":
        ext += int(scale * d / 2)
    return ext


def corner_offset(zone: int, genome: Genome, scale: int = 1, resolution: int = 1) -> int:
    """The authors' offset of the morphology's corner from its zone's corner."""
    return int((zone - 2 - genome.side * CELL_DIAMETER * resolution * scale) / 2) + 1


def check_zone(zone, genome: Genome, scale: int = 1, layout: str = "cartesian", resolution: int = 1) -> int:
    try:
        z = int(zone)
    except (TypeError, ValueError):
        raise GenomeError(f"zone {zone!r}: the side of a replicate's walled zone in pixels") from None
    need = morphology_extent(genome, scale, layout, resolution) + 4
    if z < need:
        raise GenomeError(f"zone {z} px is too small for a {genome.side * scale}×{genome.side * scale}-cell "
                          f"morphology ({need - 4} px wide): use at least {need}, better "
                          f"{max(DEFAULT_ZONE * resolution, 2 * need)} (the authors used {DEFAULT_ZONE})")
    return z


@dataclass(frozen=True)
class PifLine:
    cell_id: int
    type_name: str
    x0: int
    x1: int
    y0: int
    y1: int
    zone: int = 0                 # index of the zone (replicate slot) the box belongs to

    def text(self) -> str:
        return f"{self.cell_id} {self.type_name} {self.x0} {self.x1} {self.y0} {self.y1} 0 0"


def wall_lines(corner: tuple, zone: int, first_id: int, zone_index: int = 0) -> list:
    """The hollow box of ``Wall`` on the outermost pixels of a zone: four cells, one per side."""
    cx, cy = corner
    d = zone
    boxes = [(cx, cx + d - 2, cy, cy),                  # bottom, x from the corner
             (cx, cx, cy + 1, cy + d - 1),              # left
             (cx + d - 1, cx + d - 1, cy, cy + d - 2),  # right
             (cx + 1, cx + d - 1, cy + d - 1, cy + d - 1)]  # top
    return [PifLine(first_id + k, "Wall", *b, zone=zone_index) for k, b in enumerate(boxes)]


def cell_lines(genome: Genome, origin: tuple, first_id: int, scale: int = 1, layout: str = "cartesian",
               zone_index: int = 0, resolution: int = 1) -> list:
    """PIF boxes of the morphology with its corner at ``origin`` (the authors' order and overlap)."""
    layout = check_layout(layout)
    s = check_scale(scale)
    a = genome.grid()
    n = genome.side
    d = CELL_DIAMETER * resolution
    shift = int(s * d / 2) if layout == "hex" else 0
    out = []
    cid = first_id
    for i in range(n):
        for j in range(n):
            code = int(a[i, j])
            if code == 0:
                continue
            tname = TYPE_OF_CODE[code]
            for p1 in range(s):
                xx = s * i + p1
                for p2 in range(s):
                    yy = s * j + p2
                    x0 = d * xx + origin[0] + shift * (j % 2)
                    y0 = d * yy + origin[1]
                    out.append(PifLine(cid, tname, x0, x0 + d, y0, y0 + d, zone=zone_index))
                    cid += 1
    return out


@dataclass(frozen=True)
class LatticeLayout:
    """Where replicates go: a g×g grid of zones on a (g·zone)² lattice."""
    zone: int
    grid: int                        # zones per side
    n_used: int                      # zones holding a morphology (the first n_used, row-major)
    lines: tuple                     # PifLine tuple: walls and cells
    genome: Genome
    scale: int
    layout: str
    resolution: int = 1              # pixels per µm (cpm.protocell.resolution)

    @property
    def dims(self) -> tuple:
        return (self.zone * self.grid, self.zone * self.grid, 1)

    def zone_of_line(self) -> dict:
        return {ln.cell_id: ln.zone for ln in self.lines if ln.type_name != "Wall"}

    def pif_text(self) -> str:
        return "\n".join(ln.text() for ln in self.lines) + "\n"

    def write_pif(self, path: str) -> str:
        os.makedirs(os.path.dirname(os.path.abspath(path)) or ".", exist_ok=True)
        with open(path, "w") as f:
            f.write(self.pif_text())
        return path


def zones_grid(zones_per_lattice: int) -> int:
    g = math.isqrt(int(zones_per_lattice))
    if g < 1 or g * g != int(zones_per_lattice):
        raise GenomeError(f"zones per lattice must be a square number (1, 4, 9, ...), got {zones_per_lattice}")
    return g


def build_layout(genome: GenomeLike, zone: int = DEFAULT_ZONE, scale: int = 1, layout: str = "cartesian",
                 zones_per_lattice: int = 1, n_used: Optional[int] = None, resolution: int = 1) -> LatticeLayout:
    """Walls and cells of ``n_used`` replicates (default: every zone) on one lattice.

    Zone k sits at grid position (k // g, k % g) (x index, y index), as the authors'
    ``arrangement[x][y]``; walls of a zone come before its cells, ids from 1."""
    g_ = Genome.parse(genome)
    s = check_scale(scale)
    lay = check_layout(layout)
    zone = check_zone(zone, g_, s, lay, resolution)
    g = zones_grid(zones_per_lattice)
    used = g * g if n_used is None else int(n_used)
    if not 1 <= used <= g * g:
        raise GenomeError(f"{used} replicates do not fit {g * g} zone(s)")
    off = corner_offset(zone, g_, s, resolution)
    lines = []
    nid = 1
    for k in range(used):
        zx, zy = divmod(k, g)
        corner = (zx * zone, zy * zone)
        w = wall_lines(corner, zone, nid, k)
        nid += len(w)
        c = cell_lines(g_, (corner[0] + off, corner[1] + off), nid, s, lay, k, resolution)
        nid += len(c)
        lines += w + c
    return LatticeLayout(zone, g, used, tuple(lines), g_, s, lay, resolution)


def pif_boxes(lay: LatticeLayout) -> list:
    """The layout as ``cpm.model.pif.PifBox`` objects (what the PIF reader would return)."""
    from cpm.model.pif import PifBox
    return [PifBox(ln.cell_id, None, ln.type_name, ln.x0, ln.x1, ln.y0, ln.y1, 0, 0, line=k + 1)
            for k, ln in enumerate(lay.lines)]


def describe(genome: Genome) -> str:
    """The grid as text, rows from the top, letters (N shown as '.')."""
    s = genome.letters.replace("N", ".")
    return "\n".join(" ".join(s[i:i + genome.side]) for i in range(0, len(s), genome.side))
