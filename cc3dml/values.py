"""Reading numbers the way CompuCell3D does.

CompuCell3D converts element text and attribute values with ``std::stoi`` / ``std::stoul``
/ ``std::stod``: leading white space is skipped and the longest numeric *prefix* is used,
so ``"1000.0"`` read as an integer is ``1000`` and ``"10abc"`` is ``10``.  Text with no
numeric prefix at all (``"abc"``, ``""``) is an error there and here.

Each function returns ``(value, note)``; ``note`` is None or a short remark worth a
warning (the value was truncated, or trailing text was ignored).  Problems raise
:class:`ValueProblem` with a message and a hint.
"""
from __future__ import annotations

import math
import re
from typing import Optional

_INT_RE = re.compile(r"\s*([+-]?\d+)")
_FLOAT_RE = re.compile(
    r"\s*([+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan))",
    re.IGNORECASE,
)

INT_MAX = 2**31 - 1
INT_MIN = -(2**31)
UINT_MAX = 2**32 - 1


class ValueProblem(ValueError):
    def __init__(self, message: str, hint: Optional[str] = None):
        super().__init__(message)
        self.message = message
        self.hint = hint


def _show(s: str) -> str:
    return repr(s) if len(s) <= 40 else repr(s[:37] + "...")


def parse_int(s: Optional[str], *, unsigned: bool = False) -> tuple[int, Optional[str]]:
    """``std::stoi`` (or ``stoul`` with ``unsigned``) semantics, negative unsigned rejected."""
    raw = "" if s is None else s
    m = _INT_RE.match(raw)
    kind = "a non-negative integer" if unsigned else "an integer"
    if not m:
        if not raw.strip():
            raise ValueProblem("empty value where " + kind + " is expected", "write " + kind + ", e.g. 10")
        raise ValueProblem(f"{_show(raw.strip())} is not {kind}", "write " + kind + ", e.g. 10")
    value = int(m.group(1))
    if unsigned and value < 0:
        raise ValueProblem(f"{_show(raw.strip())} is negative; {kind} is expected",
                           "CompuCell3D reads this as an unsigned number")
    lo, hi = (0, UINT_MAX) if unsigned else (INT_MIN, INT_MAX)
    if not lo <= value <= hi:
        raise ValueProblem(f"{_show(raw.strip())} is out of range for {kind} ({lo}..{hi})")
    note = None
    rest = raw[m.end():].strip()
    if rest:
        try:
            full = float(raw.strip())
        except ValueError:
            full = None
        if full is None or not math.isfinite(full):
            note = f"{_show(raw.strip())} read as {value}: trailing text ignored, as CompuCell3D does"
        elif full != value:
            note = (f"{_show(raw.strip())} read as {value}: CompuCell3D reads this value as an integer "
                    f"and stops at the first non-digit")
    return value, note


def parse_float(s: Optional[str]) -> tuple[float, Optional[str]]:
    """``std::stod`` semantics (decimal and inf/nan forms)."""
    raw = "" if s is None else s
    m = _FLOAT_RE.match(raw)
    if not m:
        if not raw.strip():
            raise ValueProblem("empty value where a number is expected", "write a number, e.g. 2.5")
        raise ValueProblem(f"{_show(raw.strip())} is not a number", "write a number, e.g. 2.5")
    value = float(m.group(1))
    note = None
    rest = raw[m.end():].strip()
    if rest:
        note = f"{_show(raw.strip())} read as {value:g}: trailing text ignored, as CompuCell3D does"
    return value, note
