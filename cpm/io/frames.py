"""Frames of a run: what ``cpm run --snapshot-every N`` records for ``cpm view``, ``cpm movie``
and ``cpm export``.

Layout of a run folder's ``frames/``:

- ``meta.json``: written once, before the first frame: lattice dims, periodic axes, type names
  (id -> name), chemical field names, the model's label.
- ``frame_<mcs:07d>.npz``: one per frame, ``mcs`` = MCS completed when it was taken.  Each is
  written to ``<name>.tmp`` and renamed (``os.replace``, atomic on POSIX), so an interrupted run
  (Ctrl-C, a crash) leaves only complete frames; readers list ``frame_*.npz``, never the index.
- ``index.jsonl``: one line per frame written (mcs, file, cells), appended after its rename;
  informative (a kill between the rename and the append leaves it one frame behind).

A frame's ``.npz`` (deflate level 1: fast, and a cell field compresses ~10-50x) holds

- ``cell_id``: the cell field, (nx, ny, nz) in ``[x, y, z]`` order, the smallest unsigned
  dtype that holds the largest id (0 = Medium);
- ``field.<name>``: each chemical field, float32 (nx, ny, nz), exactly as the solver holds it;
- the cell table, one row per live cell in ascending id: ``cells.id`` (int64), ``cells.type``
  (type id), ``cells.volume``, ``cells.surface`` (pixels / neighbour pairs, as ``cells.csv``),
  ``cells.com`` (n, 3) float64 centre of mass (CompuCell3D's when the CenterOfMass tracker
  runs, else the mean pixel coordinate);
- ``columns.json``: the scalar entries of the cells' Python dicts (``cell.dict``, steppable
  runs): ``{key: {"kind": "num" | "cat", "entry": "colN"}}``; ``colN`` holds float64 values
  (NaN where a cell lacks the key; bools as 0/1) or strings ("" where missing).
"""
from __future__ import annotations

import glob
import io
import json
import math
import numbers
import os
import sys
import zipfile
from dataclasses import dataclass, field

import numpy as np
from numba import njit

FORMAT = 1
FRAME_GLOB = "frame_*.npz"


# ----------------------------------------------------------------------------- writing
def _atomic_bytes(path: str, data: bytes) -> None:
    tmp = path + ".tmp"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


