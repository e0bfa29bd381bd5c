"""Errors of the SBML layer: each message starts with the user's ``file:line`` (the call site in
the project's own code, found by walking out of cpm's packages), says what is wrong and what
would be right, and is raised ``from None`` so no libRoadRunner/Antimony traceback is chained.
"""
from __future__ import annotations

import difflib
import os
import sys

#: cpm's own source folders: frames in them are never "the user's call site"
_OWN_DIRS = tuple(os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), d)
                  + os.sep for d in ("steppables", "cpm", "cc3dml"))

INSTALL_HINT = 'pip install -e ".[sbml]"'


class SBMLError(RuntimeError):
    """Bad SBML/Antimony input or a failed libRoadRunner call (RuntimeError, as libRoadRunner raises)."""


class SBMLNameError(SBMLError, LookupError):
    """A name the model does not have (``cell.sbml.dp['X']``)."""


class SBMLModelNotFound(KeyError, AttributeError):
    """No model of that name on the cell, link or simulation (KeyError as CompuCell3D raises;
    an AttributeError too, so ``hasattr(cell.sbml, 'dp')`` answers False)."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


class SBMLExtraMissing(ModuleNotFoundError):
    """The optional ``sbml`` extra (libroadrunner, antimony) is not installed."""


def call_site() -> str:
    """``file:line`` of the innermost frame outside cpm's packages ('' when every frame is ours)."""
    f = sys._getframe(1)
    while f is not None:
        name = f.f_code.co_filename
        if not os.path.abspath(name).startswith(_OWN_DIRS) and not name.startswith("<frozen"):
            return f"{name}:{f.f_lineno}"
        f = f.f_back
    return ""


def at_site(message: str) -> str:
    site = call_site()
    return f"{site}: {message}" if site else message


def suggest(name: str, known) -> str:
    """" (did you mean 'X'?)" for the closest known name (case-insensitive), else ''."""
    by_lower = {}
    for k in known:
        by_lower.setdefault(str(k).lower(), str(k))
    close = difflib.get_close_matches(str(name).lower(), list(by_lower), n=1)
    return f" (did you mean '{by_lower[close[0]]}'?)" if close else ""


def missing_extra(method: str, package: str) -> SBMLExtraMissing:
    what = "Antimony models need the antimony package" if package == "antimony" else \
        "SBML models need libRoadRunner (the libroadrunner package)"
    return SBMLExtraMissing(at_site(f"self.{method}(): {what}, which is not installed; install cpm's SBML "
                                    f"extra: {INSTALL_HINT}"), name=package)
