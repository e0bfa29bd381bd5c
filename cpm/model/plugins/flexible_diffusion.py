"""Descriptors: CompuCell3D's older PDE solvers and the OpenCL DiffusionSolverFE (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

_P = "cc3dml.plugins.flexible_diffusion"
PLUGINS = tuple(Plugin(name, _P, kind=STEPPABLE, attributes=())
                for name in ("FlexibleDiffusionSolverFE", "FastDiffusionSolver2DFE", "FlexibleDiffusionSolverADE",
                             "KernelDiffusionSolver", "DiffusionSolverFE_OpenCL"))
