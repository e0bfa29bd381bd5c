"""muParser expressions, compiled once in the model layer (no numba, no XML).

CompuCell3D evaluates user formulas with muParser: FocalPointPlasticity's
``<LinkConstituentLaw>``, AdhesionFlex's ``<BindingFormula>``, ContactLocalProduct's
``<CustomFunction>``, DiffusionSolverFE's initial-concentration expressions and
ReactionDiffusionSolverFE's ``<AdditionalTerm>``.  :func:`compile_law` turns such a text into
a small postfix program (rows of ``(opcode, argument)``; only arithmetic, ``^``, comparisons,
a fixed list of math functions, numbers, ``_pi``/``_e``, the evaluator's run-time variables
and named constants) which the engine evaluates in compiled code: one evaluator for every user,
cpm/kernels/expr.py ``evaluate`` (three scalar variables, and a variable array for more).  :func:`evaluate_law` is the reference evaluator in Python (tests).  Anything else in
an expression raises :class:`LawError` with a hint.
"""
from __future__ import annotations

import ast
import math
from typing import Optional

import numpy as np

from cpm.model.names import did_you_mean

BUILTIN_VARS = ("Lambda", "Length", "TargetLength")
CONSTANTS = {"_pi": math.pi, "_e": math.e}
# opcodes of the postfix program (rows of (op, arg)); kept in step with the engine's evaluator
OP_CONST, OP_VAR, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POW, OP_NEG, OP_F1, OP_F2 = range(10)
OP_MIN, OP_MAX, OP_SUM, OP_AVG = 10, 11, 12, 13
OP_LT, OP_GT, OP_LE, OP_GE, OP_EQ, OP_NE = 14, 15, 16, 17, 18, 19
OP_SEL = 20                          # c ? a : b (pops c, a, b); only with compile_law(ternary=True)
_SEL = "_sel_"
FUNC1 = ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
         "log2", "log10", "log", "ln", "exp", "sqrt", "sign", "rint", "abs")
FUNC2 = ("atan2",)
VARIADIC = {"min": OP_MIN, "max": OP_MAX, "sum": OP_SUM, "avg": OP_AVG}
_BINOPS = {ast.Add: OP_ADD, ast.Sub: OP_SUB, ast.Mult: OP_MUL, ast.Div: OP_DIV, ast.Pow: OP_POW}
_CMPOPS = {ast.Lt: OP_LT, ast.Gt: OP_GT, ast.LtE: OP_LE, ast.GtE: OP_GE, ast.Eq: OP_EQ, ast.NotEq: OP_NE}


class LawError(ValueError):
    def __init__(self, message: str, hint: Optional[str] = None):
        super().__init__(message)
        self.message = message
        self.hint = hint


