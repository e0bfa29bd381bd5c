"""SteadyStateDiffusionSolver(2D)'s model: the parsed steppable (the engine: cpm/pde/steady_state.py).

CompuCell3D solves, once per MCS and field, the Helmholtz equation
``Lap_h u - (k dx^2 / D) u = F`` with FISHPACK (hwscrt in 2D, hw3crt in 3D) on the grid
``0 .. N`` per axis with ``N - 1`` panels (spacing ``h = N / (N - 1)``), ``F`` the secretion
field divided by ``D dt / dx^2`` (secretion negative, uptake positive, CompuCell3D's sign).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Optional

from cpm.model.spec import Source, SteppableSpec

PERIODIC, VALUE, DERIVATIVE = "Periodic", "ConstantValue", "ConstantDerivative"


@dataclass
class OxygenParameters:
    """One ``<OxygenSecretion><Parameters CellType=...>`` (3D solver)."""
    bf: float = 0.0
    pblood: float = 0.0
    beta: float = 0.0
    n: float = 0.0
    Khem: float = 0.0
    alpha: float = 0.0
    Hb: float = 0.0
    delta: float = 0.0


@dataclass
class SteadyStateFieldSpec:
    name: str
    diffusion_constant: float = 0.0            # float, as CompuCell3D's DiffusionData
    decay_constant: float = 0.0
    delta_x: float = 1.0
    delta_t: float = 1.0
    initial_expression: Optional[str] = None
    initial_points: Any = None                 # (xyz, values) of <ConcentrationFileName>
    secretion: dict[int, float] = field(default_factory=dict)
    uptake: dict[int, tuple[float, float, float]] = field(default_factory=dict)  # (MaxUptake, Relative, MM coef)
    secretes: bool = False                     # a <Secretion> or <Uptake> element: the secretion step runs
    manage_in_python: bool = False             # <ManageSecretionInPython/>: the field holds the right-hand side
    oxygen: dict[int, OxygenParameters] = field(default_factory=dict)
    source: Source = field(default_factory=Source)


@dataclass
class SteadyStateBC:
    """One field's <BoundaryConditions> as CompuCell3D's BoundaryConditionSpecifier (Periodic by default)."""
    kinds: tuple[str, ...] = (PERIODIC,) * 6
    values: tuple[float, ...] = (0.0,) * 6


@dataclass
class SteadyStateDiffusionSolverSpec(SteppableSpec):
    """``<Steppable Type="SteadyStateDiffusionSolver[2D]">``.  ``boundary[i]`` is the i-th
    <BoundaryConditions> given (CompuCell3D indexes that list by field number, so a field
    without one takes the next field's, and the last fields fall back to all Periodic)."""
    pde_engine: ClassVar[str] = "cpm.pde.steady_state:SteadyStateDiffusionSolver"
    fields: list[SteadyStateFieldSpec] = field(default_factory=list)
    boundary: list[SteadyStateBC] = field(default_factory=list)
    two_d: bool = False
