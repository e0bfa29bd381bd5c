"""``cpm measure GENOME_OR_NAME``: K runs of T actuation cycles of one protocell morphology and
the paper's metrics (D, σ, F).

    cpm measure hand-crafted-right --runs 10 --cycles 50 --out out/right
    cpm measure 4000050000000000000000000 --json

GENOME_OR_NAME: a genome (25 symbols row by row from the top: codes 0/3/4/5 or letters
N/P/E/L) or a name from the packaged genomes.yaml (models/protocell/ in the repository;
``cpm measure --list``).  The model is the packaged protocell project (cpm/resources.py).
"""
from __future__ import annotations

import json
import os
import sys
import time


def add_arguments(p):
    from cpm.cli import options as o
    p.add_argument("genome", nargs="?", help="genome string or named genome (see --list)")
    p.add_argument("--runs", "-K", type=o.positive_int, default=4, help="independent runs K (default 4)")
    p.add_argument("--cycles", "-T", type=o.positive_int, default=10, help="actuation cycles T per run (default 10)")
    p.add_argument("--layout", choices=["cartesian", "hex"], default="cartesian", help="cell layout (default cartesian)")
    p.add_argument("--scale", type=int, choices=[1, 2, 3], default=1,
                   help="expand each gene into a scale×scale block of cells (default 1)")
    p.add_argument("--zone", type=o.positive_int, default=None,
                   help="side (px) of each replicate's walled zone (default 400, the authors' value)")
    p.add_argument("--zones-per-lattice", type=o.positive_int, default=1,
                   help="replicates sharing one lattice (1, 4, 9...; default 1, the fastest)")
    p.add_argument("--cc3d-version", type=o.cc3d_version, default=None,
                   help="CompuCell3D semantics (default: the project's 4.2.4; 4.8: no MCS-0 sweep, Connectivity 64)")
    p.add_argument("--seed", type=o.seed, default=0, help="master seed (run l uses derive_seed(seed, l); default 0)")
    p.add_argument("--jobs", "-j", type=o.positive_int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--sampler", choices=["boundary", "exact"], default="boundary",
                   help="Metropolis sampler (default boundary: cost follows cell boundaries)")
    p.add_argument("--per-cell-steppables", action="store_true",
                   help="run the steppables' CompuCell3D per-cell loops instead of the vectorised path")
    p.add_argument("--count-violations", action="store_true",
                   help="count accepted Connectivity-violating copies (exact sampler; slow, use a small --zone)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--out", help="write data (measure.json, vectors.csv, tracks.csv) and the two figures here "
                                 "(a new or empty folder, see --overwrite)")
    p.add_argument("--run-figures", action="store_true",
                   help="with --out: also a Fig. 4-style picture of each run's trajectory (runs/run_NN.png)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the measurement already in --out (its files are removed first)")
    p.add_argument("--list", action="store_true", help="list the named genomes and exit")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress on stderr")


def _progress(quiet):
    if quiet:
        return None
    t0 = time.perf_counter()

    def show(done, total):
        el = time.perf_counter() - t0
        sys.stderr.write(f"\r  runs {done}/{total}  {el:6.1f} s")
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return show


def list_named(stream=None) -> int:
    from cpm.protocell.genome import GENOMES_YAML, named_genomes
    from cpm.resources import require
    stream = stream or sys.stdout
    require(GENOMES_YAML, "the named genomes")
    for name, e in named_genomes().items():
        print(f"{name:20s} {e['genome']}  {e.get('description', '')}", file=stream)
    return 0


def write_outputs(ev, out: str, genome, title: str, label: str = "", run_figures: bool = False) -> list:
    import numpy as np
    from cpm.protocell import figures
    os.makedirs(out, exist_ok=True)
    d = ev.to_dict(full=True)
    with open(os.path.join(out, "measure.json"), "w") as f:
        json.dump(d, f, indent=1)
    with open(os.path.join(out, "vectors.csv"), "w") as f:
        f.write("run,dx_um,dy_um,distance_um,angle_deg,initial_x,initial_y,final_x,final_y\n")
        ini = np.concatenate([r.initial for r in ev.run_results])[:ev.runs] if ev.run_results else []
        fin = np.concatenate([r.final for r in ev.run_results])[:ev.runs] if ev.run_results else []
        for j, v in enumerate(ev.vectors):
            a = float(np.degrees(np.arctan2(v[1], v[0])))
            extra = f",{ini[j][0]:.4f},{ini[j][1]:.4f},{fin[j][0]:.4f},{fin[j][1]:.4f}" if len(ini) else ",,,,"
            f.write(f"{j},{v[0]:.6f},{v[1]:.6f},{float(np.hypot(*v)):.6f},{a:.4f}{extra}\n")
    with open(os.path.join(out, "tracks.csv"), "w") as f:
        f.write("run,mcs,x,y\n")
        for j, tr in enumerate(ev.tracks):
            for m, p in zip(ev.track_mcs, tr):
                f.write(f"{j},{m},{p[0]:.4f},{p[1]:.4f}\n")
    ini = np.concatenate([r.initial for r in ev.run_results])[:ev.runs] if ev.run_results else None
    f4 = figures.vectors_figure(os.path.join(out, "fig4_vectors.png"), ev.vectors, ev.tracks, ini, genome,
                                title=title, cycles=ev.cycles, layout=ev.layout)
    f11 = figures.sector_figure(os.path.join(out, "fig11_sector.png"),
                                [{"vectors": ev.vectors, "label": label, "genome": genome}],
                                title=f"K = {ev.runs}, T = {ev.cycles}, CompuCell3D {ev.cc3d_version} semantics")
    files = [os.path.join(out, "measure.json"), os.path.join(out, "vectors.csv"), os.path.join(out, "tracks.csv"),
             f4, f11]
    if run_figures:                      # one run each: its trajectory every 400 MCS and its end vector
        os.makedirs(os.path.join(out, "runs"), exist_ok=True)
        for j in range(len(ev.vectors)):
            one = slice(j, j + 1)
            files.append(figures.vectors_figure(
                os.path.join(out, "runs", f"run_{j:02d}.png"), ev.vectors[one],
                ev.tracks[one] if len(ev.tracks) else None, ini[one] if ini is not None else None, genome,
                title=f"{title} — run {j}", cycles=ev.cycles, layout=ev.layout))
    return files


