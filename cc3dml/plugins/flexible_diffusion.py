"""CompuCell3D's older PDE solvers: FlexibleDiffusionSolverFE, FastDiffusionSolver2DFE,
FlexibleDiffusionSolverADE and KernelDiffusionSolver (plus the OpenCL DiffusionSolverFE, which
runs on the CPU DiffusionSolverFE).

All read DiffusionSolverFE's ``<DiffusionField>`` layout (``parse_solver``, same reading rules);
unlike DiffusionSolverFE they use the global constants only, and these DiffusionData elements:

    <DeltaT>, <DeltaX>            the diffusion step is D·DeltaT/DeltaX² per call, decay k·DeltaT
    <ExtraTimesPerMCS>            diffusion steps per MCS = 1 + n (FE and Fast2D)
    <DoNotDiffuseTo>T</..>        sites of T keep their value (decay only), neighbours of T skipped
    <DoNotDecayIn>T</..>          no decay in T
    <CouplingTerm InteractingFieldName= CouplingCoefficient=/>   + a·c·c_other (FE, ADE)
    KernelDiffusionSolver: <Kernel>n</Kernel> (neighbour order), <CoarseGrainFactor>

What each solver does with them is in its engine module (cpm/pde/flexible_fe.py, ade.py,
kernel_diffusion.py).  Elements a solver reads but never applies get a warning saying so.
"""
from __future__ import annotations

from cpm.model.pde_specs import ADE, FAST_2D, FLEXIBLE_FE, KERNEL, FlexFieldData, FlexibleSolverSpec
from cpm.model.spec import DiffusionSolverFESpec
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser
from .diffusion_solver_fe import DIFFUSION_SOLVER_FE, KNOWN as FE_KNOWN, SolverDialect, parse_solver

_USER_FUNCS = ("CallUserFuncs", "CFunc", "FuncName", "FieldDependencies")


def _unused(name, extra=()):
    out = {t: (f"CompuCell3D's {name} ignores user functions", None) for t in _USER_FUNCS}
    out["AdditionalTerm"] = (f"CompuCell3D's {name} ignores AdditionalTerm",
                             'reaction terms need <Steppable Type="ReactionDiffusionSolverFE">')
    for tag, why in extra:
        out[tag] = (why, None)
    return out


DIALECTS = {
    FLEXIBLE_FE: SolverDialect(
        name=FLEXIBLE_FE, known=("DiffusionField", "Serialize", "ReadFromFile", "AutoscaleDiffusion"),
        unused=_unused(FLEXIBLE_FE),
        delta_x_note="DeltaX divides the diffusion step (D·DeltaT/DeltaX²) in FlexibleDiffusionSolverFE"),
    FAST_2D: SolverDialect(
        name=FAST_2D, known=("DiffusionField", "Serialize", "ReadFromFile"),
        unused=_unused(FAST_2D, [
            ("DoNotDiffuseTo", "CompuCell3D's FastDiffusionSolver2DFE reads DoNotDiffuseTo but never uses it"),
            ("CouplingTerm", "CompuCell3D's FastDiffusionSolver2DFE reads CouplingTerm but never applies it"),
            ("ConcentrationThresholds",
             "CompuCell3D's FastDiffusionSolver2DFE reads ConcentrationThresholds but never applies them")]),
        delta_x_note="DeltaX divides the diffusion step (D·DeltaT/DeltaX²) in FastDiffusionSolver2DFE"),
    ADE: SolverDialect(
        name=ADE, known=("DiffusionField", "Serialize", "ReadFromFile"),
        unused=_unused(ADE, [
            ("ExtraTimesPerMCS", "CompuCell3D's FlexibleDiffusionSolverADE makes one step per MCS: "
                                 "ExtraTimesPerMCS has no effect"),
            ("InitialConcentrationExpression",
             "CompuCell3D's FlexibleDiffusionSolverADE does not use InitialConcentrationExpression")]),
        delta_x_note="DeltaX divides the diffusion step (D·DeltaT/DeltaX²) in FlexibleDiffusionSolverADE"),
    KERNEL: SolverDialect(
        name=KERNEL, known=("DiffusionField", "Serialize", "ReadFromFile"),
        unused=_unused(KERNEL, [
            (t, f"CompuCell3D's KernelDiffusionSolver reads {t} but never uses it")
            for t in ("DeltaT", "DeltaX", "ExtraTimesPerMCS", "DoNotDiffuseTo", "DoNotDecayIn", "CouplingTerm",
                      "ConcentrationThresholds")]),
        delta_x_note="", field_known=("Kernel", "CoarseGrainFactor")),
}
ENGINES = {
    FLEXIBLE_FE: "cpm.pde.flexible_fe:FlexibleDiffusionSolverFE",
    FAST_2D: "cpm.pde.flexible_fe:FastDiffusionSolver2DFE",
    ADE: "cpm.pde.ade:FlexibleDiffusionSolverADE",
    KERNEL: "cpm.pde.kernel_diffusion:KernelDiffusionSolver",
}


