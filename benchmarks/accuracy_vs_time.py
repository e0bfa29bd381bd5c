"""Accuracy versus time for the protocell measurements (issue 7, part 1).

    python benchmarks/accuracy_vs_time.py [--quick] [--json out/bench/accuracy_vs_time.json]

Everything runs in this one process (one core); cost is CPU seconds (time.process_time)
of each run, compilation excluded (kernels are warmed first).  Finished runs are cached one
file per run under out/bench/accuracy_cache/, so an interrupted run resumes.

Trick: the actuation is periodic, so the first t cycles of a T-cycle run are statistically a
t-cycle run.  One pool of N runs at T_max gives estimates for every t <= T_max by reading the
morphology's track (a sample every 400 MCS from MCS 0) at sample t.  Every displacement here,
settings and references alike, is track sample t minus track sample 0 (MCS 0 -> MCS 400 t).

Parts:
1. protocell estimates: K-subsets of a pool vs the pool reference (RMSE of D/t, F, sigma),
   CPU seconds per setting, Pareto front; exact vs boundary sampler; 4.2.4 vs 4.8 semantics.
2. evolution ranking: Spearman correlation and top-6 overlap of F rankings of ~12 genomes
   vs the ranking from the whole pool, against CPU seconds per generation of 32 genomes.
3. engine: boundary vs exact sampler on a fixed block of 100 cells as the lattice grows.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np

from benchmarks.common import machine, peer_scene_xml, place_fixed_block, write_json

CACHE = ROOT / "out" / "bench" / "accuracy_cache"
CYCLE_MCS = 400

# Pool sizes, per mode.  Seeds are master seeds; run l of a pool uses derive_seed(seed, l)
# (the same seeds cpm.protocell.evaluate(runs=N, seed=seed) gives its runs).
CONFIG = {
    "full": dict(
        est_genomes=[("hand-crafted-right", 1001), ("evolved-1", 1002)], est_N=32, est_T=50,
        est_K=[1, 2, 4, 10], est_t=[2, 5, 10, 20, 50], draws=4000,
        exact_N=24, exact_T=5, v48_N=32, v48_T=10, res_N=16, res_T=10, prec_N=32, prec_T=10,
        rank_random=5, rank_N=16, rank_T=20, rank_K=[1, 2, 4, 8], rank_t=[2, 5, 10, 20], rank_draws=2000,
        engine_L=[200, 400, 800], engine_seeds=24, engine_mcs=300),
    "quick": dict(
        est_genomes=[("hand-crafted-right", 1001)], est_N=8, est_T=10,
        est_K=[1, 2, 4], est_t=[2, 5, 10], draws=500,
        exact_N=3, exact_T=2, v48_N=6, v48_T=5, res_N=3, res_T=3, prec_N=4, prec_T=3,
        rank_random=2, rank_N=4, rank_T=5, rank_K=[1, 2, 4], rank_t=[2, 5], rank_draws=300,
        engine_L=[200, 400], engine_seeds=3, engine_mcs=60),
}
# one pool b against the main pool a of the first estimate genome, read at the same window:
# (JSON key, what, CONFIG prefix of N and T, master seed, pool() arguments, label a, label b)
PAIRS = (
    ("sampler", "1b. sampler: CompuCell3D's exact stream", "exact", 2001, dict(sampler="exact"),
     "boundary (main pool)", "exact"),
    ("version", "1c. semantics: 4.8", "v48", 3001, dict(version="4.8"), "4.2.4 (main pool)", "4.8"),
    ("precision", "1d. precision: 4.2.4 with LengthConstraint in double", "prec", 6001, dict(lc_float32=False),
     "4.2.4, LengthConstraint float32 (main pool)", "4.2.4, LengthConstraint double"),
    ("resolution", "1e. resolution: 20 px cells (2 px per µm, parameters rescaled)", "res", 5001,
     dict(resolution=2), "10 px cells (main pool)", "20 px cells"),
)
RANK_NAMED = ["two-cell", "evolved-1", "evolved-2", "evolved-3", "evolved-4", "hand-crafted", "hand-crafted-right"]
RANK_SEED = 4000                    # genome i of the ranking set: master seed RANK_SEED + i
RANDOM_GENOME_SEED = 7              # numpy Generator seed for the random genomes
GENERATION = 32                     # genomes per GA generation (the paper's population)
TOP = 6                             # the GA's survivors


def log(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


# ---------------------------------------------------------------------------------- pools
def pool(genome: str, n: int, cycles: int, seed: int, sampler: str = "boundary", version=None,
         resolution: int = 1, lc_float32=None) -> dict:
    """N runs of ``cycles`` cycles; cached per run.  Returns tracks (N, cycles+1, 2) in µm,
    cpu (N,) CPU seconds per run and sweeps (N,) wall seconds inside the kernel.
    ``resolution``: pixels per µm (2: 20 px cells, cpm.protocell.resolution; zone 800 px).
    ``lc_float32``: None as the version, else force LengthConstraint's float32 / double path."""
    from cpm.protocell.genome import resolve_genome
    from cpm.protocell.replicates import RunTask, run_task, warm_up
    from cpm.rng import derive_seed
    g, _ = resolve_genome(genome)
    key = f"{g}_{sampler}_{version or '4.2.4'}_T{cycles}_s{seed}" + (f"_r{resolution}" if resolution != 1 else "") \
        + ("" if lc_float32 is None else f"_lc{32 if lc_float32 else 64}")
    d = CACHE / key
    d.mkdir(parents=True, exist_ok=True)
    tracks, cpu, sweeps, evals = [], [], [], []
    for l in range(n):
        f = d / f"run{l:03d}.npz"
        if not f.exists():
            warm_up(version, sampler)                    # compile outside the timed run
            task = RunTask(genome=str(g), cycles=cycles, seed=derive_seed(seed, l), index=l,
                           cc3d_version=version, sampler=sampler, zone=400 * resolution, resolution=resolution,
                           length_constraint_float32=lc_float32)
            c0 = time.process_time()
            r = run_task(task)
            c = time.process_time() - c0
            np.savez(f, track=r.tracks[0], cpu=c, sweep=r.sweep_seconds, evaluated=r.evaluated)
            log(f"  {genome} {sampler} {version or '4.2.4'} T={cycles} run {l + 1}/{n}: {c:.2f} CPU s")
        z = np.load(f)
        tracks.append(z["track"]); cpu.append(float(z["cpu"])); sweeps.append(float(z["sweep"]))
        evals.append(int(z["evaluated"]))
    tr = np.stack(tracks)
    assert tr.shape[1] == cycles + 1, tr.shape
    cpu = np.array(cpu)
    steps = (4 * cycles + 1) * 100
    return {"genome": str(g), "name": genome, "seed": seed, "N": n, "T": cycles, "sampler": sampler,
            "cc3d_version": version or "4.2.4", "resolution": resolution, "lc_float32": lc_float32,
            "tracks": tr, "cpu": cpu,
            # CPU seconds per actuation cycle (400 MCS) per run, from CPU per MCS
            "cpu_per_cycle": float(cpu.sum() / (n * steps) * CYCLE_MCS),
            "sweep_per_cycle": float(np.sum(sweeps) / (n * steps) * CYCLE_MCS),
            "evaluated_per_mcs": float(np.mean(evals) / steps)}


