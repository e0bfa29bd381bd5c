"""numba's disk cache, made to notice edits of the project modules a function can call.

numba keys a cached function by the time stamp and size of the one file that defines it, so a
kernel cached by ``pde/reaction_diffusion_fe.py`` that calls ``kernels/expr.py:evaluate`` would be
loaded unchanged after an edit of ``expr.py``: stale machine code, silently wrong results.  The
locators registered here (ahead of numba's own, :func:`install`) stamp every file of this
package with the hash of its source and of the sources of every project module it imports,
transitively (read from the import statements, once per file per process), so an edit of any
module a kernel can reach invalidates its cache.  Files outside the package keep numba's stamp.
The generated kernel modules (cpm/kernels/compose.py) carry their dependencies in their file
names already and live outside the package, so they are not affected.
"""
from __future__ import annotations

import ast
import hashlib
from functools import lru_cache
from pathlib import Path

from numba.core import caching

_ROOT = Path(__file__).resolve().parents[1]          # the cpm package
_TOP = _ROOT.name


def _module_path(name: str):
    if name != _TOP and not name.startswith(_TOP + "."):
        return None
    if name == _TOP:
        return _ROOT / "__init__.py"
    rel = Path(*name.split(".")[1:])
    for cand in (_ROOT / rel.with_suffix(".py"), _ROOT / rel / "__init__.py"):
        if cand.is_file():
            return cand
    return None


@lru_cache(maxsize=None)
def _imports(path: Path) -> tuple:
    """Files of the package that ``path`` imports at module level (not inside functions or classes)."""
    try:
        tree = ast.parse(path.read_bytes())
    except (OSError, SyntaxError, ValueError):
        return ()
    rel = path.relative_to(_ROOT).parts
    pkg = ".".join((_TOP,) + rel[:-1])                  # the package a relative import starts from
    names = []
    # module-level statements only: jitted code can call only what the module's globals hold
    nodes = [n for top in tree.body for n in ast.walk(top) if not isinstance(top, (ast.FunctionDef,
                                                                                     ast.AsyncFunctionDef,
                                                                                     ast.ClassDef))]
    for node in nodes:
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = pkg.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1] + ([base] if base else []))
            names.append(base)
            names += [f"{base}.{a.name}" for a in node.names]      # `from pkg import module`
    found = {p for p in (_module_path(n) for n in names) if p is not None and p != path}
    return tuple(sorted(found))


@lru_cache(maxsize=None)
def source_stamp(path: str) -> str:
    """Hash of ``path``'s source and of every package file it reaches through imports."""
    start = Path(path).resolve()
    seen, todo = set(), [start]
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(_imports(p))
    h = hashlib.sha256()
    for p in sorted(seen):
        h.update(str(p.relative_to(_ROOT)).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def _in_package(py_file: str) -> bool:
    try:
        Path(py_file).resolve().relative_to(_ROOT)
        return True
    except (ValueError, OSError):
        return False


class _StampMixin:
    @classmethod
    def from_function(cls, py_func, py_file):
        if not _in_package(py_file):
            return None
        return super().from_function(py_func, py_file)

    def get_source_stamp(self):
        return source_stamp(self._py_file)


class UserProvidedPackageLocator(_StampMixin, caching.UserProvidedCacheLocator):
    """$NUMBA_CACHE_DIR set: numba's folder, the package's stamp."""


class InTreePackageLocator(_StampMixin, caching.InTreeCacheLocator):
    """__pycache__ beside the file, the package's stamp."""


class UserWidePackageLocator(_StampMixin, caching.UserWideCacheLocator):
    """A read-only install: numba's per-user folder, the package's stamp."""


def install() -> None:
    """Put the package locators first (idempotent); must run before the package's jitted
    functions are defined (cpm/kernels/__init__.py, imported by every module that jits)."""
    classes = caching.CacheImpl._locator_classes
    ours = [UserProvidedPackageLocator, InTreePackageLocator, UserWidePackageLocator]
    classes[:] = ours + [c for c in classes if c not in ours]
