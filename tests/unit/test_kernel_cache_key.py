"""The on-disk kernel cache key covers every module whose jitted code a kernel can call."""
from cpm.kernels import compose
from cpm.kernels.compose import TermKernel, _fingerprint, _jit_deps


def test_dependencies_follow_jitted_helpers_into_other_modules():
    deps = set()
    _jit_deps("cpm.energy.adhesion_flex", deps)
    # AdhesionFlex's binding formula runs the compiled expression evaluator (cpm/kernels/expr.py)
    assert {"cpm.energy.adhesion_flex", "cpm.kernels.expr", "cpm.neighbors"} <= deps
    assert "cpm.simulation" not in deps


def test_fingerprint_changes_when_a_dependency_changes(monkeypatch):
    tk = TermKernel("AdhesionFlex", "cpm.energy.adhesion_flex", "delta", ())
    before = _fingerprint([tk])
    real = compose._module_source
    monkeypatch.setattr(compose, "_module_source",
                        lambda d: real(d) + ("# edited" if d == "cpm.kernels.expr" else ""))
    assert _fingerprint([tk]) != before
    monkeypatch.setattr(compose, "_module_source",
                        lambda d: real(d) + ("# edited" if d == "cpm.protocell.evolve" else ""))
    assert _fingerprint([tk]) == before          # unrelated code does not invalidate the cache
