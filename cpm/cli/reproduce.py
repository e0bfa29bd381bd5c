"""``cpm reproduce [--quick] [--out DIR]``: the paper's table of locomotion numbers, ours beside
theirs, under CompuCell3D 4.2.4 semantics (the authors') and 4.8 semantics side by side.

Rows: the two-cell morphology; the four evolved genomes; the hand-crafted genome in its four
rotations (right, up, left, down); the right-facing one at 5×5, 10×10 and 15×15 cells.
T = 50 cycles, K = 10 runs (``--quick``: T = 10, K = 4).  The runs go through cpm's task
runner (cpm/tasks.py): each run's result is kept in DIR/runs/ as it arrives and each row's in
DIR/rows/ as soon as its runs are done, so an interrupted reproduction (Ctrl-C, SIGKILL) resumes
where it stopped with the same numbers (``--fresh`` recomputes).  :func:`assess` computes the
verdicts and trend checks from the rows; :func:`render_report` only writes them.  DIR/report.md
holds the table (our D and σ with 95 % bootstrap confidence intervals over runs, the paper's
numbers, a verdict per row), the trend checks, the connectivity measurement and the figures
(DIR/figures/).

Verdicts (:func:`sampling_check`): the paper's numbers are K = 10 statistics, so each is placed
in the sampling distribution of the K = 10 statistic resampled from a pool of our runs: a
study's large pool with ``--pool`` (benchmarks/directionality_study.py writes one), else the
row's own K runs; "not consistent" only when p < :data:`IMPROBABLE`.
"""
from __future__ import annotations

import json
import math
import os
import platform
import sys
import time
import zlib
from dataclasses import dataclass
from typing import Optional

VERSIONS = ("4.2.4", "4.8")
BODY = 50.0                       # µm: a 5×5 morphology's resting side


@dataclass(frozen=True)
class Row:
    key: str
    label: str
    genome_name: str
    scale: int = 1
    group: str = ""


ROWS = (
    Row("two-cell", "two-cell (E beside L)", "two-cell", group="two-cell"),
    Row("evolved-1", "evolved, trial 1 ('first success')", "evolved-1", group="evolved"),
    Row("evolved-2", "evolved, trial 2 ('second attempt')", "evolved-2", group="evolved"),
    Row("evolved-3", "evolved, trial 3 ('third attempt')", "evolved-3", group="evolved"),
    Row("evolved-4", "evolved, 'trial 4'", "evolved-4", group="evolved"),
    Row("hand-right", "hand-crafted, right (0°)", "hand-crafted-right", group="rotations"),
    Row("hand-up", "hand-crafted, up (90°)", "hand-crafted-up", group="rotations"),
    Row("hand-left", "hand-crafted, left (180°)", "hand-crafted-left", group="rotations"),
    Row("hand-down", "hand-crafted, down (270°)", "hand-crafted-down", group="rotations"),
    Row("right-5", "right-facing 5×5", "hand-crafted-right", 1, group="scaling"),
    Row("right-10", "right-facing 10×10", "hand-crafted-right", 2, group="scaling"),
    Row("right-15", "right-facing 15×15", "hand-crafted-right", 3, group="scaling"),
)

# published numbers (PROTOCELL-MODEL.md, T = 50, K = 10)
PAPER = {
    "two-cell": {"D_um": 6.8, "sigma_deg": 79.0},
    "evolved-1": {"D_um_range": (21.7, 36.1), "sigma_deg_range": (24.2, 30.1)},
    "evolved-2": {"D_um_range": (21.7, 36.1), "sigma_deg_range": (24.2, 30.1)},
    "evolved-3": {"D_um_range": (21.7, 36.1), "sigma_deg_range": (24.2, 30.1)},
    "evolved-4": {"D_um_range": (21.7, 36.1), "sigma_deg_range": (24.2, 30.1), "note": "not in the paper"},
    "hand-right": {"D_um_min": 44.0, "sigma_deg_max": 15.7},
    "hand-up": {"D_um_min": 44.0, "sigma_deg_max": 15.7},
    "hand-left": {"D_um_min": 44.0, "sigma_deg_max": 15.7},
    "hand-down": {"D_um_min": 44.0, "sigma_deg_max": 15.7},
    "right-5": {"D_um": 44.0, "sigma_deg": 14.2},
    "right-10": {"D_um": 66.1, "sigma_deg": 9.1},
    "right-15": {"D_um": 54.9, "sigma_deg": 8.3},
}
EXPECTED_DIRECTION = {"hand-right": 0.0, "hand-up": 90.0, "hand-left": 180.0, "hand-down": -90.0}


