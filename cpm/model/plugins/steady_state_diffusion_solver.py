"""Descriptors: SteadyStateDiffusionSolver and SteadyStateDiffusionSolver2D (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("SteadyStateDiffusionSolver", "cc3dml.plugins.steady_state_diffusion_solver", kind=STEPPABLE, attributes=()),
    Plugin("SteadyStateDiffusionSolver2D", "cc3dml.plugins.steady_state_diffusion_solver", kind=STEPPABLE,
           attributes=()),
)
