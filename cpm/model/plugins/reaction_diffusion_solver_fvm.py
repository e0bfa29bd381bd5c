"""Descriptor: ReactionDiffusionSolverFVM (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("ReactionDiffusionSolverFVM", "cc3dml.plugins.reaction_diffusion_solver_fvm", kind=STEPPABLE,
           facade="steppables.facades.reaction_diffusion_solver_fvm:facade",
           attributes=("reaction_diffusion_solver_fvm",)),
)
