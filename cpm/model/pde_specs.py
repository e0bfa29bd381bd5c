"""Model specs of CompuCell3D's older PDE solvers and of the fixed steppers that act inside a sweep.

FlexibleDiffusionSolverFE, FastDiffusionSolver2DFE, FlexibleDiffusionSolverADE and
KernelDiffusionSolver read the same ``<DiffusionField>`` layout as DiffusionSolverFE (the front
end parses it into :class:`cpm.model.spec.DiffusionFieldSpec`) plus the DiffusionData elements
these solvers use and DiffusionSolverFE ignores (:class:`FlexFieldData`, one per field, same
order).  ``pde_engine`` names the engine class (``"module:Class"``), which ``cpm.pde.build``
resolves: the model layer imports no engine code.

PDESolverCaller and the Secretion plugin's ``<Field>`` secretion are CompuCell3D *fixed
steppers*: Potts calls them before chosen copy attempts of every sweep
(``cpm/pde/fixed.py`` says when).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from cpm.model.spec import DiffusionFieldSpec, SteppableSpec

FLEXIBLE_FE = "FlexibleDiffusionSolverFE"
FAST_2D = "FastDiffusionSolver2DFE"
ADE = "FlexibleDiffusionSolverADE"
KERNEL = "KernelDiffusionSolver"


@dataclass
class FlexFieldData:
    """The DiffusionData of one field that only the flexible family uses (types as ids)."""
    delta_t: float = 1.0                       # <DeltaT>
    delta_x: float = 1.0                       # <DeltaX>: dt/dx^2 scales D (and dx the derivative BCs)
    extra_times: int = 0                       # <ExtraTimesPerMCS>: diffusion steps per MCS = 1 + this
    do_not_diffuse_to: frozenset = frozenset()  # <DoNotDiffuseTo> type ids (sites keep c, decay only)
    do_not_decay_in: frozenset = frozenset()   # <DoNotDecayIn> type ids
    coupling: tuple = ()                       # ((field name, coefficient), ...) <CouplingTerm>
    kernel: Optional[int] = None               # <Kernel> neighbour order (KernelDiffusionSolver)
    coarse_grain: int = 1                      # <CoarseGrainFactor> (KernelDiffusionSolver)
    detailed_bc: bool = False                  # a <BoundaryConditions> element was given


@dataclass
class FlexibleSolverSpec(SteppableSpec):
    """One ``<Steppable Type=...>`` of the flexible family: its fields in XML order."""
    fields: list[DiffusionFieldSpec] = field(default_factory=list)
    flex: list[FlexFieldData] = field(default_factory=list)
    pde_engine: str = "cpm.pde.flexible_fe:FlexibleDiffusionSolverFE"


@dataclass(frozen=True)
class CallPDE:
    solver: str                                # the solver's steppable type (PDESolverName)
    extra_times: int                           # ExtraTimesPerMC: extra solver steps inside each sweep


@dataclass
class PDESolverCallerParams:
    calls: tuple = ()                          # CallPDE, XML order


@dataclass
class SecretionFieldSpec:
    """One ``<Field Name=...>`` of the Secretion plugin: a DiffusionFieldSpec carrying only the
    secretion tables (Secretion, SecretionOnContact, ConstantConcentration, Uptake)."""
    data: DiffusionFieldSpec
    times_per_mcs: int = 1                     # 1 + ExtraTimesPerMC
