"""Encode a run's frames for the HTML player (``cpm view``).

Everything binary is zlib-deflated and base64-encoded; the page inflates it with the browser's
``DecompressionStream("deflate")`` (zlib format).  Per frame:

- ``ids``: the cell field as little-endian unsigned integers of one width for the whole run
  (``meta.id_bytes``), x fastest, then y, then z.  Every ``KEY_EVERY``-th frame is a key frame
  (the values themselves); the others hold ``ids[f] XOR ids[f-1]``, mostly zeros between two
  frames of a Potts run, so they deflate to little.  The player decodes forward from a key frame.
- ``table``: the cell table packed column after column, ``n`` rows each: int32 id, type,
  volume, surface; float32 xCOM, yCOM, zCOM; float32 for each numeric dict column (NaN where
  missing), int32 category index for each categorical one (-1 where missing).
- ``fields``: each chemical field, float32 with its 4 bytes split into 4 planes (byte shuffle:
  deflates far better than the raw floats), decoded exactly.

``columns`` lists the table's columns after the fixed ones, with global (all frames) ranges for
numeric colour scales and the category lists; ``summary`` holds per-frame series for the plot.
"""
from __future__ import annotations

import base64
import json
import zlib

import numpy as np

from cpm.io.frames import RunFrames

KEY_EVERY = 25
FIXED = [("id", "i4"), ("type", "i4"), ("volume", "i4"), ("surface", "i4"),
         ("xCOM", "f4"), ("yCOM", "f4"), ("zCOM", "f4")]


def b64z(data: bytes, level: int = 6) -> str:
    return base64.b64encode(zlib.compress(data, level)).decode("ascii")


def shuffle_f32(a: np.ndarray) -> bytes:
    b = np.ascontiguousarray(a, dtype="<f4").reshape(-1).view(np.uint8).reshape(-1, 4)
    return np.ascontiguousarray(b.T).tobytes()


def flat_ids(frame) -> np.ndarray:
    """Cell ids x fastest (the lattice's own order)."""
    return np.ravel(frame.cell_id, order="F")


def default_color(columns) -> str:
    """Colour by the first categorical cell-dict column (e.g. the protocell role) when there is
    one, else by type."""
    for c in columns:
        if c["kind"] == "cat":
            return "col:" + c["name"]
    return "type"


