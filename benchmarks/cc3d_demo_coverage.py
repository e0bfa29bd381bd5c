"""How many of CompuCell3D's own demo projects cpm accepts and runs.

    python benchmarks/cc3d_demo_coverage.py DEMOS_DIR [--json docs/data/cc3d_demo_coverage.json]
        [--run [--steps 20] [--time-cap 180]] [--only SUBSTRING ...] [--rerun-failed EARLIER.json]
    python benchmarks/cc3d_demo_coverage.py DEMOS_DIR --from-json EARLIER.json     (totals only)

DEMOS_DIR is CompuCell3D's ``CompuCell3D/core/Demos`` folder (e.g. extracted with
``git archive HEAD CompuCell3D/core/Demos | tar -x`` from a CompuCell3D checkout).  Each
project is validated (``cpm validate --exec``) in its own process (``--timeout`` s); with
``--run`` each project is also run for ``--steps`` MCS (``cpm --debug run --steps N``, its
own process, ``--time-cap`` s wall).  Run it with ``CPM_KERNEL=generic`` so that no demo
starts a background compile of a specialised kernel.  A failure is classified by the first
problem reported:

    not implemented: X      a CompuCell3D plugin/steppable/feature cpm does not have yet
    third-party module: M   the project's script imports a module outside cpm's dependencies
                            (scipy, ...): reported, not counted as a failure of cpm
    script error: E         a traceback whose innermost frame is in the project's own files
    engine error: E         a traceback whose innermost frame is in cpm/cc3dml/steppables
    model error: E          a front-end error with a file:line (XML, CC3DML values)
    timed out               the time cap was reached (a run: before ``--steps`` MCS)

Demos CompuCell3D 4.8 cannot run either (``CC3D_ALSO_FAILS``, checked against its sources) keep
their failure and carry ``cc3d_also_fails`` with the reason.  Prints the totals and the most common
blockers; ``--json`` writes every project's rows (rewritten after each project).
"""
from __future__ import annotations

import argparse
import collections
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

NI = re.compile(r"(?:plugin|steppable) (\w+) is a CompuCell3D (?:plugin|steppable) that is not implemented yet")
NI_FEATURE = re.compile(r": ([^:]*?) (?:is|are) not implemented yet")
FRAME = re.compile(r'^\s*File "([^"]+)", line (\d+)')
NOT_SUPPORTED = re.compile(r"(?:NotSupportedYet|NotImplementedError|ModuleNotFoundError): (.*? is not supported yet)")
NO_MODULE = re.compile(r"(?:ModuleNotFoundError|ImportError): No module named '([\w.]+)'")
OWN = tuple(str(Path(__file__).resolve().parent.parent / d) + os.sep for d in ("cpm", "cc3dml", "steppables"))
# modules a CompuCell3D installation ships that cpm provides itself (anything else missing is third-party)
PROVIDED = ("cc3d", "CompuCellSetup", "CompuCell", "PySteppables", "PlayerPython", "cpm", "steppables")


# demos that CompuCell3D 4.8 itself cannot run as shipped (checked against its sources): reported with the
# reason, counted apart from cpm's failures
CC3D_ALSO_FAILS = {
    "CompuCellPythonTutorial/info_printer/cellsort_2D_info_printer.cc3d":
        "len(self.cell_list_by_type): a method in CompuCell3D 4.8's PySteppables too (TypeError there as well)",
    "CompuCellPythonTutorial/info_printer_legacy/cellsort_2D_info_printer.cc3d":
        "len(self.cell_list_by_type): a method in CompuCell3D 4.8's PySteppables too (TypeError there as well)",
    "CompuCellPythonTutorial/scipy_demo/scipy_demo.cc3d":
        "a CompuCell3D 3.x script (import CompuCellSetup, getCoreSimulationObjects, mainLoop, PySteppables): "
        "CompuCell3D 4 has no top-level CompuCellSetup module",
    "CompuCellPythonTutorial/CellInitializer/CellInitilalizer.cc3d":
        "no XMLScript and no core specs from Python: CompuCell3D 4.8 raises 'No CC3D core specification "
        "available' too (CompuCellSetup/simulation_setup.py)",
    "SimulationSettings/OptimizationCMA/OptimizationCMA.cc3d":
        "a CompuCell3D 3.x script (environ['PYTHON_MODULE_PATH'], import CompuCellSetup, mainLoop)",
    "SimulationSettings/SimulationStatistics/spin_flip_stats/spin_flip_stats.cc3d":
        "a CompuCell3D 3.x script (environ['PYTHON_MODULE_PATH'], import CompuCellSetup, mainLoop)",
    "SteeringPanel/steering_panel_demo_serialize/steering_panel_demo_serialize.cc3d":
        "Python 2 print statements in its steppables (SyntaxError under CompuCell3D 4's Python 3)",
    "PluginDemos/FocalPointPlasticityOscillator/FocalPointPlasticityOscillator.cc3d":
        "set_focal_point_plasticity_parameters(cell, target_distance=...) without n_cell: CompuCell3D 4.8 loops "
        "over get_fpp_linked_cells(cell), the linked cells, and calls link.setTargetDistance on each "
        "(AttributeError: 'CellG' object has no attribute 'setTargetDistance' at MCS 0, cell 1 being linked)",
    "SteppableDemos/DiffusionSolverFE/DiffusionSolverFE_3D/DiffusionSolverFE_3D.cc3d":
        "its .cc3d names Simulation/DIffusionSolverFE_3D.xml, the file is DiffusionSolverFE_3D.xml: found only "
        "on a case-insensitive file system",
}


