"""Directionality study of the hand-crafted morphology (issue 14; docs/protocell.md "Directionality study").

    nice -n 19 python3 benchmarks/directionality_study.py --run t10 mirror bisect t50z200 t50z400
    python3 benchmarks/directionality_study.py           # tables from what the store holds; JSON

Runs go through the resumable task runner (cpm.tasks, one journal line per run,
out/directionality/runs.jsonl by default): kill it at any time and run the same command again
to continue.  Without --run nothing is simulated: the tables (and --json, default
docs/data/directionality.json) are computed from the runs stored so far, N stated per setting.

Phases (cheap first):
  t10      4.2.4 and 4.8, T = 10, zone 400 (the GA's window) and 200: the four rotations × 24
  mirror   evolved-4 and its top-bottom mirror image, 4.2.4 and 4.8, T = 10, zone 400, 48 each
  bisect   4.2.4 with one 4.8 switch at a time (no MCS-0 sweep; Connectivity penalty 64), T = 10,
           zone 400, the four rotations × 24
  t50z200  4.2.4 and 4.8, T = 50, zone 200 (CompuCell3D 4.2.4's measured setting), rotations × 24
  t50z400  the same at zone 400
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from cpm.protocell import study as S  # noqa: E402
from cpm.tasks import Journal, stderr_progress  # noqa: E402

STORE = os.path.join(ROOT, "out", "directionality", "runs.jsonl")
JSON_OUT = os.path.join(ROOT, "docs", "data", "directionality.json")
SEEDS = {n: 1400 + i for i, n in enumerate(S.ROTATIONS + ("evolved-4", "evolved-4-mirror"))}
VERSIONS = ("4.2.4", "4.8")
PER_ROTATION = 24
MIRROR_RUNS = 48
# CompuCell3D 4.2.4 itself (issue 14): the authors' project built headless from the 4.2.4 tag,
# 12 runs × 4 zones of 200, seeds 101-112, T = 50, right-facing only
CC3D_424 = {"n": 48, "D_um": 45.6, "sigma_circular_deg": 19.6, "mean_direction_deg": 2.9, "cycles": 50, "zone": 200}
BISECT = (("sweep_at_mcs0", False), ("connectivity_penalty", 64.0))
MIN_SHOWN = 20                 # pooled runs a setting needs to enter the tables


def rotations(version, cycles, zone, switches=()):
    return [S.Setting(n, version=version, cycles=cycles, zone=zone, runs=PER_ROTATION, seed=SEEDS[n],
                      switches=switches) for n in S.ROTATIONS]


def phase(name: str) -> list:
    if name == "t10":
        return [s for z in (400, 200) for v in VERSIONS for s in rotations(v, 10, z)]
    if name == "mirror":
        return [S.Setting(n, version=v, cycles=10, zone=400, runs=MIRROR_RUNS, seed=SEEDS[n])
                for v in VERSIONS for n in ("evolved-4", "evolved-4-mirror")]
    if name == "bisect":
        return [s for sw in BISECT for s in rotations("4.2.4", 10, 400, (sw,))]
    if name == "t50z200":
        return [s for v in VERSIONS for s in rotations(v, 50, 200)]
    if name == "t50z400":
        return [s for v in VERSIONS for s in rotations(v, 50, 400)]
    raise SystemExit(f"unknown phase {name!r}")


PHASES = ("t10", "mirror", "bisect", "t50z200", "t50z400")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", nargs="*", metavar="PHASE", help=f"simulate these phases ({', '.join(PHASES)})")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--store", default=STORE)
    ap.add_argument("--json", default=JSON_OUT)
    ap.add_argument("--no-json", action="store_true")
    a = ap.parse_args(argv)
    if a.run is not None:
        for p in a.run or PHASES:
            settings = phase(p)
            print(f"phase {p}: {len(settings)} settings, {sum(s.runs for s in settings)} runs", flush=True)
            for v in VERSIONS:                 # 4.2.4 (CompuCell3D 4.2.4's comparison) first
                part = [s for s in settings if s.version == v]
                if part:
                    S.run_settings(part, jobs=a.jobs, store=Journal(a.store), progress=stderr_progress(f"{p} {v}", 30))
        return 0
    return report(a)


# ---------------------------------------------------------------------- tables
def _f(x, nd=1):
    return "—" if x is None or not np.isfinite(x) else f"{x:.{nd}f}"


def _ci(d, k, nd=1):
    lo, hi = d[k + "_ci"]
    return f"{_f(d[k], nd)} [{_f(lo, nd)}, {_f(hi, nd)}]"


def _table(title, cols, rows):
    print(f"\n{title}\n")
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")


def report(a) -> int:
    held = Journal(a.store).load()
    settings = [s for p in PHASES for s in phase(p)]
    got = S.collect(settings, held)
    out = {"store": os.path.relpath(a.store, ROOT), "cc3d_424": CC3D_424, "settings": [], "pools": {},
           "comparisons": {}, "mirror": {}, "cc3d_424_tests": {}}
    for s in settings:
        out["settings"].append({"genome_name": s.genome_name, "genome": str(s.genome), "version": s.version,
                                "switches": [list(x) for x in s.switches], "cycles": s.cycles, "zone": s.zone,
                                "seed": s.seed, "runs_planned": s.runs, "vectors": got[s].tolist()})
    # pools of the four rotations in the common frame (+x = the expected direction)
    labels = [("4.2.4", ()), ("4.8", ())] + [("4.2.4", (sw,)) for sw in BISECT]
    pools, rows, rot_rows = {}, [], []
    for T, zone in ((10, 400), (10, 200), (50, 200), (50, 400)):
        for v, sw in labels:
            sub = {s: x for s, x in got.items() if s.cycles == T and s.zone == zone and s.version == v
                   and s.switches == tuple(sw) and s.genome_name in S.ROTATIONS}
            if not sub or sum(len(x) for x in sub.values()) < MIN_SHOWN:
                continue                      # a phase barely started: left out of the tables (runs in the JSON)
            lab = S.Setting(S.ROTATIONS[0], version=v, switches=tuple(sw)).label
            pv = S.pool(sub)
            sm = S.summary(pv)
            key = f"T{T}_z{zone}_{lab}"
            pools[key] = pv
            per = [S.common_frame(n, x) for s, x in sorted(sub.items(), key=lambda t: S.ROTATIONS.index(t[0].genome_name))
                   for n in [s.genome_name]]
            spread = {k: S.spread_test(per, k) for k in ("D_um", "sigma_circular_deg")} if all(len(x) > 2 for x in per) else {}
            out["pools"][key] = {"T": T, "zone": zone, "semantics": lab, **sm, "per_rotation": [S.summary(x, 500) for x in per],
                                 "rotation_spread": spread}
            rows.append((T, zone, lab, sm["n"], _ci(sm, "D_um"), _ci(sm, "sigma_branch_deg"), _ci(sm, "sigma_circular_deg"),
                         _ci(sm, "within_30_deg", 2), _ci(sm, "mean_direction_deg")))
            rot_rows.append((T, zone, lab, *(f"{S.summary(x, 2)['D_um']:.1f} / {S.summary(x, 2)['sigma_circular_deg']:.1f} ({len(x)})"
                                             for x in per),
                             _f(spread.get("D_um", {}).get("p_permutation"), 3),
                             _f(spread.get("sigma_circular_deg", {}).get("p_permutation"), 3)))
    _table("Pooled rotations (common frame), 95 % bootstrap CIs", ["T", "zone", "semantics", "N", "D µm", "σ branch °",
           "σ circ °", "within ±30°", "mean dir °"], rows)
    _table("Per rotation: D µm / σ circ ° (N), and permutation p of a common value across the four",
           ["T", "zone", "semantics", "right", "up", "left", "down", "p D", "p σ circ"], rot_rows)
    # what K = 10 runs of each pool report (the paper's sample size)
    from cpm.protocell import metrics as M
    krow = []
    for key, pv in pools.items():
        if len(pv) < 20:
            continue
        sig = M.resampled(pv, 10, "sigma_branch_deg", n=4000, seed=10)
        dd = M.resampled(pv, 10, "D_um", n=4000, seed=11)
        w = M.where_falls(14.2, sig)
        q = out["pools"][key]
        q["k10"] = {"sigma_branch": M.where_falls(14.2, sig), "p_sigma_le_15_7": float((sig <= 15.7).mean()),
                    "D": {"median": float(np.median(dd)), "central_95": [float(x) for x in np.percentile(dd, [2.5, 97.5])],
                          "p_D_ge_44": float((dd >= 44.0).mean())}}
        krow.append((q["T"], q["zone"], q["semantics"], len(pv), f"{w['median']:.1f}",
                     f"{w['central_95'][0]:.1f}–{w['central_95'][1]:.1f}", f"{w['percentile']:.1f}",
                     f"{(sig <= 15.7).mean():.3f}", f"{np.median(dd):.1f}",
                     "–".join(f"{x:.1f}" for x in np.percentile(dd, [2.5, 97.5])), f"{(dd >= 44.0).mean():.3f}"))
    _table("What K = 10 runs report (4000 draws of 10 runs from each pool): σ branch and D; the paper's 14.2° "
           "(right-facing) and its bounds σ ≤ 15.7°, D ≥ 44 µm (each rotation, T = 50)",
           ["T", "zone", "semantics", "pool", "σ10 median", "σ10 central 95 %", "percentile of 14.2°",
            "P(σ10 ≤ 15.7°)", "D10 median", "D10 central 95 %", "P(D10 ≥ 44)"], krow)
    # semantics comparisons
    crow = []
    for T, zone in ((10, 400), (10, 200), (50, 200), (50, 400)):
        base = pools.get(f"T{T}_z{zone}_4.2.4")
        for other in [k for k in pools if k.startswith(f"T{T}_z{zone}_") and not k.endswith("_4.2.4")]:
            for k in ("sigma_circular_deg", "D_um", "within_30_deg"):
                if base is None:
                    continue
                c = S.compare(base, pools[other], k)
                out["comparisons"][f"{other} vs 4.2.4: {k}"] = c
                crow.append((T, zone, other.split("_", 2)[2], k, _f(c["a"], 2), _f(c["b"], 2), _f(c["difference"], 2),
                             _f(c["se"], 2), _f(c["z"], 2), _f(c["p_permutation"], 4)))
    _table("4.2.4 (a) against other semantics (b): a − b, bootstrap SE, z, permutation p",
           ["T", "zone", "b", "statistic", "a", "b", "a − b", "SE", "z", "p"], crow)
    # mirror
    mrow = []
    for v in VERSIONS:
        o = got.get(S.Setting("evolved-4", version=v, cycles=10, zone=400, runs=MIRROR_RUNS, seed=SEEDS["evolved-4"]))
        m = got.get(S.Setting("evolved-4-mirror", version=v, cycles=10, zone=400, runs=MIRROR_RUNS,
                              seed=SEEDS["evolved-4-mirror"]))
        if o is None or m is None or len(o) < 3 or len(m) < 3:
            continue
        from cpm.protocell import metrics as M
        mr = S.reflect_y(m)
        tests = M.compare_samples(o, mr)
        so, sm_, smr = S.summary(o), S.summary(m), S.summary(mr)
        out["mirror"][v] = {"original": so, "mirror": sm_, "mirror_reflected": smr, "tests": tests,
                            "sigma": S.compare(o, mr, "sigma_circular_deg")}
        mrow.append((v, f"{len(o)} + {len(m)}", _ci(so, "mean_direction_deg"), _ci(sm_, "mean_direction_deg"),
                     _ci(so, "D_um"), _ci(sm_, "D_um"), _ci(so, "sigma_circular_deg"), _ci(sm_, "sigma_circular_deg"),
                     f"{tests['dx']['p_value']:.3f} / {tests['dy']['p_value']:.3f} / {tests['distance']['p_value']:.3f}"))
    _table("Mirror image (evolved-4 and its top-bottom mirror, T = 10, zone 400): the mirror must travel at minus "
           "the original's direction; p of equal dx / dy / |p| after reflecting the mirror's runs back",
           ["semantics", "N", "dir original", "dir mirror", "D original", "D mirror", "σc original", "σc mirror",
            "p dx / dy / dist"], mrow)
    # CompuCell3D 4.2.4
    from cpm.protocell import metrics as M
    trow = []
    base = S.Setting("hand-crafted-right", version="4.2.4", cycles=50, zone=200, runs=PER_ROTATION,
                     seed=SEEDS["hand-crafted-right"])
    traj = S.collect([x for x in settings if x.cycles == 50 and x.zone == 200], held, "trajectory_vector")
    tpool = {v: S.pool({x: w for x, w in traj.items() if x.version == v and not x.switches}) for v in VERSIONS}
    for v in VERSIONS:
        if f"T50_z200_{v}" in out["pools"] and len(tpool[v]) > 1:
            out["pools"][f"T50_z200_{v}"]["trajectory_window"] = S.summary(tpool[v])
    for name, v in (("pooled rotations", pools.get("T50_z200_4.2.4")), ("right-facing only", got.get(base)),
                    ("pooled rotations, figure-script window", tpool["4.2.4"]),
                    ("pooled rotations, 4.8", pools.get("T50_z200_4.8"))):
        if v is None or len(v) < 3:
            continue
        for k in ("D_um", "sigma_circular_deg", "mean_direction_deg"):
            t = M.reference_test(v, CC3D_424["n"], CC3D_424[k], k)
            out["cc3d_424_tests"][f"{name}: {k}"] = t
            trow.append((name, k, t["n_ours"], _f(t["ours"], 2), _f(t["reference"], 1), _f(t["difference"], 2),
                         _f(t["se"], 2), _f(t["p_two_sided"], 4), _f(t["mdd_80"], 1), _f(t["power_at_observed"], 2)))
    _table("Against CompuCell3D 4.2.4 (48 runs, T = 50, zone 200, right-facing): reference − ours, SE of that "
           "difference under H0, two-sided p, the difference detected with 80 % power (α = 0.05), power at the "
           "observed difference", ["our pool", "statistic", "N ours", "ours", "CC3D 4.2.4", "diff", "SE", "p",
                                  "mdd 80 %", "power"], trow)
    # the paper's rotation rows judged as cpm reproduce --pool judges them (cpm.cli.reproduce.sampling_check)
    from cpm.cli import reproduce as RP
    vrow = []
    for key, pv in pools.items():
        q = out["pools"][key]
        if q["T"] != 50 or "+" in q["semantics"] or len(pv) < RP.MIN_POOL:
            continue
        for rk in ("right-5", "hand-up"):
            paper = RP.PAPER[rk]
            cD, cS = RP.sampling_check(pv, paper, "D"), RP.sampling_check(pv, paper, "sigma")
            out.setdefault("paper_rows", {})[f"{key}: {rk}"] = {"D": cD, "sigma": cS}
            ref = "D 44.0, σ 14.2" if rk == "right-5" else "D ≥ 44.0, σ ≤ 15.7 (each rotation)"
            vrow.append((q["zone"], q["semantics"], len(pv), ref, f"{cD['p']:.3f}", f"{cS['p']:.3f}",
                         "consistent" if cD["ok"] and cS["ok"] else "**not consistent**"))
    _table(f"The paper's hand-crafted rows under the sampling-distribution rule (p: D, σ; not consistent at p < "
           f"{RP.IMPROBABLE}); T = 50", ["zone", "semantics", "pool", "paper", "p D", "p σ", "verdict"], vrow)
    if not a.no_json:
        os.makedirs(os.path.dirname(a.json), exist_ok=True)
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1, default=float)
        print(f"\nwrote {os.path.relpath(a.json, ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