def window(tracks: np.ndarray, t: int) -> np.ndarray:
    """(N, 2) displacements over the first t cycles: track sample t − sample 0 (µm)."""
    return tracks[:, t] - tracks[:, 0]


# ---------------------------------------------------------------------------------- statistics
def stats(v: np.ndarray, t: int) -> dict:
    """The estimates of one set of displacement vectors over t cycles."""
    from cpm.protocell import metrics as M
    return {"D_per_cycle": M.mean_distance(v) / t, "F": M.fitness(v, t),
            "sigma_circ": M.sigma_circular(v), "sigma_plain": M.sigma_plain(v)}


METRICS = ["D_per_cycle", "F", "sigma_circ", "sigma_plain"]


def fast_stats(v: np.ndarray, t: int) -> dict:
    """stats() vectorised over draws: v is (B, K, 2).  Same formulas as cpm.protocell.metrics
    (runs that did not move are kept in the angles here; none occurs in these pools)."""
    d = np.hypot(v[..., 0], v[..., 1])
    m = v.mean(axis=1)
    a = np.arctan2(v[..., 1], v[..., 0])
    R = np.hypot(np.cos(a).mean(axis=1), np.sin(a).mean(axis=1))
    circ = np.degrees(np.sqrt(np.maximum(0.0, -2.0 * np.log(np.clip(R, 1e-300, 1.0)))))
    return {"D_per_cycle": d.mean(axis=1) / t, "F": np.hypot(m[:, 0], m[:, 1]) / t,
            "sigma_circ": circ, "sigma_plain": np.degrees(a).std(axis=1)}


def draw_subsets(rng, n: int, k: int, b: int) -> np.ndarray:
    """(b, k) indices: b random k-subsets of range(n), without replacement within a subset."""
    return np.argsort(rng.random((b, n)), axis=1)[:, :k]


def bootstrap_se(v: np.ndarray, t: int, rng, b: int = 2000) -> dict:
    """Bootstrap standard errors (resampling runs with replacement) of stats(v, t)."""
    idx = rng.integers(0, len(v), size=(b, len(v)))
    s = fast_stats(v[idx], t)
    return {k: float(np.std(s[k])) for k in METRICS}


def pareto(points: list) -> list:
    """Indices of the (cost, error) points no other point beats on both (least error for its cost)."""
    front = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e and (c2 < c or e2 < e)) for j, (c2, e2) in enumerate(points) if j != i):
            front.append(i)
    return front


