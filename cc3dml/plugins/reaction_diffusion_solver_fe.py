"""<Steppable Type="ReactionDiffusionSolverFE">: DiffusionSolverFE's fields plus reaction terms.

    <DiffusionField [Name="F"]>          as DiffusionSolverFE's (DiffusionData, SecretionData,
        <DiffusionData>                  BoundaryConditions; the same reading rules), and
            <AdditionalTerm>F-F*F*F/3+0.3-H</AdditionalTerm>
        </DiffusionData>
    </DiffusionField>

``<AdditionalTerm>`` is a muParser expression (``^``, comparisons, ``c ? a : b``, math
functions, ``_pi``/``_e``) in ``CellType`` (the site's type id), ``x``, ``y``, ``z`` and the
concentrations of every field of this solver; it is compiled here (file:line errors) and
evaluated per site in compiled code (``cpm/pde/reaction_diffusion_fe.py`` says what the
solver does).  Read, as CompuCell3D 4.8 reads it, but without effect there (a warning
each): the steppable's ``DeltaX``, ``DeltaT``, ``ExtraTimesPerMCS``, ``AutoscaleDiffusion``
and ``UseBoxWatcher``; the fields' ``DeltaT``, ``ExtraTimesPerMCS``, ``DoNotDiffuseTo``,
``DoNotDecayIn``, ``CouplingTerm``, ``ConcentrationThresholds`` and
``InitialConcentrationExpression`` (its start() only reads ``ConcentrationFileName``).
``CellTypeVariableName`` cannot rename the variable (CompuCell3D reads it as a number).
"""
from __future__ import annotations

from cpm.model.spec import ReactionDiffusionSolverFESpec
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser
from .diffusion_solver_fe import KNOWN as _FE_KNOWN, UNUSED as _FE_UNUSED, SolverDialect, parse_solver

NAME = "ReactionDiffusionSolverFE"
BUILTINS = ("CellType", "x", "y", "z")          # CompuCell3D's variables before the fields
_IGNORED = "CompuCell3D's ReactionDiffusionSolverFE"
UNUSED = {k: (v[0].replace("CompuCell3D's DiffusionSolverFE (CPU)", _IGNORED)
              .replace("CompuCell3D's DiffusionSolverFE", _IGNORED), v[1])
          for k, v in _FE_UNUSED.items() if k not in ("AdditionalTerm", "DeltaT", "ExtraTimesPerMCS")}
UNUSED.update({
    "DeltaT": ("DeltaT has no effect in ReactionDiffusionSolverFE: its constants are per pixel and per MCS", None),
    "ExtraTimesPerMCS": ("ExtraTimesPerMCS has no effect in ReactionDiffusionSolverFE: the number of sub-steps "
                         "comes from the largest diffusion and decay constants of all its fields", None),
    "ConcentrationThresholds": (f"{_IGNORED} reads ConcentrationThresholds but never applies them", None),
    "InitialConcentrationExpression": (
        f"{_IGNORED} does not use InitialConcentrationExpression (its start() reads only ConcentrationFileName)",
        "give a <ConcentrationFileName>, or set the field in a steppable's start(): self.field.F[:, :, :] = ..."),
})
STEPPABLE_UNUSED = {
    "DeltaX": "the steppable's DeltaX has no effect in CompuCell3D's ReactionDiffusionSolverFE (the constants are "
              "per pixel and MCS)",
    "DeltaT": "the steppable's DeltaT has no effect in CompuCell3D's ReactionDiffusionSolverFE (each MCS is one "
              "time unit, split into equal sub-steps)",
    "ExtraTimesPerMCS": "ExtraTimesPerMCS has no effect in CompuCell3D's ReactionDiffusionSolverFE: the number of "
                        "sub-steps comes from the largest diffusion and decay constants",
    "AutoscaleDiffusion": "CompuCell3D's ReactionDiffusionSolverFE does not read AutoscaleDiffusion (and on a "
                          "square lattice its scaling factor is 1)",
    "UseBoxWatcher": "the steppable's UseBoxWatcher has no effect in CompuCell3D's ReactionDiffusionSolverFE (only "
                     "a field's <DiffusionData><UseBoxWatcher/> would)",
}
DIALECT = SolverDialect(
    name=NAME, known=_FE_KNOWN + tuple(STEPPABLE_UNUSED) + ("CellTypeVariableName",), unused=UNUSED,
    delta_x_note="a field's DeltaX only scales its ConstantDerivative boundary values in CompuCell3D's "
                 "ReactionDiffusionSolverFE (the constants are per pixel and MCS)")


def parse(el, ctx):
    for tag, why in STEPPABLE_UNUSED.items():
        e = ctx.first(el, tag, warn_repeats=False)
        if e is not None:
            ctx.warn(e, f"{why}: ignored, as in CompuCell3D")
    e = ctx.first(el, "CellTypeVariableName", warn_repeats=False)
    if e is not None:
        ctx.not_implemented(e, "ReactionDiffusionSolverFE CellTypeVariableName",
                            "CellTypeVariableName cannot rename the cell-type variable: CompuCell3D reads it "
                            "as a number (getDouble), so the name stays CellType",
                            "remove <CellTypeVariableName> and write CellType in the AdditionalTerm")
    spec, pairs = parse_solver(el, ctx, DIALECT, ReactionDiffusionSolverFESpec)
    names = BUILTINS + tuple(fs.name for _, fs in pairs)
    clash = [n for _, fs in pairs for n in (fs.name,) if n in BUILTINS]
    for fe, fs in pairs:
        if fs.name in clash:
            ctx.error(fe, f"field {fs.name}: the name is also one of the reaction terms' variables "
                          f"({', '.join(BUILTINS)})", "give the field another name")
        data = ctx.first(fe, "DiffusionData", warn_repeats=False)
        term = ctx.first(data, "AdditionalTerm") if data is not None else None
        if term is None:
            continue
        text = "" if term.text is None else term.text.strip()
        if not text:
            continue                       # CompuCell3D: an empty term is "0.0"
        from cpm.model.expr import LawError, compile_vars
        try:
            compile_vars(text, names, where="AdditionalTerm", example=f"0.01*{fs.name}")
        except LawError as err:
            ctx.error(term, f"AdditionalTerm of field {fs.name}: {err.message}", err.hint)
            continue
        fs.additional_term = text
    from cpm.model.diffusion import field_substeps
    if pairs and max(field_substeps(fs, 0.23) for _, fs in pairs) == 0:
        ctx.warn(el, "ReactionDiffusionSolverFE does nothing here: no field diffuses or decays, so CompuCell3D runs "
                     "0 sub-steps per MCS and applies neither secretion nor the AdditionalTerm reactions",
                 "give one field a positive DiffusionConstant or DecayConstant (a type may have "
                 '<DiffusionCoefficient CellType="..">0</DiffusionCoefficient> to stay still)')
    return spec


PARSERS = [ElementParser(name=NAME, kind=STEPPABLE, parse=parse, role=ROLE_STEPPABLE,
                         summary="chemical fields: forward-Euler reaction-diffusion (muParser reaction terms)")]
