"""Interleaved old/new warm speed of the 2D peer scene, boundary sampler: one persistent worker
process per tree (PYTHONPATH and CPM_CACHE_DIR per tree), rounds alternate which tree goes first.

    git worktree add /tmp/old <commit>; git worktree add /tmp/new <commit>
    ROUNDS=7 OUT=out/bench/before_after.json python benchmarks/peer_scene_before_after.py /tmp/old /tmp/new
"""
import json, os, subprocess, sys, statistics
TREES = {"old": sys.argv[1], "new": sys.argv[2]}
ROUNDS = int(os.environ.get("ROUNDS", "7"))
CASES = [(200, 410), (1000, 22)]
WORKER = r"""
import sys, json
from benchmarks.peer_scene import run
for line in sys.stdin:
    L, mcs = map(int, line.split())
    print(json.dumps(run(L, mcs, 'boundary')), flush=True)
"""
procs = {}
for name, tree in TREES.items():
    env = {**os.environ, "PYTHONPATH": tree, "CPM_CACHE_DIR": os.path.join(tree, ".cpm_cache"), "CPM_KERNEL": "specialised"}
    procs[name] = subprocess.Popen([sys.executable, "-c", WORKER], cwd=tree, env=env, stdin=subprocess.PIPE,
                                   stdout=subprocess.PIPE, text=True)
def ask(name, L, mcs):
    p = procs[name]
    p.stdin.write(f"{L} {mcs}\n"); p.stdin.flush()
    return json.loads(p.stdout.readline())
res = {k: {L: [] for L, _ in CASES} for k in TREES}
acc = {k: {L: [] for L, _ in CASES} for k in TREES}
for rnd in range(ROUNDS + 1):           # round 0: load the kernels (discarded)
    for L, mcs in CASES:
        order = list(TREES) if rnd % 2 == 0 else list(TREES)[::-1]
        for name in order:
            r = ask(name, L, mcs if rnd else 12)
            if rnd:
                res[name][L].append(r["mcs_per_s"]); acc[name][L].append(r["accepted"])
            print(rnd, name, L, round(r["mcs_per_s"], 1), r["accepted"], flush=True)
summary = {"cases": CASES, "rounds": ROUNDS, "trees": TREES}
for L, _ in CASES:
    o, n = res["old"][L], res["new"][L]
    ratios = [b / a for a, b in zip(o, n)]
    summary[str(L)] = {"old_mcs_per_s": o, "new_mcs_per_s": n, "old_median": statistics.median(o),
                       "new_median": statistics.median(n), "paired_ratio_median": statistics.median(ratios),
                       "paired_ratios": ratios, "accepted_identical": acc["old"][L] == acc["new"][L]}
    print(f"L={L}: old median {statistics.median(o):.1f} [{min(o):.1f}-{max(o):.1f}]  new median {statistics.median(n):.1f} "
          f"[{min(n):.1f}-{max(n):.1f}]  new/old paired ratio median {statistics.median(ratios):.3f} "
          f"[{min(ratios):.3f}-{max(ratios):.3f}]  accepted identical: {acc['old'][L] == acc['new'][L]}")
json.dump(summary, open(os.environ.get("OUT", "out/bench/before_after.json"), "w"), indent=1)
for p in procs.values():
    p.stdin.close(); p.wait()
