"""Descriptor: PDESolverCaller (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("PDESolverCaller", "cc3dml.plugins.pde_solver_caller"),
)
