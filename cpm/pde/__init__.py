"""Chemical fields and the PDE solvers that own them (CompuCell3D's C++ PDE steppables).

``fields``: the concentration fields of a simulation, float32 as in CompuCell3D, one padded
array per field (a ghost layer around the lattice, as CompuCell3D's solver arrays), exposed
to steppables as numpy views of the lattice part.  ``diffusion_fe``: DiffusionSolverFE;
``reaction_diffusion_fe``: ReactionDiffusionSolverFE (``expr``: its compiled reaction terms);
``flexible_fe``, ``ade``, ``kernel_diffusion``: CompuCell3D's older solvers; ``fixed``: the
fixed steppers acting inside a sweep (PDESolverCaller, the Secretion plugin's fields).
"""
from __future__ import annotations


_CPU_NOTED: set = set()


def _engine(spec):
    """The engine class path of a PDE solver spec (None: not a PDE solver).  Specs of the model
    layer name theirs in ``pde_engine`` (cpm/model/pde_specs.py)."""
    from cpm.model.spec import DiffusionSolverFESpec, ReactionDiffusionSolverFESpec
    if isinstance(spec, ReactionDiffusionSolverFESpec):
        return "cpm.pde.reaction_diffusion_fe:ReactionDiffusionSolverFE"
    if isinstance(spec, DiffusionSolverFESpec):
        return "cpm.pde.diffusion_fe:DiffusionSolverFE"
    return getattr(spec, "pde_engine", None)


def build(sim):
    """(ChemicalFields, [solver, ...]) for the model's PDE steppables (empty when it has none);
    also sets ``sim.fixed_steppers`` (cpm/pde/fixed.py: PDESolverCaller, Secretion's fields)."""
    import importlib
    import sys
    from cpm.pde.fields import ChemicalFields
    specs = [s for s in sim.model.steppables if _engine(s)]
    names = [f.name for s in specs for f in s.fields]
    fields = ChemicalFields(sim.lattice.dims, names)
    sim.fields = fields                  # the solvers index it
    solvers = []
    for s in specs:                      # XML order (CompuCell3D's steppable order)
        mod, _, cls = _engine(s).partition(":")
        solver = getattr(importlib.import_module(mod), cls)(s, sim)
        if s.type != solver.name and s.type not in _CPU_NOTED:   # the OpenCL solvers' CPU stand-ins
            _CPU_NOTED.add(s.type)
            print(f"note: {s.type} runs on the CPU solver {solver.name} (the same discretisation)", file=sys.stderr)
        solvers.append(solver)
    from cpm.pde.fixed import build as build_fixed
    sim.fixed_steppers = build_fixed(sim, solvers)
    return fields, solvers
