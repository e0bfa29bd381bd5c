"""``cpm export RUN --vtk [--out DIR]``: the run's frames as VTK files for ParaView: one ``.vti``
(ImageData: cell_id, cell_type, each chemical field, one value per lattice site) per frame and
``run.pvd``, the time series (open it in ParaView).  Format: cpm/io/vtk.py."""
from __future__ import annotations

import os
import sys


def add_arguments(p):
    p.add_argument("run", help="run folder written by `cpm run ... --snapshot-every N`")
    p.add_argument("--vtk", action="store_true", help="write .vti files and a .pvd time series")
    p.add_argument("--out", help="output folder (default: RUN/vtk)")


def main(args) -> int:
    from cpm.io.frames import FramesError
    from cpm.io.vtk import export_run
    if not args.vtk:
        print("error: say what to export: --vtk (the only format so far)", file=sys.stderr)
        return 2
    try:
        pvd = export_run(args.run, args.out)
    except FramesError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    n = sum(1 for f in os.listdir(os.path.dirname(pvd)) if f.endswith(".vti"))
    print(f"wrote {pvd} and {n} .vti files (open {os.path.basename(pvd)} in ParaView)")
    return 0
