"""Named slots of the engine state tuple ``S`` (``Simulation.S``): the one place the layout lives.

Kernel code indexes ``S`` with these names (``S[CI]``), never by number.  numba treats a
module-level int as a compile-time constant, so ``S[CI]`` is the same static tuple access as the
literal position (the state views passed to terms are heterogeneous tuples, which numba can
index only with a constant: a kernel that compiles proves it).  cpm/kernels/compose.py resolves
the names a term module's code reads (``compose.slots_read``) to build its state view, and the
generated kernel modules import every name below.  ``tests/unit/test_state_slots.py`` checks that
``Simulation.S`` has this length and order and that no numbered index is left in cpm/.
Never renumber: positions are also the order of ``Simulation.S``; a new slot goes at the end
(raise ``N_SLOTS``, append it to ``Simulation.S``; the generated ``_detach_S`` follows ``N_SLOTS``).
"""
FIELD = 0            # int32[N]        cell id of every site, flat index x + nx*(y + ny*z)
DIMS = 1             # int64[3]        nx, ny, nz
PERIODIC = 2         # int64[3]        1 where the axis wraps
CI = 3               # int64[c, NI]    cell table, integer columns (cpm/cells.py)
CF = 4               # float64[c, NF]  cell table, float64 columns
CP = 5               # float32[c, NP]  cell table, float32 columns
COPY_OFF = 6         # int64[k, 3]     copy (flip) neighbour offsets
FROZEN = 7           # uint8[types]    1 for frozen cell types
REV_K = 8            # int64[k]        index of the opposite copy offset
PAIR_POS = 9         # int[R, k+2]     boundary sampler: per boundary site, positions in PAIR_LIST (cpm/kernels/pairset.py)
PAIR_LIST = 10       # int[cap]        boundary sampler: the active (site, offset) pairs
PAIR_COUNT = 11      # int64[6]        boundary sampler: number of active pairs, row bookkeeping, paused MCS
SURF_OFF = 12        # int64[m, 3]     surface-tracker neighbour offsets
COPY_FLAT = 13       # int64[k]        flat copy offsets (valid where interior(x, y, z, COPY_MARGIN))
COPY_MARGIN = 14     # int64[3]
SURF_FLAT = 15       # int64[m]        flat surface offsets (valid where interior(x, y, z, SURF_MARGIN))
SURF_MARGIN = 16     # int64[3]
PAIR_ROW_OF = 17     # int[N]          boundary sampler: each site's row of PAIR_POS, -1 if none
N_SLOTS = 18

NAMES = {name: value for name, value in globals().items() if name.isupper() and name != "N_SLOTS"}
