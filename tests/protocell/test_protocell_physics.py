"""Physics checks of the protocell model, with stated tolerances.

* an isolated early cell's target volume follows the actuation ramp exactly (78 → 156 in
  steps of 7.8 every 10 MCS, float32 as CompuCell3D stores it) and its volume follows the
  target within 10 px (one ramp step of lag, 7.8, plus thermal noise) and stays in [74, 160];
* two touching cells form an FPP link within the first 20 MCS and stay linked through
  two actuation cycles, the link's target distance being (L₁ + L₂)/2 + 1;
* a hand-crafted morphology keeps all its cells, every cell in one piece (4-connected) and
  the morphology one group connected by FPP links from the end of the first cycle (MCS 400)
  on, for T = 2 (default run) and T = 10 (slow).  Links form during the first ~250 MCS, when
  copies bring a cell's pixel next to another cell.  (Not by contact: J(Protocell, Protocell) = 200 > 2 J(Protocell, Medium),
  so neighbouring cells keep a film of Medium between them and the links hold them at
  (L₁ + L₂)/2 + 1);
* the vectorised steppables give a bit-identical run to the CompuCell3D per-cell loops.
"""
import math

import numpy as np
import pytest

from cpm.cells import LEN_TARGET, TARGET_VOLUME, VOLUME
from cpm.protocell.fastpath import count_disconnected

from pc_helpers import components, contact_edges, fpp_links, protocell_ids, run_with_probe


def expected_targets(n_steps):
    """The actuation ramp of an early cell at steps mcs = 0, 10, 20, ... (float32 storage)."""
    tv = np.float32(78.0)
    out = []
    for k in range(n_steps):
        mcs = 10 * k
        stage = (mcs // 100) % 4
        coeff = 1.0 if 1 <= stage <= 2 else -1.0
        tv = np.float32(min(max(float(tv) + coeff * 7.800000000000001, 78.0), 156.0))
        out.append(float(tv))
    return out


def test_isolated_cell_follows_the_actuation_ramp():
    def probe(s, mcs):
        sim = s._session.sim
        c = int(protocell_ids(sim)[0])
        return mcs, int(sim.cells.ci[c, VOLUME]), float(sim.cells.cp[c, TARGET_VOLUME])
    sim, stp, pr = run_with_probe("4" + "0" * 24, cycles=2, seed=11, probe_fn=probe)
    rows = np.array(pr.rows, dtype=float)
    mcs, vol, tv = rows[:, 0], rows[:, 1], rows[:, 2]
    assert tv.tolist() == expected_targets(len(rows))
    assert tv.min() == 78 and tv.max() == 156
    settled = mcs >= 50                              # the 11-pixel PIF square relaxes first
    assert np.abs(vol[settled] - tv[settled]).max() <= 10
    assert 74 <= vol[settled].min() and vol.max() <= 160
    for c in range(2):                               # each cycle reaches both ends of the ramp
        cyc = (mcs >= 400 * c + 50) & (mcs < 400 * (c + 1) + 50)
        assert vol[cyc].max() >= 150 and vol[cyc].min() <= 82


def test_two_touching_cells_link_and_stay_linked_through_actuation():
    def probe(s, mcs):
        sim = s._session.sim
        links = fpp_links(sim)
        cf = sim.cells.cf
        return mcs, [(a, b, l0, lam, md, (cf[a, LEN_TARGET] + cf[b, LEN_TARGET]) / 2 + 1) for a, b, l0, lam, md in links]
    sim, stp, pr = run_with_probe("4000050000000000000000000", cycles=2, seed=5, probe_fn=probe, every=10)
    ids = set(protocell_ids(sim).tolist())
    assert len(ids) == 2
    for mcs, links in pr.rows:
        if mcs < 20:
            continue
        assert len(links) == 1, f"MCS {mcs}: {links}"
        a, b, l0, lam, md, want = links[0]
        assert {a, b} == ids
        assert lam == 500 and md == 100
        assert l0 == pytest.approx(want, rel=1e-6)       # set by the link updater at this MCS (float32)
    targets = [r[1][0][2] for r in pr.rows if r[0] >= 20]
    assert max(targets) > 12 and min(targets) < 11.1     # 2√(156/π) + 1 ≈ 15.1, 2√(78/π) + 1 ≈ 11.0


def _connectivity_probe(s, mcs):
    sim = s._session.sim
    ids = protocell_ids(sim).tolist()
    by_contact = components(ids, contact_edges(sim))
    by_links = components(ids, [(a, b) for a, b, *_ in fpp_links(sim)])
    return mcs, len(ids), len(by_contact), len(by_links), count_disconnected(sim, 2)


def _check_connected(cycles, seed):
    sim, stp, pr = run_with_probe("4444444444544455555555555", cycles=cycles, seed=seed,
                                  probe_fn=_connectivity_probe, every=100)
    for mcs, n, n_contact, n_links, broken in pr.rows:
        assert n == 25, f"MCS {mcs}: {n} cells"
        assert broken == 0, f"MCS {mcs}: {broken} cells in more than one piece"
        if mcs >= 400:
            assert n_links == 1, f"MCS {mcs}: the morphology fell apart ({n_links} groups by FPP links)"
    return pr.rows


def test_hand_crafted_morphology_stays_connected_short():
    rows = _check_connected(cycles=2, seed=21)
    assert rows[-1][0] == 800


@pytest.mark.slow
def test_hand_crafted_morphology_stays_connected_T10():
    rows = _check_connected(cycles=10, seed=22)
    assert rows[-1][0] == 4000


def test_fast_path_is_bit_identical():
    """Vectorised steppables (cpm arrays) vs CompuCell3D per-cell loops: the same lattice at the end."""
    finals = []
    for vect in (True, False):
        sim, stp, pr = run_with_probe("5350305554554405444054044", cycles=1, seed=8, vectorised=vect)
        finals.append((sim.lattice.field.copy(), sim.cells.cp.copy(), sim.cells.cf.copy(), fpp_links(sim),
                       np.asarray(stp[-1].final)))
    a, b = finals
    assert np.array_equal(a[0], b[0])
    assert np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
    assert a[3] == b[3]
    assert np.allclose(a[4], b[4], rtol=0, atol=1e-9)   # recorded positions: summation order differs
