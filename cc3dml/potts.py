"""The <Potts> section (cc3d-semantics §1.2-1.3, §2.5-2.7, §6.1).

Read as CompuCell3D's ``Simulator::initializePottsCC3D`` does: the first occurrence of
each element counts, Boundary_* is ``Periodic`` only when written exactly so, a
Boundary_* element for an axis of size 1 is an error, NeighborOrder wins over
FlipNeighborMaxDistance, a global FluctuationAmplitude replaces Temperature.
"""
from __future__ import annotations

from typing import Optional

from .context import ParseContext
from cpm.model.errors import did_you_mean
from cpm.model.spec import PottsSpec

KNOWN = (
    "Dimensions", "Steps", "Temperature", "FluctuationAmplitude", "CellMotility",
    "FluctuationAmplitudeFunctionName", "NeighborOrder", "FlipNeighborMaxDistance", "Flip2DimRatio",
    "Boundary_x", "Boundary_y", "Boundary_z", "RandomSeed", "RandomNumberGenerator", "Offset",
    "KBoltzman", "AcceptanceFunctionName", "CustomAcceptanceFunction", "MetropolisAlgorithm",
    "TestOutputGenerate", "TestRun", "DebugOutputFrequency", "LatticeType", "DimensionType",
    "Anneal", "EnergyFunctionCalculator", "Shape", "Depth",
)
FLUCT_FUNCTIONS = ("Min", "Max", "ArithmeticAverage")
ACCEPTANCE_FUNCTIONS = ("Boltzmann", "FirstOrderExpansion")
RNG_NAMES = ("MersenneTwister", "Legacy")
ALGORITHMS = ("Fast", "List", "BoundaryWalker")
ACCEPTANCE_VARIABLES = ("T", "DeltaE")      # CustomAcceptanceFunction's run-time variables, in order


def parse_dimensions(el, ctx: ParseContext) -> Optional[tuple[int, int, int]]:
    d = ctx.first(el, "Dimensions")
    if d is None:
        ctx.error(el, "<Potts> needs <Dimensions x= y= z=/>", 'add <Dimensions x="100" y="100" z="1"/>')
        return None
    vals = []
    ok = True
    for a in ("x", "y", "z"):
        raw = d.get(a)
        if raw is None:
            ctx.error(d, f"<Dimensions> needs the attribute {a}=", f'write {a}="1" for a flat axis' if a == "z" else None)
            ok = False
            continue
        v = ctx._int(d, raw, f"Dimensions {a}", unsigned=False, minimum=None)
        if v is None:
            ok = False
            continue
        if v <= 0:
            ctx.error(d, f"Dimensions {a} must be a positive integer, got {v}",
                      "use 1 for a flat axis (z=\"1\" for a 2D model)")
            ok = False
            continue
        vals.append(v)
    return tuple(vals) if ok else None  # type: ignore[return-value]


def parse_custom_acceptance(el, ctx: ParseContext):
    """<CustomAcceptanceFunction><Expression>exp(-DeltaE/T)</Expression> [<Variable Name Value/>]:
    CompuCell3D's ExpressionEvaluatorDepot over T (the attempt's temperature) and DeltaE."""
    from cpm.model.expr import LawError, compile_law
    from cpm.model.spec import CustomAcceptanceSpec
    ctx.check_children(el, ("Expression", "Variable", "BuiltinVariable"), "<CustomAcceptanceFunction>")
    for b in ctx.children(el, "BuiltinVariable"):
        ctx.not_implemented(b, "CustomAcceptanceFunction BuiltinVariable",
                            "<BuiltinVariable> (an alias of T or DeltaE) is not supported yet",
                            "write T and DeltaE in the expression")
    variables: dict[str, float] = {}
    for v in ctx.children(el, "Variable"):
        name = ctx.attr(v, "Name")
        val = ctx.float_attr(v, "Value")
        if name is None or val is None:
            continue
        if name in ACCEPTANCE_VARIABLES:
            ctx.error(v, f'<Variable Name="{name}"> redefines a built-in variable',
                      "T and DeltaE are set for every copy attempt; choose another name")
            continue
        variables[name] = val
    expr_el = ctx.first(el, "Expression")
    if expr_el is None:
        ctx.error(el, "<CustomAcceptanceFunction> needs an <Expression>",
                  "e.g. <Expression>exp(-DeltaE/T)</Expression>")
        return None
    text = ctx.text(expr_el).strip()
    try:
        compile_law(text, variables, builtins=ACCEPTANCE_VARIABLES, where="CustomAcceptanceFunction",
                    example="exp(-DeltaE/T)")
    except LawError as err:
        ctx.error(expr_el, f"CustomAcceptanceFunction: {err.message}", err.hint)
        return None
    return CustomAcceptanceSpec(expression=text, variables=variables)


