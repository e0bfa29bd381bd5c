"""<Plugin Name="FocalPointPlasticity">, cc3d-semantics §4.5.

    <Local/>                                   per-link λ, L0 in the energy (else the XML table)
    <Parameters Type1= Type2=>                 one per unordered type pair (stored symmetric)
        <Lambda/> <ActivationEnergy/> <TargetDistance/> <MaxDistance/> (default 100000)
        <MaxNumberOfJunctions NeighborOrder=>n</MaxNumberOfJunctions>   default 0; NeighborOrder ignored
    <InternalParameters Type1= Type2=>         the same, for cells of one cluster (compartments)
    <NeighborOrder>k</NeighborOrder>           shell scanned for partners (default 1)
    <MaxTotalNumberOfLinks CellType=>m</...>   per-type total capacity override
    <InternalMaxTotalNumberOfLinks CellType=>m</...>
    <LinkConstituentLaw>                       custom law (muParser syntax in CompuCell3D)
        <Variable Name= Value=/>               constants usable in the expression
        <Expression>Lambda*(Length-TargetLength)^2</Expression>
    </LinkConstituentLaw>

A later entry for the same pair overrides an earlier one (CompuCell3D assigns the map
entry again).  The custom expression is checked here: :func:`compile_law` turns it into
a small postfix program (only arithmetic, ``^``, a fixed list of math functions,
numbers, ``_pi``/``_e``, the three built-in variables and the ``<Variable>`` constants),
which the engine evaluates in compiled code.  FocalPointPlasticity loads CenterOfMass.
"""
from __future__ import annotations

import ast
import math
from typing import Optional

from ..errors import did_you_mean
from ..spec import FocalPointPlasticityParams, FPPPairParams
from .base import ElementParser

KNOWN = ("Local", "Parameters", "InternalParameters", "NeighborOrder", "MaxTotalNumberOfLinks",
         "InternalMaxTotalNumberOfLinks", "LinkConstituentLaw")
PAIR_KNOWN = ("Lambda", "ActivationEnergy", "TargetDistance", "MaxDistance", "MaxNumberOfJunctions")
LAW_KNOWN = ("Variable", "Expression", "BuiltinVariable")