# ---------------------------------------------------------------------------------- part 1
def estimates(p: dict, Ks, ts, draws: int, seed: int) -> dict:
    """RMSE (and bias, sd) of the K-run, t-cycle estimates against the whole pool at T_max."""
    rng = np.random.default_rng(seed)
    T, N = p["T"], p["N"]
    vref = window(p["tracks"], T)
    ref = stats(vref, T)
    ref_se = bootstrap_se(vref, T, rng)
    rows = []
    for t in ts:
        vt = window(p["tracks"], t)
        for K in Ks:
            idx = draw_subsets(rng, N, K, draws)
            s = fast_stats(vt[idx], t)
            row = {"K": K, "t": t, "cpu_s": K * t * p["cpu_per_cycle"]}
            for m in METRICS:
                err = s[m] - ref[m]
                row[f"rmse_{m}"] = float(np.sqrt(np.mean(err ** 2)))
                row[f"bias_{m}"] = float(np.mean(err))
                row[f"sd_{m}"] = float(np.std(s[m]))
            rows.append(row)
    for m in METRICS:
        for i in pareto([(r["cpu_s"], r[f"rmse_{m}"]) for r in rows]):
            rows[i].setdefault("pareto", []).append(m)
    return {"reference": ref, "reference_se": ref_se, "rows": rows,
            "finite_pool_note": f"K-subsets of a pool of {N}: the spread of a K-run estimate is understated by "
                                f"the factor sqrt((N-K)/(N-1)) for mean-like statistics"}


def compare(a: np.ndarray, b: np.ndarray, t: int, rng) -> dict:
    """Two pools' estimates at the same window t: difference and its standard error (bootstrap)."""
    sa, sb = stats(a, t), stats(b, t)
    ea, eb = bootstrap_se(a, t, rng), bootstrap_se(b, t, rng)
    out = {}
    for m in METRICS + ["dx_per_cycle", "dy_per_cycle"]:
        if m.startswith("d") and m != "D_per_cycle":
            col = 0 if m[1] == "x" else 1
            xa, xb = a[:, col].mean() / t, b[:, col].mean() / t
            se = math.hypot(a[:, col].std(ddof=1) / math.sqrt(len(a)), b[:, col].std(ddof=1) / math.sqrt(len(b))) / t
        else:
            xa, xb, se = sa[m], sb[m], math.hypot(ea[m], eb[m])
        out[m] = {"a": float(xa), "b": float(xb), "diff": float(xa - xb), "se": float(se),
                  "z": float((xa - xb) / se) if se > 0 else float("nan")}
    return out


# ---------------------------------------------------------------------------------- part 2
def ranking_genomes(n_random: int) -> list:
    """The named genomes plus ``n_random`` random GA genomes (fixed seed, at least 2 cells)."""
    from cpm.protocell.ga import GAParams, random_genome
    from cpm.protocell.genome import resolve_genome
    out = [(name, str(resolve_genome(name)[0])) for name in RANK_NAMED]
    rng = np.random.default_rng(RANDOM_GENOME_SEED)
    while len(out) < len(RANK_NAMED) + n_random:
        g = random_genome(rng, GAParams())
        if g.n_cells >= 2:
            out.append((f"random-{len(out) - len(RANK_NAMED) + 1}", str(g)))
    return out


