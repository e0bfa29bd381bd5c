"""Paying only for declared effects: MCS/s (CPU time of the single-threaded MCS loop) of the standard
peer scene (L = 200, docs/performance.md) with each energy term added alone, with all of the protocell
model's terms, and with declared-but-inert parts (NeighborTracker, PixelTracker, a zero
ExternalPotential, Secretion without fields) against leaving them out; plus compile time per set of
terms, cold (fresh CPM_CACHE_DIR, new process) and cached (a second process on the same folder).

    python benchmarks/declared_effects.py [--quick] [--part all|mcs|compile] [--sets a,b,...]
                                          [--json out/bench/declared_effects.json]

Each MCS/s measurement is repeated REPS times, interleaved across the sets (round robin), and reported
as min / median over the repeats so that the noise is visible.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.common import machine, peer_scene_xml, place_peer_cells, write_json  # noqa: E402

L = 200
SURFACE = '<Plugin Name="Surface"><TargetSurface>40</TargetSurface><LambdaSurface>0.5</LambdaSurface></Plugin>'
EXTPOT = '<Plugin Name="ExternalPotential"><Lambda x="-0.5" y="0.25" z="0"/></Plugin>'
EXTPOT0_CELL = '<Plugin Name="ExternalPotential"><Algorithm>PixelBased</Algorithm></Plugin>'   # protocell's form
EXTPOT0_GLOBAL = '<Plugin Name="ExternalPotential"><Lambda x="0" y="0" z="0"/></Plugin>'
LENGTH = ('<Plugin Name="LengthConstraint"><LengthEnergyParameters CellType="Cell" TargetLength="12" '
          'LambdaLength="2"/></Plugin>')
CONN = '<Plugin Name="Connectivity"><Penalty>100000</Penalty></Plugin>'
CONNG = '<Plugin Name="ConnectivityGlobal"><FastAlgorithm/><ConnectivityOn Type="Cell"/></Plugin>'
FPP = ('<Plugin Name="FocalPointPlasticity"><Parameters Type1="Cell" Type2="Cell"><Lambda>10</Lambda>'
       '<ActivationEnergy>-50</ActivationEnergy><TargetDistance>10</TargetDistance><MaxDistance>20</MaxDistance>'
       '<MaxNumberOfJunctions>4</MaxNumberOfJunctions></Parameters><NeighborOrder>1</NeighborOrder></Plugin>')
COM = '<Plugin Name="CenterOfMass"/>'
NT = '<Plugin Name="NeighborTracker"/>'
PT = '<Plugin Name="PixelTracker"/>'
SECR = '<Plugin Name="Secretion"/>'

# name -> (extra plugin XML, group, what it is compared with)
SETS = {
    "base": ("", "base", None),
    "+Surface": (SURFACE, "term", "base"),
    "+ExternalPotential": (EXTPOT, "term", "base"),
    "+LengthConstraint": (LENGTH, "term", "base"),
    "+Connectivity": (CONN, "term", "base"),
    "+ConnectivityGlobal": (CONNG, "term", "base"),
    "+FocalPointPlasticity": (FPP, "term", "base"),
    "protocell terms": (SURFACE + EXTPOT + COM + NT + PT + LENGTH + CONN + FPP + SECR, "combination", "base"),
    "+NeighborTracker": (NT, "inert", "base"),
    "+PixelTracker": (PT, "inert", "base"),
    "+ExternalPotential 0 (per cell)": (EXTPOT0_CELL, "inert", "base"),
    "+ExternalPotential 0 (global)": (EXTPOT0_GLOBAL, "inert", "base"),
    "+Secretion (no fields)": (SECR, "inert", "base"),
    "+CenterOfMass (tracker only)": (COM, "tracker", "base"),
}
SLOW_COMPILE = {"+FocalPointPlasticity", "protocell terms"}


def scene_xml(name, steps=10**6, seed=1):
    return peer_scene_xml(L, steps, seed).replace("</CompuCell3D>", SETS[name][0] + "\n</CompuCell3D>")


def build(name, sampler, seed=1):
    from cc3dml.parse import parse_xml_string
    from cpm.simulation import Simulation
    sim = Simulation(parse_xml_string(scene_xml(name, seed=seed)), sampler=sampler, seed=seed)
    t0 = time.perf_counter()
    sim.warm_up()
    load = time.perf_counter() - t0
    place_peer_cells(sim, L)
    for _ in range(10):
        sim.sweep()
    return sim, load


def time_mcs(sim, n):
    acc0 = sim.stats.accepted
    c = time.process_time()
    for _ in range(n):
        sim.sweep()
    cpu = time.process_time() - c
    return n / cpu, sim.stats.accepted - acc0


def part_mcs(names, reps, n_mcs, exact_names=None):
    sims = {}
    for s in ("boundary", "exact"):
        for nm in (names if s == "boundary" or exact_names is None else exact_names):
            sim, load = build(nm, s)
            sims[(nm, s)] = {"sim": sim, "load_s": load, "rates": [], "accepted": []}
            print(f"  built {nm:34s} {s:8s} compile/load {load:6.1f} s", flush=True)
    for _ in range(reps):                        # interleaved: one measurement of every set per round
        for key, d in sims.items():
            r, a = time_mcs(d["sim"], n_mcs[key[1]])
            d["rates"].append(r)
            d["accepted"].append(a)
    out = []
    for (nm, s), d in sims.items():
        out.append({"set": nm, "group": SETS[nm][1], "sampler": s, "mcs_per_rep": n_mcs[s],
                    "mcs_per_s": d["rates"], "min": min(d["rates"]), "median": statistics.median(d["rates"]),
                    "accepted_per_mcs": statistics.mean(d["accepted"]) / n_mcs[s], "compile_or_load_s": d["load_s"],
                    "terms": list(d["sim"].energy_terms().keys())})
    return out


CHILD = """
import sys, time
sys.path.insert(0, {root!r})
t0 = time.perf_counter()
from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation
t1 = time.perf_counter()
sim = Simulation(parse_xml_string({xml!r}), sampler={sampler!r}, seed=1)
sim.warm_up()
print(time.perf_counter() - t1, t1 - t0)
"""


def compile_once(name, sampler, cache_dir):
    env = dict(os.environ, CPM_CACHE_DIR=cache_dir)
    code = CHILD.format(root=str(ROOT), xml=scene_xml(name), sampler=sampler)
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    kernel_s, import_s = map(float, p.stdout.split()[-2:])
    return kernel_s, import_s


def part_compile(names, sampler="boundary"):
    out = []
    for nm in names:
        with tempfile.TemporaryDirectory(prefix="cpm_cold_") as d:
            cold, imp = compile_once(nm, sampler, d)
            cached, _ = compile_once(nm, sampler, d)
        out.append({"set": nm, "sampler": sampler, "cold_s": cold, "cached_s": cached, "import_s": imp})
        print(f"  compile {nm:34s} {sampler:8s} cold {cold:6.1f} s  cached {cached:5.2f} s", flush=True)
    return out


def table(mcs_rows, comp_rows):
    lines = ["| set of terms | boundary MCS/s min / median | vs base | exact MCS/s min / median | vs base "
             "| compile cold / cached (boundary) |", "|---|---|---|---|---|---|"]
    by = {(r["set"], r["sampler"]): r for r in mcs_rows}
    comp = {r["set"]: r for r in comp_rows}
    names = list(dict.fromkeys(r["set"] for r in mcs_rows)) or list(comp)
    for nm in names:
        cells = [nm]
        for s in ("boundary", "exact"):
            r, b = by.get((nm, s)), by.get(("base", s))
            if r is None:
                cells += ["—", "—"]
                continue
            cells.append(f"{r['min']:.0f} / {r['median']:.0f}")
            cells.append(f"{r['median'] / b['median']:.2f}×" if b else "—")
        c = comp.get(nm)
        cells.append(f"{c['cold_s']:.1f} s / {c['cached_s']:.2f} s" if c else "—")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer MCS per repeat (smoke run)")
    ap.add_argument("--part", choices=("all", "mcs", "compile"), default="all")
    ap.add_argument("--sets", default=",".join(SETS), help="comma-separated set names")
    ap.add_argument("--compile-sets", default=None, help="sets for the cold/cached compile (default: --sets)")
    ap.add_argument("--exact-sets", default=None, help="sets timed with the exact sampler (default: --sets)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--json", default="out/bench/declared_effects.json")
    a = ap.parse_args(argv)
    names = [s for s in a.sets.split(",") if s]
    if "base" not in names:
        names.insert(0, "base")
    f = 0.2 if a.quick else 1.0
    n_mcs = {"boundary": int(300 * f), "exact": int(100 * f)}
    mcs_rows, comp_rows = [], []
    if a.part in ("all", "mcs"):
        ex = None if a.exact_sets is None else [s for s in a.exact_sets.split(",") if s]
        mcs_rows = part_mcs(names, a.reps, n_mcs, ex)
    if a.part in ("all", "compile"):
        cnames = [s for s in (a.compile_sets or a.sets).split(",") if s]
        comp_rows = part_compile(cnames)
    print()
    print(table(mcs_rows, comp_rows))
    prev = {}
    if os.path.exists(a.json):                   # merge with an earlier part's results
        with open(a.json) as fh:
            prev = json.load(fh)
    data = {"benchmark": "declared_effects", "date": time.strftime("%Y-%m-%d"), "machine": machine(), "L": L,
            "reps": a.reps, "mcs_rows": mcs_rows or prev.get("mcs_rows", []),
            "compile_rows": comp_rows or prev.get("compile_rows", [])}
    write_json(a.json, data)
    print(f"\nJSON: {a.json}")


if __name__ == "__main__":
    main()
