"""``cpm exec SCRIPT.py [ARGS ...]``: run a plain Python script with CompuCell3D's modules
available (``cc3d.CompuCellSetup``, ``cc3d.CompuCellSetup.CC3DCaller``, ``cc3d.core.*``,
``cc3d.cpp.CompuCell``), e.g. a batch driver that runs a project several times through
CC3DCaller and collects the return objects.  The aliases exist only for the script's
run; ``sys.argv`` is ``[SCRIPT.py, ARGS...]`` and the script's folder is first on
``sys.path``, as with ``python SCRIPT.py``.
"""
from __future__ import annotations

import argparse
import os
import runpy
import sys


def add_arguments(p):
    from cpm.cli import options as o
    p.add_argument("script", help="Python script to run (e.g. a CC3DCaller batch driver)")
    p.add_argument("args", nargs=argparse.REMAINDER, help="arguments passed to the script (sys.argv[1:])")
    p.add_argument("--sampler", choices=["exact", "boundary"], default="boundary",
                   help="sampler for the simulations the script runs (default: boundary)")
    p.add_argument("--cc3d-version", type=o.cc3d_version, help="CompuCell3D semantics for those runs (default: each project's version)")
    p.add_argument("--seed", type=o.seed, help="random seed for every run (default: the model's RandomSeed, else random)")
    p.add_argument("--steps", type=o.nonnegative_int, help="MCS per run (default: each model's Steps)")


def main(args) -> int:
    from steppables import compucellsetup as setup
    from steppables.compat import aliases
    script = os.path.abspath(args.script)
    if not os.path.isfile(script):
        print(f"error: script not found: {args.script}", file=sys.stderr)
        return 1
    opts = setup.DEFAULT_OPTIONS
    saved = vars(opts).copy()
    opts.sampler, opts.cc3d_version, opts.seed, opts.steps = args.sampler, args.cc3d_version, args.seed, args.steps
    old_argv, old_path0 = sys.argv, list(sys.path)
    sys.argv = [args.script] + list(args.args)
    sys.path.insert(0, os.path.dirname(script))
    try:
        with aliases():
            setup.resetGlobals()
            runpy.run_path(script, run_name="__main__")
    except SystemExit as e:
        if e.code is None:
            return 0
        if isinstance(e.code, int):
            return e.code
        print(e.code, file=sys.stderr)
        return 1
    except Exception as e:
        from cpm.cli import input_errors
        from steppables.project import user_traceback
        if isinstance(e, input_errors()):      # a bad model or input file of a run the script started
            print(getattr(e, "render", lambda: f"error: {e}")(), file=sys.stderr)
            return 1
        print(f"error: {args.script} raised {type(e).__name__}", file=sys.stderr)
        print(user_traceback(e), file=sys.stderr, end="")
        return 1
    finally:
        sys.argv = old_argv
        sys.path[:] = old_path0
        for k, v in saved.items():
            setattr(opts, k, v)
    return 0
