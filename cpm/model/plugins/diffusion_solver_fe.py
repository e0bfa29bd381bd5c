"""Descriptor: DiffusionSolverFE (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("DiffusionSolverFE", "cc3dml.plugins.diffusion_solver_fe", kind=STEPPABLE, attributes=()),
)
