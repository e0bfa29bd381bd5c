"""``cc3d.cpp.PlayerPython``: CompuCell3D's Player (GUI) bindings, accepted as no-ops.

Every name a script takes from the module is a callable object whose calls, attribute reads and
method calls do nothing and return the object itself (so ``FieldStorage().setSomething(...)`` chains
work); the first use of each name says once on stderr that it only configures the Player, which
cpm does not have (runs are headless: outputs go to the run folder).  ``from cc3d.cpp.PlayerPython
import *`` imports nothing (as the demos that do it use nothing from it).
"""
from __future__ import annotations

import sys

__all__: list[str] = []
_said: set[str] = set()


class PlayerNoOp:
    """A Player object or function: calls and attributes are no-ops returning this object."""

    def __init__(self, name: str):
        self._name = name

    def __call__(self, *args, **kwargs):
        _say(self._name)
        return self

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        return PlayerNoOp(f"{self._name}.{attr}")

    def __repr__(self):
        return f"<cpm: Player no-op {self._name}>"


def _say(name: str) -> None:
    top = name.split(".")[0]
    if top not in _said:
        _said.add(top)
        print(f"note: cc3d.cpp.PlayerPython.{top} configures CompuCell3D's Player; cpm runs without a Player, "
              f"so it does nothing", file=sys.stderr)


def __getattr__(name: str):
    if name.startswith("__"):
        raise AttributeError(name)
    return PlayerNoOp(name)
