"""CustomAcceptanceFunction: the acceptance probability as a user expression (CompuCell3D's
``<Potts><CustomAcceptanceFunction><Expression>`` replacing the Boltzmann function).

For every copy attempt the probability is the muParser expression evaluated with ``T`` = the
attempt's temperature (the fluctuation amplitude of the two cells under the model's
FluctuationAmplitudeFunction, what CompuCell3D passes as ``motility``) and ``DeltaE`` = the
summed ΔE, plus the ``<Variable>`` constants; nothing else of the default function applies
(no Offset, no k_Boltzmann, no T = 0 rule).  The copy is accepted when P ≥ 1 or, otherwise,
when the attempt's ratio draw is < P (a NaN probability rejects), as CompuCell3D.

Not an energy: the object rides along with the terms only to hand the kernel its compiled
expression (``TermKernel.acceptance``: cpm/kernels/compose.py writes this kernel's
``evaluate_at`` with it).  No ΔE column, no generic slot (such a model runs on its specialised
kernel).  The expression is compiled once (cpm/model/expr.py) and evaluated by the project's one
evaluator (cpm/kernels/expr.py).
"""
from __future__ import annotations

import numpy as np

from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot
from cpm.model.expr import compile_law

NAME = "CustomAcceptanceFunction"
VARIABLES = ("T", "DeltaE")                 # run-time variables 0 and 1, CompuCell3D's order


@hot
def accept(dE, T, P):
    """The probability of accepting a copy with energy change dE at temperature T."""
    return evaluate(P[0], P[1], P[2], P[2], T, dE, 0.0)


@hot
def delta(idx, x, y, z, new, old, S, P):
    """No energy (never called: not in the sum)."""
    return 0.0


def compile_acceptance(spec) -> tuple:
    """(code int64[n, 2], consts float64[m], stack float64[d]) of a CustomAcceptanceSpec."""
    prog, consts, depth = compile_law(spec.expression, spec.variables, builtins=VARIABLES,
                                      where="CustomAcceptanceFunction", example="exp(-DeltaE/T)")
    return (np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(list(consts) + [0.0], dtype=np.float64),
            np.zeros(depth + 1, dtype=np.float64))


class CustomAcceptanceTerm(Term):
    name = NAME

    def __init__(self, spec):
        self.spec = spec
        self.P = compile_acceptance(spec)

    def kernel(self, sim) -> TermKernel:
        return TermKernel(NAME, __name__, "delta", self.P, total=None, owner=self, in_sum=False,
                          acceptance="accept")

    def probability(self, dE: float, T: float) -> float:
        """The kernel's probability (Python callers, tests)."""
        return float(accept(float(dE), float(T), self.P))


def custom_acceptance_term(potts):
    """The term of the model's ``<CustomAcceptanceFunction>``, or None when it has none."""
    spec = potts.custom_acceptance
    return None if spec is None else CustomAcceptanceTerm(spec)
