"""``cpm run MODEL``: run a .xml or .cc3d model end to end and write the run folder."""
from __future__ import annotations

import os
import sys
import time


def add_arguments(p):
    from cpm.cli import options as o
    p.add_argument("model", help="CC3DML .xml file or CompuCell3D .cc3d project")
    p.add_argument("--steps", type=o.nonnegative_int, help="number of MCS (default: the model's Steps)")
    p.add_argument("--seed", type=o.seed, help="random seed, 0 to 2**32-1 (default: the model's RandomSeed, else random)")
    p.add_argument("--sampler", choices=["exact", "boundary"], default="boundary",
                   help="exact: CompuCell3D's random stream attempt by attempt; boundary (default): "
                        "same dynamics in distribution, cost proportional to the cell boundaries")
    p.add_argument("--cc3d-version", type=o.cc3d_version,
                   help="CompuCell3D semantics to apply, e.g. 4.2.4 (default: the project's version)")
    p.add_argument("--out", help="output folder (default: ./out/<model name>); must be new or empty, "
                                 "see --overwrite")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the run already in the output folder (its files are removed first)")
    p.add_argument("--snapshot-every", type=o.nonnegative_int, default=0, metavar="N",
                   help="record a frame every N MCS and at the end (frames/, for cpm view, movie, export)")
    p.add_argument("--png-every", type=o.nonnegative_int, default=0, metavar="N",
                   help="write a PNG every N MCS (snapshots/)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary (warnings are still shown)")


def main(args) -> int:
    """Load (errors: exit 1 before anything is written), prepare the run folder (before the first
    MCS), run, write the outputs; a signal stops the run at an MCS and still writes them."""
    from cpm.model.errors import ModelErrors
    from cpm import api
    from cpm.interrupts import RunInterrupted
    from cpm.io.outputs import prepare_run_folder
    path = args.model
    name = os.path.splitext(os.path.basename(path.rstrip("/")))[0]
    out = args.out or os.path.join("out", name)
    if not os.path.exists(path):
        print(f"error: {path}: no such file (give a CC3DML .xml file or a CompuCell3D .cc3d project)",
              file=sys.stderr)
        return 1
    if os.path.isdir(path):
        print(f"error: {path}: is a folder (give the .xml file or the .cc3d project file in it)", file=sys.stderr)
        return 1
    if path.lower().endswith(".cc3d"):
        # a project whose main script does more than call CompuCellSetup.run(): run the script, as
        # CompuCell3D does (it may build the XML itself, so do this before loading an XMLScript)
        from cc3dml.project import load_project
        try:
            proj = load_project(path)
        except ModelErrors as e:
            print(e.render(), file=sys.stderr)
            return 1
        if proj.python_script and os.path.isfile(proj.python_script) \
                and not api.script_only_runs(proj.python_script):
            prepare_run_folder(out, args.overwrite)      # before the script runs: a folder problem is ours
            return run_python_project(path, args, out)
    try:
        model = api.load_model(path, args.cc3d_version)
    except ModelErrors as e:
        print(e.render(), file=sys.stderr)
        return 1
    except (FileNotFoundError, IsADirectoryError, PermissionError) as e:
        print(f"error: {e.filename or path}: {e.strerror}", file=sys.stderr)
        return 1
    print_warnings(model)
    prepare_run_folder(out, args.overwrite)
    t0 = time.perf_counter()
    sim = api.simulation(model, sampler=args.sampler, seed=args.seed, cc3d_version=args.cc3d_version,
                         output_dir=out)
    progress = None if args.quiet else api.ProgressBar()
    steps = model.potts.steps if args.steps is None else args.steps
    try:
        result = api.run(sim, steps=args.steps, out=out, progress=progress, snapshot_every=args.snapshot_every,
                         png_every=args.png_every)
    except RunInterrupted as e:
        if e.result is None:
            raise
        summary = write_run_folder(sim, e.result, out)
        if summary is None:
            return 1
        if not args.quiet:
            print_summary(summary, out, time.perf_counter() - t0)
        print(interrupted_line(e, steps, out, bool(progress and progress.shown)), file=sys.stderr)
        return e.exit_code
    summary = write_run_folder(sim, result, out)
    if summary is None:
        return 1
    if not args.quiet:
        print_summary(summary, out, time.perf_counter() - t0)
    return replay_status(result)


def print_warnings(model) -> None:
    """The model's warnings (the ones cpm validate prints), once, before the progress bar."""
    for w in getattr(model, "warnings", None) or []:
        print(f"warning: {w}", file=sys.stderr)


def write_run_folder(sim, result, out):
    """summary.json, cells.csv, field.png; None (after one line) when the folder cannot take them."""
    from cpm import api
    try:
        return api.write_outputs(sim, result, out)
    except OSError as e:
        print(f"error: cannot write the run folder {out}: {e.strerror} ({e.filename})", file=sys.stderr)
        return None


