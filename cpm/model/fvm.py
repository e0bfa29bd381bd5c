"""ReactionDiffusionSolverFVM's model: the parsed ``<Steppable Type="ReactionDiffusionSolverFVM">``.

CompuCell3D's finite-volume solver (T.J. Sego) keeps per site (finite volume) and field a
double concentration; ``cpm/pde/fvm.py`` says what one step does.  Units as CompuCell3D
reads them: ``DeltaT`` in seconds (``unit="min"``/``"hr"``/``"day"`` multiply it by 60,
3600, 86400; default 1 s per MCS), ``DeltaX``/``DeltaY``/``DeltaZ`` lengths of a volume
(float; DeltaY defaults to DeltaX, DeltaZ to DeltaX in 3D and to 1 in 2D), diffusion
coefficients per length^2 per time unit, permeation coefficients per length per time unit.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Optional

from cpm.model.spec import Source, SteppableSpec

# diffusivity modes (CompuCell3D's DiffusivityModeInitializer); the last one named in
# <DiffusionData> wins in this order: DiffusionConstant, DiffusivityByType,
# DiffusivityFieldInMedium, DiffusivityFieldEverywhere
MODE_CONSTANT, MODE_BY_TYPE, MODE_FIELD_IN_MEDIUM, MODE_FIELD_EVERYWHERE = range(4)
MODE_NAMES = ("constant", "by type", "diffusivity field in medium", "diffusivity field everywhere")
DIFFUSIVITY_SUFFIX = "Diff"            # a diffusivity field is the concentration field <Name>Diff
SYMBOL_SUFFIX = "ExpSym"               # a field's default reaction symbol: <Name>ExpSym
TIME_UNITS = {"s": 1.0, "min": 60.0, "hr": 3600.0, "day": 86400.0}
SURFACES = ("MinX", "MaxX", "MinY", "MaxY", "MinZ", "MaxZ")     # this spec's boundary order
BC_NONE, BC_VALUE, BC_FLUX = "Periodic", "ConstantValue", "ConstantDerivative"


@dataclass
class FVMFieldSpec:
    """One ``<DiffusionField Name=...>`` (type ids resolved; values as CompuCell3D stores them:
    coefficients double, boundary values and secretion constants float)."""
    name: str
    mode: int = MODE_CONSTANT
    diffusion_constant: float = 0.0                                   # <DiffusionConstant> (Medium, default)
    diffusion_by_type: dict[int, float] = field(default_factory=dict)  # <DiffusionCoefficient CellType=>
    permeation: dict[tuple[int, int], float] = field(default_factory=dict)   # <PermIntCoefficient>, both ways
    permeation_bias: dict[tuple[int, int], float] = field(default_factory=dict)  # <PermIntBias> Type1 -> Type2
    simple_permeable: bool = False                                    # <SimplePermInt/>
    initial_expression: Optional[str] = None                          # <InitialConcentrationExpression>, x y z
    symbol: str = ""                                                  # <ExpressionSymbol>, else Name + "ExpSym"
    multiplier: str = "0.0"                                           # <ExpressionMult>s joined by "+"
    independent: str = "0.0"                                          # <ExpressionIndep>s joined by "+"
    secretion: dict[int, float] = field(default_factory=dict)         # <Secretion Type=>
    uptake: dict[int, tuple[float, float]] = field(default_factory=dict)   # type -> (MaxUptake, RelativeUptakeRate)
    secretion_on_contact: dict[int, dict[int, float]] = field(default_factory=dict)
    constant_concentration: dict[int, float] = field(default_factory=dict)
    bc_kinds: tuple[str, ...] = (BC_FLUX,) * 6                        # SURFACES order
    bc_values: tuple[float, ...] = (0.0,) * 6
    source: Source = field(default_factory=Source)

    @property
    def diffusivity_field(self) -> Optional[str]:
        """The name of the field's diffusivity field (the modes that read one), else None."""
        if self.mode in (MODE_FIELD_IN_MEDIUM, MODE_FIELD_EVERYWHERE):
            return self.name + DIFFUSIVITY_SUFFIX
        return None


@dataclass(frozen=True)
class RegisteredField:
    """A concentration field a solver registers (what ``cpm.pde.build`` allocates)."""
    name: str


@dataclass
class ReactionDiffusionSolverFVMSpec(SteppableSpec):
    """``<Steppable Type="ReactionDiffusionSolverFVM">``: its diffusion fields in XML order."""
    pde_engine: ClassVar[str] = "cpm.pde.fvm:ReactionDiffusionSolverFVM"
    diffusion_fields: list[FVMFieldSpec] = field(default_factory=list)
    delta_t: float = 1.0                          # seconds per MCS (after the unit)
    unit: str = "s"
    lengths: tuple[float, float, float] = (1.0, 1.0, 1.0)
    auto_substep: bool = False                    # <AutoTimeSubStep/>
    periodic: tuple[bool, bool, bool] = (False, False, False)   # Potts boundary text == "periodic" (sic)
    fluctuation_compensator: bool = False

    def field_names(self) -> list[str]:
        """The concentration fields this solver registers: each field, then the diffusivity
        fields (``<Name>Diff``) of those that read one (CompuCell3D registers them as fields)."""
        out = [f.name for f in self.diffusion_fields]
        out += [f.diffusivity_field for f in self.diffusion_fields if f.diffusivity_field]
        return out

    @property
    def fields(self) -> tuple[RegisteredField, ...]:
        """Every registered field (``field_names``), as the solvers' specs list theirs."""
        return tuple(RegisteredField(n) for n in self.field_names())
