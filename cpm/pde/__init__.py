"""Chemical fields and the PDE solvers that own them (CompuCell3D's C++ PDE steppables).

``fields``: the concentration fields of a simulation, float32 as in CompuCell3D, one padded
array per field (a ghost layer around the lattice, as CompuCell3D's solver arrays), exposed
to steppables as numpy views of the lattice part.  ``diffusion_fe``: DiffusionSolverFE.
"""
from __future__ import annotations


def build(sim):
    """(ChemicalFields, [solver, ...]) for the model's PDE steppables (empty when it has none)."""
    from cc3dml.spec import DiffusionSolverFESpec
    from cpm.pde.fields import ChemicalFields
    specs = [s for s in sim.model.steppables if isinstance(s, DiffusionSolverFESpec)]
    names = [f.name for s in specs for f in s.fields]
    fields = ChemicalFields(sim.lattice.dims, names)
    sim.fields = fields                  # the solvers index it
    solvers = []
    if specs:
        from cpm.pde.diffusion_fe import DiffusionSolverFE
        solvers = [DiffusionSolverFE(s, sim) for s in specs]
    return fields, solvers
