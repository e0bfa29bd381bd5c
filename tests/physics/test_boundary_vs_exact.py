"""The boundary sampler is the same Markov chain in distribution as the exact one.

Cellsort-like scene (36 cells of 5×5 on a 60×60 NoFlux lattice, Volume + Surface +
Contact, NeighborOrder 2, T = 10).  Per run (one seed) we measure, over 50 MCS after
10 warm-up MCS: accepted copies per MCS, energy-evaluated attempts per MCS (attempts
that land across a cell boundary), mean cell volume, s.d. of cell volume and mean
cell surface at the end.  Runs are independent, so for each statistic the difference
of the two samplers' means over K = 8 seeds each is compared with its standard error
sqrt(s_e²/K + s_b²/K): we require |diff| < 4 standard errors (a false alarm has
probability ≈ 6e-5 per statistic if the chains agree).
"""
import numpy as np

from cpm.cells import SURFACE, VOLUME
from cpm.simulation import Simulation
from tests.helpers import contact, make_model, surface, volume

K = 8
WARM, MEASURE = 10, 50


def run_once(sampler, seed):
    model = make_model((60, 60, 1), ("NoFlux", "NoFlux", "NoFlux"),
                       [volume("global", target=25, lam=2.0), surface("global", target=20, lam=0.5),
                        contact(neighbor_order=2, seed=5)], neighbor_order=2, temperature=10.0)
    sim = Simulation(model, sampler=sampler, seed=seed)
    rs = np.random.RandomState(0)          # same initial configuration for every run
    for i in range(6):
        for j in range(6):
            cid = sim.create_cell(int(rs.randint(1, 3)))
            x0, y0 = 15 + 5 * i, 15 + 5 * j
            sim.set_pixels(sim.lattice.box_indices(x0, x0 + 4, y0, y0 + 4, 0, 0), cid)
    for _ in range(WARM):
        sim.sweep()
    acc, ev = 0, 0
    for _ in range(MEASURE):
        st = sim.sweep()
        acc += st.accepted
        ev += st.evaluated
    ids = sim.cells.alive_ids()
    V = sim.cells.ci[ids, VOLUME]
    S = sim.cells.ci[ids, SURFACE]
    return dict(accepted=acc / MEASURE, evaluated=ev / MEASURE, vol_mean=V.mean(), vol_sd=V.std(),
                surf_mean=S.mean())


def test_boundary_sampler_matches_exact_in_distribution():
    ex = [run_once("exact", 1000 + s) for s in range(K)]
    bd = [run_once("boundary", 2000 + s) for s in range(K)]
    report = []
    for key in ex[0]:
        a = np.array([r[key] for r in ex])
        b = np.array([r[key] for r in bd])
        se = np.sqrt(a.var(ddof=1) / K + b.var(ddof=1) / K)
        z = (b.mean() - a.mean()) / se if se > 0 else 0.0
        report.append(f"{key}: exact {a.mean():.3f} boundary {b.mean():.3f} z {z:+.2f}")
        assert abs(z) < 4.0, "\n".join(report)
    assert np.mean([r["accepted"] for r in ex]) > 50       # the scene really moves