def main(args) -> int:
    """The --out folder is checked before anything runs; the result goes to stdout before any file
    is written; a signal stops the workers and exits 130/143 (no partial metrics are written)."""
    from cpm.protocell.genome import DEFAULT_ZONE, GenomeError, resolve_genome
    from cpm.protocell.replicates import evaluate
    from cpm.interrupts import RunInterrupted
    from cpm.io.outputs import prepare_run_folder
    from cpm.resources import require_protocell
    if args.list:
        return list_named()
    if not args.genome:
        print("error: give a genome (e.g. 4000050000000000000000000) or a name (cpm measure --list)", file=sys.stderr)
        return 2
    try:
        genome, name = resolve_genome(args.genome)
    except GenomeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    require_protocell("the model cpm measure runs")
    if args.out:
        prepare_run_folder(args.out, args.overwrite, command="measure")
    done = [0, args.runs]
    show = None if args.json else _progress(args.quiet)

    def progress(k, total):
        done[:] = [k, total]
        if show:
            show(k, total)
    try:
        ev = evaluate(genome, runs=args.runs, cycles=args.cycles, layout=args.layout, scale=args.scale,
                      zone=DEFAULT_ZONE if args.zone is None else args.zone, zones_per_lattice=args.zones_per_lattice,
                      cc3d_version=args.cc3d_version, seed=args.seed, jobs=args.jobs, sampler=args.sampler,
                      vectorised=not args.per_cell_steppables, count_violations=args.count_violations,
                      progress=progress)
    except GenomeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except RunInterrupted as e:
        stop_workers()
        print(f"\ncpm measure: interrupted by {e.name} after {done[0]} of {done[1]} runs; no metrics written "
              f"(D, σ and F need all of them)", file=sys.stderr)
        return e.exit_code
    label = name or str(genome)
    title = (f"{label}: {genome.rows()}\n{args.layout}, scale {args.scale}, K = {ev.runs} runs, T = {ev.cycles} cycles, "
             f"CompuCell3D {ev.cc3d_version} semantics")
    print_result(ev, genome, name, label, args.json)
    sys.stdout.flush()
    if not args.out:
        return 0
    from cpm.interrupts import shielded
    try:
        with shielded():
            files = write_outputs(ev, args.out, genome, title, label, run_figures=args.run_figures)
    except OSError as e:
        print(f"error: cannot write {args.out}: {e.strerror} ({e.filename}); the result above is complete",
              file=sys.stderr)
        return 1
    if not args.json:
        for f in files:
            print(f"wrote {f}")
    return 0


def stop_workers() -> None:
    """End the measurement's worker processes now (an interrupted measurement does not wait for
    the runs in flight), then drop the pools."""
    from cpm.protocell import replicates
    from cpm.interrupts import stop_children
    stop_children()
    replicates.shutdown_pools()


def print_result(ev, genome, name, label, as_json: bool) -> None:
    m = ev.metrics
    if as_json:
        d = {"D_um": m.D_um, "sigma_deg": m.sigma_deg, "sigma_circular_deg": m.sigma_circular_deg, "F": m.F,
             "mean_direction_deg": m.mean_direction_deg, "vectors": ev.vectors.tolist(), "seconds": ev.seconds,
             "runs": ev.runs, "cycles": ev.cycles, "genome": str(genome), "name": name,
             "sigma_branch_deg": m.sigma_branch_deg, "cc3d_version": ev.cc3d_version, "seed": ev.seed,
             "layout": ev.layout, "scale": ev.scale, "zone": ev.zone, "zones_per_lattice": ev.zones_per_lattice,
             "timing": ev.timing()}
        v = [r.violations for r in ev.run_results if r.violations]
        if v:
            d["violations"] = {k: sum(x[k] for x in v) for k in v[0]}
        print(json.dumps(d))
        return
    t = ev.timing()
    print(f"{label}  {genome.rows()}  ({ev.layout}, scale {ev.scale}, zone {ev.zone} px, "
          f"CompuCell3D {ev.cc3d_version} semantics, seed {ev.seed})")
    print(f"K = {ev.runs} runs of T = {ev.cycles} cycles")
    print(f"D = {m.D_um:.2f} µm   σ = {m.sigma_deg:.2f}° (circular {m.sigma_circular_deg:.2f}°)   "
          f"F = {m.F:.4f} µm/cycle   mean direction {m.mean_direction_deg:.1f}°")
    print(f"time {ev.seconds:.2f} s  (kernel {t['sweeps']:.2f} s, steppables {t['steppables']:.2f} s summed over runs; "
          f"Python share of the MCS loops {100 * t['python_share_of_loop']:.1f} %)")
    v = [r.violations for r in ev.run_results if r.violations]
    if v:
        tot = {k: sum(x[k] for x in v) for k in v[0]}
        print(f"connectivity-violating copies accepted: {tot['accepted_violating']} of {tot['accepted']} accepted "
              f"({tot['evaluated_violating']} violating attempts evaluated)")
