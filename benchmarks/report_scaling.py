"""Seconds to report n unknown elements (issue 17 item 4: the report is linear in the problems).

    python benchmarks/report_scaling.py [--quick] [--json out/bench/report_scaling.json]

Two placements: n unknown children of one <Plugin Name="Volume"> (n warnings, all shown) and n
unknown elements under <CompuCell3D> (errors, the first 200 shown and a count).  Each row is the
best of 3 in-process runs of ``cpm validate`` (parse and print, output discarded); "per element"
staying flat as n grows is the linearity.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from benchmarks.common import machine, write_json  # noqa: E402


def model(n: int, where: str) -> str:
    kids = "\n".join(f"<Bogus{i % 7}/>" for i in range(n))
    body = (f'<Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume>\n{kids}\n'
            f'</Plugin>' if where == "plugin" else kids)
    return ('<CompuCell3D>\n<Potts><Dimensions x="20" y="20" z="1"/><Steps>10</Steps></Potts>\n'
            f'<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/></Plugin>\n{body}\n</CompuCell3D>\n')


def validate_seconds(path: str) -> tuple[float, int]:
    from cpm.cli import main
    best, rc = float("inf"), None
    for _ in range(3):
        out, err = io.StringIO(), io.StringIO()
        t = time.perf_counter()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(["validate", path])
        best = min(best, time.perf_counter() - t)
    return best, rc


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n up to 20,000 only")
    ap.add_argument("--json", default="out/bench/report_scaling.json")
    a = ap.parse_args()
    sizes = [1000, 5000, 20000] + ([] if a.quick else [50000])
    rows = []
    print(f"{'where':8} {'n':>7} {'exit':>4} {'seconds':>8} {'us/element':>10}")
    with tempfile.TemporaryDirectory() as d:
        for where in ("plugin", "root"):
            for n in sizes:
                p = os.path.join(d, f"{where}_{n}.xml")
                with open(p, "w") as f:
                    f.write(model(n, where))
                s, rc = validate_seconds(p)
                rows.append({"where": where, "n": n, "exit": rc, "seconds": s, "us_per_element": 1e6 * s / n})
                print(f"{where:8} {n:>7} {rc:>4} {s:8.3f} {1e6 * s / n:10.1f}")
    write_json(a.json, {"benchmark": "report_scaling", "machine": machine(), "rows": rows})
    print(f"\nJSON: {a.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