def compile_law(expression: str, variables: Optional[dict[str, float]] = None,
                builtins: tuple[str, ...] = BUILTIN_VARS, where: str = "LinkConstituentLaw",
                example: str = "Lambda*(Length-TargetLength)^2", max_builtins: int = 3,
                ternary: bool = False, unknown_hint: Optional[str] = None):
    """Compile a LinkConstituentLaw expression into ``(program, constants, stack_depth)``.

    ``builtins`` names the (at most three) run-time variables, in the order of the
    evaluator's arguments (``OP_VAR`` 0, 1, 2); ``where`` and ``example`` only shape the
    messages.  Other plugins' formulas (AdhesionFlex's ``<BindingFormula>``,
    ContactLocalProduct's ``<CustomFunction>``) use the same compiler with their variables.

    ``program`` is a list of ``(opcode, argument)`` pairs in postfix order; ``constants`` a
    list of floats (numbers, ``_pi``/``_e`` and the ``<Variable>`` values, which are
    constants for the whole run).  muParser's ``^`` (right-associative, binding tighter
    than unary minus, as Python's ``**``) is accepted.  Anything else — attribute access,
    calls to other functions, names not defined — raises :class:`LawError`.

    ``max_builtins`` raises the number of run-time variables for evaluators that take them
    as an array (ReactionDiffusionSolverFE, ``cpm.kernels.expr.evaluate``); ``ternary``
    accepts muParser's ``c ? a : b`` (opcode ``OP_SEL``, which only that evaluator knows);
    ``unknown_hint`` replaces the hint of an unknown name when no close match exists.
    """
    variables = dict(variables or {})
    text = (expression or "").strip()
    if not text:
        raise LawError("the expression is empty", f"write e.g. {example}")
    if "**" in text:
        raise LawError("'**' is not muParser syntax", "write powers with ^, e.g. (Length-TargetLength)^2")
    for bad, hint in (("&&", "logical operators are not supported"), ("||", "logical operators are not supported"),
                      ("?", "the ?: operator is not supported")):
        if bad in text and not (ternary and bad == "?"):
            raise LawError(f"'{bad}' is not supported in {where} here", hint)
    if ternary:
        if _SEL in text:
            raise LawError(f"unknown function '{_SEL}' in the expression")
        text = _rewrite_ternary(" ".join(text.split()))
    try:
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError as e:
        raise LawError(f"cannot parse the expression {text!r}: {e.msg}",
                       "use numbers, + - * / ^, parentheses, math functions and " + ", ".join(builtins))
    prog: list[tuple[int, int]] = []
    consts: list[float] = []
    depth = [0, 0]                       # current, maximum

    def push(op, arg=0, change=1):
        prog.append((op, arg))
        depth[0] += change
        depth[1] = max(depth[1], depth[0])

    def const(v):
        consts.append(float(v))
        push(OP_CONST, len(consts) - 1)

    if len(builtins) > max_builtins:
        raise ValueError(f"compile_law: at most {max_builtins} run-time variables")
    names = list(builtins) + list(variables) + list(CONSTANTS)

    def visit(n):
        if isinstance(n, ast.Expression):
            return visit(n.body)
        if isinstance(n, ast.Constant) and isinstance(n.value, (int, float)) and not isinstance(n.value, bool):
            return const(n.value)
        if isinstance(n, ast.Name):
            if n.id in builtins:
                return push(OP_VAR, builtins.index(n.id))
            if n.id in variables:
                return const(variables[n.id])
            if n.id in CONSTANTS:
                return const(CONSTANTS[n.id])
            raise LawError(f"unknown variable '{n.id}' in the expression",
                           did_you_mean(n.id, names, "variables") or unknown_hint or
                           "define it with <Variable Name=... Value=.../>")
        if isinstance(n, ast.BinOp) and type(n.op) in _BINOPS:
            visit(n.left)
            visit(n.right)
            return push(_BINOPS[type(n.op)], 0, -1)
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, (ast.USub, ast.UAdd)):
            visit(n.operand)
            if isinstance(n.op, ast.USub):
                push(OP_NEG, 0, 0)
            return None
        if isinstance(n, ast.Compare) and len(n.ops) == 1 and type(n.ops[0]) in _CMPOPS:
            visit(n.left)
            visit(n.comparators[0])
            return push(_CMPOPS[type(n.ops[0])], 0, -1)
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and not n.keywords:
            f = n.func.id
            args = n.args
            if ternary and f == _SEL and len(args) == 3:
                for a in args:
                    visit(a)
                return push(OP_SEL, 0, -2)
            if f in FUNC1 or f in FUNC2:
                want = 1 if f in FUNC1 else 2
                if len(args) != want:
                    raise LawError(f"{f}() takes {want} argument{'s' if want > 1 else ''}, got {len(args)}")
                for a in args:
                    visit(a)
                if want == 1:
                    return push(OP_F1, FUNC1.index(f), 0)
                return push(OP_F2, FUNC2.index(f), -1)
            if f in VARIADIC:
                if not args:
                    raise LawError(f"{f}() needs at least one argument")
                for a in args:
                    visit(a)
                return push(VARIADIC[f], len(args), 1 - len(args))
            raise LawError(f"unknown function '{f}' in the expression",
                           did_you_mean(f, list(FUNC1 + FUNC2) + list(VARIADIC), "functions"))
        raise LawError(f"unsupported syntax in the expression: {ast.unparse(n)!r}",
                       "only numbers, + - * / ^, comparisons, math functions and variables are allowed")

    visit(tree)
    return prog, consts, max(depth[1], 1)


def _split_top(s: str, seps: str):
    """Positions of the characters of ``seps`` outside parentheses."""
    out, depth = [], 0
    for i, ch in enumerate(s):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif depth == 0 and ch in seps:
            out.append(i)
    return out