def add_arguments(p):
    p.add_argument("--quick", action="store_true", help="T = 10 cycles, K = 4 runs (default T = 50, K = 10)")
    p.add_argument("--out", default="out/reproduce", help="output folder (default out/reproduce; --quick: "
                                                          "out/reproduce-quick)")
    p.add_argument("--cycles", "-T", type=int, help="override T")
    p.add_argument("--runs", "-K", type=int, help="override K")
    p.add_argument("--versions", default=",".join(VERSIONS), help="CompuCell3D semantics to run (default 4.2.4,4.8)")
    p.add_argument("--rows", help="comma-separated row keys to run (default all: " + ",".join(r.key for r in ROWS) + ")")
    p.add_argument("--seed", type=int, default=2023, help="master seed (default 2023)")
    p.add_argument("--jobs", "-j", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--zone", type=int, default=None, help="zone side (default 400)")
    p.add_argument("--no-violations", action="store_true",
                   help="skip the exact-sampler count of accepted connectivity-violating copies")
    p.add_argument("--fresh", action="store_true", help="ignore cached rows in DIR/rows/")
    p.add_argument("--report-only", action="store_true", help="rewrite report.md and the figures from the cache")
    p.add_argument("--pool", metavar="PATH",
                   help="a directionality study's output (its JSON, or a folder holding directionality.json, e.g. "
                        "docs/data): rows it covers are judged on its large pools instead of their own K runs")


# ---------------------------------------------------------------------- computing rows
def row_seed(master: int, genome: str, scale: int) -> int:
    from cpm.rng import derive_seed
    return derive_seed(master, zlib.crc32(f"{genome}:{scale}".encode()))


def _cache_path(out, key):
    return os.path.join(out, "rows", key + ".json")


def _row_key(row: Row, version: str, T: int, K: int, seed: int, zone: int) -> str:
    return f"{row.genome_name}_s{row.scale}_v{version}_T{T}_K{K}_z{zone}_seed{seed}"


def summarise_row(ev, cycles: int) -> dict:
    """Metrics, bootstrap CIs, the trajectory-based variant and diagnostics of one row's Evaluation."""
    from cpm.protocell import metrics as M
    d = ev.to_dict(full=True)
    v = ev.vectors
    d["ci"] = {k: M.bootstrap_ci(v, k, seed=1) for k in ("D_um", "sigma_deg", "sigma_branch_deg",
                                                          "sigma_circular_deg")}
    # the authors' figure script: end vectors from the trajectory, last sample minus the first (MCS 0)
    if ev.tracks.shape[1] >= 2:
        tv = ev.tracks[:, -1, :] - ev.tracks[:, 0, :]
        mt = M.summarize(tv, cycles)
        d["trajectory_vectors"] = tv.tolist()
        d["trajectory_metrics"] = mt.to_dict()
        d["trajectory_ci"] = {"D_um": M.bootstrap_ci(tv, "D_um", seed=1),
                              "sigma_branch_deg": M.bootstrap_ci(tv, "sigma_branch_deg", seed=1)}
    dis = [r.disconnected for r in ev.run_results]
    d["disconnected_max"] = max((n for run in dis for _, n in run), default=0)
    d["disconnected_checks"] = sum(len(run) for run in dis)
    d["cells_end_min"] = min((r.n_cells for r in ev.run_results), default=0)
    return d


class ReproduceError(ValueError):
    """A cached file that cannot be used (message: the file, what is wrong, what to do)."""


def _read_json(path: str) -> dict:
    try:
        with open(path, "rb") as f:
            d = json.loads(f.read().decode("utf-8"))
        if not isinstance(d, dict):
            raise ValueError(f"a JSON {type(d).__name__}, not a row record")
        return d
    except (UnicodeDecodeError, ValueError) as e:
        raise ReproduceError(f"{path}: not a cached row ({e}); delete it (or run with --fresh) and it is "
                             f"computed again") from None


def _row_runs(rows, versions, T, K, seed, zone, out, fresh):
    """(cached rows {(row key, version): dict}, pending [(row, version, key, genome, seed, tasks)])."""
    from cpm.protocell.genome import named_genomes
    from cpm.protocell.replicates import _tasks_for
    names = named_genomes()
    results, pending, seen = {}, [], set()
    for row in rows:
        g = names[row.genome_name]["genome"]
        s = row_seed(seed, str(g), row.scale)
        for v in versions:
            key = _row_key(row, v, T, K, seed, zone)
            path = _cache_path(out, key)
            if not fresh and os.path.exists(path):
                results[(row.key, v)] = _read_json(path)
                continue
            if key in seen:
                continue
            seen.add(key)
            tasks = _tasks_for(g, K, T, s, "cartesian", row.scale, zone, 1, v, "boundary", True, False, 100,
                               tag=key)
            pending.append((row, v, key, g, s, tasks))
    return results, pending


def compute(rows, versions, T, K, seed, zone, jobs, out, fresh, log=print):
    """Run every (row, version) not cached yet; all their runs go through one task runner on one
    process pool.  Each run's result is kept in DIR/runs/ as it arrives (a killed reproduction
    loses only the runs in flight) and each row in DIR/rows/ when its last run is in."""
    from cpm.protocell.replicates import (_collect, decode_result, default_jobs, encode_result, executor_for,
                                          run_task, task_key, warm_up)
    from cpm.tasks import JsonDir, Task, atomic_write, run_tasks, stderr_progress
    os.makedirs(os.path.join(out, "rows"), exist_ok=True)
    results, pending = _row_runs(rows, versions, T, K, seed, zone, out, fresh)
    if pending:
        jobs = default_jobs() if jobs is None else jobs
        todo = [t for p in pending for t in p[5]]
        # the longest runs first (cost ~ cells × MCS), so the pool does not end on a long tail
        todo.sort(key=lambda t: -(t.scale ** 2) * t.cycles)
        log(f"computing {len(pending)} row(s) x version(s): {len(todo)} runs of T = {T} on {jobs} process(es); "
            f"cached rows go to {os.path.join(out, 'rows')}/")
        for v in versions:
            warm_up(v)
        store = JsonDir(os.path.join(out, "runs"), encode_result, decode_result)
        tasks = [Task(task_key(t), run_task, (t,)) for t in todo]
        if fresh:
            for t in tasks:
                if os.path.exists(store.path(t.key)):
                    os.remove(store.path(t.key))
        row_of = {tk.key: t.tag for tk, t in zip(tasks, todo)}
        by_key = {p[2]: p for p in pending}
        got = {p[2]: [] for p in pending}

        def row_done(task, r, cached):
            key = row_of[task.key]
            got[key].append(r)
            row, v, key, g, s, row_tasks = by_key[key]
            if len(got[key]) < len(row_tasks):
                return
            ev = _collect(g, row.genome_name, K, T, s, "cartesian", row.scale, zone, 1, v, got[key],
                          sum(x.wall_seconds for x in got[key]))
            d = summarise_row(ev, T)
            d["row_key"] = key
            atomic_write(_cache_path(out, key), json.dumps(d))
            sys.stderr.write("\n")
            log(f"  done: {row.label:34s} CC3D {v:5s}  D = {d['D_um']:6.2f} µm  σ = {d['sigma_deg']:6.2f}°  "
                f"({sum(x.wall_seconds for x in got[key]):.0f} s of runs)")

        run_tasks(tasks, executor_for(todo, jobs), store=store, on_result=row_done,
                  progress=stderr_progress("runs"))
    for row in rows:
        for v in versions:
            key = _row_key(row, v, T, K, seed, zone)
            if (row.key, v) not in results and os.path.exists(_cache_path(out, key)):
                results[(row.key, v)] = _read_json(_cache_path(out, key))
    return results


def violations(versions, out, jobs, seed, fresh, cycles, runs, log=print):
    """Accepted copies with a non-zero Connectivity ΔE, counted on the exact sampler's per-attempt
    record (hand-crafted right-facing morphology, 100-px zone so the exact sampler is affordable)."""
    from cpm.protocell.replicates import evaluate
    res = {}
    for v in versions:
        path = os.path.join(out, "rows", f"violations_v{v}_T{cycles}_K{runs}_seed{seed}.json")
        if not fresh and os.path.exists(path):
            res[v] = _read_json(path)
            continue
        log(f"counting connectivity-violating copies, CC3D {v} semantics ({runs} runs of T = {cycles}, exact sampler)")
        t0 = time.perf_counter()
        ev = evaluate("hand-crafted-right", runs=runs, cycles=cycles, zone=100, cc3d_version=v, seed=seed,
                      jobs=jobs, count_violations=True, connectivity_check_every=100)
        per = [r.violations for r in ev.run_results]
        d = {"version": v, "runs": runs, "cycles": cycles, "per_run": per,
             "total": {k: sum(x[k] for x in per) for k in per[0]},
             "disconnected_max": max((n for r in ev.run_results for _, n in r.disconnected), default=0),
             "D_um": ev.D_um, "seconds": time.perf_counter() - t0}
        from cpm.tasks import atomic_write
        atomic_write(path, json.dumps(d))
        res[v] = d
    return res


# ---------------------------------------------------------------------- verdicts
def _fmt_ci(x, ci, nd=1):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{nd}f} [{ci[0]:.{nd}f}, {ci[1]:.{nd}f}]"


