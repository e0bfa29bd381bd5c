"""Descriptor: ReactionDiffusionSolverFE (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("ReactionDiffusionSolverFE", "cc3dml.plugins.reaction_diffusion_solver_fe", kind=STEPPABLE,
           specs="ReactionDiffusionSolverFE", attributes=()),
)