# CompuCell3D features that need a library outside cpm's dependencies and not on PyPI: (pattern in the run's
# output, the module CompuCell3D imports for it and why it is not a dependency); reported as a third-party module
THIRD_PARTY_FEATURES = [
    (re.compile(r"add_maboss_to_cell|MaBoSSHelper|MaBoSS models"),
     "cc3dext.MaBoSSCC3DPy (CompuCell3D's own compiled MaBoSS binding; not on PyPI, whose maboss/cmaboss are "
     "other APIs)"),
]


def classify(out: str, project_dir: str = "") -> str:
    for pattern, module in THIRD_PARTY_FEATURES:
        if pattern.search(out):
            return f"third-party module: {module}"
    m = NI.search(out)
    if m:
        return f"not implemented: {m.group(1)}"
    m = NI_FEATURE.search(out)
    if m:
        return f"not implemented: {m.group(1).strip()[:60]}"
    m = NOT_SUPPORTED.search(out)
    if m:
        return f"not implemented: {m.group(1).strip()[:80]}"
    m = NO_MODULE.search(out)
    if m and m.group(1).split(".")[0] not in PROVIDED:
        return f"third-party module: {m.group(1).split('.')[0]}"
    lines = [ln.strip() for ln in out.strip().splitlines() if ln.strip()]
    m = next((ln for ln in reversed(lines) if ln.startswith("NotImplementedError: ")), None)
    if m:
        return f"not implemented: {m.split(': ', 1)[1][:80]}"
    if any(ln.startswith("Traceback") for ln in lines):
        frames = [FRAME.match(ln) for ln in out.splitlines()]
        frames = [f.group(1) for f in frames if f]
        last = frames[-1] if frames else ""
        kind = "engine error" if last.startswith(OWN) else "script error"
        if project_dir and not last.startswith(OWN) and not last.startswith(project_dir):
            kind = "engine error" if any(f.startswith(OWN) for f in frames) else "script error"
        exc = next((ln for ln in reversed(lines) if re.match(r"^[\w.]+(Error|Exception|Exit|Interrupt)\b", ln)),
                   lines[-1])
        return f"{kind}: {exc[:100]}"
    for ln in lines:
        if ": " in ln and ("/CompuCell3D/" in ln or ".xml:" in ln or ".cc3d:" in ln or ".py:" in ln):
            return f"model error: {ln.split(': ', 2)[-1][:80]}"
    return f"other: {lines[-1][:80] if lines else '(no output)'}"


def _cpm(args: list[str], timeout: float) -> tuple[bool, str, float]:
    t0 = time.perf_counter()
    try:
        r = subprocess.run([sys.executable, "-m", "cpm.cli", *args], capture_output=True, text=True,
                           timeout=timeout, cwd="/tmp", env=dict(os.environ, PYTHONPATH=str(Path(__file__).
                                                                                           resolve().parent.parent)))
        return r.returncode == 0, r.stdout + r.stderr, time.perf_counter() - t0
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        return False, "timed out\n" + out, time.perf_counter() - t0


def check(p: Path, a) -> dict:
    ok, out, _ = _cpm(["validate", "--exec", str(p)], a.timeout)
    rel = str(p.relative_to(a.demos))
    row = {"project": rel, "ok": ok,
           "reason": "" if ok else ("timed out" if out.startswith("timed out") else classify(out, str(p.parent)))}
    if rel in CC3D_ALSO_FAILS:
        row["cc3d_also_fails"] = CC3D_ALSO_FAILS[rel]
    if a.run:
        work = Path(tempfile.mkdtemp(prefix="cc3d_cov_"))
        try:
            ok, out, dt = _cpm(["--debug", "run", "--quiet", "--steps", str(a.steps), "--out", str(work / "out"),
                                str(p)], a.time_cap)
        finally:
            shutil.rmtree(work, ignore_errors=True)
        reason = "" if ok else ("timed out" if out.startswith("timed out") else classify(out, str(p.parent)))
        row["run"] = {"ok": ok, "reason": reason, "seconds": round(dt, 1)}
    return row