def _fmt_p(p):
    return "—" if p is None or (isinstance(p, float) and math.isnan(p)) else f"{p:.3f}"


def _paper_text(p, scale_D=1.0):
    if not p:
        return "—", "—"
    sD = "" if scale_D == 1.0 else f" (×{scale_D:g} → {{}})"

    def d_text():
        if "D_um" in p:
            t = f"{p['D_um']}"
            return t + (sD.format(f"{p['D_um'] * scale_D:.1f}") if sD else "")
        if "D_um_range" in p:
            a, b = p["D_um_range"]
            return f"{a}–{b}" + (sD.format(f"{a * scale_D:.1f}–{b * scale_D:.1f}") if sD else "")
        if "D_um_min" in p:
            return f"≥ {p['D_um_min']}" + (sD.format(f"{p['D_um_min'] * scale_D:.1f}") if sD else "")
        return "—"

    def s_text():
        if "sigma_deg" in p:
            return f"{p['sigma_deg']}"
        if "sigma_deg_range" in p:
            return f"{p['sigma_deg_range'][0]}–{p['sigma_deg_range'][1]}"
        if "sigma_deg_max" in p:
            return f"≤ {p['sigma_deg_max']}"
        return "—"
    return d_text(), s_text()


PAPER_K = 10                      # the paper's runs per row
IMPROBABLE = 0.01                 # "not consistent": the paper's K = 10 value has p < this under our model
MIN_POOL = 40                     # a study pool smaller than this is not used (the row's own runs are)


