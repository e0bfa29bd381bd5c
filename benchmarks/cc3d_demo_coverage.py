"""How many of CompuCell3D's own demo projects cpm accepts: `cpm validate` on every .cc3d.

    python benchmarks/cc3d_demo_coverage.py DEMOS_DIR [--json docs/data/cc3d_demo_coverage.json]

DEMOS_DIR is CompuCell3D's ``CompuCell3D/core/Demos`` folder (e.g. extracted with
``git archive HEAD CompuCell3D/core/Demos | tar -x`` from a CompuCell3D checkout).  Each
project is validated in its own process (60 s limit); the first reported problem is
classified (a plugin/steppable not implemented yet, another front-end error, a Python error
in the project's script).  Prints the totals and the most common blockers.
"""
from __future__ import annotations

import argparse
import collections
import json
import re
import subprocess
import sys
from pathlib import Path

NI = re.compile(r"(?:plugin|steppable) (\w+) is a CompuCell3D (?:plugin|steppable) that is not implemented yet")
NI_FEATURE = re.compile(r": ([^:]*?) (?:is|are) not implemented yet")


def classify(out: str) -> str:
    m = NI.search(out)
    if m:
        return f"not implemented: {m.group(1)}"
    m = NI_FEATURE.search(out)
    if m:
        return f"not implemented: {m.group(1).strip()[:60]}"
    lines = [ln.strip() for ln in out.strip().splitlines() if ln.strip()]
    if any(ln.startswith("Traceback") for ln in lines):
        return f"script error: {lines[-1][:80]}"
    for ln in lines:
        if ": " in ln and ("/CompuCell3D/" in ln or ".xml:" in ln or ".cc3d:" in ln):
            return f"model error: {ln.split(': ', 2)[-1][:80]}"
    return f"other: {lines[-1][:80] if lines else '(no output)'}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("demos", type=Path)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--timeout", type=float, default=60.0)
    a = ap.parse_args(argv)
    projects = sorted(a.demos.rglob("*.cc3d"))
    if not projects:
        print(f"no .cc3d projects under {a.demos}", file=sys.stderr)
        return 2
    rows = []
    for i, p in enumerate(projects, 1):
        try:
            r = subprocess.run([sys.executable, "-m", "cpm.cli", "validate", "--exec", str(p)], capture_output=True,
                               text=True, timeout=a.timeout, cwd="/tmp")
            ok, out = r.returncode == 0, r.stdout + r.stderr
        except subprocess.TimeoutExpired:
            ok, out = False, "other: timed out"
        rows.append({"project": str(p.relative_to(a.demos)), "ok": ok, "reason": "" if ok else classify(out)})
        print(f"\r{i}/{len(projects)}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    n_ok = sum(r["ok"] for r in rows)
    print(f"{n_ok} of {len(rows)} CompuCell3D demo projects pass `cpm validate`")
    blockers = collections.Counter(r["reason"] for r in rows if not r["ok"])
    for reason, n in blockers.most_common(25):
        print(f"  {n:3d}  {reason}")
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps({"passed": n_ok, "total": len(rows), "projects": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