# ------------------------------------------------------------------ the custom law: a tiny compiler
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
    as an array (ReactionDiffusionSolverFE's ``cpm.pde.expr.eval_vars``); ``ternary``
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


# ------------------------------------------------------------------ the XML
def _pair(el, ctx, tag: str, label: str) -> Optional[tuple[int, int, FPPPairParams]]:
    ctx.check_children(el, PAIR_KNOWN, f"<{tag}>")
    n1, n2 = ctx.attr(el, "Type1"), ctx.attr(el, "Type2")
    a = ctx.type_id(el, n1)
    b = ctx.type_id(el, n2)
    p = FPPPairParams()
    ok = a is not None and b is not None
    for child, attr, lab in (("Lambda", "lambda_", "Lambda"), ("ActivationEnergy", "activation_energy", "ActivationEnergy"),
                             ("TargetDistance", "target_distance", "TargetDistance"),
                             ("MaxDistance", "max_distance", "MaxDistance")):
        c = ctx.first(el, child)
        if c is None:
            continue
        v = ctx.float_text(c, f"{label} {n1}-{n2} {lab}")
        if v is None:
            ok = False
            continue
        setattr(p, attr, v)
    c = ctx.first(el, "MaxNumberOfJunctions")
    if c is not None:
        v = ctx.int_text(c, f"{label} {n1}-{n2} MaxNumberOfJunctions")
        if v is None:
            ok = False
        else:
            p.max_junctions = v
            if v < 0:
                ctx.warn(c, f"MaxNumberOfJunctions {v} is negative: no link between {n1} and {n2} can form")
    else:
        ctx.warn(el, f"{label} {n1}-{n2} has no <MaxNumberOfJunctions>: CompuCell3D's default is 0, "
                     f"so these cells never link", "add <MaxNumberOfJunctions>1</MaxNumberOfJunctions>")
    if a is not None and (a == 0 or b == 0):
        ctx.warn(el, f"{label} {n1}-{n2} involves Medium, which never forms links; the entry has no effect")
    if p.lambda_ < 0:
        ctx.warn(el, f"{label} {n1}-{n2} Lambda {p.lambda_:g} is negative: links then favour stretching")
    return (a, b, p) if ok else None


def _table(el, ctx, tag: str, label: str) -> dict[tuple[int, int], FPPPairParams]:
    out: dict[tuple[int, int], FPPPairParams] = {}
    lines: dict[tuple[int, int], int] = {}
    for e in ctx.children(el, tag):
        r = _pair(e, ctx, tag, label)
        if r is None:
            continue
        a, b, p = r
        key = (min(a, b), max(a, b))
        if key in lines:
            ctx.warn(e, f"<{tag}> for {e.get('Type1')}-{e.get('Type2')} given again; this one overrides "
                        f"line {lines[key]}")
        lines[key] = e.sourceline
        out[(a, b)] = p
        out[(b, a)] = p
    return out


def _overrides(el, ctx, tag: str) -> dict[int, int]:
    out: dict[int, int] = {}
    for e in ctx.children(el, tag):
        t = ctx.type_id(e, ctx.attr(e, "CellType"))
        v = ctx.int_text(e, f"{tag} {e.get('CellType')}")
        if t is None or v is None:
            continue
        out[t] = v
    return out


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the FocalPointPlasticity plugin")
    if not ctx.has_celltype_plugin:
        ctx.error(el, "FocalPointPlasticity needs the CellType plugin",
                  'add <Plugin Name="CellType"> with the cell types')
    params = FocalPointPlasticityParams()
    params.local = ctx.first(el, "Local") is not None
    order_el = ctx.first(el, "NeighborOrder")
    if order_el is not None:
        n = ctx.int_text(order_el, "FocalPointPlasticity NeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n
    params.pairs = _table(el, ctx, "Parameters", "FocalPointPlasticity Parameters")
    params.internal_pairs = _table(el, ctx, "InternalParameters", "FocalPointPlasticity InternalParameters")
    params.max_total_links = _overrides(el, ctx, "MaxTotalNumberOfLinks")
    params.internal_max_total_links = _overrides(el, ctx, "InternalMaxTotalNumberOfLinks")
    if not params.pairs and not params.internal_pairs:
        ctx.warn(el, "FocalPointPlasticity has no <Parameters>: no link can ever form",
                 "add <Parameters Type1=... Type2=...> entries")

    law = ctx.first(el, "LinkConstituentLaw")
    if law is not None:
        ctx.check_children(law, LAW_KNOWN, "<LinkConstituentLaw>")
        if ctx.children(law, "Formula"):
            ctx.error(law, "<Formula> is not accepted in LinkConstituentLaw",
                      "CompuCell3D asks to change the Formula tag to an Expression tag")
        for b in ctx.children(law, "BuiltinVariable"):
            ctx.not_implemented(b, "FocalPointPlasticity LinkConstituentLaw BuiltinVariable",
                                "<BuiltinVariable> is not supported in LinkConstituentLaw")
        variables: dict[str, float] = {}
        for v in ctx.children(law, "Variable"):
            name = ctx.attr(v, "Name")
            val = ctx.float_attr(v, "Value")
            if name is None or val is None:
                continue
            if name in BUILTIN_VARS:
                ctx.error(v, f"<Variable Name=\"{name}\"> redefines a built-in variable",
                          "Lambda, Length and TargetLength are set by the plugin; choose another name")
                continue
            variables[name] = val
        expr_el = ctx.first(law, "Expression")
        if expr_el is None:
            ctx.error(law, "<LinkConstituentLaw> needs an <Expression>",
                      "e.g. <Expression>Lambda*(Length-TargetLength)^2</Expression>")
        else:
            text = ctx.text(expr_el).strip()
            try:
                compile_law(text, variables)
            except LawError as e:
                ctx.error(expr_el, f"LinkConstituentLaw: {e.message}", e.hint)
            else:
                params.law_expression = text
                params.law_variables = variables
    return params


PARSERS = [ElementParser(name="FocalPointPlasticity", parse=parse, requires=("CenterOfMass",),
                         summary="focal point plasticity links between cells (§4.5)")]