def sampling_check(pool, p: dict, kind: str, scale: float = 1.0, n: int = 4000, seed: int = 7) -> dict:
    """Where the paper's value falls in the sampling distribution of its K = 10 statistic under our
    model: K = 10 runs drawn with replacement from ``pool`` (our runs), the statistic (D, or σ as
    the authors' script computed it) over each draw.  A point value: percentile and two-sided p; a
    bound (D ≥ x, σ ≤ x): p = the probability of a K = 10 value beyond it; a range (the span of the
    paper's three trials): p = the probability of a value inside it.  ``ok`` is False only when
    p < :data:`IMPROBABLE`."""
    import numpy as np
    from cpm.protocell import metrics as M
    stat = "D_um" if kind == "D" else "sigma_branch_deg"
    dist = M.resampled(pool, PAPER_K, stat, n=n, seed=seed)
    if kind == "D":
        point, rng, bmin, bmax = p.get("D_um"), p.get("D_um_range"), p.get("D_um_min"), None
    else:
        point, rng, bmin, bmax = p.get("sigma_deg"), p.get("sigma_deg_range"), None, p.get("sigma_deg_max")
    out = {"stat": stat, "n_pool": int(len(pool)), "median": float(np.median(dist)) if len(dist) else float("nan"),
           "central_95": [float(x) for x in np.percentile(dist, [2.5, 97.5])] if len(dist) else [float("nan")] * 2}
    if point is not None:
        w = M.where_falls(point * scale, dist)
        out.update(kind_of="point", ref=point * scale, percentile=w["percentile"], p=w["p_two_sided"])
    elif rng is not None:
        a, b = rng[0] * scale, rng[1] * scale
        out.update(kind_of="range", ref=(a, b), p=float(((dist >= a) & (dist <= b)).mean()))
    elif bmin is not None:
        out.update(kind_of="min", ref=bmin * scale, p=float((dist >= bmin * scale).mean()))
    elif bmax is not None:
        out.update(kind_of="max", ref=bmax, p=float((dist <= bmax).mean()))
    else:
        out.update(kind_of=None, p=float("nan"))
    out["ok"] = not (out["p"] < IMPROBABLE)
    return out


def _sampling_text(c: dict, kind: str, value: float, ci) -> str:
    unit = "µm" if kind == "D" else "°"
    name = "D" if kind == "D" else "σ"
    if c["kind_of"] is None:
        return ""
    lo, hi = c["central_95"]
    tail = (f"our K = {PAPER_K} {name} has median {c['median']:.1f}{unit}, central 95 % {lo:.1f}–{hi:.1f}{unit} "
            f"(pool of {c['n_pool']}); our estimate {value:.1f} [{ci[0]:.1f}, {ci[1]:.1f}]{unit}")
    word = "consistent" if c["ok"] else "**not consistent**"
    if c["kind_of"] == "point":
        return f"{name} {word}: paper {c['ref']:.1f}{unit} at percentile {c['percentile']:.0f}, p = {c['p']:.3f}; {tail}"
    if c["kind_of"] == "range":
        a, b = c["ref"]
        return f"{name} {word}: P(K = {PAPER_K} value in the paper's range {a:.1f}–{b:.1f}{unit}) = {c['p']:.3f}; {tail}"
    rel = "≥" if c["kind_of"] == "min" else "≤"
    return f"{name} {word}: P(K = {PAPER_K} value {rel} {c['ref']:.1f}{unit}) = {c['p']:.3f}; {tail}"


def verdict(row: Row, d: dict, quick_scale: float, other: Optional[dict] = None, pool=None,
            pool_source: str = "") -> dict:
    """Verdicts from sampling distributions (:func:`sampling_check`); ``pool``: our runs for this
    row (a study pool, or None for the row's own K runs)."""
    import numpy as np
    p = PAPER.get(row.key, {})
    own = np.asarray(d["vectors"], dtype=np.float64).reshape(-1, 2)
    if pool is None:
        pool, pool_source = own, f"the row's own {len(own)} runs"
    cD = sampling_check(pool, p, "D", quick_scale)
    cS = sampling_check(pool, p, "sigma")
    okD, okS = cD["ok"], cS["ok"]
    tD = _sampling_text(cD, "D", d["D_um"], d["ci"]["D_um"])
    tS = _sampling_text(cS, "sigma", d["sigma_branch_deg"], d["ci"]["sigma_branch_deg"])
    causes = []
    if abs(d["sigma_deg"] - d["sigma_branch_deg"]) > 5:
        causes.append(f"directions straddle ±180°: the plain atan2 sd is {d['sigma_deg']:.0f}°, meaningless here; "
                      f"compared: the authors' script value (smaller of the two branch cuts) "
                      f"{d['sigma_branch_deg']:.1f}°, circular {d['sigma_circular_deg']:.1f}°")
    if not (okD and okS):
        tm = d.get("trajectory_metrics")
        if tm and not okD and "D_um" in p:
            tci = d["trajectory_ci"]["D_um"]
            ref = p["D_um"] * quick_scale
            if tci[0] <= ref <= tci[1]:
                causes.append(f"measured as the authors' figure script does (trajectory MCS 0 → last 400-MCS sample) "
                              f"D = {tm['D_um']:.1f} [{tci[0]:.1f}, {tci[1]:.1f}] µm, which contains the paper's value: "
                              f"the measurement window explains it")
        if other is not None:
            lo1, hi1 = d["ci"]["D_um"]
            lo2, hi2 = other["ci"]["D_um"]
            if hi1 < lo2 or hi2 < lo1:
                causes.append("4.2.4 and 4.8 semantics give different D (non-overlapping CIs): version semantics matter")
        if quick_scale != 1.0:
            causes.append(f"quick run: T = {d['cycles']}, K = {d['runs']}; the paper's D is scaled by T/50 assuming "
                          f"steady travel, σ is not scaled (it shrinks with T for directed motion)")
        if len(pool) < MIN_POOL:
            causes.append(f"the sampling distribution comes from only {len(pool)} runs (a bootstrap of the row's own "
                          f"runs; for σ biased low): pass --pool with a directionality study for a larger pool")
        elif not causes:
            causes.append(f"the paper's K = {PAPER_K} value is improbable under our model even allowing for its own "
                          f"sampling error (see docs/protocell.md)")
    return {"ok": okD and okS, "D": tD, "sigma": tS, "causes": causes, "checks": {"D": cD, "sigma": cS},
            "pool_source": pool_source}