def encode_run(run_dir: str, every: int = 1, max_frames: int | None = None, fields=None) -> dict:
    """``fields``: names of the chemical fields to include (None: all; they are exact float32
    and dominate the page's size when the run has large ones)."""
    rf = RunFrames(run_dir)
    if fields is not None:
        unknown = [f for f in fields if f not in rf.field_names]
        if unknown:
            from cpm.io.frames import FramesError
            raise FramesError(f"{run_dir}: no field {', '.join(unknown)} (the run has "
                              f"{', '.join(rf.field_names) or 'no chemical fields'})")
        rf.field_names = [f for f in rf.field_names if f in fields]
    idx = list(range(0, len(rf), max(1, int(every))))
    if max_frames is not None and len(idx) > max_frames:
        idx = idx[:max_frames]
    frames = [rf.load(i) for i in idx]
    # column kinds and categories over the whole run
    kinds: dict[str, str] = {}
    cats: dict[str, list] = {}
    for fr in frames:
        for k, (kind, vals) in fr.columns.items():
            kinds.setdefault(k, kind)
            if kinds[k] != kind:
                kinds[k] = "cat"
    for k, kind in kinds.items():
        if kind == "cat":
            s = set()
            for fr in frames:
                if k in fr.columns:
                    s.update(str(v) for v in fr.columns[k][1] if str(v) != "")
            cats[k] = sorted(s)
    max_id = max((int(fr.cell_id.max(initial=0)) for fr in frames), default=0)
    id_bytes = 1 if max_id < 256 else 2 if max_id < 65536 else 4
    id_dt = {1: "<u1", 2: "<u2", 4: "<u4"}[id_bytes]
    nums = {"volume": [np.inf, -np.inf], "surface": [np.inf, -np.inf], "xCOM": [np.inf, -np.inf],
            "yCOM": [np.inf, -np.inf], "zCOM": [np.inf, -np.inf]}
    for k, kind in kinds.items():
        if kind == "num":
            nums[k] = [np.inf, -np.inf]
    frange = {n: [np.inf, -np.inf] for n in rf.field_names}
    summary: dict[str, list] = {"cells": [], "mean volume": [], "mean surface": []}
    type_ids = sorted(t for t in rf.type_names if t > 0)

    out_frames = []
    prev = None
    for j, fr in enumerate(frames):
        ids = flat_ids(fr).astype(id_dt)
        key = j % KEY_EVERY == 0
        payload = ids if key else np.bitwise_xor(ids, prev)
        prev = ids
        n = len(fr.cells["id"])
        com = fr.cells["com"]
        table = {"id": fr.cells["id"], "type": fr.cells["type"], "volume": fr.cells["volume"],
                 "surface": fr.cells["surface"], "xCOM": com[:, 0], "yCOM": com[:, 1], "zCOM": com[:, 2]}
        parts = [np.asarray(table[name], dtype="<" + dt).tobytes() for name, dt in FIXED]
        for k, kind in kinds.items():
            if kind == "num":
                v = fr.columns[k][1].astype("<f4") if k in fr.columns and fr.columns[k][0] == "num" \
                    else np.full(n, np.nan, "<f4")
                table[k] = v
                parts.append(v.tobytes())
            else:
                code = {c: i for i, c in enumerate(cats[k])}
                v = fr.columns.get(k, (None, np.full(n, "")))[1]
                parts.append(np.array([code.get(str(s), -1) for s in v], dtype="<i4").tobytes())
                for c in cats[k]:
                    summary.setdefault(f"count {k}={c}", []).append(int(sum(1 for s in v if str(s) == c)))
        for k, r in nums.items():
            v = np.asarray(table[k], dtype=np.float64)
            v = v[np.isfinite(v)]
            if v.size:
                r[0], r[1] = min(r[0], float(v.min())), max(r[1], float(v.max()))
        fields = {}
        for name in rf.field_names:
            a = fr.fields[name]
            frange[name] = [min(frange[name][0], float(a.min())), max(frange[name][1], float(a.max()))]
            fields[name] = b64z(shuffle_f32(np.ravel(a, order="F")))
            summary.setdefault(f"{name} mean", []).append(float(a.mean(dtype=np.float64)))
            summary.setdefault(f"{name} max", []).append(float(a.max()))
        summary["cells"].append(n)
        summary["mean volume"].append(float(fr.cells["volume"].mean()) if n else 0.0)
        summary["mean surface"].append(float(fr.cells["surface"].mean()) if n else 0.0)
        types = fr.cells["type"]
        for t in type_ids:
            sel = types == t
            nm = rf.type_names[t]
            summary.setdefault(f"cells {nm}", []).append(int(sel.sum()))
            for ax, c in (("x", 0), ("y", 1), ("z", 2)):
                if ax == "z" and rf.dims[2] == 1:
                    continue
                summary.setdefault(f"mean {ax}COM {nm}", []).append(float(com[sel, c].mean()) if sel.any() else None)
        for k, kind in kinds.items():
            if kind == "num":
                v = np.asarray(table[k], dtype=np.float64)
                v = v[np.isfinite(v)]
                summary.setdefault(f"mean {k}", []).append(float(v.mean()) if v.size else None)
        out_frames.append({"mcs": fr.mcs, "key": key, "ids": b64z(payload.tobytes()), "n": n,
                           "table": b64z(b"".join(parts)), "fields": fields})

    columns = []
    for k, kind in kinds.items():
        c = {"name": k, "kind": kind}
        if kind == "cat":
            c["categories"] = cats[k]
        columns.append(c)
    ranges = {k: ([r[0], r[1]] if np.isfinite(r[0]) else [0.0, 1.0]) for k, r in nums.items()}
    frange = {k: ([r[0], r[1]] if np.isfinite(r[0]) else [0.0, 1.0]) for k, r in frange.items()}
    # summary series may have been started late (a column first seen in frame j): pad at the front
    F = len(out_frames)
    summary = {k: [None] * (F - len(v)) + v for k, v in summary.items()}
    meta = {"dims": list(rf.dims), "periodic": rf.meta.get("periodic"), "label": rf.meta.get("label", ""),
            "type_names": {str(k): v for k, v in sorted(rf.type_names.items())}, "fields": rf.field_names,
            "id_bytes": id_bytes, "key_every": KEY_EVERY, "columns": columns, "ranges": ranges,
            "field_ranges": frange, "default_color": default_color(columns)}
    return {"meta": meta, "frames": out_frames, "summary": summary}


def payload_json(data: dict) -> str:
    """JSON safe inside a <script> element (no '</' sequence)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