def _rewrite_ternary(s: str) -> str:
    """muParser's ``c ? a : b`` (lowest precedence, right-associative) as ``_sel_((c),(a),(b))``,
    inside parentheses and argument lists too."""
    marks = _split_top(s, "?:")
    q = next((i for i in marks if s[i] == "?"), None)
    if q is None:
        if any(s[i] == ":" for i in marks):
            raise LawError("':' without a matching '?'", "write a conditional as  condition ? value : other")
        out, i, depth, start = [], 0, 0, None
        for j, ch in enumerate(s):          # rewrite each top-level parenthesis group's arguments
            if ch == "(":
                if depth == 0:
                    out.append(s[i:j + 1])
                    start = j + 1
                depth += 1
            elif ch == ")":
                depth -= 1
                if depth == 0 and start is not None:
                    inner = s[start:j]
                    cuts = [-1] + _split_top(inner, ",") + [len(inner)]
                    out.append(",".join(_rewrite_ternary(inner[a + 1:b]) for a, b in zip(cuts, cuts[1:])))
                    i = j
                    start = None
        out.append(s[i:])
        return "".join(out)
    level, colon = 0, None
    for i in marks:
        if i <= q:
            continue
        if s[i] == "?":
            level += 1
        elif level == 0:
            colon = i
            break
        else:
            level -= 1
    if colon is None:
        raise LawError("'?' without a matching ':'", "write a conditional as  condition ? value : other")
    parts = (s[:q], s[q + 1:colon], s[colon + 1:])
    if any(not p.strip() for p in parts):
        raise LawError("a conditional needs a condition, a value and another value",
                       "write a conditional as  condition ? value : other")
    return f"{_SEL}(" + ",".join(f"({_rewrite_ternary(p)})" for p in parts) + ")"


def evaluate_law(program, consts, lam: float, length: float, target: float) -> float:
    """Reference evaluator in Python (tests; the engine has a compiled one)."""
    st: list[float] = []
    f1 = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos,
          "atan": math.atan, "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh, "asinh": math.asinh,
          "acosh": math.acosh, "atanh": math.atanh, "log2": math.log2, "log10": math.log10, "log": math.log,
          "ln": math.log, "exp": math.exp, "sqrt": math.sqrt,
          "sign": lambda v: float((v > 0) - (v < 0)), "rint": lambda v: float(round(v)), "abs": abs}
    var = (lam, length, target)
    for op, arg in program:
        if op == OP_CONST:
            st.append(consts[arg])
        elif op == OP_VAR:
            st.append(var[arg])
        elif op == OP_NEG:
            st.append(-st.pop())
        elif op == OP_F1:
            st.append(f1[FUNC1[arg]](st.pop()))
        elif op == OP_F2:
            b, a = st.pop(), st.pop()
            st.append(math.atan2(a, b))
        elif op in (OP_MIN, OP_MAX, OP_SUM, OP_AVG):
            vals = st[-arg:]
            del st[-arg:]
            st.append({OP_MIN: min, OP_MAX: max, OP_SUM: sum}.get(op, lambda v: sum(v) / len(v))(vals))
        else:
            b, a = st.pop(), st.pop()
            st.append({OP_ADD: lambda: a + b, OP_SUB: lambda: a - b, OP_MUL: lambda: a * b,
                       OP_DIV: lambda: a / b, OP_POW: lambda: a ** b, OP_LT: lambda: float(a < b),
                       OP_GT: lambda: float(a > b), OP_LE: lambda: float(a <= b),
                       OP_GE: lambda: float(a >= b), OP_EQ: lambda: float(a == b),
                       OP_NE: lambda: float(a != b)}[op]())
    return st[-1]


def compile_vars(expression: str, names, where: str, example: str):
    """(code int64[n, 2], consts float64[m], stack float64[d]) of ``expression`` over ``names``
    (raises :class:`LawError`)."""
    names = tuple(names)
    prog, consts, depth = compile_law(
        expression, builtins=names, where=where, example=example, max_builtins=len(names), ternary=True,
        unknown_hint="the expression can use " + ", ".join(names))
    code = np.array(prog, dtype=np.int64).reshape(-1, 2)
    return code, np.array(consts + [0.0], dtype=np.float64), np.zeros(depth + 1, dtype=np.float64)


def is_zero(code, consts) -> bool:
    """The program is the constant 0 (CompuCell3D's default AdditionalTerm "0.0")."""
    return code.shape[0] == 1 and code[0, 0] == OP_CONST and consts[code[0, 1]] == 0.0
