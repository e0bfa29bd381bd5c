"""``return_object.json``: the JSON-serialisable parts of a run's return object.

NumPy arrays become (nested) lists, NumPy scalars Python numbers, tuples and sets
lists, dict keys strings; NaN and infinities are written as null (strict JSON).
Values that have no JSON form (cells, functions, arbitrary objects) are left out: from
a dict their key is dropped, in a list they become null, and their paths are listed
once on stderr.
"""
from __future__ import annotations

import json
import math

import numpy as np

_SKIP = object()


def to_jsonable(value, path="return_object", skipped=None):
    if skipped is None:
        skipped = []
    v = value
    if v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, (complex, np.complexfloating)):
        skipped.append(path)
        return _SKIP
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "biuf":
            return to_jsonable(v.tolist(), path, skipped)
        return to_jsonable(v.tolist(), path, skipped)
    if isinstance(v, dict):
        out = {}
        for k, x in v.items():
            key = k if isinstance(k, str) else (str(k.item()) if isinstance(k, np.generic) else str(k))
            c = to_jsonable(x, f"{path}[{k!r}]", skipped)
            if c is not _SKIP:
                out[key] = c
        return out
    if isinstance(v, (list, tuple, set, frozenset)):
        items = sorted(v, key=repr) if isinstance(v, (set, frozenset)) else v
        out = []
        for i, x in enumerate(items):
            c = to_jsonable(x, f"{path}[{i}]", skipped)
            out.append(None if c is _SKIP else c)
        return out
    skipped.append(f"{path} ({type(v).__name__})")
    return _SKIP


def write_return_object(value, path) -> list:
    skipped: list = []
    data = to_jsonable(value, skipped=skipped)
    if data is _SKIP:
        data = None
    with open(path, "w") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    if skipped:
        shown = ", ".join(skipped[:8]) + (f" ... ({len(skipped)} in all)" if len(skipped) > 8 else "")
        from .compucellsetup import warn_once       # once per run, though the file is written twice
        msg = f"return_object.json leaves out values with no JSON form: {shown}"
        warn_once(msg, msg)
    return skipped
