"""OrientedGrowth: ΔE = e_new − e_old, e_c = Penalty + (d − w)²/Falloff beyond the width w of
the cell's elongation axis (cpm/energy/oriented_growth.py).

The term has no total energy (ΔE prices the copied pixel only, against the current COM), so
ΔE is compared with a plain recomputation of CompuCell3D's formula on the tracked COM, in
CompuCell3D's float arithmetic (numpy float32), on 2D and 3D lattices, NoFlux and periodic.
CompuCell3D's own trace of its OrientedGrowthDemo (cc3d/tests/plugin_test_suite, 938 attempts,
271 with a non-zero OrientedGrowth column) passes ``cpm run`` TestRun; it is not among the
recorded scenes the suite ships.
"""
import math

import numpy as np
import pytest

from cc3dml.plugins.oriented_growth import OrientedGrowthParams
from cpm.energy.oriented_growth import ENABLED, EX, EY, WIDTH
from tests.energy.com_terms_scene import GEOM_IDS, GEOMS, column, copies, scene, term

F32 = np.float32


def _e(sim, og, c, tgt, is_new):
    """(Penalty, (d − w)²/Falloff) of CompuCell3D's changeEnergy branch for cell c and pixel
    tgt, or None inside the width."""
    d = og.data[c]
    if c == 0 or d[ENABLED] == 0:
        return None
    x, y, _ = (int(v) for v in sim.lattice.coords(tgt))
    cx, cy, _ = sim.com(c)
    vx, vy = F32(cx - x), F32(cy - y)
    dot = abs(vx * d[EY] + vy * (d[EX] * F32(-1)))
    w = F32(int(d[WIDTH])) if is_new else d[WIDTH]
    if dot > w:
        off = float(dot - w)
        return og.consts[0], off * off / og.consts[1]
    return None


def reference(sim, og, tgt, new, old):
    """ΔE accumulated as CompuCell3D: e −= Penalty; e −= q_old; e += Penalty; e += q_new."""
    e = 0.0
    if (r := _e(sim, og, old, tgt, False)) is not None:
        e -= r[0]
        e -= r[1]
    if (r := _e(sim, og, new, tgt, True)) is not None:
        e += r[0]
        e += r[1]
    return e


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
def test_delta_is_the_penalty_beyond_the_axis_width(geom):
    sim = scene(*geom)
    og, col = term(sim, "OrientedGrowth"), column(sim, "OrientedGrowth")
    rs = np.random.RandomState(11)
    nonzero = 0
    for tgt, new, old in copies(sim, rs, 200):
        _, per = sim.delta_energy(tgt, new)
        exp = reference(sim, og, tgt, new, old)
        assert per[col] == exp, (tgt, new, old)          # same operations: bit for bit
        nonzero += exp != 0
        if rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert nonzero > 40


def test_hand_computed_and_the_new_cells_integer_width():
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False,
                og=OrientedGrowthParams(penalty=999.0, falloff=2.0))
    og, col = term(sim, "OrientedGrowth"), column(sim, "OrientedGrowth")
    c = sim.create_cell(1)
    sim.set_pixels(sim.lattice.box_indices(4, 6, 4, 6, 0, 0), c)      # COM (5, 5)
    og.set_axis(c, 2.0, 0.0)                                            # axis x: distance = |y − 5|
    og.set_width(c, 2.7)
    og.set_enabled(c, True)
    assert (og.data[c, EX], og.data[c, EY]) == (1.0, 0.0)
    # gaining (5, 8): d = 3 > int(2.7) = 2 -> 999 + 1²/2 (the new cell's width is truncated)
    _, per = sim.delta_energy(int(sim.lattice.index(5, 8, 0)), c)
    assert per[col] == 999.0 + 0.5
    # gaining (5, 7): d = 2, not beyond the truncated width 2
    _, per = sim.delta_energy(int(sim.lattice.index(5, 7, 0)), c)
    assert per[col] == 0.0
    # a second cell loses (5, 8) to c: the old branch keeps the float width 2.7
    c2 = sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(4, 6, 8, 10, 0, 0), c2)     # COM (5, 9)
    og.set_axis(c2, 1.0, 0.0)
    og.set_width(c2, 0.5)
    og.set_enabled(c2, True)
    # old c2 loses (5, 8): d = 1 > 0.5 -> −(999 + 0.5²/2); new c gains it: +999.5
    _, per = sim.delta_energy(int(sim.lattice.index(5, 8, 0)), c)
    off = float(F32(1.0) - F32(0.5))
    assert per[col] == (((0.0 - 999.0) - off * off / 2.0) + 999.0) + 0.5
    # disabled cells and Medium contribute nothing
    og.set_enabled(c, False)
    og.set_enabled(c2, False)
    _, per = sim.delta_energy(int(sim.lattice.index(5, 8, 0)), c)
    assert per[col] == 0.0


def test_facade_normalises_in_float_and_a_zero_axis_disables():
    from steppables.facades import of
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False)
    og = term(sim, "OrientedGrowth")
    f = of(og)
    c = sim.create_cell(1)
    f.setElongationAxis(c, math.cos(math.pi / 3), math.sin(math.pi / 3))
    f.setConstraintWidth(c, 2.0)
    f.setElongationEnabled(c, True)
    ex, ey = F32(math.cos(math.pi / 3)), F32(math.sin(math.pi / 3))
    mag = F32(math.sqrt(float(ex) ** 2 + float(ey) ** 2))
    assert f.getElongationAxis_X(c) == float(ex / mag) and f.getElongationAxis_Y(c) == float(ey / mag)
    assert f.getElongationEnabled(c) is True and f.getConstraintWidth(c) == 2.0
    f.setElongationAxis(c, 0.0, 0.0)                 # CompuCell3D: magnitude 0 disables, axis kept
    assert f.getElongationEnabled(c) is False and f.getElongationAxis_X(c) == float(ex / mag)
    # the cell table grows: the data grow with it (new cells start disabled, zero axis)
    for _ in range(sim.cells.capacity + 1):
        last = sim.create_cell(1)
    assert og.data.shape[0] >= sim.cells.capacity and not f.getElongationEnabled(last)
    assert f.getElongationEnabled(c) is False and f.getConstraintWidth(c) == 2.0


def test_parse_defaults_and_values(tmp_path):
    from cc3dml.parse import load_model
    xml = tmp_path / "m.xml"
    body = ('<Plugin Name="CenterOfMass"/><Plugin Name="OrientedGrowth"><Penalty>999</Penalty>'
            '<Falloff>2</Falloff></Plugin>')
    xml.write_text(f'<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/></Potts><Plugin Name="CellType">'
                   f'<CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>'
                   f'{body}</CompuCell3D>')
    p = load_model(str(xml)).plugin("OrientedGrowth").params
    assert (p.penalty, p.falloff) == (999.0, 2.0)
    xml.write_text(xml.read_text().replace("<Penalty>999</Penalty><Falloff>2</Falloff>", ""))
    p = load_model(str(xml)).plugin("OrientedGrowth").params
    assert (p.penalty, p.falloff) == (99999.0, 1.0)
