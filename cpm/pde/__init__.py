"""Chemical fields and the PDE solvers that own them (CompuCell3D's C++ PDE steppables).

``fields``: the concentration fields of a simulation, float32 as in CompuCell3D, one padded
array per field (a ghost layer around the lattice, as CompuCell3D's solver arrays), exposed
to steppables as numpy views of the lattice part.  ``diffusion_fe``: DiffusionSolverFE;
``reaction_diffusion_fe``: ReactionDiffusionSolverFE (``expr``: its compiled reaction terms).
"""
from __future__ import annotations


def build(sim):
    """(ChemicalFields, [solver, ...]) for the model's PDE steppables (empty when it has none)."""
    from cpm.model.spec import DiffusionSolverFESpec, ReactionDiffusionSolverFESpec
    from cpm.pde.fields import ChemicalFields
    specs = [s for s in sim.model.steppables if isinstance(s, (DiffusionSolverFESpec, ReactionDiffusionSolverFESpec))]
    names = [f.name for s in specs for f in s.fields]
    fields = ChemicalFields(sim.lattice.dims, names)
    sim.fields = fields                  # the solvers index it
    solvers = []
    for s in specs:                      # XML order (CompuCell3D's steppable order)
        if isinstance(s, ReactionDiffusionSolverFESpec):
            from cpm.pde.reaction_diffusion_fe import ReactionDiffusionSolverFE as cls
        else:
            from cpm.pde.diffusion_fe import DiffusionSolverFE as cls
        solvers.append(cls(s, sim))
    return fields, solvers
