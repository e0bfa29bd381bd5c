"""The one compiled muParser evaluator (cpm/kernels/expr.py) against the model layer's reference
evaluator, and numba's disk cache noticing edits of a module a kernel calls (cachestamp.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cpm.kernels import cachestamp
from cpm.kernels.expr import evaluate
from cpm.model.expr import FUNC1, compile_law, evaluate_law


def _program(text, builtins=("Lambda", "Length", "TargetLength"), ternary=False):
    prog, consts, depth = compile_law(text, {}, builtins=builtins, max_builtins=len(builtins), ternary=ternary)
    return prog, consts, np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(consts + [0.0]), np.zeros(depth + 1)


@pytest.mark.parametrize("name", FUNC1)
def test_every_function_matches_the_reference(name):
    arg = {"acosh": 1.7, "log2": 3.0, "log10": 3.0, "log": 3.0, "ln": 3.0, "sqrt": 3.0}.get(name, 0.3)
    prog, consts, code, cst, stack = _program(f"{name}(Length) + Lambda")
    got = evaluate(code, cst, stack, stack, 0.5, arg, 0.0)
    assert got == evaluate_law(prog, consts, 0.5, arg, 0.0)


def test_three_scalars_then_the_variable_array():
    names = ("a", "b", "c", "d", "e")
    prog, consts, code, cst, stack = _program("a + 10*b + 100*c + 1000*d + 10000*e + (a > b ? 7 : 9)",
                                              builtins=names, ternary=True)
    vars_ = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    got = evaluate(code, cst, stack, vars_, vars_[0], vars_[1], vars_[2])
    assert got == 54321.0 + 9.0          # each variable read from its place; the ternary's else branch


def test_a_kernel_cache_is_stamped_with_the_modules_it_calls(monkeypatch):
    """Editing cpm/kernels/expr.py changes the cache stamp of the diffusion kernels that call it."""
    rd = str(Path(cachestamp.__file__).parents[1] / "pde" / "reaction_diffusion_fe.py")
    expr = (Path(cachestamp.__file__).parent / "expr.py").resolve()
    assert expr in cachestamp._imports(Path(rd).resolve())
    before = cachestamp.source_stamp(rd)
    real = Path.read_bytes

    def edited(self):
        data = real(self)
        return data + b"\n# edited\n" if self.resolve() == expr else data

    cachestamp.source_stamp.cache_clear()
    monkeypatch.setattr(Path, "read_bytes", edited)
    try:
        assert cachestamp.source_stamp(rd) != before
    finally:
        cachestamp.source_stamp.cache_clear()
