"""How much memory a run of a model needs, estimated from its specification, and the check
that refuses a model the machine cannot hold (before anything is allocated).

Pure Python (no numpy, no numba): the front end calls it at the end of every parse.
The counts follow the arrays the engine really allocates (bytes; "site" = lattice site,
"padded site" = site of the lattice grown by one ghost layer on each side):

persistent for the whole run
- cell field: int32 per site (``cpm/lattice.py``);
- boundary sampler (``cpm/kernels/pairset.py``), int32 (int64 from 2**31 - 1 sites x k on):
  dense (up to 128 MiB) a row of k + 2 ints and k list entries per site, plus the site's row
  number; else compact: one int per site (its row), per boundary site (a site with a copy
  neighbour in another cell) a row of k + 2 ints, per active pair one list entry (about k / 2
  per boundary site);
  the boundary sites are those within the copy reach of the initializers' cells (both sides,
  overlaps counted twice), doubled for the roughening of a run, at least the set's first
  capacity;
- chemical fields (``cpm/pde/fields.py``): float32 per padded site per field; each
  DiffusionSolverFE / ReactionDiffusionSolverFE adds uint8 types + float32 scratch + int8
  boundary indicator per padded site, ReactionDiffusionSolverFE float32 per padded site per
  field it solves (``cpm/pde/``);
- ConnectivityGlobal without FastAlgorithm: int32 marks + int64 queue per site;
- cell table (``cpm/cells.py``): 15 int64 + 11 float64 + 7 float32 columns per row, the
  capacity doubling from 64 past the highest cell id.

transient (the largest one counts, on top of the persistent part)
- initialisation: a PIF/Uniform/Blob box of B pixels is written through index arrays,
  about 40 B per pixel of the largest box (measured with tracemalloc);
- writing cells.csv without a surface tracker: the surfaces are counted from neighbour
  pairs, about 66 + 32 k B per site (k = 2 x lattice axes first-order neighbours; measured);
- field.png (and each snapshot): about 112 B per image pixel + 24 MiB (matplotlib), the
  image being the z = 0 plane scaled up to 800 pixels (``cpm/io/outputs.py``).

Small per-type and per-term tables and Python objects are not counted: the estimate is
meant for the lattices where memory runs out, and ``tests/frontend/test_memory_estimate.py``
checks it against tracemalloc.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Optional

MiB = 1024 ** 2
GiB = 1024 ** 3

CELL_ROW_BYTES = 15 * 8 + 11 * 8 + 7 * 4       # ci int64[15], cf float64[11], cp float32[7]
INIT_BYTES_PER_BOX_PIXEL = 40
CSV_SURFACE_BYTES = (66, 32)                   # per site: a + b * neighbours
PNG_BYTES_PER_PIXEL = 112
PNG_FIXED_BYTES = 24 * MiB
ENV_OVERRIDE = "CPM_AVAILABLE_MEMORY"          # bytes (suffix K, M, G, T allowed): the memory to assume


def neighbour_count(order: int, ndim: int) -> int:
    """Offsets of neighbour shells 1..order on a lattice with ``ndim`` axes longer than 1
    (the copy neighbourhood; an upper bound for lattices shorter than the offsets)."""
    from .shells import shell_sq_lengths
    order = max(int(order), 1)
    shells = shell_sq_lengths(ndim)
    if order > len(shells):
        return 0
    top = shells[order - 1]
    r = math.isqrt(top)
    axes = [range(-r, r + 1)] * ndim
    n = 0
    if ndim == 1:
        n = sum(1 for a in axes[0] if 0 < a * a <= top)
    elif ndim == 2:
        n = sum(1 for a in axes[0] for b in axes[1] if 0 < a * a + b * b <= top)
    else:
        n = sum(1 for a in axes[0] for b in axes[1] for c in axes[2] if 0 < a * a + b * b + c * c <= top)
    return n


def cell_capacity(max_id: int) -> int:
    """The cell table's rows once ids up to ``max_id`` exist (``CellTable._ensure``)."""
    cap = 64
    while cap <= max_id:               # ids created in order: the table doubles at each full capacity
        cap *= 2
    return cap