# ---------------------------------------------------------------------- pools from a directionality study
def load_pools(path: str) -> list:
    """The settings of a directionality study output (benchmarks/directionality_study.py): a JSON
    file, or a folder holding directionality.json."""
    if os.path.isdir(path):
        path = os.path.join(path, "directionality.json")
    d = _read_json(path)
    if not isinstance(d.get("settings"), list):
        raise ReproduceError(f"{path}: no 'settings' list; give the JSON benchmarks/directionality_study.py writes")
    return d["settings"]


def pool_for(row: Row, version: str, T: int, zone: int, settings: list):
    """(vectors, description) of the study's runs matching a row (scale 1, no switches, same
    semantics, T and zone), or None.  The hand-crafted rotations (and the right-facing 5×5 row)
    use the four rotations pooled in the common frame, turned to the row's expected direction
    (rotation symmetry, tested in tests/protocell/test_symmetry.py)."""
    import numpy as np
    from cpm.protocell import study
    if row.scale != 1:
        return None
    match = [s for s in settings if s["version"] == version and s["cycles"] == T and s["zone"] == zone
             and not s["switches"] and s["vectors"]]
    if row.group == "rotations" or row.key == "right-5":
        want = EXPECTED_DIRECTION.get(row.key, 0.0)
        parts = [study.turn(study.common_frame(s["genome_name"], s["vectors"]), want)
                 for s in match if s["genome_name"] in study.ROTATIONS]
        what = "the four rotations pooled"
    else:
        parts = [np.asarray(s["vectors"], dtype=np.float64) for s in match if s["genome_name"] == row.genome_name]
        what = row.genome_name
    if not parts:
        return None
    v = np.concatenate(parts)
    if len(v) < MIN_POOL:
        return None
    return v, f"study pool: {what}, {len(v)} runs"


# ---------------------------------------------------------------------- assessment
@dataclass
class Cell:
    """One (row, version) of the table: the row's numbers and its verdict."""
    row: Row
    version: str
    d: dict
    verdict: dict


@dataclass
class Assessment:
    """Everything the report states, computed from the rows (no text layout here)."""
    rows: tuple
    versions: tuple
    T: int
    K: int
    quick: bool
    quick_scale: float                  # the paper's D is compared scaled by T/50 (1 at T = 50)
    cells: dict                         # (row key, version) -> Cell
    table_rows: list                    # per row: label, paper (scaled), {version: D, D_ci, sigma, sigma_ci}
    trends: dict                        # version -> {"directions": ..., "scaling": ...} (see trend_checks)
    fragments: list                     # (row label, version, max pieces, checks) over all table runs
    pool_path: str = ""                 # the directionality study the pools came from ("" : own runs)

    @property
    def details(self) -> list:
        """(row, version, d, verdict) in table order (rows, then versions)."""
        return [(c.row, c.version, c.d, c.verdict) for r in self.rows for v in self.versions
                if (c := self.cells.get((r.key, v))) is not None]


def trend_checks(res, versions) -> dict:
    """Per version: the four rotations' mean directions against 0/90/180/270° (tolerance
    max(15°, 2σ_circ)), and for the 5×5/10×10/15×15 rows whether σ_circ and D per body length fall."""
    out = {}
    for v in versions:
        t: dict = {"directions": None, "scaling": None}
        dirs = []
        for key, want in EXPECTED_DIRECTION.items():
            d = res.get((key, v))
            if d is None:
                continue
            md = d["mean_direction_deg"]
            off = (md - want + 180) % 360 - 180
            dirs.append((key, md, off, d["sigma_circular_deg"]))
        if dirs:
            t["directions"] = {"ok": all(abs(off) <= max(15.0, 2 * s) for _, _, off, s in dirs), "items": dirs}
        sc = [res.get((k, v)) for k in ("right-5", "right-10", "right-15")]
        if all(x is not None for x in sc):
            sig = [x["sigma_circular_deg"] for x in sc]
            per_body = [x["D_um"] / (BODY * s) for s, x in zip((1, 2, 3), sc)]
            t["scaling"] = {"sigma": sig, "sigma_falls": sig[0] > sig[1] > sig[2], "sigma_falls_overall": sig[0] > sig[2],
                            "per_body": per_body, "per_body_falls": per_body[0] > per_body[1] > per_body[2]}
        out[v] = t
    return out


def assess(rows, res, versions, T, K, quick, pools: Optional[dict] = None, pool_path: str = "") -> Assessment:
    """Verdicts per (row, version), the comparison-figure rows, trends and fragmentation.
    ``pools``: {(row key, version): (vectors, description)} from a study (:func:`pool_for`); rows
    without one are judged on their own runs."""
    pools = pools or {}
    qs = T / 50.0 if T != 50 else 1.0
    cells, table_rows = {}, []
    for row in rows:
        tr = {"label": row.label, "versions": {}, "paper": dict(PAPER.get(row.key, {}))}
        if qs != 1.0:
            for k in ("D_um", "D_um_min"):
                if k in tr["paper"]:
                    tr["paper"][k] = tr["paper"][k] * qs
            if "D_um_range" in tr["paper"]:
                tr["paper"]["D_um_range"] = tuple(x * qs for x in tr["paper"]["D_um_range"])
        for v in versions:
            d = res.get((row.key, v))
            if d is None:
                continue
            other = res.get((row.key, [x for x in versions if x != v][0])) if len(versions) > 1 else None
            pv = pools.get((row.key, v))
            cells[(row.key, v)] = Cell(row, v, d, verdict(row, d, qs, other, *(pv or (None, ""))))
            ci = d["ci"]
            tr["versions"][v] = {"D": d["D_um"], "D_ci": ci["D_um"], "sigma": d["sigma_branch_deg"],
                                 "sigma_ci": ci["sigma_branch_deg"]}
        table_rows.append(tr)
    fragments = [(row.label, v, d.get("disconnected_max", 0), d.get("disconnected_checks", 0))
                 for row in rows for v in versions if (d := res.get((row.key, v))) is not None]
    return Assessment(rows=tuple(rows), versions=tuple(versions), T=T, K=K, quick=quick, quick_scale=qs, cells=cells,
                      table_rows=table_rows, trends=trend_checks(res, versions), fragments=fragments,
                      pool_path=pool_path)