def _npz_bytes(arrays: dict) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as z:
        for name, arr in arrays.items():
            with z.open(name + ".npy", "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.asanyarray(arr), allow_pickle=False)
    return buf.getvalue()


def id_dtype(max_id: int):
    for dt in (np.uint8, np.uint16, np.uint32):
        if max_id <= np.iinfo(dt).max:
            return dt
    return np.uint64


@njit(cache=True)
def _site_sums(field, nx, ny, nz, offsets, per_x, per_y, per_z, n_cells):
    """One pass over the lattice: per cell id the pixel count, raw coordinate sums and the
    surface (pairs (own site, valid neighbour of another cell) over ``offsets``, as
    cc3d-semantics §4.2 counts them; cpm.energy.base.surfaces_from_lattice is the reference)."""
    cnt = np.zeros(n_cells, np.int64)
    sx = np.zeros(n_cells, np.float64)
    sy = np.zeros(n_cells, np.float64)
    sz = np.zeros(n_cells, np.float64)
    surf = np.zeros(n_cells, np.int64)
    n_off = offsets.shape[0]
    r = 0                                   # sites at least r from every face need no wrap test
    flat = np.empty(n_off, np.int64)
    for k in range(n_off):
        r = max(r, abs(offsets[k, 0]), abs(offsets[k, 1]), abs(offsets[k, 2]))
        flat[k] = offsets[k, 0] + nx * (offsets[k, 1] + ny * offsets[k, 2])
    p = 0
    for z in range(nz):
        zin = r <= z < nz - r or (nz == 1 and offsets[:, 2].max() == 0 and offsets[:, 2].min() == 0)
        for y in range(ny):
            yin = zin and r <= y < ny - r
            for x in range(nx):
                c = field[p]
                cnt[c] += 1
                sx[c] += x
                sy[c] += y
                sz[c] += z
                if yin and r <= x < nx - r:
                    for k in range(n_off):
                        if field[p + flat[k]] != c:
                            surf[c] += 1
                    p += 1
                    continue
                p += 1
                for k in range(n_off):
                    qx = x + offsets[k, 0]
                    qy = y + offsets[k, 1]
                    qz = z + offsets[k, 2]
                    if qx < 0 or qx >= nx:
                        if not per_x:
                            continue
                        qx %= nx
                    if qy < 0 or qy >= ny:
                        if not per_y:
                            continue
                        qy %= ny
                    if qz < 0 or qz >= nz:
                        if not per_z:
                            continue
                        qz %= nz
                    if field[qx + nx * (qy + ny * qz)] != c:
                        surf[c] += 1
    return cnt, sx, sy, sz, surf


def site_sums(sim):
    lat = sim.lattice
    nx, ny, nz = (int(d) for d in lat.dims)
    per = [bool(v) for v in lat.periodic_arr]
    return _site_sums(lat.field, nx, ny, nz, np.ascontiguousarray(sim.surface_offsets, dtype=np.int64),
                      per[0], per[1], per[2], int(sim.cells.capacity))


def lattice_surfaces(sim) -> np.ndarray:
    """Per-cell surface counted from the lattice (no SurfaceTracker compiled in)."""
    return site_sums(sim)[4]


def cell_table(sim):
    """(ids, types, volumes, surfaces, com (n, 3)) of the live cells.  Surface and centre of mass
    from the trackers when they run (CompuCell3D's values), else from one pass over the lattice
    (surface: the same pair count; centre of mass: the mean pixel coordinate)."""
    from cpm.cells import SURFACE, TYPE, VOLUME, XCM, YCM, ZCM
    ci, cf = sim.cells.ci, sim.cells.cf
    ids = sim.cells.alive_ids()
    vol = ci[ids, VOLUME].astype(np.int64)
    V = np.maximum(vol, 1).astype(np.float64)
    have_surf, have_com = "surface" in sim.trackers, "com" in sim.trackers
    sums = None if (have_surf and have_com) else site_sums(sim)
    surf = ci[ids, SURFACE].astype(np.int64) if have_surf else sums[4][ids]
    if have_com:
        com = np.stack([cf[ids, XCM] / V, cf[ids, YCM] / V, cf[ids, ZCM] / V], axis=1)
    else:
        cnt = np.maximum(sums[0][ids], 1).astype(np.float64)
        com = np.stack([sums[1][ids] / cnt, sums[2][ids] / cnt, sums[3][ids] / cnt], axis=1)
    com[vol <= 0] = 0.0
    return ids.astype(np.int64), ci[ids, TYPE].astype(np.int16), vol, surf, com


def cell_dicts_of(sim):
    """The Python cell dicts of ``sim`` when a steppable session runs it (else None); looked up
    without importing the steppable layer into plain runs."""
    setup = sys.modules.get("steppables.compucellsetup")
    s = getattr(getattr(setup, "persistent_globals", None), "session", None) if setup else None
    if s is None or getattr(s, "sim", None) is not sim:
        return None
    return getattr(s.inventory, "_dicts", None)


def _scalar(v):
    """('num', float) / ('cat', str) for a scalar dict entry, None for anything else."""
    if isinstance(v, (bool, np.bool_)):
        return "num", float(v)
    if isinstance(v, numbers.Real):
        return "num", float(v)
    if isinstance(v, str):
        return "cat", v
    return None


def dict_columns(ids, dicts) -> dict:
    """{key: (kind, values)} of the scalar entries of the cells' dicts; a key whose values mix
    numbers and strings is categorical (numbers written as text)."""
    if not dicts:
        return {}
    seen: dict[str, str] = {}
    rows = []
    for c in ids:
        d = dicts.get(int(c))
        r = {}
        if d:
            for k, v in d.items():
                if not isinstance(k, str):
                    continue
                sv = _scalar(v)
                if sv is None:
                    continue
                r[k] = sv
                seen[k] = "cat" if (seen.get(k, sv[0]) != sv[0]) else sv[0]
        rows.append(r)
    cols = {}
    for k, kind in seen.items():
        if kind == "num":
            vals = np.array([r[k][1] if k in r else np.nan for r in rows], dtype=np.float64)
        else:
            vals = np.array([(str(r[k][1]) if r[k][0] == "cat" else repr(r[k][1])) if k in r else ""
                             for r in rows])
            if vals.dtype.kind != "U":
                vals = vals.astype("U1")
        cols[k] = (kind, vals)
    return cols


def run_label(sim) -> str:
    m = sim.model
    label = m.source_file or (m.project.path if getattr(m, "project", None) is not None else None) or "model"
    return os.path.basename(str(label))


class FrameWriter:
    """Callable ``writer(mcs)`` that records one frame of ``sim`` into ``<run>/frames/``."""

    def __init__(self, sim, run_dir: str):
        self.sim = sim
        self.dir = os.path.join(run_dir, "frames")
        os.makedirs(self.dir, exist_ok=True)
        for old in glob.glob(os.path.join(self.dir, FRAME_GLOB)):   # a new run replaces old frames
            os.remove(old)
        lat = sim.lattice
        meta = {"format": FORMAT, "dims": [int(d) for d in lat.dims],
                "periodic": [bool(p) for p in lat.periodic_arr],
                "type_names": {str(k): v for k, v in sorted(sim.type_names.items())},
                "fields": list(sim.fields.names) if sim.fields is not None else [],
                "label": run_label(sim)}
        _atomic_bytes(os.path.join(self.dir, "meta.json"), json.dumps(meta, indent=1).encode())
        self._index = open(os.path.join(self.dir, "index.jsonl"), "w")

    def close(self):
        if not self._index.closed:
            self._index.close()

    def __call__(self, mcs: int) -> str:
        sim = self.sim
        mcs = int(mcs)
        grid = np.asarray(sim.lattice.grid)
        ids, types, vol, surf, com = cell_table(sim)
        max_id = int(ids[-1]) if ids.size else 0
        arrays = {"cell_id": grid.astype(id_dtype(max_id)), "mcs": np.array(mcs, dtype=np.int64),
                  "cells.id": ids, "cells.type": types, "cells.volume": vol, "cells.surface": surf,
                  "cells.com": com}
        if sim.fields is not None:
            for name in sim.fields.names:
                arrays["field." + name] = np.asarray(sim.fields.view(name), dtype=np.float32)
        spec = {}
        for i, (k, (kind, vals)) in enumerate(dict_columns(ids, cell_dicts_of(sim)).items()):
            spec[k] = {"kind": kind, "entry": f"col{i}"}
            arrays[f"col{i}"] = vals
        arrays["columns.json"] = np.frombuffer(json.dumps(spec).encode(), dtype=np.uint8)
        name = f"frame_{mcs:07d}.npz"
        _atomic_bytes(os.path.join(self.dir, name), _npz_bytes(arrays))
        if not self._index.closed:                  # one line per frame, after the frame is in place
            self._index.write(json.dumps({"mcs": mcs, "file": name, "cells": int(ids.size)}) + "\n")
            self._index.flush()
        return name


class Snapshots:
    """The run's per-MCS recording hook (``Runner.snapshot``): a frame every ``frames_every`` MCS,
    a PNG every ``png_every`` MCS (``snapshots/field_<mcs>.png``); ``every`` is the period at
    which the runner must call it (their gcd).  ``finish(mcs)`` adds the last frame of a run
    whose length is not a multiple of ``frames_every``."""

    def __init__(self, sim, out: str, frames_every: int = 0, png_every: int = 0):
        for name, v in (("--snapshot-every", frames_every), ("--png-every", png_every)):
            if v < 0:
                raise ValueError(f"{name} must be a positive number of MCS (0 = off), got {v}")
        self.sim, self.out = sim, out
        self.frames_every, self.png_every = int(frames_every), int(png_every)
        self.every = math.gcd(self.frames_every, self.png_every)
        self.frames = FrameWriter(sim, out) if self.frames_every else None
        self.last = None

    def __call__(self, mcs: int) -> None:
        if self.frames is not None and mcs % self.frames_every == 0:
            self.frames(mcs)
            self.last = mcs
        if self.png_every and mcs % self.png_every == 0:
            from cpm.io import outputs
            d = outputs.ensure_dir(os.path.join(self.out, "snapshots"))
            outputs.render_field(self.sim, os.path.join(d, f"field_{mcs:07d}.png"), title=f"MCS {mcs}")

    def finish(self, mcs: int) -> None:
        if self.frames is not None:
            if self.last != mcs:
                self.frames(mcs)
                self.last = mcs
            self.frames.close()


# ----------------------------------------------------------------------------- reading
class FramesError(ValueError):
    """A run folder without readable frames (one clear message, no traceback)."""


@dataclass
class Frame:
    mcs: int
    cell_id: np.ndarray                  # (nx, ny, nz) int64
    fields: dict                         # name -> (nx, ny, nz) float32
    cells: dict                          # "id", "type", "volume", "surface", "com" -> arrays
    columns: dict = field(default_factory=dict)   # dict key -> (kind, values) aligned with cells["id"]

    def type_field(self, n_types: int | None = None) -> np.ndarray:
        """Type id per site (Medium 0)."""
        lut = np.zeros(int(self.cell_id.max(initial=0)) + 1, dtype=np.int64)
        lut[self.cells["id"]] = self.cells["type"]
        return lut[self.cell_id]


class RunFrames:
    """The frames of a run folder (``RUN`` or ``RUN/frames``), in MCS order."""

    def __init__(self, run_dir: str):
        d = run_dir
        if os.path.basename(os.path.normpath(d)) != "frames":
            d = os.path.join(run_dir, "frames")
        meta_path = os.path.join(d, "meta.json")
        if not os.path.isfile(meta_path):
            raise FramesError(f"{run_dir}: no recorded frames (expected {meta_path}); record them with "
                              f"`cpm run MODEL --out {run_dir} --snapshot-every N`")
        try:
            with open(meta_path) as f:
                self.meta = json.load(f)
        except (OSError, ValueError) as e:
            raise FramesError(f"{meta_path}: unreadable frame metadata ({e})") from None
        self.dir = d
        self.run_dir = os.path.dirname(os.path.normpath(d))
        self.paths = sorted(glob.glob(os.path.join(d, FRAME_GLOB)))
        if not self.paths:
            raise FramesError(f"{d}: no frame files (frame_*.npz); the run recorded none "
                              f"(--snapshot-every N larger than the run?)")
        self.mcs = [int(os.path.basename(p)[6:-4]) for p in self.paths]
        self.dims = tuple(int(v) for v in self.meta["dims"])
        self.type_names = {int(k): v for k, v in self.meta["type_names"].items()}
        self.field_names = list(self.meta.get("fields", []))

    def __len__(self):
        return len(self.paths)

    def load(self, i: int) -> Frame:
        p = self.paths[i]
        try:
            with np.load(p, allow_pickle=False) as z:
                spec = json.loads(bytes(z["columns.json"]).decode())
                cols = {k: (s["kind"], z[s["entry"]]) for k, s in spec.items()}
                cells = {k: z["cells." + k] for k in ("id", "type", "volume", "surface", "com")}
                fields = {n: z["field." + n] for n in self.field_names if "field." + n in z.files}
                return Frame(int(z["mcs"]), z["cell_id"].astype(np.int64), fields, cells, cols)
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as e:
            raise FramesError(f"{p}: unreadable frame ({e})") from None

    def __iter__(self):
        for i in range(len(self)):
            yield self.load(i)

