"""File references of a model (PIFName, ConcentrationFileName, the .cc3d file's XMLScript,
PythonScript, Resource and PIFFile): where they point, relative to the project folder.

A reference that leaves the project folder (an absolute path, ``../``, or a symbolic link
out of it) gets a warning at the referencing element: CompuCell3D projects keep their files
under the folder of the .cc3d file (the XML file's folder for a bare .xml), and a model
copied elsewhere would read someone else's file.  Such a file is still read (it may be
meant), but messages about it quote none of its content (``cpm.model.excerpt``: inside the
project, at most one truncated line).
"""
from __future__ import annotations

import os
from typing import Any, Optional


def inside(path: str, folder: Optional[str]) -> bool:
    """True when ``path`` (after resolving symbolic links) lies under ``folder``; True when
    there is no folder to compare with."""
    if not folder:
        return True
    root = os.path.realpath(folder)
    real = os.path.realpath(path)
    return real == root or real.startswith(root.rstrip(os.sep) + os.sep)


def check_inside(ctx: Any, el: Any, what: str, path: str, folder: Optional[str] = None) -> bool:
    """Warn at ``el`` when ``path`` leaves the project folder (``folder``, default ctx.base_dir);
    returns whether it stays inside."""
    folder = folder if folder is not None else ctx.base_dir
    if inside(path, folder):
        return True
    ctx.warn(el, f"{what} {path} lies outside the project folder {os.path.realpath(folder)}",
             "keep the files a model reads under its project folder and name them with relative paths; "
             "its content is not quoted in messages")
    return False


__all__ = ["inside", "check_inside"]