def spearman(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Spearman correlation of each row of a (B, G) with the vector b (G,)."""
    from scipy.stats import rankdata
    ra = rankdata(a, axis=1)
    rb = rankdata(b)
    ra = ra - ra.mean(axis=1, keepdims=True)
    rb = rb - rb.mean()
    return (ra @ rb) / np.sqrt((ra ** 2).sum(axis=1) * (rb ** 2).sum())


def spearman_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Spearman correlation of each row of a (B, G) with the same row of b (B, G)."""
    from scipy.stats import rankdata
    ra, rb = rankdata(a, axis=1), rankdata(b, axis=1)
    ra = ra - ra.mean(axis=1, keepdims=True)
    rb = rb - rb.mean(axis=1, keepdims=True)
    return (ra * rb).sum(axis=1) / np.sqrt((ra ** 2).sum(axis=1) * (rb ** 2).sum(axis=1))


def ranking(pools: list, Ks, ts, draws: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    T = pools[0]["T"]
    N = pools[0]["N"]
    G = len(pools)
    ref = np.array([stats(window(p["tracks"], T), T)["F"] for p in pools])
    ref_se = np.array([bootstrap_se(window(p["tracks"], T), T, rng)["F"] for p in pools])
    top_ref = set(np.argsort(-ref)[:TOP])
    c_cycle = float(np.mean([p["cpu_per_cycle"] for p in pools]))   # CPU s per cycle per run, mean genome
    # how reproducible is the reference itself: two disjoint halves of each pool
    h = N // 2
    halves = []
    for _ in range(draws // 4):
        Fa, Fb = [], []
        for p in pools:
            perm = rng.permutation(N)
            v = window(p["tracks"], T)
            Fa.append(stats(v[perm[:h]], T)["F"]); Fb.append(stats(v[perm[h:2 * h]], T)["F"])
        halves.append(float(spearman(np.array([Fa]), np.array(Fb))[0]))
    rows = []
    for t in ts:
        for K in Ks:
            est = np.empty((draws, G))
            held = np.empty((draws, G))          # reference from the N − K runs not in the subset
            for gi, p in enumerate(pools):
                vt, vT = window(p["tracks"], t), window(p["tracks"], T)
                perm = np.argsort(rng.random((draws, N)), axis=1)   # same draws as draw_subsets
                est[:, gi] = fast_stats(vt[perm[:, :K]], t)["F"]
                held[:, gi] = fast_stats(vT[perm[:, K:]], T)["F"] if K < N else np.nan
            rho = spearman(est, ref)
            top = np.argsort(-est, axis=1)[:, :TOP]
            overlap = np.array([len(top_ref.intersection(r)) / TOP for r in top])
            row = {"K": K, "t": t, "spearman_mean": float(rho.mean()), "spearman_sd": float(rho.std()),
                   "top6_overlap_mean": float(overlap.mean()), "top6_overlap_sd": float(overlap.std()),
                   "cpu_s_per_generation": GENERATION * K * t * c_cycle}
            if K < N:                            # no shared runs with the reference (it has N − K runs)
                rho_h = spearman_rows(est, held)
                top_h = np.argsort(-held, axis=1)[:, :TOP]
                ov_h = np.array([len(set(a).intersection(b)) / TOP for a, b in zip(top, top_h)])
                row |= {"heldout_spearman_mean": float(rho_h.mean()), "heldout_spearman_sd": float(rho_h.std()),
                        "heldout_top6_overlap_mean": float(ov_h.mean()), "heldout_reference_runs": N - K}
            rows.append(row)
    for i in pareto([(r["cpu_s_per_generation"], -r["spearman_mean"]) for r in rows]):
        rows[i]["pareto"] = True
    return {"genomes": [{"name": p["name"], "genome": p["genome"], "seed": p["seed"], "F_ref": float(ref[i]),
                         "F_ref_se": float(ref_se[i]), "cpu_per_cycle": p["cpu_per_cycle"]}
                        for i, p in enumerate(pools)],
            "cpu_per_cycle_mean": c_cycle, "rows": rows,
            "reference_split_half_spearman_mean": float(np.mean(halves)),
            "reference_split_half_spearman_sd": float(np.std(halves)),
            "note": f"subsets of {N} runs are compared with the ranking from the same {N} runs, so large K overlap "
                    f"the reference (K = {max(Ks)} of {N} is optimistic); heldout_*: against the F ranking "
                    f"(at T) of the N - K runs not in the subset (independent, but a noisier reference); "
                    f"split-half row: two disjoint {h}-run halves"}


# ---------------------------------------------------------------------------------- part 3
def boundary_pairs(grid: np.ndarray) -> int:
    """First-order neighbour pairs with different ids on the periodic lattice (total boundary length, px)."""
    g = grid[:, :, 0]
    return int((g != np.roll(g, 1, axis=0)).sum() + (g != np.roll(g, 1, axis=1)).sum())


def engine_run(L: int, sampler: str, seed: int, mcs: int) -> dict:
    """The 100 cells of the L = 200 peer scene (10×10 block of 10×10 px cells) centred in an L×L
    periodic lattice: CPU seconds per MCS and observables after ``mcs`` MCS."""
    f = CACHE / "engine" / f"L{L}_{sampler}_s{seed}_m{mcs}.json"
    if f.exists():
        return json.loads(f.read_text())
    from cc3dml.parse import parse_xml_string
    from cpm.cells import VOLUME
    from cpm.simulation import Simulation
    sim = Simulation(parse_xml_string(peer_scene_xml(L, mcs, seed)), sampler=sampler, seed=seed)
    sim.warm_up()
    place_fixed_block(sim, L)
    acc0 = sim.stats.accepted
    c0 = time.process_time()
    for _ in range(mcs):
        sim.sweep()
    cpu = time.process_time() - c0
    vols = sim.cells.ci[sim.cells.alive_ids(), VOLUME]
    r = {"L": L, "sampler": sampler, "seed": seed, "mcs": mcs, "cpu_s_per_mcs": cpu / mcs,
         "boundary_length": boundary_pairs(sim.lattice.grid), "accepted_per_mcs": (sim.stats.accepted - acc0) / mcs,
         "volume_sd": float(vols.std())}
    f.parent.mkdir(parents=True, exist_ok=True)
    f.write_text(json.dumps(r))
    log(f"  engine L={L} {sampler} seed {seed}: {1e3 * r['cpu_s_per_mcs']:.2f} CPU ms/MCS, "
        f"boundary {r['boundary_length']}")
    return r


def engine(Ls, n_seeds: int, mcs: int) -> list:
    rows = []
    for L in Ls:
        per = {s: [engine_run(L, s, seed, mcs) for seed in range(1, n_seeds + 1)] for s in ("boundary", "exact")}
        row = {"L": L, "seeds": n_seeds, "mcs": mcs}
        for s, rs in per.items():
            row[f"{s}_cpu_ms_per_mcs"] = 1e3 * float(np.mean([r["cpu_s_per_mcs"] for r in rs]))
        row["cost_ratio_exact_over_boundary"] = row["exact_cpu_ms_per_mcs"] / row["boundary_cpu_ms_per_mcs"]
        for obs in ("boundary_length", "accepted_per_mcs", "volume_sd"):
            a = np.array([r[obs] for r in per["boundary"]], float)
            b = np.array([r[obs] for r in per["exact"]], float)
            se = math.hypot(a.std(ddof=1) / math.sqrt(len(a)), b.std(ddof=1) / math.sqrt(len(b)))
            row[obs] = {"boundary_mean": float(a.mean()), "exact_mean": float(b.mean()), "se_diff": float(se),
                        "z": float((a.mean() - b.mean()) / se) if se > 0 else float("nan")}
        rows.append(row)
    return rows


# ---------------------------------------------------------------------------------- plot
def tidy_log_axes(ax, y=True):
    """Plain-number major labels, no minor labels (log axes)."""
    from matplotlib.ticker import FuncFormatter, NullFormatter
    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis in ([ax.xaxis, ax.yaxis] if y else [ax.xaxis]):
        axis.set_major_formatter(fmt)
        axis.set_minor_formatter(NullFormatter())


def _legend(plt, markers, rows, ts, cmap, front_label):
    """Legend handles: a marker per K, a colour per window t, the Pareto front's dashed line."""
    h = [plt.Line2D([], [], marker=markers[k], ls="", color="gray", label=f"K = {k}")
         for k in sorted({r["K"] for r in rows})]
    h += [plt.Line2D([], [], marker="o", ls="", color=cmap(i), label=f"t = {t}") for i, t in enumerate(ts)]
    return h + [plt.Line2D([], [], ls="--", color="k", label=front_label)]


def plot(est: dict, rank: dict, path: str, engine_rows=None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [("D_per_cycle", "RMSE of D/t (µm/cycle)"), ("F", "RMSE of F (µm/cycle)"),
              ("sigma_circ", "RMSE of σ circular (deg)"), ("sigma_plain", "RMSE of σ plain (deg)")]
    genomes = list(est)
    fig, axes = plt.subplots(len(genomes) + 1, 4, figsize=(17, 4 * (len(genomes) + 1)), squeeze=False)
    markers = {1: "o", 2: "s", 4: "^", 8: "D", 10: "D"}
    for gi, g in enumerate(genomes):
        rows = est[g]["rows"]
        ts = sorted({r["t"] for r in rows})
        cmap = plt.get_cmap("viridis", len(ts))
        for pi, (m, label) in enumerate(panels):
            ax = axes[gi, pi]
            for r in rows:
                ax.scatter(r["cpu_s"], max(r[f"rmse_{m}"], 1e-3), marker=markers.get(r["K"], "o"),
                           color=cmap(ts.index(r["t"])), s=40)
            fr = sorted([r for r in rows if m in r.get("pareto", [])], key=lambda r: r["cpu_s"])
            ax.plot([r["cpu_s"] for r in fr], [max(r[f"rmse_{m}"], 1e-3) for r in fr], "k--", lw=1,
                    label="Pareto front")
            ax.set_xscale("log"); ax.set_yscale("log")
            tidy_log_axes(ax)
            ax.set_xlabel("CPU seconds per estimate (K·t·s per cycle)"); ax.set_ylabel(label)
            ax.set_title(f"{g}: {label.split(' (')[0]}", fontsize=10)
            ax.grid(True, which="both", alpha=0.3)
        axes[gi, 0].legend(handles=_legend(plt, markers, rows, ts, cmap, "Pareto front"), fontsize=7)
    rows = rank["rows"]
    ts = sorted({r["t"] for r in rows})
    cmap = plt.get_cmap("viridis", len(ts))
    for pi, (key, label) in enumerate([("spearman_mean", "Spearman ρ with the reference ranking"),
                                       ("top6_overlap_mean", "top-6 overlap with the reference")]):
        ax = axes[-1, pi]
        for r in rows:
            ax.scatter(r["cpu_s_per_generation"], r[key], marker=markers.get(r["K"], "o"),
                       color=cmap(ts.index(r["t"])), s=40)
        fr = sorted([r for r in rows if r.get("pareto")], key=lambda r: r["cpu_s_per_generation"])
        ax.plot([r["cpu_s_per_generation"] for r in fr], [r[key] for r in fr], "k--", lw=1)
        ax.set_xscale("log"); tidy_log_axes(ax, y=False)
        ax.set_xlabel("CPU seconds per generation of 32 genomes"); ax.set_ylabel(label)
        ax.set_title(f"ranking of {len(rank['genomes'])} genomes", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(handles=_legend(plt, markers, rows, ts, cmap, "Pareto front (by ρ)"), fontsize=7)
    ax = axes[-1, 2]
    if engine_rows:
        Ls = [r["L"] for r in engine_rows]
        for s, mk in (("boundary", "o-"), ("exact", "s-")):
            ax.plot(Ls, [r[f"{s}_cpu_ms_per_mcs"] for r in engine_rows], mk, label=s)
        ax.set_xscale("log"); ax.set_yscale("log"); tidy_log_axes(ax)
        ax.set_xticks(Ls)
        ax.set_xlabel("lattice side L (100 cells fixed)"); ax.set_ylabel("CPU ms per MCS")
        ax.set_title("engine: samplers vs lattice size", fontsize=10)
        ax.grid(True, which="both", alpha=0.3); ax.legend(fontsize=8)
    else:
        ax.axis("off")
    axes[-1, 3].axis("off")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)




# ---------------------------------------------------------------------------------- re-timing
def retime(pool_desc: dict, version=None) -> dict:
    """Run 0 of a cached pool again with the code as it is now: CPU seconds per cycle now vs
    when the pool was simulated, and whether the track is bit-identical to the cached one."""
    from cpm.protocell.replicates import RunTask, run_task, warm_up
    from cpm.rng import derive_seed
    T, sampler, seed = pool_desc["T"], pool_desc["sampler"], pool_desc["seed"]
    version = None if pool_desc["cc3d_version"] == "4.2.4" else pool_desc["cc3d_version"]
    key = f"{pool_desc['genome']}_{sampler}_{version or '4.2.4'}_T{T}_s{seed}"
    cached = np.load(CACHE / key / "run000.npz")
    warm_up(version, sampler)
    c0 = time.process_time()
    r = run_task(RunTask(genome=pool_desc["genome"], cycles=T, seed=derive_seed(seed, 0), index=0,
                         cc3d_version=version, sampler=sampler))
    c = time.process_time() - c0
    steps = (4 * T + 1) * 100
    return {"pool": key, "cpu_per_cycle_then": float(cached["cpu"]) / steps * CYCLE_MCS,
            "cpu_per_cycle_now": c / steps * CYCLE_MCS, "ratio_now_over_then": float(c / float(cached["cpu"])),
            "track_bit_identical": bool(np.array_equal(r.tracks[0], cached["track"]))}

# ---------------------------------------------------------------------------------- report
def fmt(x, d=3):
    return "—" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{d}g}"


def report(out: dict) -> str:
    """Markdown tables of a results JSON (what docs/accuracy-vs-time.md shows)."""
    L = []
    names = {"D_per_cycle": "D/t", "F": "F", "sigma_circ": "σ circ", "sigma_plain": "σ plain"}
    for g, e in out.get("estimates", {}).items():
        p, r, se = e["pool"], e["reference"], e["reference_se"]
        L.append(f"**{g}** (`{p['genome']}`): pool N = {p['N']} runs at T = {p['T']}, master seed {p['seed']}; "
                 f"{p['cpu_per_cycle']:.3f} CPU s per cycle per run. Reference (all {p['N']} runs, t = {p['T']}; "
                 f"± bootstrap standard error): D/T = {r['D_per_cycle']:.3f} ± {se['D_per_cycle']:.3f} µm/cycle, "
                 f"F = {r['F']:.3f} ± {se['F']:.3f} µm/cycle, σ circ = {r['sigma_circ']:.2f} ± {se['sigma_circ']:.2f}°, "
                 f"σ plain = {r['sigma_plain']:.2f} ± {se['sigma_plain']:.2f}°.\n")
        L.append("| K | t | CPU s | RMSE D/t (µm/cycle) | RMSE F (µm/cycle) | RMSE σ circ (°) | RMSE σ plain (°) "
                 "| bias D/t | bias σ circ | Pareto front |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for row in e["rows"]:
            fr = ", ".join(names[m] for m in row.get("pareto", []))
            mark = lambda m, v: f"**{v}**" if m in row.get("pareto", []) else v
            L.append(f"| {row['K']} | {row['t']} | {row['cpu_s']:.3g} | {mark('D_per_cycle', fmt(row['rmse_D_per_cycle']))} "
                     f"| {mark('F', fmt(row['rmse_F']))} | {mark('sigma_circ', fmt(row['rmse_sigma_circ']))} "
                     f"| {mark('sigma_plain', fmt(row['rmse_sigma_plain']))} | {row['bias_D_per_cycle']:+.3f} "
                     f"| {row['bias_sigma_circ']:+.2f} | {fr} |")
        L.append("")
    for key, *_ in PAIRS:
        c = out.get(key)
        if not c:
            continue
        label = key
        pb, ratio, na = c["pool_b"], c["cost_ratio_b_over_a"], c["pool_a_N"]
        L.append(f"**{label}**: {c['genome']}, window t = {c['t']} cycles; a = {c['a']} (N = {na}), "
                 f"b = {c['b']} (N = {pb['N']} runs at T = {pb['T']}, master seed {pb['seed']}, "
                 f"{pb['cpu_per_cycle']:.3f} CPU s per cycle per run; cost ratio b/a = {ratio:.2f}).\n")
        L.append("| quantity | a | b | a − b | SE of the difference | z |")
        L.append("|---|---|---|---|---|---|")
        for m, v in c["comparison"].items():
            L.append(f"| {m} | {v['a']:.3f} | {v['b']:.3f} | {v['diff']:+.3f} | {v['se']:.3f} | {v['z']:+.2f} |")
        L.append("")
    for c in out.get("window_check", []):
        L.append(f"**window check**: {c['genome']}, t = {c['t']}; a = {c['a']}, b = {c['b']}.\n")
        L.append("| quantity | a | b | a − b | SE of the difference | z |")
        L.append("|---|---|---|---|---|---|")
        for m, v in c["comparison"].items():
            L.append(f"| {m} | {v['a']:.3f} | {v['b']:.3f} | {v['diff']:+.3f} | {v['se']:.3f} | {v['z']:+.2f} |")
        L.append("")
    rk = out.get("ranking")
    if rk:
        L.append("| genome | code | seed | F reference (µm/cycle) | SE |")
        L.append("|---|---|---|---|---|")
        for g in sorted(rk["genomes"], key=lambda g: -g["F_ref"]):
            L.append(f"| {g['name']} | `{g['genome']}` | {g['seed']} | {g['F_ref']:.3f} | {g['F_ref_se']:.3f} |")
        L.append(f"\nSplit-half reproducibility of the reference ranking (two disjoint halves of each pool): "
                 f"Spearman ρ = {rk['reference_split_half_spearman_mean']:.2f} ± "
                 f"{rk['reference_split_half_spearman_sd']:.2f}; mean CPU s per cycle per run "
                 f"{rk['cpu_per_cycle_mean']:.3f}.\n")
        L.append("| K | t | CPU s per generation (32 genomes) | Spearman ρ (mean ± sd) | top-6 overlap (mean ± sd) "
                 "| front | ρ vs held-out runs | top-6 vs held-out | held-out runs |")
        L.append("|---|---|---|---|---|---|---|---|---|")
        for r in rk["rows"]:
            L.append(f"| {r['K']} | {r['t']} | {r['cpu_s_per_generation']:.0f} | {r['spearman_mean']:.2f} ± "
                     f"{r['spearman_sd']:.2f} | {r['top6_overlap_mean']:.2f} ± {r['top6_overlap_sd']:.2f} "
                     f"| {'yes' if r.get('pareto') else ''} | {fmt(r.get('heldout_spearman_mean'), 2)} "
                     f"| {fmt(r.get('heldout_top6_overlap_mean'), 2)} | {r.get('heldout_reference_runs', '—')} |")
        L.append("")
    rt = out.get("retime")
    if rt:
        L.append("| pool (run 0) | CPU s per cycle when simulated | CPU s per cycle now | now / then | track bit-identical |")
        L.append("|---|---|---|---|---|")
        for r in rt:
            L.append(f"| `{r['pool']}` | {r['cpu_per_cycle_then']:.3f} | {r['cpu_per_cycle_now']:.3f} "
                     f"| {r['ratio_now_over_then']:.2f} | {'yes' if r['track_bit_identical'] else 'NO'} |")
        L.append("")
    en = out.get("engine")
    if en:
        L.append("| L | boundary CPU ms/MCS | exact CPU ms/MCS | exact / boundary | boundary length b / e (z) "
                 "| accepted per MCS b / e (z) | volume sd b / e (z) |")
        L.append("|---|---|---|---|---|---|---|")
        for r in en:
            cell = lambda o, d: f"{r[o]['boundary_mean']:.{d}f} / {r[o]['exact_mean']:.{d}f} ({r[o]['z']:+.2f})"
            L.append(f"| {r['L']} | {r['boundary_cpu_ms_per_mcs']:.3f} | {r['exact_cpu_ms_per_mcs']:.2f} "
                     f"| {r['cost_ratio_exact_over_boundary']:.1f} | {cell('boundary_length', 0)} "
                     f"| {cell('accepted_per_mcs', 1)} | {cell('volume_sd', 2)} |")
        L.append("")
    return "\n".join(L)

# ---------------------------------------------------------------------------------- main
def git_state() -> dict:
    def git(*a):
        try:
            return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True, timeout=10).stdout.strip()
        except Exception:                                    # pragma: no cover
            return ""
    return {"commit": git("rev-parse", "HEAD"), "dirty_files": git("status", "--porcelain", "-uno").splitlines()}


def strip(p: dict) -> dict:
    """A pool's description for the JSON (no tracks)."""
    return {k: v for k, v in p.items() if k not in ("tracks", "cpu")} | {"cpu_total_s": float(p["cpu"].sum())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small pools (a few minutes)")
    ap.add_argument("--json", default=str(ROOT / "out" / "bench" / "accuracy_vs_time.json"))
    ap.add_argument("--plot", default=None, help="PNG path (default: docs/figures/accuracy_vs_time.png, "
                                                 "out/bench/accuracy_vs_time_quick.png with --quick)")
    ap.add_argument("--skip", default="", help="comma-separated parts to skip: engine,estimates,sampler,version,precision,resolution,ranking,retime")
    ap.add_argument("--report", action="store_true",
                    help="only print the markdown tables of --json and redraw the plot (no simulation)")
    a = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    if a.report:
        out = json.loads(Path(a.json).read_text())
        print(report(out))
        png = a.plot or str(ROOT / ("out/bench/accuracy_vs_time_quick.png" if out["mode"] == "quick"
                                    else "docs/figures/accuracy_vs_time.png"))
        if out.get("estimates") and out.get("ranking"):
            plot(out["estimates"], out["ranking"], png, out.get("engine"))
            print(f"plot: {png}")
        return 0
    mode = "quick" if a.quick else "full"
    C = CONFIG[mode]
    skip = set(filter(None, a.skip.split(",")))
    out = {"benchmark": "accuracy_vs_time", "mode": mode, "config": C, "machine": machine(), "git": git_state(),
           "date": time.strftime("%Y-%m-%d %H:%M:%S"),
           "method": "track-based displacements (sample t - sample 0, MCS 0 -> 400 t) for every setting and "
                     "reference; cost = K * t * (CPU s per cycle per run, measured on the pool, jobs = 1)"}
    c_start = time.process_time()

    if "engine" not in skip:
        log("3. engine: boundary vs exact, 100 fixed cells, growing lattice")
        out["engine"] = engine(C["engine_L"], C["engine_seeds"], C["engine_mcs"])
        for r in out["engine"]:
            log(f"   L={r['L']}: boundary {r['boundary_cpu_ms_per_mcs']:.2f}, exact {r['exact_cpu_ms_per_mcs']:.2f} "
                f"CPU ms/MCS (x{r['cost_ratio_exact_over_boundary']:.1f}); boundary length z = "
                f"{r['boundary_length']['z']:+.2f}, accepted/MCS z = {r['accepted_per_mcs']['z']:+.2f}")

    est, main_pools = {}, {}
    if "estimates" not in skip:
        for name, seed in C["est_genomes"]:
            log(f"1. estimates: {name}, pool N = {C['est_N']} at T = {C['est_T']}, seed {seed}")
            p = pool(name, C["est_N"], C["est_T"], seed)
            main_pools[name] = p
            e = estimates(p, C["est_K"], C["est_t"], C["draws"], seed)
            est[name] = e | {"pool": strip(p)}
            r = e["reference"]
            log(f"   reference D/T {r['D_per_cycle']:.3f} ± {e['reference_se']['D_per_cycle']:.3f} µm/cycle, "
                f"F {r['F']:.3f} ± {e['reference_se']['F']:.3f}, σ_circ {r['sigma_circ']:.1f}°; "
                f"{p['cpu_per_cycle']:.3f} CPU s per cycle per run")
        out["estimates"] = est

    first = C["est_genomes"][0][0]
    for key, what, cfg, seed, kw, label_a, label_b in PAIRS:
        if key in skip or first not in main_pools:
            continue
        T, N = C[f"{cfg}_T"], C[f"{cfg}_N"]
        log(f"{what}: pool N = {N} at T = {T} vs the main pool read at t = {T}")
        pa, pb = main_pools[first], pool(first, N, T, seed, **kw)
        cmp_ = compare(window(pa["tracks"], T), window(pb["tracks"], T), T, np.random.default_rng(seed))
        ratio = pb["cpu_per_cycle"] / pa["cpu_per_cycle"]
        out[key] = {"genome": first, "t": T, "a": label_a, "b": label_b, "pool_b": strip(pb), "pool_a_N": pa["N"],
                    "comparison": cmp_, "cost_ratio_b_over_a": ratio}
        log(f"   D/t diff {cmp_['D_per_cycle']['diff']:+.3f} ± {cmp_['D_per_cycle']['se']:.3f}, σ_circ diff "
            f"{cmp_['sigma_circ']['diff']:+.1f} ± {cmp_['sigma_circ']['se']:.1f}; b costs x{ratio:.2f}")

    if "ranking" not in skip:
        gs = ranking_genomes(C["rank_random"])
        log(f"2. ranking: {len(gs)} genomes, pools N = {C['rank_N']} at T = {C['rank_T']}")
        pools = []
        for i, (name, g) in enumerate(gs):
            p = pool(g, C["rank_N"], C["rank_T"], RANK_SEED + i)
            p["name"] = name
            pools.append(p)
        out["ranking"] = ranking(pools, C["rank_K"], C["rank_t"], C["rank_draws"], RANK_SEED)
        # check of the window trick: the same genome's T_max pool read at t = rank_T against its
        # ranking pool, whose runs end at rank_T (independent seeds)
        for p in pools:
            for name, mp in main_pools.items():
                if p["genome"] == mp["genome"] and C["rank_T"] < mp["T"]:
                    T = C["rank_T"]
                    out.setdefault("window_check", []).append(
                        {"genome": name, "t": T, "a": f"pool at T = {mp['T']} read at t = {T} (N = {mp['N']})",
                         "b": f"pool at T = {T} (N = {p['N']}, seed {p['seed']})",
                         "comparison": compare(window(mp["tracks"], T), window(p["tracks"], T), T,
                                               np.random.default_rng(p["seed"]))})
        for r in out["ranking"]["rows"]:
            log(f"   K={r['K']} t={r['t']}: ρ {r['spearman_mean']:.2f}, top-6 {r['top6_overlap_mean']:.2f}, "
                f"{r['cpu_s_per_generation']:.0f} CPU s/generation")

    if "retime" not in skip:
        log("4. re-timing: run 0 of each pool again with the current code")
        descs = [e["pool"] for e in est.values()]
        descs += [out[k]["pool_b"] for k in ("sampler", "version") if k in out]
        if "ranking" in out:
            descs += [{"genome": g["genome"], "sampler": "boundary", "cc3d_version": "4.2.4", "T": C["rank_T"],
                       "seed": g["seed"]} for g in out["ranking"]["genomes"]]
        out["retime"] = []
        for dsc in descs:
            r = retime(dsc)
            out["retime"].append(r)
            log(f"   {r['pool']}: {r['cpu_per_cycle_then']:.3f} -> {r['cpu_per_cycle_now']:.3f} CPU s per cycle "
                f"(x{r['ratio_now_over_then']:.2f}), track bit-identical: {r['track_bit_identical']}")
    out["cpu_seconds_this_process"] = time.process_time() - c_start
    write_json(a.json, out)
    log(f"wrote {a.json}")
    print(report(out), flush=True)
    if est and "ranking" in out:
        png = a.plot or str(ROOT / ("out/bench/accuracy_vs_time_quick.png" if a.quick
                                    else "docs/figures/accuracy_vs_time.png"))
        plot(est, out["ranking"], png, out.get("engine"))
        log(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
