"""Run folder outputs: summary.json, cells.csv, a PNG of the cell field; and the run folder's
preparation (:func:`prepare_run_folder`: checked and made writable before the first MCS, one
policy for every command, see docs/cli.md)."""
from __future__ import annotations

import csv
import json
import os
import shutil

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
        # a signal (SIGINT/SIGTERM) stopped the run after "mcs" MCS; "signal" names it
        "interrupted": bool(getattr(result, "interrupted", None)),
    }
    if getattr(result, "interrupted", None):
        d["signal"] = result.interrupted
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


def field_image(sim, z: int = 0, scale: int | None = None) -> np.ndarray:
    """RGB image (x right, y up) of one z-plane: cells coloured by type, one-sub-pixel black
    borders between different cells; each lattice site becomes scale × scale pixels."""
    grid = np.asarray(sim.lattice.grid[:, :, z])
    nx, ny = grid.shape
    if scale is None:
        scale = max(1, min(8, 800 // max(nx, ny)))
    types = sim.cells.ci[grid, 0]
    img = type_colors(sim.n_types)[types]                       # (nx, ny, 3)
    big = np.repeat(np.repeat(img, scale, axis=0), scale, axis=1)
    g = np.repeat(np.repeat(grid, scale, axis=0), scale, axis=1)
    edge = np.zeros(g.shape, dtype=bool)
    edge[:-1, :] |= g[:-1, :] != g[1:, :]
    edge[:, :-1] |= g[:, :-1] != g[:, 1:]
    big[edge] = 0.0
    return np.transpose(big, (1, 0, 2))[::-1]                   # rows = y from the top


def render_field(sim, path, z: int = 0, title: str | None = None) -> None:
    """PNG of one z-plane, coloured by type with cell borders, legend of type names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    nx, ny = sim.lattice.dims[0], sim.lattice.dims[1]
    img = field_image(sim, z)
    fig, ax = plt.subplots(figsize=(6.4, 6.4 * ny / max(nx, 1) + 0.4), dpi=130)
    ax.imshow(img, extent=(0, nx, 0, ny), interpolation="nearest")
    ax.set_xlabel("x (pixels)")
    ax.set_ylabel("y (pixels)")
    if title:
        ax.set_title(title)
    cols = type_colors(sim.n_types)
    handles = [matplotlib.patches.Patch(facecolor=cols[t], edgecolor="k", label=n)
               for t, n in sorted(sim.type_names.items()) if t > 0]
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def ensure_dir(path) -> str:
    os.makedirs(path, exist_ok=True)
    return path


# ----------------------------------------------------------------------------- the run folder
MARKER = ".cpm-run"              # written first into every run folder cpm prepares
RESULT_FILES = ("summary.json", "measure.json")   # a folder holding one of these is a cpm run folder


class OutputFolderError(Exception):
    """The output folder cannot be used (not writable, a file, another run's folder).  The
    message is one line naming the folder and what would be right."""


def is_run_folder(path) -> bool:
    """True for a folder cpm wrote a run into (its marker, or a summary.json/measure.json)."""
    return any(os.path.isfile(os.path.join(path, n)) for n in (MARKER,) + RESULT_FILES)


def _contents(path) -> list[str]:
    return sorted(n for n in os.listdir(path) if n != MARKER)


def prepare_run_folder(path, overwrite: bool = False, command: str = "run", option: str = "--out") -> str:
    """Make ``path`` ready for a run, before anything is computed; returns it.

    Policy (docs/cli.md): an empty or new folder is used; a folder that already holds files
    is refused (:class:`OutputFolderError`) unless ``overwrite``, and then only when it is a
    cpm run folder (:func:`is_run_folder`), whose contents are removed first — so a folder
    never mixes the files of two runs.  The folder is checked for writability by writing
    its marker file (``.cpm-run``)."""
    path = os.fspath(path)
    shown = path
    if os.path.exists(path) and not os.path.isdir(path):
        raise OutputFolderError(f"{option} {shown}: is an existing file, not a folder; give a folder path")
    try:
        os.makedirs(path, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        parent = _file_on_the_way(path)
        raise OutputFolderError(f"{option} {shown}: cannot create the folder: {parent} is a file") from None
    except PermissionError:
        raise OutputFolderError(f"{option} {shown}: cannot create the folder: permission denied "
                                f"(give a folder you can write to)") from None
    except OSError as e:
        raise OutputFolderError(f"{option} {shown}: cannot create the folder: {e.strerror}") from None
    try:
        present = _contents(path)
    except PermissionError:
        raise OutputFolderError(f"{option} {shown}: the folder cannot be read (permission denied)") from None
    if present:
        listed = ", ".join(present[:3]) + (", ..." if len(present) > 3 else "")
        if not overwrite:
            what = "another run's files" if is_run_folder(path) else "files"
            raise OutputFolderError(f"{option} {shown}: the folder already holds {what} ({listed}); give "
                                    f"--overwrite to replace that run, or another {option} folder")
        if not is_run_folder(path):
            raise OutputFolderError(f"{option} {shown}: the folder holds files ({listed}) but is not a cpm run "
                                    f"folder (no {MARKER} or summary.json); --overwrite only replaces run folders, "
                                    f"so give an empty or new {option} folder")
        try:
            for n in present:
                p = os.path.join(path, n)
                if os.path.isdir(p) and not os.path.islink(p):
                    shutil.rmtree(p)
                else:
                    os.remove(p)
        except OSError as e:
            raise OutputFolderError(f"{option} {shown}: --overwrite could not clear the folder: "
                                    f"{e.strerror} ({e.filename})") from None
    try:
        with open(os.path.join(path, MARKER), "w") as f:
            json.dump({"command": f"cpm {command}", "cpm_version": cpm.__version__}, f)
            f.write("\n")
    except OSError as e:
        why = "permission denied" if isinstance(e, PermissionError) else e.strerror
        raise OutputFolderError(f"{option} {shown}: the folder is not writable ({why}); give a folder "
                                f"you can write to") from None
    return path


def check_writable_folder(path, option: str = "output folder") -> str:
    """Create ``path`` if needed and check that files can be written there (no policy on what it
    already holds: CC3DCaller and scripts choose their folders); :class:`OutputFolderError`."""
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise OutputFolderError(f"{option} {path}: is an existing file, not a folder")
    try:
        os.makedirs(path, exist_ok=True)
        probe = os.path.join(path, f".cpm-write-test-{os.getpid()}")
        with open(probe, "w"):
            pass
        os.remove(probe)
    except (FileExistsError, NotADirectoryError):
        raise OutputFolderError(f"{option} {path}: cannot create the folder: {_file_on_the_way(path)} "
                                f"is a file") from None
    except OSError as e:
        why = "permission denied" if isinstance(e, PermissionError) else e.strerror
        raise OutputFolderError(f"{option} {path}: the folder is not writable ({why})") from None
    return path


def _file_on_the_way(path) -> str:
    """The first existing non-folder among ``path`` and its parents."""
    p = os.path.abspath(path)
    chain = []
    while True:
        chain.append(p)
        q = os.path.dirname(p)
        if q == p:
            break
        p = q
    for p in reversed(chain):
        if os.path.exists(p) and not os.path.isdir(p):
            return p
    return path
