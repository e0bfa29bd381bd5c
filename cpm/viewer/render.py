"""Pictures of recorded frames with numpy (``cpm movie``; the run's ``field.png`` when cells carry a
role): the same colourings as the HTML player.

``color``: ``"type"``, ``"id"``, a fixed numeric column (``volume``, ``surface``, ``xCOM``,
``yCOM``, ``zCOM``) or a cell-dict column by name (numeric: viridis over the run's range;
categorical: tab10 by sorted category).  Images have x to the right and y (z for x/y slices) up;
each site is ``scale`` x ``scale`` pixels with a black border pixel row/column where the next
site belongs to another cell.
"""
from __future__ import annotations

import numpy as np

FIXED_NUMERIC = ("volume", "surface", "xCOM", "yCOM", "zCOM")
MISSING = np.array([200, 200, 200], dtype=np.uint8)


class ColorError(ValueError):
    pass


def _u8(rgb) -> np.ndarray:
    return np.clip(np.round(np.asarray(rgb, dtype=np.float64) * 255), 0, 255).astype(np.uint8)


def viridis(t: np.ndarray) -> np.ndarray:
    import matplotlib
    return _u8(matplotlib.colormaps["viridis"](np.clip(np.nan_to_num(t, nan=0.0), 0, 1))[..., :3])


def tab10(i: int) -> np.ndarray:
    import matplotlib
    return _u8(matplotlib.colormaps["tab10"](i % 10)[:3])


def choices(frames_or_columns) -> list[str]:
    cols = frames_or_columns
    return ["type", "id", *FIXED_NUMERIC, *cols]


def frame_column(frame, name):
    """(kind, values aligned with frame.cells['id']) of a colouring column, or None."""
    c = frame.cells
    fixed = {"volume": c["volume"], "surface": c["surface"], "xCOM": c["com"][:, 0], "yCOM": c["com"][:, 1],
             "zCOM": c["com"][:, 2]}
    if name in fixed:
        return "num", np.asarray(fixed[name], dtype=np.float64)
    return frame.columns.get(name)


class Colorer:
    """Colour lookup for one colouring over a whole run (global ranges and categories)."""

    def __init__(self, rf, color: str, frames=None):
        """``rf``: a RunFrames (or anything with ``type_names``, id -> name); ``frames``: the
        frames the ranges and categories are taken over (default: all of ``rf``)."""
        from cpm.io.outputs import type_colors
        self.color = color
        self.n_types = max(rf.type_names) + 1
        self.type_rgb = _u8(type_colors(self.n_types))
        self.kind = None
        if color in ("type", "id"):
            self.kind = color
            return
        frames = frames if frames is not None else list(rf)
        kinds = {frame_column(f, color)[0] for f in frames if frame_column(f, color) is not None}
        if not kinds:
            known = sorted({k for f in frames for k in f.columns})
            raise ColorError(f"unknown colouring {color!r}: choose type, id, {', '.join(FIXED_NUMERIC)}"
                             + (f" or a cell column ({', '.join(known)})" if known else " (this run's cells have "
                                "no dict columns)"))
        self.kind = "cat" if "cat" in kinds else "num"
        if self.kind == "num":
            vals = np.concatenate([frame_column(f, color)[1] for f in frames if frame_column(f, color) is not None])
            vals = vals[np.isfinite(vals)]
            self.range = (float(vals.min()), float(vals.max())) if vals.size else (0.0, 1.0)
        else:
            cats = set()
            for f in frames:
                fc = frame_column(f, color)
                if fc is not None:
                    cats.update(str(v) for v in fc[1] if str(v) != "")
            self.categories = sorted(cats)

    def lut(self, frame) -> np.ndarray:
        """(max id + 1, 3) uint8 colours by cell id; Medium white."""
        ids = frame.cells["id"]
        n = int(max(ids.max(initial=0), frame.cell_id.max(initial=0))) + 1
        lut = np.full((n, 3), 255, dtype=np.uint8)
        if self.kind == "type":
            lut[ids] = self.type_rgb[frame.cells["type"]]
        elif self.kind == "id":
            h = (ids * 0.61803398875) % 1.0
            import matplotlib.colors as mc
            lut[ids] = _u8(mc.hsv_to_rgb(np.stack([h, np.full_like(h, 0.6), np.full_like(h, 0.9)], axis=1)))
        else:
            fc = frame_column(frame, self.color)
            if fc is None:
                lut[ids] = MISSING
            elif self.kind == "num":
                lo, hi = self.range
                v = np.asarray(fc[1], dtype=np.float64)
                t = (v - lo) / (hi - lo) if hi > lo else np.full_like(v, 0.5)
                c = viridis(t)
                c[~np.isfinite(v)] = MISSING
                lut[ids] = c
            else:
                code = {c: i for i, c in enumerate(self.categories)}
                for i, v in zip(ids, fc[1]):
                    k = code.get(str(v))
                    lut[i] = MISSING if k is None else tab10(k)
        return lut

    def legend(self) -> list[tuple[str, np.ndarray]]:
        if self.kind == "type":
            return []
        if self.kind == "cat":
            return [(c, tab10(i)) for i, c in enumerate(self.categories)]
        return []


