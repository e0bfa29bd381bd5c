"""One model for the tests of the terms that read centres of mass per copy (OrientedGrowth,
VectorFieldPolarization, ContactOrientation) and of BoundaryMonitor: Volume + Contact +
CenterOfMass + those four, so the four test files share ONE specialised kernel (lattice size,
boundary conditions and every parameter are runtime values)."""
from __future__ import annotations

import numpy as np

from cc3dml.plugins.contact_orientation import ContactOrientationParams
from cc3dml.plugins.oriented_growth import OrientedGrowthParams
from cc3dml.plugins.vector_field_polarization import VectorFieldPolarizationParams
from cpm.model.spec import PluginSpec
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, volume

GEOMS = [((20, 19, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((20, 19, 1), ("Periodic", "Periodic", "NoFlux")),
         ((10, 11, 9), ("NoFlux", "NoFlux", "NoFlux")),
         ((10, 11, 9), ("Periodic", "NoFlux", "Periodic"))]
GEOM_IDS = ["2D-NoFlux", "2D-Periodic", "3D-NoFlux", "3D-Periodic"]
TERMS = ("OrientedGrowth", "VectorFieldPolarization", "ContactOrientation", "BoundaryMonitor")


def scene(dims, bnd, seed=3, n_cells=10, og=None, vfp=None, co=None, fill=True):
    """A filled simulation with random per-cell data for the three terms (cells in pairs of a
    cluster every third cell, so ContactOrientation's cluster rule is exercised)."""
    plugins = [volume(target=12.0, lam=1.0), contact(n_types=3, neighbor_order=2),
               PluginSpec("OrientedGrowth", og or OrientedGrowthParams(penalty=7.5, falloff=2.0)),
               PluginSpec("VectorFieldPolarization", vfp or VectorFieldPolarizationParams(polarization_lambda=1.5,
                                                                                          field_name="Fibers")),
               PluginSpec("ContactOrientation", co or ContactOrientationParams(neighbor_order=2)),
               PluginSpec("BoundaryMonitor", None)]
    model = make_model(dims, bnd, plugins, n_types=3, neighbor_order=2, temperature=6.0,
                       implicit=("CenterOfMass",))
    sim = Simulation(model, sampler="boundary", seed=seed)
    if fill:
        fill_random_cells(sim, n_cells=n_cells, seed=seed, block=3)
        randomise(sim, seed)
    return sim


def randomise(sim, seed):
    rs = np.random.RandomState(seed + 100)
    og, vfp, co = (term(sim, n) for n in TERMS[:3])
    for c in sim.cells.alive_ids():
        a = rs.uniform(0, 2 * np.pi)
        og.set_axis(c, np.cos(a), np.sin(a))
        og.set_width(c, rs.uniform(0.0, 2.5))
        og.set_enabled(c, rs.rand() < 0.8)
        co.data[c, :3] = rs.uniform(-1, 1, size=3)
        co.data[c, 3] = rs.uniform(-3, 3)
        if c % 3 == 0 and c > 1:
            sim.cells.ci[c, 1] = sim.cells.ci[c - 1, 1]       # CLUSTER: shares its predecessor's cluster
    vfp.field[...] = rs.uniform(-2, 2, size=vfp.field.shape).astype(np.float32)


def term(sim, name):
    return next(t for t in sim.terms if t.name == name)


def column(sim, name) -> int:
    return [tk.name for tk in sim.term_kernels].index(name)


def copies(sim, rs, n):
    """(target, new, old) of n random copy attempts between different cells (CompuCell3D's draw:
    a source site, one of its copy neighbours)."""
    from tests.helpers import random_copy
    field = sim.lattice.field
    done = 0
    while done < n:
        pair = random_copy(sim, rs)
        if pair is None:
            continue
        src, tgt = pair
        new, old = int(field[src]), int(field[tgt])
        if new != old:
            yield tgt, new, old
            done += 1


def unwrapped(sim, c, gain=None, lose=None):
    """c's pixels (``gain`` added, ``lose`` removed) as float coordinates, periodic axes unwrapped
    around the tracked centroid by minimum image."""
    lat = sim.lattice
    idx = [i for i in np.nonzero(lat.field == c)[0] if i != lose]
    if gain is not None:
        idx.append(gain)
    pts = np.array(lat.coords(np.array(idx, dtype=np.int64)), dtype=float).T
    ref = np.array(sim.com(c))
    dims = np.array(lat.dims, dtype=float)
    for a in range(3):
        if lat.periodic_arr[a]:
            pts[:, a] = ref[a] + (pts[:, a] - ref[a] + dims[a] / 2) % dims[a] - dims[a] / 2
    return pts
