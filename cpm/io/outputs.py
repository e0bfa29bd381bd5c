"""Run folder outputs: summary.json, cells.csv, a PNG of the cell field."""
from __future__ import annotations

import csv
import json
import os

import numpy as np

import cpm


def write_cells_csv(sim, path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "type", "volume", "surface", "xCOM", "yCOM", "zCOM"])
        for row in sim.cell_table_rows():
            w.writerow([row[0], row[1], row[2], row[3], f"{row[4]:.6f}", f"{row[5]:.6f}", f"{row[6]:.6f}"])


def summary_dict(sim, result, extra=None) -> dict:
    st = sim.stats
    secs = result.seconds if result is not None else sim.sweep_seconds
    d = {
        "mcs": result.mcs if result is not None else sim.mcs,
        "sweeps": result.sweeps if result is not None else None,
        "attempts": st.attempts,
        "energy_evaluations": st.evaluated,
        "accepted": st.accepted,
        "seconds": secs,
        "sweep_seconds": sim.sweep_seconds,
        "compile_seconds": sim.compile_seconds,
        "attempts_per_second": (st.attempts / sim.sweep_seconds) if sim.sweep_seconds > 0 else None,
        "mcs_per_second": (result.sweeps / sim.sweep_seconds) if (result and sim.sweep_seconds > 0) else None,
        "seed": sim.seed,
        "sampler": sim.sampler,
        "rng": sim.rng_kind,
        "cc3d_version": sim.semantics.label,
        "cpm_version": cpm.__version__,
        "lattice": list(sim.lattice.dims),
        "cells": len(sim.cells),
        "terms": [tk.name for tk in sim.term_kernels],
        "stopped_by_steppable": bool(result.stopped) if result is not None else False,
    }
    if result is not None and result.replay is not None:
        r = result.replay
        d["test_run"] = {"rows": r.rows, "checked": r.checked, "ok": r.ok, "mismatch": r.mismatch,
                         "missing_terms": r.missing_terms, "max_abs_err": r.max_abs_err}
    if extra:
        d.update(extra)
    return d


def write_summary(sim, result, path, extra=None) -> dict:
    d = summary_dict(sim, result, extra)
    with open(path, "w") as f:
        json.dump(d, f, indent=2)
    return d


def type_colors(n_types: int) -> np.ndarray:
    """Medium white, then a qualitative palette."""
    import matplotlib
    cmap = matplotlib.colormaps["tab10"]
    cols = np.ones((max(n_types, 1), 3))
    for t in range(1, n_types):
        cols[t] = cmap((t - 1) % 10)[:3]
    return cols


def render_field(sim, path, z: int = 0, title: str | None = None) -> None:
    """PNG of one z-plane: cells coloured by type, borders between cells in black."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    grid = sim.lattice.grid[:, :, z]
    types = sim.cells.ci[grid, 0]
    img = type_colors(sim.n_types)[types]
    border = np.zeros(grid.shape, dtype=bool)
    border[1:, :] |= grid[1:, :] != grid[:-1, :]
    border[:, 1:] |= grid[:, 1:] != grid[:, :-1]
    img[border] = 0.0
    nx, ny = grid.shape
    fig, ax = plt.subplots(figsize=(6, 6 * ny / max(nx, 1)), dpi=max(100, min(300, int(2 * max(nx, ny) / 6))))
    ax.imshow(np.transpose(img, (1, 0, 2)), origin="lower", interpolation="nearest")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title:
        ax.set_title(title)
    handles = [matplotlib.patches.Patch(color=type_colors(sim.n_types)[t], label=n)
               for t, n in sorted(sim.type_names.items()) if t > 0]
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def ensure_dir(path) -> str:
    os.makedirs(path, exist_ok=True)
    return path
