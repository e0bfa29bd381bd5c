"""Cell division from steppables (MitosisSteppableBase), CompuCell3D's rules:
the split plane passes through the centre of mass; the child is a new cell whose type,
targetVolume and lambdaVolume the default update_attributes copies from the parent;
the position flag picks the side; periodic cells divide through their real centre."""
import numpy as np
import pytest

from cpm.cells import CLUSTER, TYPE
from cpm.simulation import Simulation
from steppables import MitosisSteppableBase, run_steppables
from tests.helpers import contact, make_model, volume


class Divider(MitosisSteppableBase):
    def __init__(self, body, flag=None):
        MitosisSteppableBase.__init__(self, frequency=1)
        self.body = body
        self.updates = []
        if flag is not None:
            self.set_parent_child_position_flag(flag)

    def start(self):
        self.body(self)

    def update_attributes(self):
        self.updates.append((self.parent_cell.id, self.child_cell.id))
        MitosisSteppableBase.update_attributes(self)


def box_sim(dims, box, boundary=("NoFlux",) * 3, type_id=2, seed=5):
    """One cell of type ``type_id`` filling box = (x0, x1, y0, y1, z0, z1) (inclusive)."""
    sim = Simulation(make_model(dims=dims, boundary=boundary, plugins=[volume(), contact()]), sampler="exact",
                     seed=seed)
    cid = sim.create_cell(type_id)
    sim.set_pixels(sim.lattice.box_indices(*box), cid)
    return sim, cid


def pixels(sim, cid):
    return {tuple(int(v) for v in sim.lattice.coords(i)) for i in np.flatnonzero(sim.lattice.field == cid)}


def run_body(sim, body, flag=None):
    st = Divider(body, flag)
    run_steppables(sim, [st], steps=1)
    return st


def test_vector_division_splits_at_the_centre_and_copies_attributes():
    sim, cid = box_sim((24, 20, 1), (4, 13, 5, 10, 0, 0))          # 10 x 6, centre x = 8.5
    got = {}

    def body(s):
        cell = s.fetch_cell_by_id(cid)
        cell.targetVolume, cell.lambdaVolume = 33.0, 4.0
        assert s.divide_cell_orientation_vector_based(cell, 1, 0, 0)
        got["child"] = s.child_cell.id
        assert s.parent_cell.id == cid and s.parentCell is s.parent_cell
        assert (s.child_cell.type, s.child_cell.targetVolume, s.child_cell.lambdaVolume) == (2, 33.0, 4.0)
        assert s.child_cell.volume + s.parent_cell.volume == 60

    st = run_body(sim, body, flag=1)      # positive flag: the child takes the side n·(p - c) <= 0
    child = got["child"]
    assert st.updates == [(cid, child)]
    assert child == cid + 1 and sim.cells.ci[child, CLUSTER] != sim.cells.ci[cid, CLUSTER]
    assert sim.cells.ci[child, TYPE] == 2


@pytest.mark.parametrize("flag,child_side", [(1, "low"), (-1, "high")])
def test_position_flag_picks_the_childs_side(flag, child_side):
    sim, cid = box_sim((24, 20, 1), (4, 13, 5, 10, 0, 0))
    seen = {}

    def body(s):
        s.divide_cell_orientation_vector_based(s.fetch_cell_by_id(cid), 1, 0, 0)
        seen["child"] = pixels(s._session.sim, s.child_cell.id)
        seen["parent"] = pixels(s._session.sim, cid)

    run_body(sim, body, flag=flag)
    low = {(x, y, 0) for x in range(4, 9) for y in range(5, 11)}      # x <= 8.5
    high = {(x, y, 0) for x in range(9, 14) for y in range(5, 11)}
    assert seen["child"] == (low if child_side == "low" else high)
    assert seen["parent"] == (high if child_side == "low" else low)


