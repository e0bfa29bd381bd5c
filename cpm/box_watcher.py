"""BoxWatcher: CompuCell3D's C++ steppable that keeps the bounding box of the cells.

At start and every MCS it is due (after the sweep, with the other C++ steppables, in XML
order) it scans the lattice: every site holding a cell whose type is not frozen widens the box
[lo, hi] (Medium and frozen cells are skipped).  Then, per axis, CompuCell3D's rules:

* an empty scan leaves lo = dim, hi = 0, which are swapped (lo > hi): lo = 0, hi = dim;
* lo' = 0 if lo − margin ≤ 0, else lo − margin;
* hi' = dim if hi + margin ≥ dim − 1, else hi + margin + 1 (exclusive upper bound).

The result is ``min_coordinates`` / ``max_coordinates`` (Potts3D's minCoordinates and
maxCoordinates, which the BoxWatcher sets).  Who reads it in CompuCell3D 4.8: the Metropolis
*List* algorithm (it samples only inside the box) and the PDE solvers and Secretion with
``<UseBoxWatcher/>``.  Potts3D::metropolisFast, CompuCell3D's default and the only algorithm
this engine implements, ignores the box ("FOR NOW WE WILL IGNORE BOX WATCHER FOR POTTS
SECTION"), so the box changes no copy attempt here; MetropolisAlgorithm List and UseBoxWatcher
are refused by the front end as not implemented.  CompuCell3D's Python exposes no BoxWatcher
object; ``Simulation.box_watcher`` holds this one for the engine's own readers.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE

NAME = "BoxWatcher"


def bounding_box(field3d: np.ndarray, cell_type: np.ndarray, frozen: np.ndarray, margins) -> tuple:
    """(lo, hi) int tuples of CompuCell3D's BoxWatcher::adjustBox for a (nx, ny, nz) lattice of
    cell ids, the type of every cell id and the frozen flag of every type."""
    dims = field3d.shape
    live = field3d != 0
    live &= frozen[cell_type[field3d]] == 0
    lo, hi = [], []
    for axis in range(3):
        other = tuple(a for a in range(3) if a != axis)
        hit = np.nonzero(live.any(axis=other))[0]
        n = int(dims[axis])
        a, b = (int(hit[0]), int(hit[-1])) if hit.size else (n, 0)
        if a > b:
            a, b = b, a
        m = int(margins[axis])
        lo.append(0 if a - m <= 0 else a - m)
        hi.append(n if b + m >= n - 1 else b + m + 1)
    return tuple(lo), tuple(hi)


class BoxWatcher:
    """The steppable object (frequency, start, step) run by ``Simulation.run_steppers``."""
    name = NAME

    def __init__(self, spec, sim):
        self.spec = spec
        self.sim = sim
        self.frequency = max(int(spec.frequency), 1)
        self.margins = tuple(int(m) for m in spec.margins)
        dims = tuple(int(d) for d in sim.lattice.dims)
        self.min_coordinates = (0, 0, 0)          # Potts3D's values before the first adjustBox
        self.max_coordinates = dims

    def _adjust(self):
        sim = self.sim
        field3d = sim.lattice.grid
        cell_type = sim.cells.ci[:, TYPE]
        self.min_coordinates, self.max_coordinates = bounding_box(field3d, cell_type, sim.frozen, self.margins)

    def start(self):
        self._adjust()

    def step(self, mcs: int = 0):
        self._adjust()

    def steer(self, spec):
        """CompuCell3D's update(): the margins re-read."""
        self.spec = spec
        self.margins = tuple(int(m) for m in spec.margins)


def box_watchers(sim) -> dict:
    """The model's BoxWatcher steppable by id of its spec (at most one: steppable types are unique)."""
    return {id(s): BoxWatcher(s, sim) for s in sim.model.steppables if s.type == NAME}
