"""Compiled muParser-style expressions over an array of variables (ReactionDiffusionSolverFE).

The programs come from :func:`cpm.model.expr.compile_law` (postfix
``(opcode, argument)`` rows, ``ternary=True`` for ``c ? a : b``); FocalPointPlasticity's
evaluator takes three scalar variables, this one reads ``OP_VAR k`` from ``vars[k]`` so a
reaction term can name ``CellType``, ``x``, ``y``, ``z`` and every field of its solver.
Arithmetic is double, as muParser's.  The math functions are this module's own copy (not
FPP's ``_func1``) so that the kernels calling them can be cached on disk.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm.kernels.jit import OPTIONS as OPT
from cpm.model import expr as _law

OP_CONST, OP_VAR, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POW, OP_NEG, OP_F1, OP_F2 = range(10)
OP_MIN, OP_MAX, OP_SUM, OP_AVG = 10, 11, 12, 13
OP_LT, OP_GT, OP_LE, OP_GE, OP_EQ, OP_NE = 14, 15, 16, 17, 18, 19
OP_SEL = 20
# the compiler's opcode and function tables must match the evaluator below
assert (_law.OP_CONST, _law.OP_VAR, _law.OP_NEG, _law.OP_F1, _law.OP_AVG, _law.OP_NE, _law.OP_SEL) == \
    (OP_CONST, OP_VAR, OP_NEG, OP_F1, OP_AVG, OP_NE, OP_SEL)
assert _law.FUNC1 == ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh",
                      "atanh", "log2", "log10", "log", "ln", "exp", "sqrt", "sign", "rint", "abs")
assert _law.FUNC2 == ("atan2",)


@njit(**OPT)
def _f1(f, v):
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


@njit(**OPT)
def eval_vars(code, consts, stack, vars):
    """Value (double) of the postfix program ``code`` with variables ``vars`` (float64[:])."""
    sp = 0
    for i in range(code.shape[0]):
        op = code[i, 0]
        arg = code[i, 1]
        if op == OP_CONST:
            stack[sp] = consts[arg]
            sp += 1
        elif op == OP_VAR:
            stack[sp] = vars[arg]
            sp += 1
        elif op == OP_NEG:
            stack[sp - 1] = -stack[sp - 1]
        elif op == OP_F1:
            stack[sp - 1] = _f1(arg, stack[sp - 1])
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
