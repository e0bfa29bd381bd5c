"""CompuCell3D's C++ initializers (§6.5-6.6): PIFInitializer, UniformInitializer, BlobInitializer
(with its legacy CellSortInit and Engulfment), Tube/PolygonInitializer (cpm/io/shape_initializers.py),
RandomField/RandomBlobInitializer (cpm/io/field_builder.py).

All writes go through ``Simulation.set_pixels`` (the kernel's single write path), so
volumes, surfaces, centres of mass and the boundary set are right from the start and
cells that lose every pixel to a later box die, as in CompuCell3D.  The initializers that
draw cell types share one generator, CompuCell3D's singleton (``_type_rng``), in XML order.
"""
from __future__ import annotations

import numpy as np

from cpm.model import initializer_specs as ispec
from cpm.model.spec import BlobInitializerSpec, PIFInitializerSpec, UniformInitializerSpec
from cpm import rng as rngmod


def apply_initializers(sim) -> None:
    from cpm.io import field_builder, shape_initializers as shapes
    singleton = _type_rng(sim)
    draw = singleton[0]

    def type_of(types):
        """CompuCell3D's initCellType: type 1 without types, else one draw (also for one type)."""
        return types[draw(0, len(types) - 1)] if types else 1

    for init in sim.model.initializers:
        if isinstance(init, PIFInitializerSpec):
            apply_pif(sim, init.path)
        elif isinstance(init, UniformInitializerSpec):
            _apply_grid(sim, init.regions, singleton, blob=False)
        elif isinstance(init, BlobInitializerSpec):
            _apply_grid(sim, init.regions, singleton, blob=True, cell_sort=init.cell_sort_init)
            if init.engulfment is not None:
                apply_engulfment(sim, init.engulfment)
        elif isinstance(init, ispec.TubeInitializerSpec):
            for r in init.regions:
                (shapes.tube_cubes if r.cube else shapes.tube_wedges)(sim, r, type_of)
        elif isinstance(init, ispec.PolygonInitializerSpec):
            for r in init.regions:
                shapes.polygon(sim, r, type_of)
        elif isinstance(init, ispec.RandomFieldInitializerSpec):
            field_builder.apply_random_field(sim, init)
        elif isinstance(init, ispec.RandomBlobInitializerSpec):
            field_builder.apply_random_blob(sim, init)
        else:  # pragma: no cover - the front end only produces the specs above
            raise NotImplementedError(f"initializer {type(init).__name__} is not implemented yet")


def apply_engulfment(sim, e) -> None:
    """Every cell type 1, then by the coordinate of its last pixel in x, y, z loop order (x outermost,
    as CompuCell3D's loop visits them): < cutoff bottom type, else top type."""
    ids = sim.cells.alive_ids()
    ids = ids[ids > 0]
    for cid in ids:
        sim.set_cell_type(int(cid), 1)
    if e.axis is None:
        return
    g = np.asarray(sim.lattice.grid)                  # (nx, ny, nz)
    flat = g.reshape(-1)                              # C order of (x, y, z): z fastest = CompuCell3D's loop
    order = np.arange(flat.size)
    last = np.full(int(flat.max()) + 1, -1, dtype=np.int64)
    np.maximum.at(last, flat, order)
    for cid in ids:
        x, y, z = np.unravel_index(last[cid], g.shape)
        coord = (x, y, z)[e.axis]
        sim.set_cell_type(int(cid), e.bottom_type if coord < e.cutoff else e.top_type)


def apply_pif(sim, path: str) -> dict[int, int]:
    """Apply a PIF file; returns {PIF cell id: engine cell id}."""
    from cpm.model.pif import read_pif
    boxes = read_pif(path)
    return apply_pif_boxes(sim, boxes)


def apply_pif_boxes(sim, boxes) -> dict[int, int]:
    ids: dict[int, int] = {}
    lat = sim.lattice
    for b in boxes:
        cid = ids.get(b.cell_id)
        if cid is None or not sim.cells.is_alive(cid):
            type_id = sim.type_ids[b.type_name]
            engine_id = sim.cells.pif_id(b.cell_id) if b.cell_id > 0 else sim.cells.next_id
            cid = sim.create_cell(type_id, engine_id, b.cluster_id)
            ids[b.cell_id] = cid
        sim.set_pixels(lat.box_indices(b.x0, b.x1, b.y0, b.y1, b.z0, b.z1), cid)
    return ids


def _type_rng(sim):
    """CompuCell3D's singleton generator (same kind and seed as the Potts stream):
    (integer draw f(a, b), ratio draw f()) sharing one state."""
    kind = sim.semantics.rng_kind(sim.model.potts.rng_name)
    if kind == "mt":
        st = rngmod.mt_new(sim.semantics.mt_seed(sim.seed))
        return (lambda a, b: int(rngmod.mt_integer(st, a, b))), (lambda: float(rngmod.mt_ratio(st)))
    st = rngmod.knuth_new(sim.seed)
    return (lambda a, b: int(rngmod.knuth_integer(st, a, b))), (lambda: float(rngmod.knuth_ratio(st)))


def _apply_grid(sim, regions, singleton, blob: bool, cell_sort: bool = False) -> None:
    nx, ny, nz = sim.lattice.dims
    draw, ratio = singleton
    made = []
    for r in regions:
        w, g = int(r.width), int(r.gap)
        step = w + g
        if blob:
            lo, hi = (0, 0, 0), (nx, ny, nz)
        else:
            lo, hi = r.box_min, r.box_max
        wz = w if nz > 1 else 1
        for z0 in range(lo[2], hi[2], step if nz > 1 else max(hi[2] - lo[2], 1)):
            for y0 in range(lo[1], hi[1], step):
                for x0 in range(lo[0], hi[0], step):
                    if blob:
                        c = r.center
                        d2 = (x0 - c[0]) ** 2 + (y0 - c[1]) ** 2 + ((z0 - c[2]) ** 2 if nz > 1 else 0)
                        if d2 >= r.radius ** 2:
                            continue
                    if not r.types:
                        t = 1                    # CompuCell3D's default type without <Types>
                    else:
                        t = r.types[draw(0, len(r.types) - 1)]     # drawn also for one type
                    x1, y1, z1 = min(x0 + w, nx) - 1, min(y0 + w, ny) - 1, min(z0 + wz, nz) - 1
                    cid = sim.create_cell(t)
                    sim.set_pixels(sim.lattice.box_indices(x0, x1, y0, y1, z0, z1), cid)
                    made.append(cid)
    if cell_sort:
        for cid in made:
            if sim.cells.is_alive(cid):
                sim.set_cell_type(cid, 1 if ratio() < 0.5 else 2)
