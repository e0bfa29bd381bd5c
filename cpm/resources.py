"""Files that ship inside the package: the example model projects.

In the repository they are the top-level ``models/`` folder; pyproject.toml maps it into the
package as ``cpm.examples`` (``[tool.setuptools.package-dir]``), so an editable install and a
wheel both find them through ``importlib.resources.files("cpm.examples")``.  A checkout used
without installing (only on ``PYTHONPATH``) has no ``cpm.examples`` module; then the
``models/`` folder beside the ``cpm`` package is used.

Nothing here raises at import: :func:`example_dir` and :func:`protocell_file` return where a
file is (or should be); :func:`require` checks that it is there and raises
:class:`ResourceError` (one line, exit 1 in the ``cpm`` command) when it is not.
"""
from __future__ import annotations

import importlib.resources
from pathlib import Path

PACKAGE = "cpm.examples"
PROTOCELL = "protocell"
# What the protocell commands (cpm measure, evolve, reproduce) read at run time.
PROTOCELL_FILES = ("protocell.cc3d", "Simulation/protocell.xml", "Simulation/protocellSteppables.py",
                   "genomes.yaml", "evolve.yaml")


class ResourceError(LookupError):
    """A file that ships with cpm is missing (a broken or partial install)."""

    def render(self) -> str:
        return f"error: {self}"


def examples_root() -> Path:
    """The folder holding the example projects (``cpm.examples``, else the checkout's models/)."""
    try:
        root = importlib.resources.files(PACKAGE)
    except ModuleNotFoundError:
        root = None
    if isinstance(root, Path):
        return root
    if root is not None:       # e.g. installed inside a zip: the runner needs real files
        raise ResourceError(f"cpm's example projects ({PACKAGE}) are not plain files on disk ({root}); "
                            f"install cpm unzipped (pip install the wheel)")
    return Path(__file__).resolve().parent.parent / "models"


def example_dir(name: str) -> Path:
    return examples_root() / name


def protocell_file(relative: str = "") -> Path:
    """A file of the packaged protocell project, e.g. ``protocell_file("genomes.yaml")``."""
    d = example_dir(PROTOCELL)
    return d / relative if relative else d


def require(path: Path, what: str = "") -> Path:
    """``path`` if it exists, else :class:`ResourceError` naming it and what needs it."""
    p = Path(path)
    if not p.exists():
        try:
            rel = p.relative_to(examples_root()).as_posix()
        except ValueError:
            rel = p.name
        need = f" ({what})" if what else ""
        raise ResourceError(f"cpm's packaged file {PACKAGE}/{rel}{need} is missing (looked in {p.parent}); "
                            f"the installation is incomplete: reinstall cpm-potts")
    return p


def require_protocell(what: str = "the protocell model") -> Path:
    """The protocell project folder, after checking every file the protocell commands read."""
    for f in PROTOCELL_FILES:
        require(protocell_file(f), what)
    return protocell_file()
