"""``cpm run MODEL``: run a .xml or .cc3d model end to end and write the run folder."""
from __future__ import annotations

import os
import sys
import time


def add_arguments(p):
    p.add_argument("model", help="CC3DML .xml file or CompuCell3D .cc3d project")
    p.add_argument("--steps", type=int, help="number of MCS (default: the model's Steps)")
    p.add_argument("--seed", type=int, help="random seed (default: the model's RandomSeed, else random)")
    p.add_argument("--sampler", choices=["exact", "boundary"], default="boundary",
                   help="exact: CompuCell3D's random stream attempt by attempt; boundary (default): "
                        "same dynamics in distribution, cost proportional to the cell boundaries")
    p.add_argument("--cc3d-version", help="CompuCell3D semantics to apply (default: the project's version)")
    p.add_argument("--out", help="output folder (default: ./out/<model name>)")
    p.add_argument("--snapshot-every", type=int, default=0, metavar="N",
                   help="record a frame every N MCS and at the end (frames/, for cpm view, movie, export)")
    p.add_argument("--png-every", type=int, default=0, metavar="N", help="write a PNG every N MCS (snapshots/)")
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")


def main(args) -> int:
    from cc3dml.errors import ModelErrors
    from cpm import api
    path = args.model
    name = os.path.splitext(os.path.basename(path.rstrip("/")))[0]
    out = args.out or os.path.join("out", name)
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
            from steppables.project import run_project
            return run_project(path, args, out)
    try:
        model = api.load_model(path, args.cc3d_version)
    except ModelErrors as e:
        print(e.render(), file=sys.stderr)
        return 1
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    t0 = time.perf_counter()
    sim = api.simulation(model, sampler=args.sampler, seed=args.seed, cc3d_version=args.cc3d_version,
                         output_dir=out)
    progress = None if args.quiet else api.ProgressBar()
    result = api.run(sim, steps=args.steps, out=out, progress=progress, snapshot_every=args.snapshot_every,
                     png_every=args.png_every)
    summary = api.write_outputs(sim, result, out)
    if not args.quiet:
        print_summary(summary, out, time.perf_counter() - t0)
    return replay_status(result)


def replay_status(result) -> int:
    """Report a <TestRun/> replay (if the run had one): 0 when it agrees with CompuCell3D."""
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