def summary(rows: list[dict], key) -> tuple[int, collections.Counter]:
    got = [key(r) for r in rows]
    return sum(ok for ok, _ in got), collections.Counter(reason for ok, reason in got if not ok)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("demos", type=Path)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--timeout", type=float, default=60.0, help="validate: seconds per project")
    ap.add_argument("--run", action="store_true", help="also run each project for --steps MCS")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--time-cap", type=float, default=180.0, help="run: wall seconds per project")
    ap.add_argument("--only", nargs="*", default=None, help="projects whose path contains one of these")
    ap.add_argument("--rerun-failed", type=Path, default=None, metavar="JSON",
                    help="rerun only the projects that failed (validate or run) in this earlier JSON; the rows "
                         "of the others are copied from it, marked \"rerun\": false")
    ap.add_argument("--from-json", type=Path, default=None, metavar="JSON",
                    help="run nothing: print the totals of this earlier JSON (the CompuCell3D-also-fails table "
                         "applied as it is now)")
    a = ap.parse_args(argv)
    if a.from_json:
        doc = json.loads(a.from_json.read_text())
        for r in doc["projects"]:
            r.pop("cc3d_also_fails", None)
            if r["project"] in CC3D_ALSO_FAILS:
                r["cc3d_also_fails"] = CC3D_ALSO_FAILS[r["project"]]
        a.run, a.steps = "run" in doc["projects"][0], doc.get("steps", 20)
        report(doc["projects"], a)
        return 0
    projects = sorted(a.demos.rglob("*.cc3d"))
    if a.only:
        projects = [p for p in projects if any(s in str(p) for s in a.only)]
    if not projects:
        print(f"no .cc3d projects under {a.demos}", file=sys.stderr)
        return 2
    old = {}
    if a.rerun_failed:
        old = {r["project"]: r for r in json.loads(a.rerun_failed.read_text())["projects"]
               if r["ok"] and r.get("run", {}).get("ok", True)}
    rows = []
    for i, p in enumerate(projects, 1):
        rel = str(p.relative_to(a.demos))
        if rel in old:
            row = dict(old[rel], rerun=False)
            if rel in CC3D_ALSO_FAILS:
                row["cc3d_also_fails"] = CC3D_ALSO_FAILS[rel]
            rows.append(row)
        else:
            rows.append(check(p, a))
        print(f"\r{i}/{len(projects)}", end="", file=sys.stderr, flush=True)
        if a.json:                          # partial results survive an interrupted sweep
            _write(a, rows)
    print(file=sys.stderr)
    report(rows, a)
    if a.json:
        _write(a, rows)
    return 0


def report(rows, a) -> None:
    n_ok, blockers = summary(rows, lambda r: (r["ok"], r["reason"]))
    print(f"{n_ok} of {len(rows)} CompuCell3D demo projects pass `cpm validate`")
    for reason, n in blockers.most_common(25):
        print(f"  {n:3d}  {reason}")
    if a.run:
        n_run, why = summary(rows, lambda r: (r["run"]["ok"], r["run"]["reason"]))
        third = sum(n for r, n in why.items() if r.startswith("third-party module"))
        also = sum(1 for r in rows if not r["run"]["ok"] and "cc3d_also_fails" in r)
        print(f"{n_run} of {len(rows)} run {a.steps} MCS ({third} more need a third-party module; {also} of the "
              f"failures fail in CompuCell3D 4.8 too, see cc3d_also_fails)")
        kinds = collections.Counter(r.split(":")[0] for r in why.elements())
        print("  failures by kind: " + ", ".join(f"{k} {n}" for k, n in kinds.most_common()))
        for reason, n in why.most_common(30):
            print(f"  {n:3d}  {reason}")


def _write(a, rows) -> None:
    a.json.parent.mkdir(parents=True, exist_ok=True)
    doc = {"passed": sum(r["ok"] for r in rows), "total": len(rows)}
    if a.run:
        doc.update(steps=a.steps, time_cap_s=a.time_cap, ran=sum(r["run"]["ok"] for r in rows),
                   kernel=os.environ.get("CPM_KERNEL", "auto"),
                   cc3d_also_fails=sum(1 for r in rows if not r["run"]["ok"] and "cc3d_also_fails" in r))
        if a.rerun_failed:
            doc["rerun_failed_of"] = str(a.rerun_failed)
    doc["projects"] = rows
    a.json.write_text(json.dumps(doc, indent=1))


if __name__ == "__main__":
    sys.exit(main())
