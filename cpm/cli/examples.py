"""``cpm examples [--copy NAME DIR]``: the example projects that ship with cpm.

    cpm examples                          # name, main file, what it shows
    cpm examples --copy cellsort work     # work/cellsort/cellsort.xml ...; then
    cpm run work/cellsort/cellsort.xml

The projects are the package data of ``cpm.examples`` (models/ in the repository; found by
cpm/resources.py); models/examples.yaml describes them.  Exit status: 0 done; 1 the
destination cannot be written or already holds the project; 2 an unknown NAME.
"""
from __future__ import annotations

import difflib
import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

CATALOGUE = "examples.yaml"
MAIN_SUFFIXES = (".cc3d", ".xml", ".py")      # a project's main file when the catalogue names none


@dataclass(frozen=True)
class Example:
    name: str
    folder: Path
    main: str                 # relative to folder
    description: str
    uses: tuple = ()          # other example folders it needs beside it

    @property
    def command(self) -> str:
        return "cpm exec" if self.main.endswith(".py") else "cpm run"


def add_arguments(p):
    p.add_argument("--copy", nargs=2, metavar=("NAME", "DIR"),
                   help="copy example NAME to DIR/NAME (with the examples it uses beside it)")


def catalogue() -> list:
    """Every example project, in the catalogue's order, then any folder it does not list."""
    import yaml
    from cpm.resources import examples_root, require
    root = examples_root()
    with open(require(root / CATALOGUE, "the list of examples"), encoding="utf-8") as f:
        listed = yaml.safe_load(f) or {}
    folders = sorted(d.name for d in root.iterdir()
                     if d.is_dir() and not d.name.startswith(("_", ".")) and d.name != "__pycache__")
    out = []
    for name in [n for n in listed if n in folders] + [n for n in folders if n not in listed]:
        e = listed.get(name) or {}
        main = e.get("main") or _main_file(root / name)
        out.append(Example(name, root / name, main, e.get("description") or "(not described in examples.yaml)",
                           tuple(e.get("uses") or ())))
    return out


def _main_file(folder: Path) -> str:
    for suffix in MAIN_SUFFIXES:
        found = sorted(p.name for p in folder.glob(f"*{suffix}"))
        if found:
            return found[0]
    return "?"


def main(args) -> int:
    examples = catalogue()
    if not args.copy:
        w = max(len(e.name) for e in examples)
        m = max(len(e.main) for e in examples)
        for e in examples:
            print(f"{e.name:{w}}  {e.main:{m}}  {e.description}")
        print("\ncopy one out to start from it: cpm examples --copy NAME DIR  (then: cpm run DIR/NAME/MAIN)")
        return 0
    name, dest = args.copy
    by_name = {e.name: e for e in examples}
    if name not in by_name:
        close = difflib.get_close_matches(name, list(by_name), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        print(f"cpm examples: error: no example named {name!r}{hint} (examples: {', '.join(by_name)})",
              file=sys.stderr)
        return 2
    ex = by_name[name]
    wanted = [ex] + [by_name[u] for u in ex.uses if u in by_name]
    for e in wanted:
        target = Path(dest) / e.name
        if os.path.lexists(target):
            print(f"error: {target} already exists; copy into another DIR or remove it first", file=sys.stderr)
            return 1
    try:
        for e in wanted:
            shutil.copytree(e.folder, Path(dest) / e.name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    except OSError as e:
        print(f"error: cannot copy {name} into {dest}: {e.strerror or e} ({e.filename or dest})", file=sys.stderr)
        return 1
    main_path = Path(dest) / ex.name / ex.main
    also = f" (with {', '.join(u.name for u in wanted[1:])} beside it)" if wanted[1:] else ""
    print(f"copied {name} to {Path(dest) / ex.name}{also}; run it: {ex.command} {main_path}")
    return 0