def slice_of(a: np.ndarray, axis: str, k: int) -> np.ndarray:
    """2D (u, v) slice of an (nx, ny, nz) array: z -> (x, y), y -> (x, z), x -> (y, z)."""
    if axis == "x":
        return a[k, :, :]
    if axis == "y":
        return a[:, k, :]
    return a[:, :, k]


def render(frame, colorer: Colorer, axis="z", k=None, scale=None, borders=True, field=None, field_mode="under",
           field_range=None) -> np.ndarray:
    """(rows, columns, 3) uint8 picture of one slice."""
    ids = frame.cell_id
    if k is None:
        k = ids.shape["xyz".index(axis)] // 2 if ids.shape[2] > 1 else 0
    sl = slice_of(ids, axis, k)                          # (W, H)
    W, H = sl.shape
    if scale is None:
        scale = max(2, min(8, 800 // max(W, H)))
    rgb = colorer.lut(frame)[sl]                         # (W, H, 3)
    if field is not None:
        f = slice_of(frame.fields[field], axis, k).astype(np.float64)
        lo, hi = field_range if field_range is not None else (float(f.min()), float(f.max()))
        heat = viridis((f - lo) / (hi - lo) if hi > lo else np.full_like(f, 0.5))
        where = np.ones_like(sl, dtype=bool) if field_mode == "only" else (sl == 0)
        rgb[where] = heat[where]
    big = np.repeat(np.repeat(rgb, scale, axis=0), scale, axis=1)
    if borders:
        right = np.zeros((W, H), dtype=bool)
        up = np.zeros((W, H), dtype=bool)
        right[:-1, :] = sl[:-1, :] != sl[1:, :]
        up[:, :-1] = sl[:, :-1] != sl[:, 1:]
        e = np.zeros((W * scale, H * scale), dtype=bool)
        e[scale - 1::scale, :] |= np.repeat(right, scale, axis=1)
        e[:, scale - 1::scale] |= np.repeat(up, scale, axis=0)
        big[e] = 0
    return np.ascontiguousarray(np.transpose(big, (1, 0, 2))[::-1])   # rows = v from the top


def role_picture(sim, path, title=None) -> bool:
    """The run's ``field.png`` coloured by the first categorical entry of the cells' dicts (the
    protocell role, ``Phenotype``) when the run has one, with a legend; False (nothing written)
    when it has none, so the caller draws the usual picture by type."""
    from types import SimpleNamespace
    from cpm.io.frames import Frame, cell_dicts_of, cell_table, dict_columns
    dicts = cell_dicts_of(sim)
    if not dicts:
        return False
    ids, types, vol, surf, com = cell_table(sim)
    cols = dict_columns(ids, dicts)
    cat = next((k for k, (kind, _) in cols.items() if kind == "cat"), None)
    if cat is None:
        return False
    grid = np.asarray(sim.lattice.grid)
    frame = Frame(int(sim.mcs), grid, {}, {"id": ids, "type": types, "volume": vol, "surface": surf, "com": com},
                  cols)
    colorer = Colorer(SimpleNamespace(type_names=sim.type_names), cat, [frame])
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    nx, ny = grid.shape[:2]
    img = render(frame, colorer, axis="z", k=0, scale=max(1, min(8, 800 // max(nx, ny))))
    fig, ax = plt.subplots(figsize=(6.4, 6.4 * ny / max(nx, 1) + 0.4), dpi=130)
    ax.imshow(img, extent=(0, nx, 0, ny), interpolation="nearest")
    ax.set_xlabel("x (pixels)")
    ax.set_ylabel("y (pixels)")
    if title:
        ax.set_title(title)
    handles = [matplotlib.patches.Patch(facecolor=c / 255, edgecolor="k", label=f"{cat} {name}")
               for name, c in colorer.legend()]
    handles.append(matplotlib.patches.Patch(facecolor=MISSING / 255, edgecolor="k", label=f"no {cat}"))
    ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return True
