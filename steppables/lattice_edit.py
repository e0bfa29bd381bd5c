"""Steppable methods that rewrite whole regions of the cell field: ``build_wall``,
``destroy_wall``, ``move_cell`` (CompuCell3D 4.8's PySteppables semantics), installed on
SteppableBasePy by steppables/base.py.

Every pixel goes through the cell field's write path (``cell_field.set_indices``), so volumes,
surfaces, centroids and the boundary sampler stay exact, and a cell that loses its last pixel
is destroyed as after any copy.  The final lattice of each operation does not depend on the
order of its writes (each pixel is written at most once per phase).
"""
from __future__ import annotations

import numpy as np

from .cells import cell_id_of


def wall_mask(dims) -> np.ndarray:
    """Sites of CompuCell3D's 1-pixel wall, flat (x fastest): on a 2D lattice (the first axis of
    size 1, in x, y, z order, is the flat one) the border of the other two axes; in 3D the six faces."""
    nx, ny, nz = (int(v) for v in dims)
    z, y, x = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    coords, sizes = (x, y, z), (nx, ny, nz)
    flat = next((a for a in range(3) if sizes[a] == 1), None)
    mask = np.zeros((nz, ny, nx), dtype=bool)
    for a in range(3):
        if a != flat:
            mask |= (coords[a] == 0) | (coords[a] == sizes[a] - 1)
    return mask.reshape(-1)


def build_wall(self, cell_type):
    """A 1-pixel wall around the lattice made of one new cell of ``cell_type`` (type 0: Medium,
    which is how ``destroy_wall`` removes it).  CompuCell3D makes one cell for the whole wall."""
    session = self._need_session("build_wall")
    sim = session.sim
    t = int(cell_type)
    if t == 0:
        cid = 0
    else:
        if t not in sim.type_names:
            raise ValueError(f"build_wall({cell_type!r}): not a cell type of this model "
                             f"(types: {dict(sorted(sim.type_names.items()))})")
        cid = sim.create_cell(t)
        session.inventory.created(cid)
    idx = np.nonzero(wall_mask(sim.lattice.dims))[0].astype(np.int64)
    session.cell_field.set_indices(idx, cid)


def destroy_wall(self):
    """Medium over the wall's pixels (CompuCell3D: ``build_wall(0)``); the wall cell disappears
    with its last pixel."""
    build_wall(self, 0)


def move_cell(self, cell, shift_vector):
    """Shift a cell's pixels by ``shift_vector`` (a sequence of 3 or a Point3D): the shifted pixels
    that fall inside the lattice take the cell (overwriting what was there), then its old pixels
    not among them become Medium.  A shift that moves every pixel out destroys the cell.  As in
    CompuCell3D it needs the PixelTracker plugin, and the lattice is not wrapped (periodic axes
    included: a pixel shifted past the edge is dropped)."""
    if not cell:
        raise TypeError(f"Cannot move non existing cell. Expected cell to be CompuCell.CellG, got {type(cell)}")
    if not self.pixel_tracker_plugin:
        raise AttributeError("Could not find PixelTracker Plugin")
    session = self._need_session("move_cell")
    sim = session.sim
    cid = cell_id_of(cell, "move_cell")
    if isinstance(shift_vector, (list, tuple)):
        shift = [int(shift_vector[0]), int(shift_vector[1]), int(shift_vector[2])]
    else:
        shift = [int(shift_vector.x), int(shift_vector.y), int(shift_vector.z)]
    from cpm.trackers.pixel import cell_pixels
    old = cell_pixels(sim, cid).astype(np.int64)
    if not len(old):
        return
    dims = np.asarray(sim.lattice.dims, dtype=np.int64)
    new = old + np.asarray(shift, dtype=np.int64)
    new = new[np.all((new >= 0) & (new < dims), axis=1)]
    nx, ny = int(dims[0]), int(dims[1])
    flat = lambda p: p[:, 0] + nx * (p[:, 1] + ny * p[:, 2])      # noqa: E731
    new_idx, old_idx = np.unique(flat(new)), np.unique(flat(old))
    if len(new_idx):
        session.cell_field.set_indices(new_idx, cid)
    gone = np.setdiff1d(old_idx, new_idx, assume_unique=True)
    if len(gone):
        session.cell_field.set_indices(gone, 0)


METHODS = {"build_wall": build_wall, "buildWall": build_wall, "destroy_wall": destroy_wall,
           "destroyWall": destroy_wall, "move_cell": move_cell, "moveCell": move_cell}