def interrupted_line(e, steps, out, newline: bool = False) -> str:
    mcs = e.result.mcs if e.result is not None else 0
    lead = "\n" if newline else ""
    return (f"{lead}cpm run: interrupted by {e.name} after {mcs} of {steps} MCS; "
            f"summary.json (\"interrupted\": true), cells.csv and field.png in {out}/")


def replay_status(result) -> int:
    """Report a <TestRun/> replay (if the run had one): 0 when it agrees with CompuCell3D."""
    if result is not None and result.replay is None and getattr(result, "replay_skipped", None):
        print(f"TestRun NOT checked: {result.replay_skipped}", file=sys.stderr)
        return 1
    if result is None or result.replay is None:
        return 0
    r = result.replay
    if r.missing_terms:
        print(f"TestRun: the trace records {', '.join(r.missing_terms)}, not implemented yet; "
              f"their recorded ΔE was used for the acceptance check", file=sys.stderr)
    if not r.ok:
        print(f"TestRun FAILED: {r.mismatch}", file=sys.stderr)
        return 1
    print(f"TestRun passed: {r.checked} recorded attempts agree with CompuCell3D")
    return 0


def print_summary(s, out, wall):
    print(f"cpm {s['cpm_version']}  sampler {s['sampler']} ({s['rng']})  CompuCell3D semantics {s['cc3d_version']}"
          f"  seed {s['seed']}")
    print(f"lattice {'x'.join(str(d) for d in s['lattice'])}  cells {s['cells']}  terms {', '.join(s['terms']) or '-'}")
    aps = s["attempts_per_second"]
    mps = s["mcs_per_second"]
    print(f"MCS {s['mcs']} ({s['sweeps']} sweeps)  attempts {s['attempts']}  evaluated {s['energy_evaluations']}"
          f"  accepted {s['accepted']}")
    print(f"loop {s['seconds']:.3f} s" + (f"  ({mps:.1f} MCS/s, {aps:.3g} attempts/s)" if aps else "")
          + f"  compile/load {s['compile_seconds']:.2f} s  total {wall:.2f} s")
    print(f"outputs in {out}/")


def run_python_project(path, args, out) -> int:
    """``cpm run project.cc3d`` for a project with Python: exit status.  The run folder ``out``
    was prepared by the caller (cpm.io.outputs.prepare_run_folder)."""
    from cpm.model.errors import ModelErrors
    from cpm.cli import input_errors
    from cpm.interrupts import RunInterrupted
    from steppables import compucellsetup as setup
    from steppables.compat import aliases
    from steppables.project import exec_project, report_error
    from steppables.returns import write_return_object

    opts = setup.RunOptions(sampler=args.sampler, seed=args.seed, cc3d_version=args.cc3d_version,
                            steps=args.steps, out=out, progress=not args.quiet, quiet=args.quiet,
                            snapshot_every=args.snapshot_every or 0,
                            png_every=getattr(args, "png_every", 0) or 0, warnings=True)
    t0 = time.perf_counter()
    with aliases():
        setup.resetGlobals()
        pg = setup.persistent_globals
        pg.cpm_options = opts
        pg.set_output_dir(out)
        try:
            exec_project(path)
        except ModelErrors as e:
            print(e.render(), file=sys.stderr)
            return 1
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
            if pg.run_called and pg.session is not None:
                write_return_object(pg.return_object, os.path.join(out, "return_object.json"))
            return code
        except RunInterrupted as e:
            if pg.session is None:
                raise                                  # nothing ran yet: cpm.cli reports it
            steps = pg.session.runner.steps if pg.session.runner is not None else "?"
            if not args.quiet and pg.summary is not None:
                print_summary(pg.summary, out, time.perf_counter() - t0)
            print(interrupted_line(e if e.result is not None else RunInterrupted(e.signum, pg.result),
                                   steps, out, not args.quiet), file=sys.stderr)
            return e.exit_code
        except Exception as e:
            if isinstance(e, input_errors()):         # ours (a broken trace or PIF file), not the script's
                print(getattr(e, "render", lambda: str(e))(), file=sys.stderr)
                return 1
            report_error(e, pg)
            if pg.run_called and pg.session is not None and pg.error is None:
                # the simulation finished, the script failed afterwards: keep what was computed
                pg.error = (e, "the main script after CompuCellSetup.run()")
                setup.write_run_folder(pg, out)
            if pg.session is not None:
                print(f"outputs so far in {out}/", file=sys.stderr)
            return 1
        if not pg.run_called:
            print(f"error: {path}: the project's Python script never called CompuCellSetup.run(), so nothing ran",
                  file=sys.stderr)
            return 1
        # the script may set the return object after run() returned
        write_return_object(pg.return_object, os.path.join(out, "return_object.json"))
        summary, result = pg.summary, pg.result
    if not args.quiet and summary is not None:
        print_summary(summary, out, time.perf_counter() - t0)
    return replay_status(result)