def _type_set(ctx, data, tag, fs_name):
    out = set()
    for e in ctx.children(data, tag):
        name = ctx.text(e).strip()
        t = ctx.type_id(e, name)
        if t is not None:
            out.add(t)
    return frozenset(out)


def _flex_data(ctx, fe, fs, solver, names) -> FlexFieldData:
    d = FlexFieldData(detailed_bc=ctx.first(fe, "BoundaryConditions", warn_repeats=False) is not None)
    data = ctx.first(fe, "DiffusionData", warn_repeats=False)
    unused = DIALECTS[solver].unused
    if data is None:
        return d
    for tag, attr in (("DeltaT", "delta_t"), ("DeltaX", "delta_x")):
        e = ctx.first(data, tag, warn_repeats=False)
        if e is not None and tag not in unused:
            v = ctx.float_text(e, f"{tag} of field {fs.name}", positive=True)
            if v is not None:
                setattr(d, attr, v)
    e = ctx.first(data, "ExtraTimesPerMCS", warn_repeats=False)
    if e is not None and "ExtraTimesPerMCS" not in unused:
        v = ctx.int_text(e, f"ExtraTimesPerMCS of field {fs.name}", unsigned=True)
        if v is not None:
            d.extra_times = v
    if "DoNotDiffuseTo" not in unused:
        d.do_not_diffuse_to = _type_set(ctx, data, "DoNotDiffuseTo", fs.name)
    if "DoNotDecayIn" not in unused:
        d.do_not_decay_in = _type_set(ctx, data, "DoNotDecayIn", fs.name)
    if "CouplingTerm" not in unused:
        coupling = []
        for e in ctx.children(data, "CouplingTerm"):
            other = e.get("InteractingFieldName", "")
            coef = ctx.float_attr(e, "CouplingCoefficient", required=False, default=0.0)
            if other not in names:
                ctx.warn(e, f"CouplingTerm of field {fs.name}: {other!r} is not a field of this {solver}: "
                            "CompuCell3D drops the term", f"fields of this solver: {', '.join(names)}")
                continue
            if coef is not None:
                coupling.append((other, coef))
        d.coupling = tuple(coupling)
    for tag in ("DiffusionCoefficient", "DecayCoefficient"):
        e = ctx.first(data, tag, warn_repeats=False)
        if e is not None:
            ctx.warn(e, f"CompuCell3D's {solver} uses only the global constants: <{tag} CellType=...> is ignored",
                     'per-type coefficients need <Steppable Type="DiffusionSolverFE">')
    return d


def _kernel_data(ctx, fe, fs, d: FlexFieldData, dim) -> None:
    e = ctx.first(fe, "Kernel")
    if e is None:
        ctx.error(fe, f"KernelDiffusionSolver field {fs.name} has no <Kernel>",
                  "give the neighbour order of the kernel, e.g. <Kernel>4</Kernel>")
    else:
        d.kernel = ctx.int_text(e, f"Kernel of field {fs.name}", minimum=1)
    e = ctx.first(fe, "CoarseGrainFactor")
    if e is not None:
        v = ctx.int_text(e, f"CoarseGrainFactor of field {fs.name}", minimum=1)
        if v is not None:
            d.coarse_grain = v
    if dim is not None and d.coarse_grain > 1:
        bad = [n for n in dim if n != 1 and n % d.coarse_grain]
        if bad:
            ctx.error(e, f"CoarseGrainFactor {d.coarse_grain} does not divide the lattice {tuple(dim)}: "
                         "CompuCell3D stops ('DIMENSIONS OF THE LATTICE ARE INCOMPATIBLE WITH COARSE "
                         "GRAINING FACTOR')", "choose a factor that divides every dimension longer than 1")


