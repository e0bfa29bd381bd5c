"""What runs on the hexagonal lattice (cpm/hex_lattice.py), and a clear refusal for the rest.

A plugin is listed here once its code reads neighbours through the simulation's tables
(``Simulation.neighbor_offsets``, the per-class rows of ``cpm.site_offsets``) and applies
CompuCell3D's hex rules (Surface: ``surfaceMF`` per pair; CenterOfMass: ``HexCoord`` positions).
Anything else would silently use square offsets, so ``Simulation`` refuses it before building
kernels: "<plugin> on the hexagonal lattice is not implemented yet".
"""
from __future__ import annotations

# plugins that read no neighbour table, or read it the hex way
HEX_PLUGINS = frozenset({
    "CellType", "Volume", "VolumeTracker", "Contact", "Surface", "SurfaceTracker", "CenterOfMass",
    "PixelTracker", "Curvature", "FocalPointPlasticity", "ExternalPotential",
})


def check_simulation(sim) -> None:
    """Raise NotImplementedError for a plugin, tracker mode or PDE solver not done on hex yet."""
    model = sim.model
    for p in model.plugins:
        if p.name not in HEX_PLUGINS:
            raise NotImplementedError(f"hexagonal lattice: {p.name} on the hexagonal lattice is not implemented "
                                      f"yet (supported there: {', '.join(sorted(HEX_PLUGINS))})")
    for t in sim.terms:                  # Surface with a user expression has no surfaceMF yet
        if type(t).__module__ == "cpm.energy.surface_expression":
            raise NotImplementedError("hexagonal lattice: Surface with an <Expression> on the hexagonal lattice "
                                      "is not implemented yet (CompuCell3D's surfaceMF per neighbour pair)")
    if model.has("CenterOfMass") or any("com" in getattr(t, "trackers", ()) for t in sim.terms):
        if any(bool(v) for v in sim.lattice.periodic_arr):
            raise NotImplementedError("hexagonal lattice: CenterOfMass with periodic boundaries on the hexagonal "
                                      "lattice is not implemented yet (CompuCell3D's shifted sums in hex coordinates)")
    for s in sim.solvers:
        name = getattr(getattr(s, "spec", None), "name", None) or type(s).__name__
        raise NotImplementedError(f"hexagonal lattice: {name} on the hexagonal lattice is not implemented yet "
                                  "(CompuCell3D's hex stencil and diffusion scaling)")
