"""BoxWatcher: CompuCell3D's bounding box of the non-frozen cells with margins, recomputed at
start and every MCS it is due (cpm/box_watcher.py); under MetropolisAlgorithm Fast it changes
no copy attempt (CompuCell3D's metropolisFast ignores it)."""
import numpy as np
import pytest

from cpm.box_watcher import bounding_box


def _grid(dims, boxes, types=None):
    g = np.zeros(dims, dtype=np.int32)
    for cid, (lo, hi) in boxes.items():
        g[lo[0]:hi[0] + 1, lo[1]:hi[1] + 1, lo[2]:hi[2] + 1] = cid
    t = np.zeros(16, dtype=np.int64)
    for cid, ty in (types or {}).items():
        t[cid] = ty
    return g, t


def test_margins_clip_at_the_lattice_and_the_upper_bound_is_exclusive():
    g, t = _grid((50, 40, 1), {1: ((10, 12, 0), (20, 30, 0))}, {1: 1})
    frozen = np.zeros(4, dtype=np.uint8)
    assert bounding_box(g, t, frozen, (0, 0, 0)) == ((10, 12, 0), (21, 31, 1))
    assert bounding_box(g, t, frozen, (5, 5, 5)) == ((5, 7, 0), (26, 36, 1))
    # lo − m <= 0 -> 0; hi + m >= dim − 1 -> dim (CompuCell3D's comparisons)
    assert bounding_box(g, t, frozen, (10, 9, 0)) == ((0, 3, 0), (31, 40, 1))
    # x: 20 + 28 = 48 < 49 -> 48 + 1; y: 30 + 8 = 38 < 39 -> 39; 30 + 9 = 39 -> dim
    assert bounding_box(g, t, frozen, (28, 8, 0)) == ((0, 4, 0), (49, 39, 1))
    assert bounding_box(g, t, frozen, (29, 9, 0)) == ((0, 3, 0), (50, 40, 1))


def test_frozen_cells_and_medium_do_not_count_and_an_empty_scan_is_the_lattice():
    g, t = _grid((30, 30, 6), {1: ((2, 2, 1), (4, 4, 2)), 2: ((20, 21, 3), (25, 27, 5))}, {1: 3, 2: 1})
    frozen = np.array([0, 0, 0, 1], dtype=np.uint8)            # type 3 frozen: cell 1 ignored
    assert bounding_box(g, t, frozen, (1, 1, 1)) == ((19, 20, 2), (27, 29, 6))
    frozen[1] = 1                                              # every cell frozen: lo/hi swapped
    assert bounding_box(g, t, frozen, (0, 0, 0)) == ((0, 0, 0), (30, 30, 6))


def test_steppable_runs_every_mcs_and_changes_no_copy(tmp_path):
    from cc3dml.parse import load_model
    from cpm.simulation import Simulation
    body = ('<Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>'
            '<Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy>'
            '<Energy Type1="A" Type2="A">2</Energy><Energy Type1="A" Type2="Medium">12</Energy></Plugin>'
            '<Steppable Type="UniformInitializer"><Region><BoxMin x="10" y="12" z="0"/>'
            '<BoxMax x="20" y="22" z="1"/><Gap>0</Gap><Width>5</Width><Types>A</Types></Region></Steppable>')
    watcher = '<Steppable Type="BoxWatcher"><XMargin>2</XMargin><YMargin>3</YMargin><ZMargin>1</ZMargin></Steppable>'

    def sim_of(extra):
        xml = tmp_path / "m.xml"
        xml.write_text('<CompuCell3D><Potts><Dimensions x="40" y="40" z="1"/><Temperature>10</Temperature>'
                       '<NeighborOrder>2</NeighborOrder></Potts><Plugin Name="CellType">'
                       '<CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>'
                       f'{body}{extra}</CompuCell3D>')
        s = Simulation(load_model(str(xml)), sampler="exact", seed=5)
        s.initialize()
        return s
    ref, sim = sim_of(""), sim_of(watcher)
    bw = sim.box_watcher
    assert ref.box_watcher is None and bw in sim.solvers and bw.margins == (2, 3, 1)
    # cells at x 10..19, y 12..21 (BoxMax exclusive): lo − m, hi + m + 1
    assert (bw.min_coordinates, bw.max_coordinates) == ((8, 9, 0), (22, 25, 1))   # at start
    for _ in range(5):
        ref.sweep()
        sim.sweep()
        ref.mcs += 1
        sim.mcs += 1
        g = sim.lattice.grid
        xs, ys, _ = np.nonzero(g)
        assert bw.min_coordinates[:2] == (max(xs.min() - 2, 0), max(ys.min() - 3, 0))
        assert bw.max_coordinates[:2] == (xs.max() + 3, ys.max() + 4)
    assert np.array_equal(ref.lattice.field, sim.lattice.field)
