"""Imports run one way: model <- front end, engine <- CompuCell3D's Python API <- applications.

docs/architecture.md draws the layers; this test is their definition.  Every import statement of
the three packages is read from the source (also the lazy ones inside functions, which Python
only executes on demand), resolved to the module it names, and checked against the table below.
A failure names the file, the line and the two layers, so a new import against the direction is
caught the day it is written, not when an import circle shows up at run time.
"""
from __future__ import annotations

import ast
from pathlib import Path

from tests.conftest import ROOT

PACKAGES = ("cpm", "cc3dml", "steppables")

# layer -> the layers its modules may import (its own included)
MAY_IMPORT = {
    "model": {"model"},
    "frontend": {"frontend", "model"},
    "engine": {"engine", "model"},
    "api": {"api", "engine", "frontend", "model"},
    "apps": {"apps", "api", "engine", "frontend", "model"},
}

# modules of the pure-Python model layer may import only these outside the project
MODEL_THIRD_PARTY = {"numpy", "yaml"}

# Imports against the direction that are known and scheduled, each with its reason.  The list
# may only shrink: a new entry needs a reason here, and an entry that no longer occurs fails
# the test (delete it).  Empty since CompuCell3D's plugin facades moved to steppables/facades/.
KNOWN_DEBT: dict[str, str] = {}


def layer_of(module: str) -> str | None:
    """The layer of a dotted module of the project (None: not a project module)."""
    top = module.split(".")[0]
    if top not in PACKAGES:
        return None
    if module == "cpm" or module.startswith("cpm.model"):
        return "model"
    if top == "cc3dml":
        return "frontend"
    if top == "steppables":
        return "api"
    if module == "cpm.api" or module.startswith(("cpm.cli", "cpm.protocell")):
        return "apps"
    return "engine"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports(path: Path):
    """(line, imported module) for every import in the file, lazy ones included; relative
    imports resolved against the file's package; ``from pkg import name`` yields pkg.name when
    that is a module of the project (importing a submodule), else pkg."""
    mod = module_name(path)
    package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for a in node.names:
                sub = f"{target}.{a.name}"
                yield node.lineno, sub if _is_project_module(sub) else target


def _is_project_module(dotted: str) -> bool:
    p = ROOT.joinpath(*dotted.split("."))
    return p.with_suffix(".py").is_file() or (p / "__init__.py").is_file()


def project_files():
    for pkg in PACKAGES:
        yield from sorted((ROOT / pkg).rglob("*.py"))


def test_every_import_follows_the_layer_direction():
    wrong, debt_seen = set(), set()
    for f in project_files():
        src_layer = layer_of(module_name(f))
        for line, target in imports(f):
            dst_layer = layer_of(target)
            if dst_layer is None:
                top = target.split(".")[0]
                if src_layer == "model" and top not in MODEL_THIRD_PARTY and not _stdlib(top):
                    wrong.add(f"{f.relative_to(ROOT)}:{line}: the model layer imports {target}")
                continue
            if dst_layer not in MAY_IMPORT[src_layer]:
                key = f"{f.relative_to(ROOT)} -> {target}"
                if key in KNOWN_DEBT:
                    debt_seen.add(key)
                    continue
                wrong.add(f"{f.relative_to(ROOT)}:{line}: {src_layer} imports {target} ({dst_layer})")
    assert not wrong, "imports against the layer direction (docs/architecture.md):\n" + "\n".join(sorted(wrong))
    assert debt_seen == set(KNOWN_DEBT), f"KNOWN_DEBT entries that no longer occur: {set(KNOWN_DEBT) - debt_seen}"


def _stdlib(top: str) -> bool:
    import sys
    return top in sys.stdlib_module_names or top == "__future__"


def test_the_layer_table_knows_every_package_folder():
    # a new subpackage must be placed in a layer on purpose: the default (engine) is checked here
    engine_dirs = {"energy", "kernels", "pde", "trackers", "io", "viewer"}
    for d in sorted(p for p in (ROOT / "cpm").iterdir() if (p / "__init__.py").is_file()):
        assert d.name in engine_dirs | {"model", "cli", "protocell"}, \
            f"cpm/{d.name}/ is not placed in a layer: add it to tests/unit/test_import_direction.py"


def test_the_checker_sees_lazy_and_relative_imports():
    # the checker itself: an import inside a function and a relative import are both found
    f = ROOT / "steppables" / "project.py"
    found = {t for _, t in imports(f)}
    assert any(t.startswith("cc3dml") for t in found)
    assert layer_of("cpm.model.spec") == "model" and layer_of("cc3dml.parse") == "frontend"
    assert layer_of("cpm.kernels.compose") == "engine" and layer_of("cpm.cli.run") == "apps"
