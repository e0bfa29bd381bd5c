"""argparse types shared by every ``cpm`` command: a value the model's XML would refuse is
refused on the command line too, with one line and exit 2 (docs/cli.md).

``cpm.cli.SHARED_OPTIONS`` applies them by option name to every command (an option named
``--seed`` is checked the same way everywhere); commands may also name them directly.
"""
from __future__ import annotations

import argparse
import re

SEED_MAX = 2 ** 32 - 1     # CompuCell3D's RandomSeed is an unsigned 32-bit integer


def _whole(text: str, what: str) -> int:
    t = str(text).strip()
    if not re.fullmatch(r"[+-]?\d+", t):
        hint = ""
        try:
            f = float(t)
            if f == int(f):
                hint = f" (write it as {int(f)})"
        except (ValueError, OverflowError):
            pass
        raise argparse.ArgumentTypeError(f"{what}, got {text!r}{hint}")
    return int(t)


def bounded_int(minimum: int, maximum: int | None = None, what: str | None = None):
    """An argparse type: a whole number in [minimum, maximum]."""
    if what is None:
        what = {0: "a whole number >= 0", 1: "a whole number >= 1"}.get(minimum, f"a whole number >= {minimum}")
        if maximum is not None:
            what = f"a whole number from {minimum} to {maximum}"

    def parse(text):
        v = _whole(text, f"must be {what}")
        if v < minimum or (maximum is not None and v > maximum):
            raise argparse.ArgumentTypeError(f"must be {what}, got {v}")
        return v
    parse.__name__ = "whole number"
    return parse


#: MCS counts, snapshot periods: 0 allowed
nonnegative_int = bounded_int(0)
#: counts of runs, cycles, workers, jobs, a zone side in pixels
positive_int = bounded_int(1)
#: a random seed CompuCell3D can take
seed = bounded_int(0, SEED_MAX, what=f"a whole number from 0 to {SEED_MAX} "
                                     f"(CompuCell3D's RandomSeed is an unsigned 32-bit integer)")

_VERSION = re.compile(r"^\d+(\.\d+){0,3}$")


def cc3d_version(text: str) -> str:
    """A CompuCell3D version number: its semantics change at 4.3 (MersenneTwister), 4.4
    (LengthConstraint in double) and 4.7 (no sweep at MCS 0, Connectivity penalty 64)."""
    t = str(text).strip()
    if not _VERSION.match(t):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a CompuCell3D version; give a version number such as 3.6.1, 4.2.4 or 4.8.0 "
            f"(any X.Y[.Z] is accepted: behaviour changes at 4.3, 4.4 and 4.7; later versions behave as 4.8.0)")
    return t
