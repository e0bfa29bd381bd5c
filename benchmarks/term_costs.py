"""Nanoseconds per call of each energy term's ΔE on real protocell attempts.

    python benchmarks/term_costs.py [--cycles 2] [--reps 20] [--json out/bench/term_costs.json]

Runs the protocell model (an evolved genome) for --cycles actuation cycles so links exist,
takes every active (site, neighbour) pair of the boundary sampler at that moment as an
attempt, and calls each declared term's ΔE on all of them --reps times inside one jitted
loop, with the kernels' raw array views (what the Metropolis kernel passes).  Also times the
FocalPointPlasticity junction search alone.  CPU seconds (time.process_time).
"""
from __future__ import annotations

import argparse
import importlib
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np
from numba import njit

from benchmarks.common import machine, write_json
from cpm.kernels.rawarray import raw_view

GENOME = "5350305554554405444054044"


def _raw_expr(obj, expr: str) -> str:
    if isinstance(obj, np.ndarray):
        return f"raw_view({expr})"
    if isinstance(obj, tuple):
        items = [_raw_expr(o, f"{expr}[{j}]") for j, o in enumerate(obj)]
        return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"
    return expr


def _loop(body: str, S, P, env: dict):
    """A jitted ``loop(att, S, P, reps)`` whose inner statement is ``body``."""
    code = f"""
@njit
def loop(att, S, P, reps):
    SS = {_raw_expr(S, 'S')}
    PP = {_raw_expr(P, 'P')}
    e = 0.0
    for r in range(reps):
        for a in range(att.shape[0]):
            new = np.int32(att[a, 4])
            old = np.int32(att[a, 5])
            {body}
    return e
"""
    ns = {"njit": njit, "raw_view": raw_view, "np": np, **env}
    exec(code, ns)
    return ns["loop"]


def attempts(sim) -> np.ndarray:
    """(tgt, x, y, z, new, old) for every active pair of the boundary sampler."""
    S = sim.S
    nk = S[6].shape[0]
    pairs = S[10][:S[11][0]]
    src = pairs // nk
    k = pairs - src * nk
    nx, ny, _ = sim.lattice.dims
    x, y = src % nx, (src // nx) % ny
    tx, ty = x + S[6][k, 0], y + S[6][k, 1]
    tgt = tx + nx * ty
    return np.stack([tgt, tx, ty, np.zeros_like(tx), S[0][src], S[0][tgt]], axis=1).astype(np.int64)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=2)
    ap.add_argument("--reps", type=int, default=20)
    ap.add_argument("--json", default="out/bench/term_costs.json")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    import cpm.protocell.replicates as R
    import cpm.energy.focal_point_plasticity as F
    from steppables import run_steppables
    R.warm_up()
    sim, stp, _ = R.build_simulation(R.RunTask(genome=GENOME, cycles=args.cycles, seed=5))
    run_steppables(sim, stp)
    att = attempts(sim)
    out = {"machine": machine(), "genome": GENOME, "cycles": args.cycles, "attempts": int(len(att)),
           "reps": args.reps, "ns_per_call": {}}
    print(f"{len(att)} attempts (active pairs after {args.cycles} cycles), {args.reps} repetitions")
    call = "e += fn(att[a, 0], att[a, 1], att[a, 2], att[a, 3], new, old, SS, PP)"
    rows = [(tk.name, tk.params, call, {"fn": getattr(importlib.import_module(tk.module), tk.delta)})
            for tk in sim.term_kernels if tk.in_sum]
    fpp = next((tk for tk in sim.term_kernels if tk.name == "FocalPointPlasticity"), None)
    if fpp is not None:
        junction = ("if new != 0:\n                e += F._try_junction(PP, SS, att[a, 1], att[a, 2], att[a, 3], new, F.K_INT)"
                    "\n                e += F._try_junction(PP, SS, att[a, 1], att[a, 2], att[a, 3], new, F.K_REG)")
        rows.append(("FocalPointPlasticity junction search", fpp.params, junction, {"F": F}))
    for name, P, body, env in rows:
        loop = _loop(body, sim.S, P, env)
        loop(att[:4], sim.S, P, 1)                      # compile
        t = time.process_time()
        loop(att, sim.S, P, args.reps)
        ns = 1e9 * (time.process_time() - t) / (args.reps * len(att))
        out["ns_per_call"][name] = ns
        print(f"  {name:38s} {ns:8.1f} ns per call")
    write_json(args.json, out)
    print(f"JSON: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
