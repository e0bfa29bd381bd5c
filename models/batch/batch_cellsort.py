"""Batch driver: run the cellsort_python project several times through CompuCell3D's
CC3DCaller and collect the return objects (a CompuCell3D script; run it with

    cpm exec models/batch/batch_cellsort.py [--steps N] [--out DIR] [--temperatures 2,10,20]

Each run gets its parameters through ``sim_input`` (the project's steppables read them as
``self.external_input``) and hands its result back through ``self.external_output``.
The collected results are printed as a table and written to DIR/batch_results.json.
"""
import argparse
import json
import os
from os.path import abspath, dirname, join

from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller

HERE = dirname(abspath(__file__))
PROJECT = join(HERE, "..", "cellsort_python", "cellsort_python.cc3d")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=301, help="MCS per run")
    ap.add_argument("--out", default=join("out", "batch_cellsort"), help="output folder")
    ap.add_argument("--temperatures", default="2,10,20", help="comma-separated temperatures, one run each")
    ap.add_argument("--repeats", type=int, default=1, help="runs per temperature (different layouts)")
    args = ap.parse_args()
    temperatures = [float(t) for t in args.temperatures.split(",")]

    results = []
    for i, T in enumerate(temperatures):
        for r in range(args.repeats):
            tag = f"T{T:g}_r{r}"
            caller = CC3DCaller(cc3d_sim_fname=PROJECT, output_dir=join(args.out, tag), result_identifier_tag=tag,
                                sim_input={"temperature": T, "steps": args.steps, "layout_seed": 100 + r})
            results.append(caller.run())

    print(f"{'run':>12} {'T':>6} {'cells':>6} {'unlike (first)':>15} {'unlike (last)':>14}")
    for res in results:
        ro = res["result"]
        first, last = ro["unlike_fraction"][0][1], ro["unlike_fraction"][-1][1]
        print(f"{res['tag']:>12} {ro['temperature']:6.1f} {ro['cells']:6d} {first:15.3f} {last:14.3f}")
    os.makedirs(args.out, exist_ok=True)
    with open(join(args.out, "batch_results.json"), "w") as f:
        json.dump(results, f, indent=1)
    print(f"results of {len(results)} runs in {join(args.out, 'batch_results.json')}")


if __name__ == "__main__":
    main()
