"""Figures in the paper's style (matplotlib, Agg; PNG files).

* :func:`vectors_figure` — paper Fig. 4/6/7/8: the K end vectors p_j from a common start,
  three full trajectories (sampled every 400 MCS), a scale bar of one cell diameter
  (10 µm), D and σ, and the morphology drawn in a corner.
* :func:`sector_figure` — paper Fig. 11/12: for each morphology a polar sector plot: orange
  sectors whose radii are the minimum, mean and maximum distance and whose straight edges
  span the total angular range of directions; a pink sector of ± σ centred on the mean
  direction.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from . import metrics as M
from .genome import Genome

EARLY = "#e8d268"        # the authors' colours (analyse_data.py)
LATE = "#8738d2"
PASSIVE = "#27cbbc"
NOCELL = "#ffffff"
ORANGE = "#f28e2b"
PINK = "#e377c2"
TRAJ_COLOURS = ("#d62728", "#1f77b4", "#2ca02c")
COLOUR_OF_CODE = {0: NOCELL, 3: PASSIVE, 4: EARLY, 5: LATE}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def draw_genome(ax, genome: Genome, x0: float, y0: float, size: float, layout: str = "cartesian"):
    """The grid as the lattice sees it: row i of the listing along +x, position j along +y."""
    from matplotlib.patches import Circle, Rectangle
    n = genome.side
    c = size / n
    a = genome.grid()
    ax.add_patch(Rectangle((x0, y0), size + (c / 2 if layout == "hex" else 0), size, fill=True, fc="white",
                           ec="0.6", lw=0.6, zorder=5))
    for i in range(n):
        for j in range(n):
            code = int(a[i, j])
            if code == 0:
                continue
            sx = c / 2 if (layout == "hex" and j % 2) else 0.0
            ax.add_patch(Circle((x0 + (i + 0.5) * c + sx, y0 + (j + 0.5) * c), 0.45 * c, fc=COLOUR_OF_CODE[code],
                                ec="0.25", lw=0.4, zorder=6))


def typical_runs(vectors, k: int = 3) -> list:
    """Indices of k runs spread over the distance distribution (quartiles and median)."""
    d = M.distances(vectors)
    if len(d) <= k:
        return list(range(len(d)))
    order = np.argsort(d)
    picks = []
    for q in np.linspace(0.25, 0.75, k):
        i = int(order[int(round(q * (len(d) - 1)))])
        if i not in picks:
            picks.append(i)
    for i in order:
        if len(picks) >= k:
            break
        if int(i) not in picks:
            picks.append(int(i))
    return picks


def vectors_figure(path: str, vectors, tracks=None, initial=None, genome: Optional[Genome] = None,
                   title: str = "", cycles: Optional[int] = None, layout: str = "cartesian",
                   paper: Optional[dict] = None, cell_diameter: float = 10.0):
    """Fig. 4 style: end vectors, three trajectories, scale bar, D and σ."""
    plt = _plt()
    v = np.asarray(vectors, dtype=float).reshape(-1, 2)
    fig, ax = plt.subplots(figsize=(6.4, 6.0), dpi=130)
    picks = typical_runs(v) if len(v) else []
    pts = [np.zeros((1, 2)), v]
    if tracks is not None and len(tracks) and initial is not None:
        tr = np.asarray(tracks, dtype=float)
        ini = np.asarray(initial, dtype=float).reshape(-1, 2)
        for n, j in enumerate(picks):
            rel = tr[j] - ini[j]
            rel = np.vstack([rel, v[j]])          # the trajectory, then the final position
            ax.plot(rel[:, 0], rel[:, 1], "-", color=TRAJ_COLOURS[n % 3], lw=1.4, alpha=0.9,
                    label="full trajectories (every 400 MCS)" if n == 0 else None, zorder=3)
            pts.append(rel)
    for j, p in enumerate(v):
        ax.plot([0, p[0]], [0, p[1]], "--", color="0.45", lw=1.0, zorder=2,
                label="end vectors $\\mathbf{p}_j$" if j == 0 else None)
        ax.plot(p[0], p[1], "*", color="k", ms=8, zorder=4, label="end positions" if j == 0 else None)
    ax.plot(0, 0, "D", color="k", ms=6, zorder=4, label="start (MCS 100)")
    allp = np.vstack(pts)
    lo = allp.min(axis=0)
    hi = allp.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1], 3 * cell_diameter)) * 1.25
    cx, cy = (lo + hi) / 2
    ax.set_xlim(cx - span / 2, cx + span / 2)
    ax.set_ylim(cy - span / 2, cy + span / 2)
    ax.set_aspect("equal")
    # scale bar: one unstimulated cell diameter, bottom left
    x0 = cx - span / 2 + 0.06 * span
    y0 = cy - span / 2 + 0.06 * span
    ax.plot([x0, x0 + cell_diameter], [y0, y0], "-", color="k", lw=5, solid_capstyle="butt", zorder=6)
    ax.text(x0 + cell_diameter / 2, y0 + 0.025 * span, f"{cell_diameter:g} µm (one cell)", ha="center",
            va="bottom", fontsize=8)
    if len(v):
        m = M.summarize(v, cycles or 1)
        txt = f"$D$ = {m.D_um:.1f} µm\n$\\sigma$ = {m.sigma_deg:.1f}° (circular {m.sigma_circular_deg:.1f}°)"
        if cycles:
            txt += f"\n$F$ = {m.F:.3f} µm/cycle"
        if paper and paper.get("D_um") is not None:
            txt += f"\npaper: $D$ = {paper['D_um']} µm, $\\sigma$ = {paper.get('sigma_deg')}°"
        ax.text(0.98, 0.02, txt, transform=ax.transAxes, ha="right", va="bottom", fontsize=9,
                bbox=dict(fc="white", ec="0.7", alpha=0.9), zorder=7)
    if genome is not None:
        s = 0.2 * span
        draw_genome(ax, genome, cx + span / 2 - s - 0.03 * span, cy + span / 2 - s - 0.03 * span, s, layout)
    ax.set_xlabel("x displacement (µm)")
    ax.set_ylabel("y displacement (µm)")
    ax.grid(True, color="0.92", lw=0.6)
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    K = len(v)
    ax.set_title(title or f"{K} runs" + (f", T = {cycles}" if cycles else ""), fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _sector(ax, a0, a1, r, **kw):
    th = np.linspace(a0, a1, max(8, int(abs(a1 - a0) / 0.02)))
    ax.fill(np.concatenate([[0.0], th, [0.0]]), np.concatenate([[0.0], np.full(len(th), r), [0.0]]), **kw)


def sector_panel(ax, vectors, label: str = "", genome: Optional[Genome] = None, rmax: Optional[float] = None,
                 paper: Optional[dict] = None):
    v = np.asarray(vectors, dtype=float).reshape(-1, 2)
    d = M.distances(v)
    if not len(d):
        ax.set_title(label + "\n(no runs)", fontsize=9)
        return
    a_lo, a_hi = M.angular_range_deg(v)
    m = M.summarize(v, 1)
    lo, hi = math.radians(a_lo), math.radians(a_hi)
    if hi - lo < math.radians(1.0):
        lo -= math.radians(0.5)
        hi += math.radians(0.5)
    for r, alpha in ((d.max(), 0.25), (d.mean(), 0.45), (d.min(), 0.75)):
        _sector(ax, lo, hi, r, color=ORANGE, alpha=alpha, lw=0, zorder=2)
    mu = math.radians(m.mean_direction_deg)
    sg = math.radians(m.sigma_circular_deg if not math.isnan(m.sigma_circular_deg) else 0.0)
    _sector(ax, mu - sg, mu + sg, d.mean(), color=PINK, alpha=0.55, lw=0, zorder=3)
    ang = np.arctan2(v[:, 1], v[:, 0])
    ax.plot(ang, d, "k.", ms=4, zorder=4)
    ax.set_rlim(0, rmax or d.max() * 1.1)
    ax.set_theta_zero_location("E")
    ax.tick_params(labelsize=7)
    txt = f"{label}\nD = {m.D_um:.1f} µm, σ = {m.sigma_branch_deg:.1f}° (circ. {m.sigma_circular_deg:.1f}°)"
    if paper and paper.get("D_um") is not None:
        txt += f"\npaper: D = {paper['D_um']} µm, σ = {paper.get('sigma_deg')}°"
    ax.set_title(txt, fontsize=8.5, pad=12)


def sector_figure(path: str, panels: Sequence[dict], title: str = "", shared_radius: bool = False):
    """panels: [{"vectors": (K, 2), "label": str, "genome": Genome, "paper": {...}}, ...]."""
    plt = _plt()
    n = max(1, len(panels))
    cols = min(n, 4)
    rows = int(math.ceil(n / cols))
    w = max(3.3 * cols, 5.6)
    fig = plt.figure(figsize=(w, 3.6 * rows + (0.9 if cols < 2 else 0.5)), dpi=130)
    rmax = None
    if shared_radius:
        rmax = max((M.distances(p["vectors"]).max(initial=0) for p in panels), default=1.0) * 1.1
    for k, p in enumerate(panels):
        ax = fig.add_subplot(rows, cols, k + 1, projection="polar")
        sector_panel(ax, p["vectors"], p.get("label", ""), p.get("genome"), rmax, p.get("paper"))
    from matplotlib.patches import Patch
    fig.legend(handles=[Patch(color=ORANGE, alpha=0.6, label="min / mean / max distance (µm) over the angular range"),
                        Patch(color=PINK, alpha=0.6, label="mean direction ± σ (circular)")],
               loc="lower center", ncol=2 if cols >= 2 else 1, fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.1 if cols < 2 else 0.05, 1, 0.96))
    fig.savefig(path)
    plt.close(fig)
    return path


def comparison_figure(path: str, rows: Sequence[dict], title: str = ""):
    """Forest plot: our D and σ (95 % CI) per row and version beside the paper's numbers.

    rows: [{"label", "versions": {v: {"D": x, "D_ci": (lo, hi), "sigma": s, "sigma_ci": (lo, hi)}},
            "paper": {...}}]"""
    plt = _plt()
    n = len(rows)
    fig, axes = plt.subplots(1, 2, figsize=(11, 0.42 * n + 1.6), dpi=130, sharey=True)
    versions = sorted({v for r in rows for v in r["versions"]})
    marks = {v: m for v, m in zip(versions, ("o", "s", "^", "v"))}
    cols = {v: c for v, c in zip(versions, ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"))}
    for ax, key, pkey, unit in ((axes[0], "D", "D_um", "µm"), (axes[1], "sigma", "sigma_deg", "deg")):
        shown = set()

        def lab(name):
            if name in shown:
                return None
            shown.add(name)
            return name
        for i, r in enumerate(rows):
            y = n - 1 - i
            for k, v in enumerate(versions):
                e = r["versions"].get(v)
                if not e or e.get(key) is None:
                    continue
                dy = (k - (len(versions) - 1) / 2) * 0.22
                lo, hi = e[key + "_ci"]
                ax.plot([lo, hi], [y + dy, y + dy], "-", color=cols[v], lw=1.6)
                ax.plot(e[key], y + dy, marks[v], color=cols[v], ms=5, label=lab(f"ours, {v}"))
            p = r.get("paper") or {}
            if p.get(pkey) is not None:
                ax.plot(p[pkey], y, "k|", ms=14, mew=2.2, label=lab("paper"))
            rng = p.get(pkey + "_range")
            if rng:
                ax.plot(rng, [y, y], "-", color="k", alpha=0.25, lw=7, solid_capstyle="butt",
                        label=lab("paper: range over its trials"))
            bound_min = p.get("D_um_min") if key == "D" else None
            bound_max = p.get("sigma_deg_max") if key == "sigma" else None
            if bound_min is not None and p.get(pkey) is None:
                ax.plot(bound_min, y, "k>", ms=7, label=lab("paper: at least"))
            if bound_max is not None and p.get(pkey) is None:
                ax.plot(bound_max, y, "k<", ms=7, label=lab("paper: at most"))
        ax.set_xlabel("D (µm)" if key == "D" else "σ (deg; the authors' script: smaller sd of the two branch cuts)")
        ax.grid(True, axis="x", color="0.9")
    axes[0].set_yticks(range(n))
    axes[0].set_yticklabels([r["label"] for r in rows][::-1], fontsize=8)
    handles, labels = [], []
    for ax in axes:
        h, l = ax.get_legend_handles_labels()
        for hh, ll in zip(h, l):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 6), fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    fig.savefig(path)
    plt.close(fig)
    return path