# ---------------------------------------------------------------------- rendering
def _trend_lines(trends) -> list:
    lines = []
    for v, t in trends.items():
        lines.append(f"**CompuCell3D {v} semantics**")
        if t["directions"]:
            dr = t["directions"]
            txt = ", ".join(f"{k.split('-')[1]} {md:.0f}° ({off:+.0f}°)" for k, md, off, _ in dr["items"])
            lines.append(f"- rotations travel in four directions 90° apart: {'yes' if dr['ok'] else 'NO'} — mean "
                         f"directions {txt} (deviation from 0/90/180/270°; tolerance max(15°, 2σ_circ))")
        if t["scaling"]:
            sc = t["scaling"]
            sig, per_body = sc["sigma"], sc["per_body"]
            falls = 'yes' if sc["sigma_falls"] else ('overall yes (not monotone)' if sc["sigma_falls_overall"] else 'NO')
            lines.append(f"- σ falls from 5×5 to 15×15: {falls}"
                         f" — σ_circ {sig[0]:.1f}°, {sig[1]:.1f}°, {sig[2]:.1f}° (paper 14.2°, 9.1°, 8.3°)")
            lines.append(f"- distance per body length falls: {'yes' if sc['per_body_falls'] else 'NO'} — "
                         f"{100 * per_body[0]:.0f} %, {100 * per_body[1]:.0f} %, {100 * per_body[2]:.0f} % of 50, "
                         f"100, 150 µm (paper at T = 50: 88 %, 66 %, 37 %)")
        lines.append("")
    return lines


