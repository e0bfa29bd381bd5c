"""``cpm evolve CONFIG.yaml``: the paper's genetic algorithm over protocell morphologies.

    cpm evolve models/protocell/evolve.yaml --out out/evo --workers 2
    cpm evolve --resume out/evo                 # continue an interrupted run
    cpm evolve --plot out/evo                   # redraw the figures from the files
    cpm evolve models/protocell/evolve.yaml --scheduler tcp://host:8786   # dask cluster
"""
from __future__ import annotations

import sys


def add_arguments(p):
    p.add_argument("config", nargs="?", help="evolution config (YAML), e.g. models/protocell/evolve.yaml")
    p.add_argument("--out", "-o", help="output directory (default out/evolve)")
    p.add_argument("--resume", metavar="DIR", help="continue the evolution checkpointed in DIR")
    p.add_argument("--plot", metavar="DIR", help="redraw the figures of DIR from its files and exit")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="dask.distributed scheduler address ('local' starts a LocalCluster); needs cpm[dask]")
    p.add_argument("--workers", "-j", type=int, default=None, help="worker processes (default: all cores; 1: inline)")
    p.add_argument("--seed", type=int, default=None, help="master seed (overrides the config)")
    p.add_argument("--population", type=int, default=None,
                   help="population size (overrides the config; survivors/children/random scaled)")
    p.add_argument("--generations", type=int, default=None, help="generations (overrides the config)")
    p.add_argument("--runs", "-K", type=int, default=None, help="runs K per evaluation (overrides the config)")
    p.add_argument("--cycles", "-T", type=int, default=None, help="actuation cycles T per run (overrides the config)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress on stderr")


def main(args) -> int:
    from cpm.evolution import evolve as E
    try:
        if args.plot:
            for f in E.plot(args.plot):
                print(f)
            return 0
        if args.resume:
            if args.config:
                print("cpm evolve: --resume DIR uses the config saved in DIR; do not give CONFIG too", file=sys.stderr)
                return 2
            E.run({"generations": args.generations}, args.resume, workers=args.workers, scheduler=args.scheduler,
                  resume=True, progress=not args.quiet)
            print(f"results in {args.resume}")
            return 0
        if not args.config:
            print("cpm evolve: give a CONFIG.yaml (e.g. models/protocell/evolve.yaml), --resume DIR or --plot DIR",
                  file=sys.stderr)
            return 2
        cfg = E.load_config(args.config, {"seed": args.seed, "population": args.population,
                                          "generations": args.generations, "runs": args.runs,
                                          "cycles": args.cycles})
        out = args.out or "out/evolve"
        E.run(cfg, out, workers=args.workers, scheduler=args.scheduler, progress=not args.quiet)
        print(f"results in {out}")
        return 0
    except E.ConfigError as e:
        print(f"cpm evolve: {e}", file=sys.stderr)
        return 2
