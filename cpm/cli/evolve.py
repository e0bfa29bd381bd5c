"""``cpm evolve [CONFIG.yaml]``: the paper's genetic algorithm over protocell morphologies.

    cpm evolve --out out/evo --workers 2        # the packaged paper setting
    cpm evolve --print-config > evolve.yaml     # write it out for editing, then
    cpm evolve evolve.yaml --out out/evo --workers 2
    cpm evolve --resume out/evo                 # continue an interrupted run
    cpm evolve --plot out/evo                   # redraw the figures from the files
    cpm evolve evolve.yaml --scheduler tcp://host:8786   # dask cluster

Exit status: 0 done; 1 bad input (config file, checkpoint, partial.jsonl, a folder that is not an
evolution's); 2 bad command-line use (conflicting or out-of-range options); 130 interrupted.
Every failure is one line on stderr, no traceback.
"""
from __future__ import annotations

import sys

OVERRIDES = ("seed", "population", "generations", "runs", "cycles")


def add_arguments(p):
    p.add_argument("config", nargs="?",
                   help="evolution config (YAML; default: the paper's setting, see --print-config)")
    p.add_argument("--print-config", action="store_true",
                   help="write the packaged paper setting to stdout (to edit and pass as CONFIG) and exit")
    p.add_argument("--out", "-o", help="output directory (default out/evolve)")
    p.add_argument("--resume", metavar="DIR", help="continue the evolution checkpointed in DIR")
    p.add_argument("--plot", metavar="DIR", help="redraw the figures of DIR from its files and exit")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="dask.distributed scheduler address ('local' starts a LocalCluster); "
                        "needs the dask extra: pip install 'cpm-potts[dask]'")
    p.add_argument("--workers", "-j", type=int, default=None, help="worker processes (default: all cores; 1: inline)")
    p.add_argument("--seed", type=int, default=None, help="master seed (overrides the config)")
    p.add_argument("--population", type=int, default=None,
                   help="population size (overrides the config; survivors/children/random scaled)")
    p.add_argument("--generations", type=int, default=None,
                   help="generations (overrides the config; with --resume: at least those done)")
    p.add_argument("--runs", "-K", type=int, default=None, help="runs K per evaluation (overrides the config)")
    p.add_argument("--cycles", "-T", type=int, default=None, help="actuation cycles T per run (overrides the config)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress on stderr")


def _usage(args) -> str | None:
    """Why this combination of options cannot work, or None."""
    if args.print_config and (args.config or args.resume or args.plot):
        return "--print-config writes the packaged paper setting and does nothing else; give it alone"
    if args.plot and (args.config or args.resume):
        return "--plot DIR redraws the figures of DIR and does nothing else; give it alone"
    if args.resume:
        if args.config:
            return "--resume DIR uses the config saved in DIR; do not give CONFIG too"
        fixed = [f"--{k}" for k in OVERRIDES if k != "generations" and getattr(args, k) is not None]
        if fixed:
            return (f"--resume DIR continues the saved evolution unchanged; {', '.join(fixed)} cannot change it "
                    f"(only --generations can extend it)")
        if args.out:
            return "--resume DIR writes into DIR; do not give --out too"
    if args.workers is not None and args.workers < 1:
        return f"--workers {args.workers}: give 1 (this process) or more worker processes"
    if args.workers is not None and args.scheduler:
        return "--workers and --scheduler exclude each other (a dask cluster has its own workers)"
    return None


def main(args) -> int:
    from cpm.protocell import evolve as E
    from cpm.tasks import StoreError
    why = _usage(args)
    if why:
        print(f"cpm evolve: {why}", file=sys.stderr)
        return 2
    try:
        if args.print_config:
            with open(E.paper_config_path(), encoding="utf-8") as f:
                sys.stdout.write(f.read())
            return 0
        if args.plot:
            for f in E.plot(args.plot):
                print(f)
            return 0
        if args.resume:
            ck = E.run({"generations": args.generations}, args.resume, workers=args.workers,
                       scheduler=args.scheduler, resume=True, progress=not args.quiet)
            print(f"results in {args.resume} ({ck.next_generation} of {ck.config['generations']} generations done)")
            return 0
        cfg = E.load_config(args.config or E.paper_config_path(), {k: getattr(args, k) for k in OVERRIDES})
        out = args.out or "out/evolve"
        E.run(cfg, out, workers=args.workers, scheduler=args.scheduler, progress=not args.quiet)
        print(f"results in {out}")
        return 0
    except E.UsageError as e:
        print(f"cpm evolve: {e}", file=sys.stderr)
        return 2
    except (E.ConfigError, E.CheckpointError, StoreError) as e:
        print(f"cpm evolve: {e}", file=sys.stderr)
        return 1
