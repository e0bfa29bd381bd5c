"""The one compiled evaluator of muParser programs (cpm/model/expr.py compiles the text).

Every user formula runs here: FocalPointPlasticity's LinkConstituentLaw, AdhesionFlex's
BindingFormula, ContactLocalProduct's CustomFunction, DiffusionSolverFE's initial-concentration
expressions and ReactionDiffusionSolverFE's AdditionalTerm.  A program is rows of
``(opcode, argument)`` in postfix order with the opcodes of :mod:`cpm.model.expr` (imported
from there: one table).  Variables: ``OP_VAR k`` reads the scalar ``v0``, ``v1``, ``v2`` for
k = 0, 1, 2 and ``vars[k]`` for k >= 3 (callers with at most three variables pass an empty
``vars``, e.g. ``stack``; ReactionDiffusionSolverFE passes its whole variable array and its
first three entries as the scalars).  Arithmetic is double, as muParser's; ``stack`` is the
caller's scratch of the program's depth (cpm.model.expr.compile_law).
"""
from __future__ import annotations

import math

import numpy as np

from cpm.kernels.jit import hot
from cpm.model.expr import (OP_ADD, OP_AVG, OP_CONST, OP_DIV, OP_EQ, OP_F1, OP_F2, OP_GE, OP_GT, OP_LE, OP_LT,
                            OP_MAX, OP_MIN, OP_MUL, OP_NEG, OP_POW, OP_SEL, OP_SUB, OP_VAR)

# FUNC1 of cpm.model.expr, in its order: sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh
# log2 log10 log ln exp sqrt sign rint abs (tests/unit/test_expr_evaluator.py checks each against math)


@hot
def _func1(f, v):
    if f == 0:
        return math.sin(v)
    if f == 1:
        return math.cos(v)
    if f == 2:
        return math.tan(v)
    if f == 3:
        return math.asin(v)
    if f == 4:
        return math.acos(v)
    if f == 5:
        return math.atan(v)
    if f == 6:
        return math.sinh(v)
    if f == 7:
        return math.cosh(v)
    if f == 8:
        return math.tanh(v)
    if f == 9:
        return math.asinh(v)
    if f == 10:
        return math.acosh(v)
    if f == 11:
        return math.atanh(v)
    if f == 12:
        return math.log2(v)
    if f == 13:
        return math.log10(v)
    if f == 14 or f == 15:
        return math.log(v)
    if f == 16:
        return math.exp(v)
    if f == 17:
        return math.sqrt(v)
    if f == 18:
        return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)
    if f == 19:
        return np.rint(v)
    return abs(v)


@hot
def evaluate(code, consts, stack, vars, v0, v1, v2):
    """The value (float64) of the postfix program ``code`` (see the module doc for variables)."""
    sp = 0
    for i in range(code.shape[0]):
        op = code[i, 0]
        arg = code[i, 1]
        if op == OP_CONST:
            stack[sp] = consts[arg]
            sp += 1
        elif op == OP_VAR:
            if arg == 0:
                stack[sp] = v0
            elif arg == 1:
                stack[sp] = v1
            elif arg == 2:
                stack[sp] = v2
            else:
                stack[sp] = vars[arg]
            sp += 1
        elif op == OP_NEG:
            stack[sp - 1] = -stack[sp - 1]
        elif op == OP_F1:
            stack[sp - 1] = _func1(arg, stack[sp - 1])
        elif op == OP_F2:
            stack[sp - 2] = math.atan2(stack[sp - 2], stack[sp - 1])
            sp -= 1
        elif op == OP_SEL:
            stack[sp - 3] = stack[sp - 2] if stack[sp - 3] != 0.0 else stack[sp - 1]
            sp -= 2
        elif op >= OP_MIN and op <= OP_AVG:
            v = stack[sp - arg]
            for j in range(sp - arg + 1, sp):
                w = stack[j]
                if op == OP_MIN:
                    v = w if w < v else v
                elif op == OP_MAX:
                    v = w if w > v else v
                else:
                    v += w
            if op == OP_AVG:
                v /= arg
            sp -= arg
            stack[sp] = v
            sp += 1
        else:
            b = stack[sp - 1]
            a = stack[sp - 2]
            sp -= 1
            if op == OP_ADD:
                r = a + b
            elif op == OP_SUB:
                r = a - b
            elif op == OP_MUL:
                r = a * b
            elif op == OP_DIV:
                r = a / b
            elif op == OP_POW:
                r = a ** b
            elif op == OP_LT:
                r = 1.0 if a < b else 0.0
            elif op == OP_GT:
                r = 1.0 if a > b else 0.0
            elif op == OP_LE:
                r = 1.0 if a <= b else 0.0
            elif op == OP_GE:
                r = 1.0 if a >= b else 0.0
            elif op == OP_EQ:
                r = 1.0 if a == b else 0.0
            else:
                r = 1.0 if a != b else 0.0
            stack[sp - 1] = r
    return stack[sp - 1]
