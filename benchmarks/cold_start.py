"""Time to first result: the wall (and CPU) time of the first ``cpm run`` (10 MCS) of three
models on an empty kernel cache, with and without ``cpm warmup`` first; and warm speed of
this tree against an older commit checked out beside it (``git worktree``), interleaved.

    python benchmarks/cold_start.py --scene3d DIR_OR_CC3D [--old a27246c] [--json out/bench/cold_start.json]
        [--skip-warm-speed] [--skip-cold]
    python benchmarks/cold_start.py --suite [--venv] [--shared DIR]

``--scene3d`` (or $CPM_COLD_START_3D): a 3D scene, e.g. CompuCell3D's elongationTest3D
conformance project.  "Empty cache" = fresh CPM_CACHE_DIR *and* NUMBA_CACHE_DIR (numba's
cache of the term modules' own functions), so nothing compiled before is reused.
Scenarios (each in its own empty cache):
- ``warmup``: ``cpm warmup``, then the first run of each model;
- ``no warmup``: the first run of each model in turn, in one cache (the first model pays
  the specialised compile; later ones use the generic kernel if the background compile of
  the generic kernels, started by the first run, has finished: the table says how long
  the script waited for it before the second model);
- each row also gives the second run (the specialised kernel compiled in the background).
``--suite``: only the cold test suite, the README's test command in a fresh clone of HEAD with
empty caches (``--venv``: after the README's set-up in a new virtual environment).
Warm speed: ``benchmarks/peer_scene.py --quick`` and ``benchmarks/protocell_eval.py --quick``
of both trees, alternating, CPM_KERNEL=specialised (the kernel runs are timed on).
The machine may be shared: CPU seconds are given beside wall seconds.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.common import machine, write_json  # noqa: E402


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd, env, cwd) -> dict:
    c0, t0 = _children_cpu(), time.perf_counter()
    p = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    out = {"wall_s": time.perf_counter() - t0, "cpu_s": _children_cpu() - c0, "rc": p.returncode}
    if p.returncode != 0:
        out["stderr"] = p.stderr[-2000:]
    return out


def wait_background(cache: Path, limit: float = 900.0) -> float:
    """Seconds until no background kernel compile holds a lock in ``cache``."""
    t0 = time.perf_counter()
    while list((cache / "kernels").glob("*.compiling")) and time.perf_counter() - t0 < limit:
        time.sleep(1.0)
    return time.perf_counter() - t0


def cold_scenarios(models: dict, tree: Path) -> list[dict]:
    rows = []
    for scenario in ("warmup", "no warmup"):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            env = dict(os.environ, CPM_CACHE_DIR=str(tmp / "cpm"), NUMBA_CACHE_DIR=str(tmp / "numba"),
                       CPM_KERNEL="auto", PYTHONPATH=str(tree))
            cpm = [sys.executable, "-m", "cpm.cli"]
            if scenario == "warmup":
                r = timed(cpm + ["warmup"], env, tree)
                rows.append({"scenario": scenario, "model": "(cpm warmup)", **r})
                print(f"  {scenario:10s} {'(cpm warmup)':14s} wall {r['wall_s']:7.1f} s  cpu {r['cpu_s']:7.1f} s",
                      flush=True)
            for i, (name, path) in enumerate(models.items()):
                waited = wait_background(tmp / "cpm") if i else 0.0
                first = timed(cpm + ["run", str(path), "--steps", "10", "--out", str(tmp / f"o_{name}")], env, tree)
                bg = wait_background(tmp / "cpm")
                second = timed(cpm + ["run", str(path), "--steps", "10", "--out", str(tmp / f"p_{name}")], env, tree)
                row = {"scenario": scenario, "model": name, "waited_for_background_s": waited, **first,
                       "background_after_s": bg, "second_wall_s": second["wall_s"], "second_cpu_s": second["cpu_s"]}
                rows.append(row)
                print(f"  {scenario:10s} {name:14s} wall {first['wall_s']:7.1f} s  cpu {first['cpu_s']:7.1f} s  "
                      f"(waited {waited:.0f} s before; 2nd run {second['wall_s']:.1f} s wall)"
                      + ("  FAILED" if first["rc"] else ""), flush=True)
    return rows


def warm_speed(old: str, rounds: int) -> dict:
    """peer_scene --quick and protocell_eval --quick in this tree and in ``old``, alternating."""
    res = {"new": {"peer": [], "protocell": []}, "old": {"peer": [], "protocell": []}}
    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / "old"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), old], check=True,
                       capture_output=True)
        try:
            for r in range(rounds + 1):           # round 0 compiles (not counted)
                for tag, tree in (("new", ROOT), ("old", wt)):
                    env = dict(os.environ, CPM_KERNEL="specialised", PYTHONPATH=str(tree))
                    pj, ej = Path(tmp) / f"peer_{tag}.json", Path(tmp) / f"eval_{tag}.json"
                    a = timed([sys.executable, "benchmarks/peer_scene.py", "--quick", "--json", str(pj)], env, tree)
                    b = timed([sys.executable, "benchmarks/protocell_eval.py", "--quick", "--json", str(ej)], env, tree)
                    if r == 0 or a["rc"] or b["rc"]:
                        if a["rc"] or b["rc"]:
                            print(f"  {tag}: failed: {a.get('stderr', '')}{b.get('stderr', '')}", flush=True)
                        continue
                    peer = json.loads(pj.read_text())
                    ev = json.loads(ej.read_text())
                    res[tag]["peer"].append({f"{x['sampler']}_L{x['L']}": x["mcs_per_s"] for x in peer["rows"]})
                    res[tag]["protocell"].append(ev.get("T10_K4", ev))
                    print(f"  round {r} {tag}: peer " + ", ".join(f"{k} {v:.1f}" for k, v in
                                                                  res[tag]["peer"][-1].items())
                          + f" MCS/s; protocell_eval {_eval_s(res[tag]['protocell'][-1])}", flush=True)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], capture_output=True)
    return res


def cold_suite(shared: Path, venv: bool) -> dict:
    """The README's test command in a fresh clone of this repository's HEAD with an empty kernel
    cache (fresh CPM_CACHE_DIR and NUMBA_CACHE_DIR; a fresh clone has no ``__pycache__``):
    wall and CPU seconds (children's user+system) and pytest's closing line.  ``venv``: the
    README's developer set-up in a new virtual environment first (timed apart); else this
    Python with PYTHONPATH = the clone."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        clone = tmp / "clone"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        head = subprocess.run(["git", "-C", str(clone), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
        env = dict(os.environ, CPM_CACHE_DIR=str(tmp / "cpm"), NUMBA_CACHE_DIR=str(tmp / "numba"),
                   CPM_SHARED=str(shared))
        env.pop("CPM_KERNEL", None)
        py = sys.executable
        out = {"commit": head, "venv": venv}
        if venv:
            r = timed(["bash", "-c", 'python3 -m venv .venv && . .venv/bin/activate && '
                       'python3 -m pip install -q -e ".[test,sbml,viewer]"'], env, clone)
            out["setup"] = r
            py = str(clone / ".venv" / "bin" / "python3")
        else:
            env["PYTHONPATH"] = str(clone)
        load0 = os.getloadavg()
        c0, t0 = _children_cpu(), time.perf_counter()
        p = subprocess.run([py, "-m", "pytest", "-q"], env=env, cwd=clone, capture_output=True, text=True)
        out.update(wall_s=time.perf_counter() - t0, cpu_s=_children_cpu() - c0, rc=p.returncode,
                   load_before=load0, load_after=os.getloadavg(),
                   summary=(p.stdout.strip().splitlines() or [""])[-1], head=p.stdout[:2000],
                   tail=(p.stdout + p.stderr)[-4000:])
        return out


def _eval_s(d) -> str:
    for k in ("jobs_1_s", "median_s", "s1"):
        if isinstance(d, dict) and k in d:
            return f"{d[k]}"
    return json.dumps(d)[:120]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene3d", default=os.environ.get("CPM_COLD_START_3D"),
                    help="3D scene (.cc3d or its folder), e.g. elongationTest3D; or $CPM_COLD_START_3D")
    ap.add_argument("--old", default="a27246c", help="commit to compare warm speed with")
    ap.add_argument("--rounds", type=int, default=2, help="timed warm-speed rounds per tree")
    ap.add_argument("--skip-cold", action="store_true")
    ap.add_argument("--skip-warm-speed", action="store_true")
    ap.add_argument("--suite", action="store_true",
                    help="only the cold test suite: the README's test command in a fresh clone, empty caches")
    ap.add_argument("--venv", action="store_true", help="--suite: the README's set-up in a fresh venv first")
    ap.add_argument("--shared", default=os.environ.get("CPM_SHARED", str(ROOT.parent / "shared")),
                    help="--suite: the shared folder (conformance data) for the clone")
    ap.add_argument("--json", default="out/bench/cold_start.json")
    a = ap.parse_args(argv)
    models = {"cellsort": ROOT / "models/cellsort/cellsort.xml", "protocell": ROOT / "models/protocell/protocell.cc3d"}
    if a.scene3d:
        p = Path(a.scene3d)
        models["3D scene"] = sorted(p.glob("*.cc3d"))[0] if p.is_dir() else p
    else:
        print("no --scene3d / $CPM_COLD_START_3D: the 3D scene is skipped", file=sys.stderr)
    out = {"benchmark": "cold_start", "machine": machine(), "note": "machine possibly shared: see cpu_s"}
    if a.suite:
        print("the README's test command, fresh clone, empty kernel cache:", flush=True)
        r = out["cold_suite"] = cold_suite(Path(a.shared), a.venv)
        if "setup" in r:
            print(f"  set-up (fresh venv): wall {r['setup']['wall_s']:.0f} s", flush=True)
        print(f"  {r['summary']}\n  wall {r['wall_s'] / 60:.1f} min, CPU {r['cpu_s'] / 60:.1f} min, "
              f"load average before {r['load_before'][0]:.1f}, after {r['load_after'][0]:.1f}", flush=True)
        write_json(a.json, out)
        print(f"JSON: {a.json}")
        return 0 if r["rc"] == 0 else 1
    if not a.skip_cold:
        print("first `cpm run --steps 10` on an empty cache (wall / CPU seconds):", flush=True)
        out["cold"] = cold_scenarios(models, ROOT)
    if not a.skip_warm_speed:
        print(f"warm speed, this tree vs {a.old} (interleaved):", flush=True)
        out["warm_speed"] = warm_speed(a.old, a.rounds)
    write_json(a.json, out)
    print(f"JSON: {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