@dataclass
class MemoryEstimate:
    """Bytes a run needs: ``persistent`` parts (dict name -> bytes) for both samplers,
    ``boundary_pairs`` (only with the boundary sampler) and the ``transients`` (the largest counts)."""
    dims: tuple[int, int, int]
    persistent: dict[str, int] = field(default_factory=dict)
    boundary_pairs: int = 0
    transients: dict[str, int] = field(default_factory=dict)

    def total(self, sampler: str = "boundary") -> int:
        t = sum(self.persistent.values()) + max(self.transients.values(), default=0)
        return t + (self.boundary_pairs if sampler == "boundary" else 0)

    def parts(self, sampler: str = "boundary") -> str:
        items = list(self.persistent.items())
        if sampler == "boundary":
            items.insert(1, ("boundary sampler", self.boundary_pairs))
        if self.transients:
            name, b = max(self.transients.items(), key=lambda kv: kv[1])
            items.append((f"peak {name}", b))
        return ", ".join(f"{k} {human(v)}" for k, v in items if v)

    def describe(self) -> str:
        """One line for ``cpm validate``."""
        return (f"about {human(self.total('boundary'))} with the boundary sampler, "
                f"{human(self.total('exact'))} with --sampler exact ({self.parts('boundary')})")


def human(n: float) -> str:
    for unit, size in (("TiB", 1024 ** 4), ("GiB", GiB), ("MiB", MiB), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{int(n)} B"


def _box_pixels(b) -> int:
    return max(0, b.x1 - b.x0 + 1) * max(0, b.y1 - b.y0 + 1) * max(0, b.z1 - b.z0 + 1)


def _region_grid(r, blob: bool, dims) -> int:
    """Cells a Uniform (or Blob) initializer region creates: its grid points (inside the ball)."""
    nz = dims[2]
    step = max(int(r.width) + int(r.gap), 1)
    lo, hi = ((0, 0, 0), dims) if blob else (r.box_min, r.box_max)
    counts = [max(0, math.ceil((h - l) / step)) for l, h in zip(lo, hi)]
    if nz == 1:
        counts[2] = 1 if hi[2] > lo[2] else 0
    grid = counts[0] * counts[1] * counts[2]
    if blob:       # the grid points inside the sphere (disk in 2D), at most the grid
        ball = (math.pi * r.radius ** 2 / step ** 2 if nz == 1
                else 4 / 3 * math.pi * r.radius ** 3 / step ** 3)
        grid = min(grid, int(ball) + 1)
    return grid


def _initializer_cells_and_box(model, dims) -> tuple[int, int]:
    """(highest cell id the initializers create, pixels of their largest box)."""
    from cpm.model.spec import BlobInitializerSpec, PIFInitializerSpec, UniformInitializerSpec
    nx, ny, nz = dims
    n_cells, biggest = 0, 0
    for init in model.initializers:
        if isinstance(init, PIFInitializerSpec):
            ids = [b.cell_id for b in init.boxes]
            n_cells = max(n_cells + len(set(ids)), max(ids, default=0))
            biggest = max([biggest] + [_box_pixels(b) for b in init.boxes])
        elif isinstance(init, (UniformInitializerSpec, BlobInitializerSpec)):
            blob = isinstance(init, BlobInitializerSpec)
            for r in init.regions:
                n_cells += _region_grid(r, blob, dims)
                w = int(r.width)
                biggest = max(biggest, min(w, nx) * min(w, ny) * (min(w, nz) if nz > 1 else 1))
    return n_cells, biggest


PAIR_FIRST_ROWS = 256        # cpm/kernels/pairset.py FIRST_ROWS
PAIR_DENSE_LIMIT = 128 * MiB  # cpm/kernels/pairset.py DENSE_LIMIT


def boundary_sampler_bytes(boundary_sites: int, sites: int, k: int) -> int:
    """The boundary sampler's pair set for about ``boundary_sites`` boundary sites at the start
    (doubled for a run's roughening, at most the lattice): one int per site, rows of k + 2 ints
    and ~k / 2 active pairs per boundary site."""
    isz = 4 if sites * k < 2 ** 31 - 1 else 8
    if sites * (2 * k + 3) * isz <= PAIR_DENSE_LIMIT:
        return sites * (2 * k + 3) * isz
    rows = max(min(2 * boundary_sites, sites), PAIR_FIRST_ROWS)
    return isz * (sites + rows * (k + 2 + max(k // 2, 1)))


def _top_shell(order: int, ndim: int) -> int:
    from .shells import shell_sq_lengths
    shells = shell_sq_lengths(ndim)
    return shells[min(max(int(order), 1), len(shells)) - 1]


def _boundary_sites(model, dims, reach: int) -> int:
    """Sites within ``reach`` of the surface of an initializer's cell, on either side, summed
    over the cells (PIF boxes, Uniform/Blob grid cells), at most the lattice."""
    from cpm.model.spec import BlobInitializerSpec, PIFInitializerSpec, UniformInitializerSpec

    def shell(extent):
        outer = inner = 1
        for d, n in zip(extent, dims):
            if n > 1:
                outer *= min(d + 2 * reach, n)
                inner *= max(min(d, n) - 2 * reach, 0)
        return outer - inner

    nx, ny, nz = dims
    total = 0
    for init in model.initializers:
        if isinstance(init, PIFInitializerSpec):
            total += sum(shell((b.x1 - b.x0 + 1, b.y1 - b.y0 + 1, b.z1 - b.z0 + 1)) for b in init.boxes)
        elif isinstance(init, (UniformInitializerSpec, BlobInitializerSpec)):
            blob = isinstance(init, BlobInitializerSpec)
            for r in init.regions:
                w = int(r.width)
                total += _region_grid(r, blob, dims) * shell((w, w, w))
    return min(total, nx * ny * nz)


def estimate(model) -> MemoryEstimate:
    """The memory a run of ``model`` (a ModelSpec) needs, by part."""
    from cpm.model.spec import DiffusionSolverFESpec, ReactionDiffusionSolverFESpec
    dims = tuple(int(d) for d in model.potts.dim)
    nx, ny, nz = dims
    sites = nx * ny * nz
    padded = (nx + 2) * (ny + 2) * (nz + 2)
    ndim = max(1, sum(1 for d in dims if d > 1))
    est = MemoryEstimate(dims=dims)
    est.persistent["cell field"] = 4 * sites

    k = neighbour_count(model.potts.neighbor_order, ndim)
    reach = math.isqrt(_top_shell(model.potts.neighbor_order, ndim))
    est.boundary_pairs = boundary_sampler_bytes(_boundary_sites(model, dims, reach), sites, k)

    solvers = [s for s in model.steppables if isinstance(s, (DiffusionSolverFESpec, ReactionDiffusionSolverFESpec))]
    n_fields = sum(len(s.fields) for s in solvers)
    if n_fields:
        est.persistent["chemical fields"] = 4 * n_fields * padded
        per_solver = 0
        for s in solvers:
            per_solver += 6 * padded
            if isinstance(s, ReactionDiffusionSolverFESpec):
                per_solver += 4 * len(s.fields) * padded
        est.persistent["PDE solver arrays"] = per_solver
    cg = model.plugin("ConnectivityGlobal")
    if cg is not None and not getattr(cg.params, "fast", False):
        est.persistent["ConnectivityGlobal search"] = 12 * sites

    n_cells, biggest = _initializer_cells_and_box(model, dims)
    est.persistent["cell table"] = CELL_ROW_BYTES * cell_capacity(n_cells)

    if biggest:
        est.transients["initialisation"] = INIT_BYTES_PER_BOX_PIXEL * biggest
    surface_tracked = model.has("SurfaceTracker") or model.plugin("Surface") is not None
    if not surface_tracked:
        a, b = CSV_SURFACE_BYTES
        est.transients["writing cells.csv"] = (a + b * 2 * ndim) * sites
    scale = max(1, min(8, 800 // max(nx, ny)))
    est.transients["drawing field.png"] = PNG_BYTES_PER_PIXEL * nx * ny * scale * scale + PNG_FIXED_BYTES
    return est


# ------------------------------------------------------------------------------ available memory
def _parse_size(text: str) -> Optional[int]:
    t = text.strip().upper().removesuffix("B")
    mult = 1
    for suffix, m in (("K", 1024), ("M", MiB), ("G", GiB), ("T", 1024 ** 4)):
        if t.endswith(suffix):
            t, mult = t[:-1], m
            break
    try:
        v = float(t)
    except ValueError:
        return None
    return int(v * mult) if math.isfinite(v) and v >= 0 else None


def _meminfo_available() -> Optional[int]:
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _cgroup_available() -> Optional[int]:
    """What this process's cgroup (v2) still allows, when it sets a limit."""
    try:
        with open("/proc/self/cgroup") as f:
            rel = next((ln.split(":", 2)[2].strip() for ln in f if ln.startswith("0::")), None)
        if rel is None:
            return None
        base = os.path.join("/sys/fs/cgroup", rel.lstrip("/"))
        with open(os.path.join(base, "memory.max")) as f:
            limit = f.read().strip()
        if limit == "max":
            return None
        with open(os.path.join(base, "memory.current")) as f:
            current = int(f.read().strip())
        return max(int(limit) - current, 0)
    except (OSError, ValueError, StopIteration):
        return None


def available_bytes() -> Optional[int]:
    """Memory this process may still use: ``$CPM_AVAILABLE_MEMORY`` if set, else the smaller of
    /proc/meminfo's MemAvailable and the cgroup's remaining limit, else os.sysconf's free
    physical pages; None when none of these can be read (then nothing is refused)."""
    env = os.environ.get(ENV_OVERRIDE)
    if env:
        v = _parse_size(env)
        if v is not None:
            return v
    found = [v for v in (_meminfo_available(), _cgroup_available()) if v is not None]
    if found:
        return min(found)
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


# ------------------------------------------------------------------------------ the checks
def _where(model) -> tuple[Optional[str], Optional[int], str]:
    src = model.potts.source
    return src.file or model.source_file, src.line, src.xpath or "/CompuCell3D/Potts"


def _dims_text(dims) -> str:
    return "x".join(str(d) for d in dims)


def _hint(est: MemoryEstimate) -> str:
    hint = "use a smaller lattice (Dimensions), or run on a machine with more free memory"
    top = max(est.transients.items(), key=lambda kv: kv[1], default=("", 0))[0]
    if top == "writing cells.csv":
        hint += ('; most of it is counting surfaces for cells.csv: <Plugin Name="SurfaceTracker"/> keeps '
                 "them tracked instead")
    return hint


def check_model(model, diag: Any) -> Optional[MemoryEstimate]:
    """At load: an error when even the exact sampler (the smaller state) needs more memory than
    is available, a warning when only the default boundary sampler does.  Returns the estimate."""
    est = estimate(model)
    avail = available_bytes()
    if avail is None:
        return est
    f, line, xpath = _where(model)
    exact, boundary = est.total("exact"), est.total("boundary")
    if exact > avail:
        diag.error_at(f, line, xpath,
                      f"the model needs about {human(exact)} of memory even with --sampler exact "
                      f"(lattice {_dims_text(est.dims)}: {est.parts('exact')}; with the default boundary "
                      f"sampler {human(boundary)}), more than the {human(avail)} available on this machine",
                      _hint(est))
    elif boundary > avail:
        diag.warn_at(f, line, xpath,
                     f"with the default boundary sampler the model needs about {human(boundary)} of memory "
                     f"({est.parts('boundary')}), more than the {human(avail)} available; "
                     f"run it with --sampler exact (about {human(exact)})")
    return est


def require(model, sampler: str) -> None:
    """Before a Simulation allocates: raise ModelErrors when ``sampler``'s estimate exceeds the
    available memory (the load check already refused what no sampler can hold)."""
    est = estimate(model)
    avail = available_bytes()
    need = est.total(sampler)
    if avail is None or need <= avail:
        return
    from .errors import ModelError, ModelErrors
    f, line, xpath = _where(model)
    hint = ("run it with --sampler exact (about " + human(est.total("exact")) + ")"
            if sampler == "boundary" and est.total("exact") <= avail else _hint(est))
    raise ModelErrors([ModelError(f, line, xpath,
                                  f"the {sampler} sampler needs about {human(need)} of memory for this model "
                                  f"(lattice {_dims_text(est.dims)}: {est.parts(sampler)}), more than the "
                                  f"{human(avail)} available on this machine", hint)], source=f)


__all__ = ["MemoryEstimate", "estimate", "available_bytes", "check_model", "require", "human"]