def render_report(out, a: Assessment, res, seed, zone, viol, seconds) -> str:
    """DIR/report.md and DIR/figures/ from an :class:`Assessment` (and the rows' vectors for the
    figures); returns the report's path."""
    import numpy as np
    from cpm.protocell import figures
    from cpm.protocell.genome import named_genomes
    names = named_genomes()
    rows, versions, T, K, quick, qs = a.rows, a.versions, a.T, a.K, a.quick, a.quick_scale
    figdir = os.path.join(out, "figures")
    os.makedirs(figdir, exist_ok=True)
    L = []
    L.append("# Reproduction: Uppington et al. (2023), protocell locomotion")
    L.append("")
    L.append(f"T = {T} actuation cycles, K = {K} runs per row{' (quick mode)' if quick else ''}; master seed {seed}; "
             f"one {zone}×{zone} walled zone per run; boundary sampler; cartesian layout.  Paper: T = 50, K = 10.")
    L.append(f"Generated {time.strftime('%Y-%m-%d %H:%M')} on {platform.machine()} with {os.cpu_count()} cores; "
             f"compute this invocation {seconds:.0f} s (cached rows are not recomputed).")
    L.append("")
    L.append("D = mean |p_j| (µm), p_j = final − initial position of the morphology's geometric centre (initial at "
             "MCS 100, final at the end, as PROTOCELL-MODEL.md).  σ: the plain sd of the atan2 directions; "
             "σ_s: the authors' script's value (the smaller of the sds in (−180°, 180°] and [0°, 360°)), what the "
             "paper's numbers are and what the verdict compares; σ_c: circular sd.  Brackets: 95 % percentile "
             "bootstrap CI over the K runs.")
    L.append("")
    L.append(f"Verdicts come from sampling distributions, not from our CI: the paper's numbers are K = {PAPER_K} "
             f"statistics, and σ from 10 runs is heavy-tailed (one run going another way moves it by 20° or more).  "
             f"For each row, K = {PAPER_K} runs are drawn with replacement from a pool of our runs (4000 draws) and D "
             f"and σ_s computed for each draw; the paper's value is placed in that distribution: a point value by "
             f"its percentile and two-sided p, a bound (D ≥, σ ≤) by the probability of a K = {PAPER_K} value beyond "
             f"it, a range (the span of the paper's three evolved trials) by the probability of a value inside it.  "
             f"Rule: **not consistent** only when p < {IMPROBABLE} (the paper's value is improbable under our model); "
             f"else consistent.  Our own estimate and its CI stay in the table.  The p values are in the verdict "
             f"column (D, σ).")
    L.append("")
    srcs = sorted({c.verdict["pool_source"] for c in a.cells.values()})
    L.append("Pools used: " + "; ".join(srcs) + (f" (from {a.pool_path})" if a.pool_path else "") + ".  "
             + ("Rows judged on their own K runs use a bootstrap of those runs, whose σ is biased low and whose "
                "tails are short: run `cpm reproduce --pool DIR` with a directionality study "
                "(benchmarks/directionality_study.py) for large pools." if any("own" in x for x in srcs) else ""))
    if quick:
        L.append("")
        L.append(f"**Quick mode**: the paper's D (at T = 50) is shown scaled by T/50 = {qs:g} (steady travel); σ is "
                 f"compared unscaled.  Verdicts are indicative only.")
    L.append("")
    hdr = "| row | paper D | paper σ |"
    sep = "|---|---|---|"
    for v in versions:
        hdr += f" D {v} | σ / σ_s / σ_c {v} | verdict {v} |"
        sep += "---|---|---|"
    L.append(hdr)
    L.append(sep)
    for row in rows:
        pD, pS = _paper_text(PAPER.get(row.key, {}), qs)
        line = f"| {row.label} | {pD} | {pS} |"
        for v in versions:
            c = a.cells.get((row.key, v))
            if c is None:
                line += " (not run) | | |"
                continue
            d, ci = c.d, c.d["ci"]
            s_txt = f"{d['sigma_deg']:.1f} / {_fmt_ci(d['sigma_branch_deg'], ci['sigma_branch_deg'])} / " \
                    f"{d['sigma_circular_deg']:.1f}"
            ck = c.verdict["checks"]
            line += (f" {_fmt_ci(d['D_um'], ci['D_um'])} | {s_txt} | "
                     f"{'consistent' if c.verdict['ok'] else '**not consistent**'} "
                     f"(p {_fmt_p(ck['D']['p'])}, {_fmt_p(ck['sigma']['p'])}) |")
        L.append(line)
    L.append("")
    L.append("## Verdicts")
    L.append("")
    for row, v, d, vd in a.details:
        L.append(f"- **{row.label}**, {v} ({vd['pool_source']}): {vd['D']}; {vd['sigma']}." + (
            (" Note: " if vd["ok"] else " Likely cause: ") + "; ".join(vd["causes"]) + "." if vd["causes"] else ""))
    L.append("")
    L.append("## Trends")
    L.append("")
    L += _trend_lines(a.trends)
    # connectivity
    L.append("## Connectivity under 4.2.4 and 4.8 semantics")
    L.append("")
    L.append("CompuCell3D before 4.7 adds the `<Penalty>` (100000) to a copy that breaks a cell locally, 4.7+ adds 64: "
             "at T = 3, exp(−64/3) ≈ 5·10⁻¹⁰, so a violating copy is accepted only when the other terms gain ≳ 64.")
    L.append("")
    if viol:
        L.append("| semantics | runs × T | violating attempts evaluated | violating copies accepted | accepted copies | "
                 "cells in pieces (max at 100-MCS checks) |")
        L.append("|---|---|---|---|---|---|")
        for v, x in viol.items():
            t = x["total"]
            L.append(f"| {v} | {x['runs']} × {x['cycles']} | {t['evaluated_violating']} | {t['accepted_violating']} | "
                     f"{t['accepted']} | {x['disconnected_max']} |")
        L.append("")
        L.append("(hand-crafted right-facing morphology in a 100-px zone with the exact sampler, whose per-attempt "
                 "record gives each term's ΔE; the boundary sampler runs the same chain.)")
    if a.fragments:
        bad = [f for f in a.fragments if f[2]]
        L.append("")
        L.append("Cells found in more than one piece at the 100-MCS checks of all table runs: "
                 + ("none." if not bad else "; ".join(f"{lab} ({ver}): up to {n}" for lab, ver, n, _ in bad) + "."))
    L.append("")
    # figures
    L.append("## Figures")
    L.append("")
    fp = figures.comparison_figure(os.path.join(figdir, "comparison.png"), a.table_rows,
                                   title=f"Ours (95 % CI) vs the paper: T = {T}, K = {K}")
    L.append(f"![comparison](figures/{os.path.basename(fp)})")
    L.append("")
    for v in versions:
        panels11 = []
        for key in ("evolved-2", "evolved-3", "hand-right", "hand-up", "hand-left", "hand-down"):
            row = next(r for r in rows if r.key == key) if any(r.key == key for r in rows) else None
            d = res.get((key, v))
            if row is None or d is None:
                continue
            panels11.append({"vectors": np.asarray(d["vectors"]), "label": row.label,
                             "genome": names[row.genome_name]["genome"]})
        if panels11:
            f = figures.sector_figure(os.path.join(figdir, f"fig11_sectors_{v}.png"), panels11,
                                      title=f"Fig. 11 style: evolved and hand-crafted morphologies, CC3D {v}, T = {T}, "
                                            f"K = {K}", shared_radius=True)
            L.append(f"![fig11 {v}](figures/{os.path.basename(f)})")
            L.append("")
        panels12 = []
        for key, side in (("right-5", "5×5"), ("right-10", "10×10"), ("right-15", "15×15")):
            d = res.get((key, v))
            if d is None:
                continue
            p = PAPER[key]
            panels12.append({"vectors": np.asarray(d["vectors"]), "label": f"right-facing {side}",
                             "paper": {"D_um": p["D_um"], "sigma_deg": p["sigma_deg"]} if not quick else None})
        if panels12:
            f = figures.sector_figure(os.path.join(figdir, f"fig12_scaling_{v}.png"), panels12,
                                      title=f"Fig. 12 style: scaling, CC3D {v}, T = {T}, K = {K}", shared_radius=True)
            L.append(f"![fig12 {v}](figures/{os.path.basename(f)})")
            L.append("")
    v0 = versions[0]
    L.append(f"End vectors and three trajectories per row (Fig. 4 style, CC3D {v0}):")
    L.append("")
    for row in rows:
        d = res.get((row.key, v0))
        if d is None:
            continue
        tr = np.asarray(d["tracks"])
        vec = np.asarray(d["vectors"])
        ini = np.asarray(d["initial"])
        f = figures.vectors_figure(os.path.join(figdir, f"fig4_{row.key}_{v0}.png"), vec, tr, ini,
                                   names[row.genome_name]["genome"],
                                   title=f"{row.label} ({names[row.genome_name]['genome'].rows()})\n"
                                         f"scale {row.scale}, K = {K}, T = {T}, CC3D {v0}",
                                   cycles=T, paper=PAPER.get(row.key) if not quick else None)
        L.append(f"![{row.key}](figures/{os.path.basename(f)})")
    L.append("")
    L.append("## Timing")
    L.append("")
    L.append("| row | semantics | seconds per run (mean) | kernel share | steppables share |")
    L.append("|---|---|---|---|---|")
    for row in rows:
        for v in versions:
            d = res.get((row.key, v))
            if d is None:
                continue
            t = d["timing"]
            L.append(f"| {row.label} | {v} | {t['runs_total'] / max(d['runs'], 1):.1f} | "
                     f"{100 * t['sweeps'] / t['loop']:.1f} % | {100 * t['steppable_share_of_loop']:.2f} % |")
    path = os.path.join(out, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    return path


def write_report(out, rows, res, versions, T, K, seed, zone, viol, quick, seconds):
    """:func:`assess` then :func:`render_report`; (report path, comparison rows, details)."""
    a = assess(rows, res, versions, T, K, quick)
    return render_report(out, a, res, seed, zone, viol, seconds), a.table_rows, a.details


def main(args) -> int:
    from cpm.tasks import StoreError
    try:
        return _main(args)
    except (ReproduceError, StoreError) as e:
        print(f"cpm reproduce: {e}", file=sys.stderr)
        return 1


def _main(args) -> int:
    T = args.cycles or (10 if args.quick else 50)
    K = args.runs or (4 if args.quick else 10)
    out = args.out
    if args.quick and out == "out/reproduce":
        out = "out/reproduce-quick"
    versions = tuple(v.strip() for v in args.versions.split(",") if v.strip())
    rows = ROWS
    if args.rows:
        want = [k.strip() for k in args.rows.split(",")]
        unknown = [k for k in want if k not in {r.key for r in ROWS}]
        if unknown:
            print(f"error: unknown row(s) {', '.join(unknown)}; rows: {', '.join(r.key for r in ROWS)}", file=sys.stderr)
            return 2
        rows = tuple(r for r in ROWS if r.key in want)
    zone = args.zone or 400
    t0 = time.perf_counter()
    os.makedirs(out, exist_ok=True)
    log = lambda s: print(s, file=sys.stderr, flush=True)
    if args.report_only:
        res = {}
        for row in rows:
            for v in versions:
                p = _cache_path(out, _row_key(row, v, T, K, args.seed, zone))
                if os.path.exists(p):
                    res[(row.key, v)] = _read_json(p)
    else:
        res = compute(rows, versions, T, K, args.seed, zone, args.jobs, out, args.fresh, log)
    viol = {}
    if not args.no_violations:
        vT, vK = (3, 2) if args.quick else (10, 4)
        if args.report_only:
            for v in versions:
                p = os.path.join(out, "rows", f"violations_v{v}_T{vT}_K{vK}_seed{args.seed}.json")
                if os.path.exists(p):
                    viol[v] = _read_json(p)
        else:
            viol = violations(versions, out, args.jobs, args.seed, args.fresh, vT, vK, log)
    pools = {}
    if getattr(args, "pool", None):
        settings = load_pools(args.pool)
        for row in rows:
            for v in versions:
                pv = pool_for(row, v, T, zone, settings)
                if pv is not None:
                    pools[(row.key, v)] = pv
        log(f"pools from {args.pool}: {len(pools)} of {len(rows) * len(versions)} row(s) x version(s)")
    a = assess(rows, res, versions, T, K, args.quick, pools, getattr(args, "pool", None) or "")
    path = render_report(out, a, res, args.seed, zone, viol, time.perf_counter() - t0)
    print_table(a)
    print(f"report: {path}")
    return 0


def print_table(a: Assessment) -> None:
    """The table on stdout (the paper's D unscaled; verdicts as in the report)."""
    print(f"T = {a.T}, K = {a.K}  (paper: T = 50, K = 10)")
    print(f"{'row':36s} {'paper D':>10s} {'paper σ':>10s} " + " ".join(
        f"{'D ' + v:>20s} {'σ_s ' + v:>20s} {'':13s}" for v in a.versions))
    for row in a.rows:
        pD, pS = _paper_text(PAPER.get(row.key, {}))
        line = f"{row.label:36s} {pD:>10s} {pS:>10s} "
        for v in a.versions:
            c = a.cells.get((row.key, v))
            if c is None:
                line += f"{'—':>20s} {'—':>20s} {'':13s} "
                continue
            d = c.d
            line += (f"{_fmt_ci(d['D_um'], d['ci']['D_um']):>20s} "
                     f"{_fmt_ci(d['sigma_branch_deg'], d['ci']['sigma_branch_deg']):>20s} "
                     f"{'consistent' if c.verdict['ok'] else 'NOT consist.':13s} ")
        print(line)
