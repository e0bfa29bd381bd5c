"""``cpm view``: one self-contained HTML player of a run's frames (cpm/io/frames.py).

``build_html(run_dir)`` returns the page: ``player.html`` (markup, style and the whole player
script, no external resource) with the run's frames encoded by ``encode.py`` inlined as JSON.
"""
from __future__ import annotations

import html
import os

from cpm.viewer.encode import encode_run, payload_json


def palettes(n_types: int) -> tuple[list, list]:
    """Type colours as ``field.png`` draws them (Medium white, then tab10) and the category
    colours (tab10), as 0-255 integers."""
    import matplotlib
    from cpm.io.outputs import type_colors
    types = [[int(round(255 * c)) for c in row] for row in type_colors(n_types)]
    cmap = matplotlib.colormaps["tab10"]
    cats = [[int(round(255 * c)) for c in cmap(i)[:3]] for i in range(10)]
    return types, cats


def build_html(run_dir: str, every: int = 1, max_frames: int | None = None, title: str | None = None,
               fields=None) -> str:
    data = encode_run(run_dir, every=every, max_frames=max_frames, fields=fields)
    meta = data["meta"]
    n_types = max(int(k) for k in meta["type_names"]) + 1
    meta["type_colors"], meta["category_colors"] = palettes(n_types)
    title = title or f"cpm view: {meta['label'] or os.path.basename(os.path.abspath(run_dir))}"
    with open(os.path.join(os.path.dirname(__file__), "player.html"), encoding="utf-8") as f:
        page = f.read()
    return page.replace("__TITLE__", html.escape(title)).replace("__DATA__", payload_json(data), 1)


def write_html(run_dir: str, out: str, **kw) -> str:
    page = build_html(run_dir, **kw)
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, out)
    return out