def test_major_axis_division_of_a_tilted_2d_cell_is_lengthwise():
    sim = Simulation(make_model(dims=(30, 30, 1), plugins=[volume(), contact()]), sampler="exact", seed=2)
    cid = sim.create_cell(1)
    idx = {sim.lattice.index(3 + t + a, 5 + t // 2 + b, 0) for t in range(16) for a in range(3) for b in range(3)}
    sim.set_pixels(sorted(idx), cid)
    seen = {}

    def body(s):
        assert s.divide_cell_along_major_axis(s.fetch_cell_by_id(cid))
        seen["c"] = np.array(sorted(pixels(s._session.sim, s.child_cell.id)), dtype=float)
        seen["p"] = np.array(sorted(pixels(s._session.sim, cid)), dtype=float)

    run_body(sim, body, flag=1)
    d = np.array([1.0, 0.5, 0.0]) / np.linalg.norm([1.0, 0.5])
    sc, sp = seen["c"] @ d, seen["p"] @ d
    assert abs(sc.mean() - sp.mean()) < 1.5 and np.ptp(sc) > 12 and np.ptp(sp) > 12


def test_major_and_minor_axis_divisions_of_an_axis_aligned_cell():
    # CompuCell3D's branch for a diagonal 2D tensor (Ixy == 0) returns the long axis itself as the
    # plane normal, so "along the major axis" cuts an axis-aligned rod across (a tilted rod: lengthwise)
    for method, halves in (("divide_cell_along_major_axis", "x"), ("divide_cell_along_minor_axis", "y")):
        sim, cid = box_sim((24, 20, 1), (2, 13, 6, 9, 0, 0))       # 12 x 4: long along x
        seen = {}

        def body(s):
            assert getattr(s, method)(s.fetch_cell_by_id(cid))
            seen["c"] = pixels(s._session.sim, s.child_cell.id)
            seen["p"] = pixels(s._session.sim, cid)

        run_body(sim, body, flag=1)
        xs = {p[0] for p in seen["c"]}
        ys = {p[1] for p in seen["c"]}
        if halves == "x":
            assert len(seen["c"]) == len(seen["p"]) == 24
            assert (xs == set(range(2, 8)) and ys == set(range(6, 10))) or \
                   (xs == set(range(8, 14)) and ys == set(range(6, 10)))
        else:
            assert len(seen["c"]) == len(seen["p"]) == 24
            assert xs == set(range(2, 14)) and len(ys) == 2


def test_periodic_cell_divides_through_its_real_centre():
    # 8 x 4 cell wrapping around x: columns 28..31 and 0..3 of a 32-wide periodic lattice
    sim = Simulation(make_model(dims=(32, 16, 1), boundary=("Periodic", "NoFlux", "NoFlux"),
                                plugins=[volume(), contact()]), sampler="exact", seed=2)
    cid = sim.create_cell(1)
    idx = [sim.lattice.index(x, y, 0) for x in list(range(28, 32)) + list(range(0, 4)) for y in range(6, 10)]
    sim.set_pixels(idx, cid)
    seen = {}

    def body(s):
        assert s.divide_cell_orientation_vector_based(s.fetch_cell_by_id(cid), 1, 0, 0)
        seen["c"] = pixels(s._session.sim, s.child_cell.id)

    run_body(sim, body, flag=1)
    xs = {p[0] for p in seen["c"]}
    assert xs in ({28, 29, 30, 31}, {0, 1, 2, 3})        # one contiguous half, not a stripe across x = 16
    assert len(seen["c"]) == 16


def test_3d_axis_aligned_box_is_not_divided_along_an_axis_as_in_compucell3d():
    # a box's inertia tensor is diagonal: CompuCell3D's eigenvectors (normalised with y = 1) then
    # have 0/0 components, it returns zero vectors and does not divide
    sim, cid = box_sim((16, 10, 10), (2, 9, 3, 6, 3, 6))      # 8 x 4 x 4
    seen = {}

    def body(s):
        v = s.mitosisSteppable.getOrientationVectorsMitosis(s.fetch_cell_by_id(cid))
        seen["minor"] = v.semiminorVec.copy()
        seen["done"] = s.divide_cell_along_major_axis(s.fetch_cell_by_id(cid))
        seen["n"] = len(s.cell_list)

    st = run_body(sim, body, flag=1)
    assert seen["done"] is False and seen["n"] == 1 and st.updates == []
    assert np.all(seen["minor"] == 0.0)


def test_3d_division_of_a_tilted_cell():
    sim = Simulation(make_model(dims=(20, 20, 20), plugins=[volume(), contact()]), sampler="exact", seed=2)
    cid = sim.create_cell(1)
    # a rod along d = (1, 0.5, 0.3), 2 x 2 x 2 thick (no symmetry plane through an axis, so
    # CompuCell3D's y = 1 eigenvector formula is defined)
    idx = [sim.lattice.index(2 + t + a, 4 + int(0.5 * t) + b, 5 + int(0.3 * t) + c) for t in range(14)
           for a in range(2) for b in range(2) for c in range(2)]
    sim.set_pixels(sorted(set(idx)), cid)
    n0 = int((sim.lattice.field == cid).sum())
    seen = {}

    def body(s):
        seen["done"] = s.divide_cell_along_major_axis(s.fetch_cell_by_id(cid))
        if seen["done"]:
            seen["c"] = pixels(s._session.sim, s.child_cell.id)
            seen["p"] = pixels(s._session.sim, cid)

    run_body(sim, body, flag=1)
    assert seen["done"]
    assert len(seen["c"]) + len(seen["p"]) == n0
    assert abs(len(seen["c"]) - len(seen["p"])) <= 0.2 * n0
    d = np.array([1.0, 0.5, 0.3]) / np.linalg.norm([1.0, 0.5, 0.3])
    sc = np.array(sorted(seen["c"])) @ d
    sp = np.array(sorted(seen["p"])) @ d
    # the cleavage plane contains the major axis: both halves run the rod's length
    assert abs(sc.mean() - sp.mean()) < 1.5 and sc.max() - sc.min() > 12 and sp.max() - sp.min() > 12


def test_random_orientation_is_reproducible_for_a_seed_and_conserves_pixels():
    results = []
    for _ in range(2):
        sim, cid = box_sim((30, 30, 1), (5, 20, 5, 20, 0, 0), seed=11)
        seen = {}

        def body(s):
            assert s.divide_cell_random_orientation(s.fetch_cell_by_id(cid))
            seen["c"] = pixels(s._session.sim, s.child_cell.id)
            seen["p"] = pixels(s._session.sim, cid)

        run_body(sim, body)
        assert len(seen["c"]) + len(seen["p"]) == 256 and seen["c"] and seen["p"]
        results.append(seen["c"])
    assert results[0] == results[1]


def test_zero_vector_is_refused():
    # (cluster divisions: tests/steppables/test_cluster_mitosis.py)
    sim, cid = box_sim((24, 20, 1), (4, 13, 5, 10, 0, 0))

    def body(s):
        assert s.divide_cell_orientation_vector_based(s.fetch_cell_by_id(cid), 0, 0, 0) is False
        assert len(s.cell_list) == 1

    run_body(sim, body)


def test_bundled_mitosis_model_grows_a_colony(tmp_path):
    import json
    import subprocess
    import sys
    from pathlib import Path
    proj = Path(__file__).resolve().parents[2] / "models" / "mitosis" / "mitosis.cc3d"
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "run", str(proj), "--steps", "301", "--seed", "3",
                        "--out", str(tmp_path), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    counts = json.loads((tmp_path / "return_object.json").read_text())["cell_counts"]
    n = [c for _, c in counts]
    assert n[0] == 9 and n == sorted(n)           # cells only divide here (none is squeezed out)
    assert n[-1] >= 2 * n[0]                      # each cell reaches 50 pixels by MCS ~250 and divides
