"""Frozen model specification: what the front end hands to the engine.

The front end (``cc3dml.parse``) turns CC3DML into these dataclasses; type names are
already resolved to type ids, defaults filled in, and every problem reported before
the engine sees anything.  The engine (``cpm``) never imports lxml; it only reads
these objects.  Each plugin spec keeps ``source`` so later errors can still point at
the XML line.

Conventions
- Type ids are ints (Medium = 0).  Per-type tables are dicts ``{type_id: value}``.
- Lengths are in pixels, energies in CompuCell3D units.
- ``None`` means "not given in the XML" where CompuCell3D distinguishes that case.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional


@dataclass(frozen=True)
class Source:
    """Where an element came from: file, 1-based line, element path (``/CompuCell3D/Potts/Steps``)."""
    file: Optional[str] = None
    line: Optional[int] = None
    xpath: str = ""

    def where(self) -> str:
        loc = self.file or "<xml>"
        if self.line is not None:
            loc += f":{self.line}"
        return f"{loc} {self.xpath}".strip()


@dataclass
class PottsSpec:
    dim: tuple[int, int, int]
    steps: int = 0
    temperature: float = 0.0
    # per type id fluctuation amplitude (FluctuationAmplitudeParameters or legacy CellMotility)
    fluctuation_by_type: dict[int, float] = field(default_factory=dict)
    fluctuation_function: str = "Min"          # Min | Max | ArithmeticAverage
    neighbor_order: int = 1                    # copy neighbourhood (NeighborOrder wins over FlipNeighborMaxDistance)
    flip_neighbor_max_distance: Optional[float] = None
    flip2dim_ratio: float = 1.0
    boundary: tuple[str, str, str] = ("NoFlux", "NoFlux", "NoFlux")   # "Periodic" | "NoFlux" per axis
    random_seed: Optional[int] = None
    rng_name: Optional[str] = None             # "MersenneTwister" | "Legacy" | None (not given)
    offset: float = 0.0
    k_boltzmann: float = 1.0
    acceptance_function: str = "Boltzmann"     # Boltzmann | FirstOrderExpansion
    metropolis_algorithm: str = "Fast"
    test_output_generate: bool = False
    test_run: bool = False
    debug_output_frequency: int = 0
    # <EnergyFunctionCalculator Type="Statistics"/>: per-attempt energy records for Python
    # (get_energy_calculations, steppables/energy_records.py); "" when not declared
    energy_function_calculator: str = ""
    source: Source = field(default_factory=Source)
    lattice_type: str = "Square"               # LatticeType: Square or Hexagonal (cpm/hex_lattice.py)
    # <CustomAcceptanceFunction>: the acceptance probability as a muParser expression in T and
    # DeltaE replacing Boltzmann's (cpm/energy/custom_acceptance.py); None: AcceptanceFunctionName's
    custom_acceptance: Optional["CustomAcceptanceSpec"] = None


@dataclass
class CustomAcceptanceSpec:
    expression: str                            # muParser text over T, DeltaE and the variables
    variables: dict[str, float] = field(default_factory=dict)   # <Variable Name Value/> constants


@dataclass
class CellTypeSpec:
    id: int
    name: str
    frozen: bool = False


@dataclass
class PluginSpec:
    """One ``<Plugin>`` element.

    ``name`` is the canonical plugin name (aliases such as ``VolumeFlex`` map to
    ``Volume``); ``params`` is the plugin's own parameter dataclass (below) or None
    for plugins without parameters (trackers).  Plugins appear in XML order;
    dependencies CompuCell3D loads implicitly are listed in ``ModelSpec.implicit``.
    """
    name: str
    params: Any = None
    source: Source = field(default_factory=Source)
    xml_name: str = ""                          # the Name attribute as written


# ---------------------------------------------------------------- energy plugins
@dataclass
class VolumeParams:
    mode: str                                  # "global" | "by_type" | "by_cell"
    target: float = 0.0                        # global mode
    lambda_: float = 0.0                       # global mode
    by_type: dict[int, tuple[float, float]] = field(default_factory=dict)   # type -> (target, lambda); by_type mode
    expression: Optional[str] = None           # VolumeEnergyExpression (cpm/energy/volume_expression.py)
    expression_variables: dict[str, float] = field(default_factory=dict)   # its <Variable> constants


@dataclass
class SurfaceParams:
    mode: str                                  # "global" | "by_type" | "by_cell"
    target: float = 0.0
    lambda_: float = 0.0
    by_type: dict[int, tuple[float, float]] = field(default_factory=dict)
    scale: float = 1.0                         # ScaleSurface
    neighbor_order: Optional[int] = None       # Surface's NeighborOrder child (None = SurfaceTracker default)
    expression: Optional[str] = None           # SurfaceEnergyExpression (cpm/energy/surface_expression.py)
    expression_variables: dict[str, float] = field(default_factory=dict)


@dataclass
class ContactParams:
    energies: dict[tuple[int, int], float] = field(default_factory=dict)  # symmetric: both (a,b) and (b,a) present
    neighbor_order: int = 1                    # resolved from NeighborOrder or Depth
    depth: Optional[float] = None
    weight_by_distance: bool = False
    missing_pairs: list[tuple[int, int]] = field(default_factory=list)    # type pairs not listed (energy 0), for the one warning


@dataclass
class ContactInternalParams:
    """ContactInternal: J between two cells of one cluster (compartments of one cell)."""
    energies: dict[tuple[int, int], float] = field(default_factory=dict)  # symmetric
    neighbor_order: int = 1
    depth: Optional[float] = None
    weight_by_distance: bool = False


@dataclass
class ContactCompartmentParams:
    """ContactCompartment: ``energies`` between cells of different clusters (or with Medium),
    ``internal_energies`` between cells of one cluster.  CompuCell3D reads no
    WeightEnergyByDistance for this plugin."""
    energies: dict[tuple[int, int], float] = field(default_factory=dict)
    internal_energies: dict[tuple[int, int], float] = field(default_factory=dict)
    neighbor_order: int = 1
    depth: Optional[float] = None
    missing_pairs: list[tuple[int, int]] = field(default_factory=list)


@dataclass
class CellOrientationParams:
    lambda_: float = 0.0                       # <LambdaCellOrientation>
    lambda_flex: bool = False                  # per-cell λ from Python (<LambdaFlex/> or no children)
    algorithm: str = "PixelBased"              # or CenterOfMassBased (the energy is 0 either way)


@dataclass
class SurfaceTrackerParams:
    neighbor_order: int = 1


@dataclass
class SecretionParams:
    """The Secretion plugin: its ``<Field>`` secretion (cpm.model.pde_specs.SecretionFieldSpec, XML
    order; run inside the sweep, cpm/pde/fixed.py) and the trackers its FieldSecretor uses."""
    disable_pixel_tracker: bool = False
    disable_boundary_pixel_tracker: bool = False
    fields: tuple = ()


# ---------------------------------------------------------------- initializers (C++ steppables)
@dataclass
class PIFInitializerSpec:
    path: str                                  # resolved absolute path of the PIF file
    source: Source = field(default_factory=Source)
    boxes: list = field(default_factory=list)  # cpm.model.pif.PifBox list, already read and validated


@dataclass
class UniformRegion:
    box_min: tuple[int, int, int]
    box_max: tuple[int, int, int]              # exclusive
    gap: int = 0
    width: int = 1
    types: tuple[int, ...] = ()


@dataclass
class UniformInitializerSpec:
    regions: list[UniformRegion]
    source: Source = field(default_factory=Source)


@dataclass
class BlobRegion:
    center: tuple[int, int, int]
    radius: int
    gap: int = 0
    width: int = 1
    types: tuple[int, ...] = ()


@dataclass
class BlobInitializerSpec:
    regions: list[BlobRegion]
    source: Source = field(default_factory=Source)
    # the legacy form's <CellSortInit>yes</CellSortInit>: each cell, in id order, becomes type 1 or 2
    # with probability 1/2 (CompuCell3D's generator) after the blob is laid out
    cell_sort_init: bool = False
    # the legacy form's <Engulfment> (cpm.model.initializer_specs.Engulfment), applied after CellSortInit
    engulfment: Any = None


@dataclass
class SteppableSpec:
    """A ``<Steppable>`` the engine does not run itself (kept for information and for get_xml_element)."""
    type: str
    frequency: int = 1
    source: Source = field(default_factory=Source)


# ---------------------------------------------------------------- chemical fields (DiffusionSolverFE, Chemotaxis)
BC_PERIODIC, BC_VALUE, BC_DERIVATIVE = "Periodic", "ConstantValue", "ConstantDerivative"


@dataclass
class DiffusionFieldSpec:
    """One ``<DiffusionField>`` of DiffusionSolverFE (type ids resolved; constants as written,
    before CompuCell3D's division by the number of sub-steps)."""
    name: str
    diffusion_constant: float = 0.0            # <DiffusionConstant> / <GlobalDiffusionConstant>
    decay_constant: float = 0.0                # <DecayConstant> / <GlobalDecayConstant>
    diffusion_by_type: dict[int, float] = field(default_factory=dict)   # <DiffusionCoefficient CellType=>
    decay_by_type: dict[int, float] = field(default_factory=dict)       # <DecayCoefficient CellType=>
    delta_x: float = 1.0                       # <DeltaX> (only ConstantDerivative ghost values use it)
    initial_expression: Optional[str] = None   # <InitialConcentrationExpression> (x, y, z), wins over the file
    concentration_file: Optional[str] = None   # <ConcentrationFileName>, resolved path
    initial_points: Any = None                 # (int64[n, 3] x y z, float32[n] values) read from that file
    secretion: dict[int, float] = field(default_factory=dict)           # <Secretion Type=>
    secretion_on_contact: dict[int, dict[int, float]] = field(default_factory=dict)  # type -> {contact type: c}
    constant_concentration: dict[int, float] = field(default_factory=dict)  # <ConstantConcentration Type=>
    uptake: dict[int, tuple[float, float]] = field(default_factory=dict)    # type -> (MaxUptake, RelativeUptakeRate)
    thresholds: Optional[tuple[float, float]] = None   # <ConcentrationThresholds> (min, max)
    bc_kinds: tuple[str, ...] = (BC_PERIODIC,) * 6     # min x, max x, min y, max y, min z, max z
    bc_values: tuple[float, ...] = (0.0,) * 6
    additional_term: Optional[str] = None      # <AdditionalTerm> (ReactionDiffusionSolverFE only)
    source: Source = field(default_factory=Source)


@dataclass
class DiffusionSolverFESpec(SteppableSpec):
    """``<Steppable Type="DiffusionSolverFE">``: the fields it owns and solves, in XML order."""
    fields: list[DiffusionFieldSpec] = field(default_factory=list)


@dataclass
class ReactionDiffusionSolverFESpec(SteppableSpec):
    """``<Steppable Type="ReactionDiffusionSolverFE">``: its fields, in XML order (each with its
    ``additional_term``; the reaction terms may name every field of this solver)."""
    fields: list[DiffusionFieldSpec] = field(default_factory=list)


@dataclass
class ChemotaxisByTypeSpec:
    """One ``<ChemotaxisByType>`` (CompuCell3D's ChemotaxisData; λ and coefficients are float32 there)."""
    type_id: int
    lambda_: float = 0.0
    saturation: float = 0.0                    # SaturationCoef / SaturationLinearCoef / LogScaledCoef
    power: float = 0.0                         # PowerCoef
    formula: str = "SimpleChemotaxisFormula"   # CompuCell3D's formula name
    allow_between_compartments: bool = True    # False with DisallowChemotaxisBetweenCompartments
    towards: tuple[int, ...] = ()              # ChemotactTowards / ChemotactAtInterfaceWith type ids


@dataclass
class ChemicalFieldSpec:
    name: str
    by_type: dict[int, ChemotaxisByTypeSpec] = field(default_factory=dict)
    source: Source = field(default_factory=Source)


@dataclass
class ChemotaxisParams:
    algorithm: str = "merks"                   # merks | regular | reciprocated (<Algorithm>)
    fields: list[ChemicalFieldSpec] = field(default_factory=list)   # <ChemicalField> in XML order


# ---------------------------------------------------------------- the project
@dataclass
class ResourceSpec:
    """One ``<Resource>`` of a ``.cc3d`` file (path resolved)."""
    path: str
    type: Optional[str] = None                 # Type="Python" ...
    module: Optional[str] = None
    origin: Optional[str] = None
    copy: bool = True                          # Copy="No" -> False


@dataclass
class ProjectSpec:
    """A ``.cc3d`` file's content; paths resolved to absolute paths."""
    path: str
    version: Optional[str] = None              # Simulation version="..."
    xml_script: Optional[str] = None
    python_script: Optional[str] = None
    resources: list[str] = field(default_factory=list)
    folder: str = ""                           # the .cc3d file's folder: base of all relative paths
    pif_file: Optional[str] = None             # <PIFFile> (informational; PIFInitializer uses PIFName)
    resource_specs: list[ResourceSpec] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


@dataclass
class ModelSpec:
    potts: PottsSpec
    cell_types: list[CellTypeSpec]
    plugins: list[PluginSpec]                  # XML order, first occurrence of each name only
    initializers: list[Any] = field(default_factory=list)   # PIF/Uniform/Blob specs in XML order
    steppables: list[SteppableSpec] = field(default_factory=list)
    implicit: list[str] = field(default_factory=list)       # trackers loaded as dependencies (VolumeTracker, ...)
    source_file: Optional[str] = None          # the XML file (None for Python-built XML)
    project: Optional[ProjectSpec] = None
    cc3d_version: Optional[str] = None         # effective CompuCell3D version whose semantics apply
    xml_root: Any = None                       # lxml root, for get_xml_element and steering
    warnings: list[str] = field(default_factory=list)
    # every plugin (explicit and implicit) in the order CompuCell3D initialises them:
    # dependencies before the plugin that loads them, extraInit-time ones last
    load_order: list[str] = field(default_factory=list)
    # effective SurfaceTracker neighbour order (Surface's NeighborOrder child or
    # SurfaceTracker's own, whichever CompuCell3D honours; 1 by default)
    surface_tracker_order: int = 1
    # features skipped because they are not implemented (only with allow_not_implemented)
    not_implemented: list[str] = field(default_factory=list)

    # convenience -----------------------------------------------------------
    def plugin(self, name: str) -> Optional[PluginSpec]:
        for p in self.plugins:
            if p.name == name:
                return p
        return None

    def has(self, name: str) -> bool:
        return self.plugin(name) is not None or name in self.implicit

    def type_id(self, name: str) -> int:
        for t in self.cell_types:
            if t.name == name:
                return t.id
        raise KeyError(name)

    @property
    def type_names(self) -> dict[int, str]:
        return {t.id: t.name for t in self.cell_types}


# ---------------------------------------------------------------- LengthConstraint, Connectivity,
# ConnectivityGlobal, ExternalPotential, BoundaryPixelTracker (appended)
@dataclass
class LengthConstraintParams:
    """<LengthEnergyParameters CellType TargetLength LambdaLength [MinorTargetLength]/> rows.

    Per-cell values (setLengthConstraintData) win whenever the cell's lambda is non-zero."""
    by_type: dict[int, tuple[float, float, float]] = field(default_factory=dict)  # type -> (target, lambda, minor)


@dataclass
class ConnectivityParams:
    """The 2D local Connectivity energy: <Penalty> (required before CompuCell3D 4.7, ignored from 4.7)."""
    penalty: Optional[float] = None
    override: Optional[float] = None           # explicit penalty (API/CLI): wins over the version rule


@dataclass
class ConnectivityGlobalParams:
    """Hard connectivity constraint.  ``by_type``: type -> |Penalty| (ConnectivityOn gives 1.0);
    a non-zero entry switches the constraint on for that type (per-cell ``connectivityOn`` too)."""
    fast: bool = False                         # <FastAlgorithm/>: local check around the pixel
    by_type: dict[int, float] = field(default_factory=dict)
    do_not_precheck: bool = False              # <DoNotPrecheckConnectivity/> (legacy algorithm only)


@dataclass
class ExternalPotentialParams:
    mode: str = "by_cell"                      # "global" | "by_type" | "by_cell"
    algorithm: str = "PixelBased"              # "PixelBased" | "CenterOfMassBased"
    lambda_: tuple[float, float, float] = (0.0, 0.0, 0.0)                   # global mode
    by_type: dict[int, tuple[float, float, float]] = field(default_factory=dict)


@dataclass
class BoundaryPixelTrackerParams:
    neighbor_order: int = 1
    depth: Optional[float] = None              # <Depth> (wins over NeighborOrder in CompuCell3D)
    extra_orders: tuple[int, ...] = ()         # <ExtraBoundary NeighborOrder=.../>


# ---------------------------------------------------------------- FocalPointPlasticity (§4.5)
@dataclass
class FPPPairParams:
    """One ``<Parameters>``/``<InternalParameters Type1= Type2=>`` entry (CompuCell3D stores them as float32)."""
    lambda_: float = 0.0                       # <Lambda>
    activation_energy: float = 0.0             # <ActivationEnergy>
    target_distance: float = 0.0               # <TargetDistance>
    max_distance: float = 100000.0             # <MaxDistance>
    max_junctions: int = 0                     # <MaxNumberOfJunctions> (its NeighborOrder attribute is ignored)


@dataclass
class FocalPointPlasticityParams:
    local: bool = False                        # <Local/>: energy from per-link λ, L0
    neighbor_order: int = 1                    # plugin-level <NeighborOrder>: shell scanned for partners
    pairs: dict[tuple[int, int], FPPPairParams] = field(default_factory=dict)           # symmetric
    internal_pairs: dict[tuple[int, int], FPPPairParams] = field(default_factory=dict)  # same cluster, symmetric
    max_total_links: dict[int, int] = field(default_factory=dict)            # <MaxTotalNumberOfLinks CellType=>
    internal_max_total_links: dict[int, int] = field(default_factory=dict)   # <InternalMaxTotalNumberOfLinks>
    law_expression: Optional[str] = None       # <LinkConstituentLaw><Expression> (variables Lambda, Length, TargetLength)
    law_variables: dict[str, float] = field(default_factory=dict)            # its <Variable Name= Value=/>


# ---------------------------------------------------------------- AdhesionFlex, ContactLocalProduct,
# ContactMultiCad: contact energies from per-cell molecule levels
@dataclass
class AdhesionFlexParams:
    """AdhesionFlex: J(σ, σ') = −Σ_ij F(d_σ[i], d_σ'[j]) · B[i][j] per neighbour pair."""
    molecules: list[str] = field(default_factory=list)          # <AdhesionMolecule> names = index order
    densities: dict[int, list[float]] = field(default_factory=dict)   # type -> density per molecule (listed types)
    binding: dict[tuple[int, int], float] = field(default_factory=dict)  # molecule index pair, symmetric
    formula: str = "min(Molecule1,Molecule2)"  # <BindingFormula><Formula> (variables Molecule1, Molecule2)
    neighbor_order: int = 1
    depth: Optional[float] = None
    weight_by_distance: bool = False


@dataclass
class ContactLocalProductParams:
    """ContactLocalProduct: J = offset − g(c_σ, c_σ') · K(τ, τ') (cell-cell), offset − K(τ, 0) or
    offset − c_σ[1] (cell-Medium, ``medium_local``)."""
    specificity: dict[tuple[int, int], float] = field(default_factory=dict)  # K, symmetric
    function: str = "linear"                   # linear | quadratic | min | custom (the effective one)
    medium_local: bool = False                 # UseMediumLocal, where CompuCell3D honours it
    expression: Optional[str] = None           # <CustomFunction><Expression> (function "custom")
    variables: tuple[str, ...] = ("J1", "J2")  # its two <Variable> names: the cell's, the neighbour's c[0]
    energy_offset: float = 0.0                 # <EnergyOffset> (float32 in CompuCell3D)
    neighbor_order: int = 1
    depth: Optional[float] = None
    weight_by_distance: bool = False


@dataclass
class ContactMultiCadParams:
    """ContactMultiCad: J = offset + E(τ, τ') − Σ_ij c_σ[i] c_σ'[j] S[i][j] (cell-cell),
    offset + E(τ, 0) (cell-Medium)."""
    energies: dict[tuple[int, int], float] = field(default_factory=dict)     # <Energy>, symmetric
    cadherins: list[str] = field(default_factory=list)         # sorted names (CompuCell3D's std::set order)
    specificity: dict[tuple[int, int], float] = field(default_factory=dict)  # cadherin index pair, symmetric
    energy_offset: float = 0.0
    neighbor_order: int = 1
    depth: Optional[float] = None
    weight_by_distance: bool = False
    missing_pairs: list[tuple[int, int]] = field(default_factory=list)    # type pairs without <Energy> (0)


# ---------------------------------------------------------------- ImplicitMotility, BiasVectorSteppable
@dataclass
class ImplicitMotilityParams:
    """ImplicitMotility: ΔE = −λ·(unit COM displacement)·biasVec for the old and the new cell.

    ``mode`` "by_type" when any <MotilityEnergyParameters> is given (types not listed get λ = 0),
    else "by_cell" (each cell's ``lambdaMotility``)."""
    mode: str = "by_cell"                      # "by_type" | "by_cell"
    by_type: dict[int, float] = field(default_factory=dict)   # type id -> LambdaMotility


@dataclass
class BiasVectorSteppableSpec(SteppableSpec):
    """``<Steppable Type="BiasVectorSteppable">`` (or the one ImplicitMotility loads, ``implicit``):
    the bias vectors' update rule, run after every sweep.  ``bias_type`` as written in
    ``<BiasChange Type>`` lower-cased ("white" without it); "manual" and "custom" update as
    "white" (CompuCell3D's placeholders).  ``alpha``: persistent Alpha per type (others 0)."""
    type: str = "BiasVectorSteppable"
    bias_type: str = "white"                   # white | persistent | manual | custom
    alpha: dict[int, float] = field(default_factory=dict)
    implicit: bool = False                     # loaded by ImplicitMotility, not declared in the XML