def parse_flexible(solver):
    def parse(el, ctx):
        spec, pairs = parse_solver(el, ctx, DIALECTS[solver], FlexibleSolverSpec)
        spec.pde_engine = ENGINES[solver]
        names = [fs.name for _, fs in pairs]
        if solver == FAST_2D and ctx.dim is not None and ctx.dim[2] != 1:
            ctx.error(el, f"FastDiffusionSolver2DFE needs a lattice with z = 1, got {tuple(ctx.dim)} (CompuCell3D "
                          "stops)", 'use <Steppable Type="FlexibleDiffusionSolverFE"> in 3D')
        for fe, fs in pairs:
            d = _flex_data(ctx, fe, fs, solver, names)
            if solver == KERNEL:
                _kernel_data(ctx, fe, fs, d, ctx.dim)
            if solver == ADE:
                bc = ctx.first(fe, "BoundaryConditions", warn_repeats=False)
                if bc is not None:
                    ctx.warn(bc, "CompuCell3D's FlexibleDiffusionSolverADE ignores <BoundaryConditions>: its "
                                 "boundaries follow the Potts boundary (Periodic, else no flux)")
                if fs.concentration_file:
                    ctx.warn(fe, "CompuCell3D 4.8's FlexibleDiffusionSolverADE stops with 'Could not open chemical "
                                 "concentration file' when the ConcentrationFileName exists (its test is inverted); "
                                 "cpm reads the file")
            if solver == KERNEL and d.detailed_bc:
                ctx.warn(fe, "CompuCell3D's KernelDiffusionSolver ignores <BoundaryConditions>: the kernel wraps "
                             "around periodic Potts axes and is cut at the others")
            if solver == FAST_2D and fs.diffusion_constant * d.delta_t / d.delta_x ** 2 > 0.25:
                ctx.warn(fe, f"field {fs.name}: D·DeltaT/DeltaX² = "
                             f"{fs.diffusion_constant * d.delta_t / d.delta_x ** 2:g} > 0.25: the explicit 2D "
                             "scheme is unstable", "raise ExtraTimesPerMCS and lower the constant accordingly")
            spec.flex.append(d)
        return spec
    return parse


def parse_opencl(el, ctx):
    """DiffusionSolverFE_OpenCL: DiffusionSolverFE's XML and discretisation, solved on the CPU."""
    gpu = [t for t in ("GPUDeviceIndex", "GPUBlockSize") if ctx.first(el, t, warn_repeats=False) is not None]
    dialect = SolverDialect(name="DiffusionSolverFE_OpenCL", known=FE_KNOWN + ("GPUDeviceIndex", "GPUBlockSize"),
                            unused=DIFFUSION_SOLVER_FE.unused, delta_x_note=DIFFUSION_SOLVER_FE.delta_x_note)
    spec, _ = parse_solver(el, ctx, dialect, DiffusionSolverFESpec)
    if gpu:
        ctx.warn(ctx.first(el, gpu[0], warn_repeats=False), f"<{gpu[0]}> is ignored: the solver runs on the CPU")
    return spec


PARSERS = [
    ElementParser(name=FLEXIBLE_FE, kind=STEPPABLE, parse=parse_flexible(FLEXIBLE_FE), role=ROLE_STEPPABLE,
                  summary="chemical fields: explicit diffusion with DeltaT/DeltaX, DoNotDiffuseTo, coupling"),
    ElementParser(name=FAST_2D, kind=STEPPABLE, parse=parse_flexible(FAST_2D), role=ROLE_STEPPABLE,
                  summary="chemical fields: explicit 2D diffusion (5-point stencil)"),
    ElementParser(name=ADE, kind=STEPPABLE, parse=parse_flexible(ADE), role=ROLE_STEPPABLE,
                  summary="chemical fields: alternating-direction explicit (Saul'yev) diffusion"),
    ElementParser(name=KERNEL, kind=STEPPABLE, parse=parse_flexible(KERNEL), role=ROLE_STEPPABLE,
                  summary="chemical fields: diffusion by a Gaussian kernel over a neighbour shell"),
    ElementParser(name="DiffusionSolverFE_OpenCL", kind=STEPPABLE, parse=parse_opencl, role=ROLE_STEPPABLE,
                  summary="DiffusionSolverFE's discretisation on the CPU (the OpenCL solver's stand-in)"),
]
