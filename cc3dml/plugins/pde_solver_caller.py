"""<Plugin Name="PDESolverCaller">: extra PDE solver steps inside each Metropolis sweep.

    <Plugin Name="PDESolverCaller">
        <CallPDE PDESolverName="FlexibleDiffusionSolverFE" ExtraTimesPerMC="8"/>
    </Plugin>

Each ``<CallPDE>`` makes CompuCell3D's Potts call that solver's step ``ExtraTimesPerMC`` times
per MCS, at evenly spaced copy attempts (cpm/pde/fixed.py), besides its regular call after the
sweep.  The solver is found by its steppable type; it must be declared in the model.
"""
from __future__ import annotations

from cpm.model.pde_specs import CallPDE, PDESolverCallerParams
from .base import ElementParser
from .diffusion_solver_fe import PDE_SOLVERS


def parse(el, ctx):
    ctx.check_children(el, ("CallPDE",), "the PDESolverCaller plugin")
    root = el.getparent()
    declared = [c.get("Type") for c in root if getattr(c, "tag", None) == "Steppable"] if root is not None else []
    calls = []
    for e in ctx.children(el, "CallPDE"):
        name = ctx.attr(e, "PDESolverName")
        n = ctx.int_attr(e, "ExtraTimesPerMC", unsigned=True)
        if name is None or n is None:
            continue
        if name not in declared:
            ctx.error(e, f"PDESolverCaller calls {name!r}, which the model does not declare",
                      f"declared PDE solvers: {', '.join(t for t in declared if t in PDE_SOLVERS) or 'none'}")
            continue
        if n == 0:
            ctx.warn(e, f"ExtraTimesPerMC=0: PDESolverCaller never calls {name}")
        calls.append(CallPDE(name, n))
    if not calls:
        ctx.warn(el, "PDESolverCaller calls no solver: it has no effect")
    return PDESolverCallerParams(calls=tuple(calls))


PARSERS = [ElementParser(name="PDESolverCaller", parse=parse,
                         summary="extra PDE solver steps inside each sweep (CompuCell3D fixed stepper)")]