def parse_potts(el, ctx: ParseContext) -> Optional[PottsSpec]:
    ctx.check_children(el, KNOWN, "<Potts>")
    dim = parse_dimensions(el, ctx)
    ctx.dim = dim
    spec = PottsSpec(dim=dim or (1, 1, 1), source=ctx.src(el))

    def first(tag):
        return ctx.first(el, tag)

    if (e := first("Steps")) is not None:
        v = ctx.int_text(e, unsigned=True)
        if v is not None:
            spec.steps = v
    if (e := first("EnergyFunctionCalculator")) is not None:
        spec.energy_function_calculator = ctx.attr(e, "Type", required=False) or ""
    if (e := first("Anneal")) is not None:
        ctx.int_text(e, unsigned=True)
        ctx.warn(e, "Anneal has no effect when CompuCell3D runs from Python; it is ignored")

    # temperature and fluctuation amplitude ------------------------------------------
    global_fa = False
    by_type_fa = False
    if (fa := first("FluctuationAmplitude")) is not None:
        fap = ctx.children(fa, "FluctuationAmplitudeParameters")
        if fap:
            by_type_fa = True
            for p in fap:
                tid = ctx.type_id(p, ctx.attr(p, "CellType"))
                v = ctx.float_attr(p, "FluctuationAmplitude")
                if tid is not None and v is not None:
                    spec.fluctuation_by_type[tid] = v
        else:
            v = ctx.float_text(fa, "FluctuationAmplitude")
            if v is not None:
                spec.temperature = v
                global_fa = True
    if (t := first("Temperature")) is not None:
        if global_fa:
            ctx.warn(t, "Temperature is ignored because a global FluctuationAmplitude is given")
            ctx.float_text(t, "Temperature")
        else:
            v = ctx.float_text(t, "Temperature")
            if v is not None:
                spec.temperature = v
    if (cm := first("CellMotility")) is not None:
        mps = ctx.children(cm, "MotilityParameters")
        if by_type_fa:
            ctx.warn(cm, "CellMotility is ignored because FluctuationAmplitudeParameters are given")
        else:
            for p in mps:
                tid = ctx.type_id(p, ctx.attr(p, "CellType"))
                v = ctx.float_attr(p, "Motility")
                if tid is not None and v is not None:
                    spec.fluctuation_by_type[tid] = v
    if (e := first("FluctuationAmplitudeFunctionName")) is not None:
        name = ctx.text(e).strip()
        if name in FLUCT_FUNCTIONS:
            spec.fluctuation_function = name
        else:
            ctx.warn(e, f"unknown FluctuationAmplitudeFunctionName '{name}': CompuCell3D uses Min",
                     did_you_mean(name, FLUCT_FUNCTIONS))

    # neighbourhood ---------------------------------------------------------------
    no_el = first("NeighborOrder")
    fd_el = first("FlipNeighborMaxDistance")
    if fd_el is not None:
        d = ctx.float_text(fd_el, "FlipNeighborMaxDistance", positive=True)
        spec.flip_neighbor_max_distance = d
        n = ctx.order_from_distance(fd_el, d, "FlipNeighborMaxDistance")
        if n is not None and no_el is None:
            spec.neighbor_order = n
        if no_el is not None:
            ctx.warn(fd_el, "FlipNeighborMaxDistance is ignored because NeighborOrder is given "
                            "(CompuCell3D uses NeighborOrder)")
    if no_el is not None:
        n = ctx.int_text(no_el, "NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            spec.neighbor_order = n
    if (e := first("Flip2DimRatio")) is not None:
        v = ctx.float_text(e, "Flip2DimRatio")
        if v is not None:
            if v < 0:
                ctx.error(e, f"Flip2DimRatio must be >= 0, got {v:g}",
                          "it is the number of copy attempts per lattice site per MCS; 1 is the usual value")
            else:
                if v == 0:
                    ctx.warn(e, "Flip2DimRatio 0: no copy attempts, the cells never move (as in CompuCell3D; "
                                "used for field-only simulations)")
                spec.flip2dim_ratio = v

    # boundaries --------------------------------------------------------------------
    bounds = list(spec.boundary)
    for i, axis in enumerate("xyz"):
        b = first(f"Boundary_{axis}")
        if b is None:
            continue
        text = ctx.text(b).strip()
        if dim is not None and dim[i] == 1:
            ctx.error(b, f"Boundary_{axis} is given but the lattice {axis}-dimension is 1",
                      f"remove <Boundary_{axis}> (CompuCell3D rejects it for a flat axis)")
            continue
        if text == "Periodic":
            bounds[i] = "Periodic"
        else:
            bounds[i] = "NoFlux"
            if text != "NoFlux":
                if text.lower() == "periodic":
                    msg = (f"Boundary_{axis} '{text}' is not 'Periodic' (the comparison is "
                           f"case-sensitive): CompuCell3D treats it as NoFlux")
                else:
                    msg = f"Boundary_{axis} '{text}' is neither Periodic nor NoFlux: treated as NoFlux"
                ctx.warn(b, msg, "write Periodic or NoFlux")
    spec.boundary = tuple(bounds)  # type: ignore[assignment]

    # random numbers ----------------------------------------------------------------
    if (e := first("RandomSeed")) is not None:
        v = ctx.int_text(e, "RandomSeed", unsigned=True)
        if v is not None:
            spec.random_seed = v
    if (e := first("RandomNumberGenerator")) is not None:
        name = e.get("Name")
        if name is None:
            ctx.warn(e, "RandomNumberGenerator without Name= is ignored (MersenneTwister is used)")
        elif name in RNG_NAMES:
            spec.rng_name = name
        else:
            ctx.warn(e, f"unknown RandomNumberGenerator '{name}': CompuCell3D uses MersenneTwister",
                     did_you_mean(name, RNG_NAMES))

    # acceptance --------------------------------------------------------------------
    if (e := first("Offset")) is not None:
        v = ctx.float_text(e, "Offset")
        if v is not None:
            spec.offset = v
    if (e := first("KBoltzman")) is not None:
        v = ctx.float_text(e, "KBoltzman")
        if v is not None:
            if v <= 0:
                ctx.error(e, f"KBoltzman must be > 0, got {v:g}", "the acceptance divides by KBoltzman*T")
            else:
                spec.k_boltzmann = v
    if (e := first("AcceptanceFunctionName")) is not None:
        name = ctx.text(e).strip()
        if name in ACCEPTANCE_FUNCTIONS:
            spec.acceptance_function = name
        else:
            ctx.warn(e, f"unknown AcceptanceFunctionName '{name}': CompuCell3D uses the default (Boltzmann)",
                     did_you_mean(name, ACCEPTANCE_FUNCTIONS))
    if (e := first("CustomAcceptanceFunction")) is not None:
        spec.custom_acceptance = parse_custom_acceptance(e, ctx)

    # algorithm and lattice -----------------------------------------------------------
    if (e := first("MetropolisAlgorithm")) is not None:
        name = ctx.text(e).strip()
        if name == "Fast":
            spec.metropolis_algorithm = name
        elif name in ALGORITHMS:
            spec.metropolis_algorithm = name
            ctx.not_implemented(e, f"MetropolisAlgorithm {name}",
                                f"MetropolisAlgorithm {name} is not implemented yet (only Fast is)",
                                "remove <MetropolisAlgorithm> to use Fast")
        else:
            ctx.error(e, f"unknown MetropolisAlgorithm '{name}'", did_you_mean(name, ALGORITHMS))
    if (e := first("LatticeType")) is not None:
        name = ctx.text(e).strip()
        if name.lower() == "hexagonal":
            spec.lattice_type = "Hexagonal"         # cpm/hex_lattice.py (what runs there: cpm/hex_support.py)
        elif name.lower() != "square":
            ctx.warn(e, f"unknown LatticeType '{name}': CompuCell3D uses the square lattice",
                     did_you_mean(name, ("Square", "Hexagonal")))
    if (e := first("DimensionType")) is not None:
        name = ctx.text(e).strip()
        if name == "2.5D":
            ctx.not_implemented(e, "DimensionType 2.5D")
    if (e := first("Shape")) is not None:
        ctx.not_implemented(e, "Potts Shape", "<Shape> (irregular lattices) is not implemented yet")

    # test / debug flags ------------------------------------------------------------
    spec.test_output_generate = first("TestOutputGenerate") is not None
    spec.test_run = first("TestRun") is not None
    if (e := first("DebugOutputFrequency")) is not None:
        v = _debug_frequency(e, ctx)
        if v is not None:
            spec.debug_output_frequency = v
    return spec if dim is not None else None


def parse_metadata(el, ctx: ParseContext, potts: Optional[PottsSpec]) -> None:
    ctx.check_children(el, ("NumberOfProcessors", "VirtualProcessingUnits", "DebugOutputFrequency",
                            "NonParallelModule", "MCSConversionFactor", "VoxelConversionFactor"),
                       "<Metadata>")
    e = ctx.first(el, "NumberOfProcessors")
    if e is not None:
        n = ctx.int_text(e, unsigned=True)
        if n is not None and n > 1:
            ctx.warn(e, f"NumberOfProcessors {n}: this simulator runs the Metropolis sweep on one "
                        f"thread (CompuCell3D's checkerboard order is not reproduced)")
    e = ctx.first(el, "DebugOutputFrequency")
    if e is not None:
        v = _debug_frequency(e, ctx)
        if v is not None and potts is not None:
            potts.debug_output_frequency = v


def _debug_frequency(e, ctx: ParseContext) -> Optional[int]:
    """DebugOutputFrequency: CompuCell3D reads an unsigned number, so a negative one (demos
    write -1) wraps to 'never'; 0 here means no debug output either."""
    v = ctx.int_text(e)
    if v is not None and v < 0:
        ctx.warn(e, f"DebugOutputFrequency {v}: CompuCell3D reads it as unsigned (no debug output); ignored")
        return 0
    return v


__all__ = ["parse_potts", "parse_metadata"]
