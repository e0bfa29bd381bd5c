"""ContactOrientation: the angular contact terms f(α, θ) between the copied pixel's neighbours
(cpm/energy/contact_orientation.py).

No total energy exists (each pair is priced at the copied pixel with the cells' current
COMs), so ΔE is compared with a recomputation of CompuCell3D's loop: COMs before from the
tracker, the "after" COMs from the cells' pixels (minimum image on periodic axes), angles by
numpy, clusters and one-pixel cells as CompuCell3D; 2D and 3D, NoFlux and periodic, the default
α|cos θ| and an <AngularTerm> expression."""
import math

import numpy as np
import pytest

from cc3dml.plugins.contact_orientation import ContactOrientationParams
from cpm.cells import CLUSTER, VOLUME
from cpm.energy.contact_orientation import compile_angular
from cpm.neighbors import offsets as neighbor_offsets
from tests.energy.com_terms_scene import GEOM_IDS, GEOMS, column, copies, scene, term, unwrapped


def _angle(a, b):
    p = float(a @ a) * float(b @ b)
    if p <= 0:
        return 0.0
    return math.acos(max(-1.0, min(1.0, float(a @ b) / math.sqrt(p))))


def reference(sim, co, f, tgt, new, old):
    lat, ci = sim.lattice, sim.cells.ci
    p = np.array(lat.coords(tgt), dtype=float)
    com = {c: np.array(sim.com(c)) for c in set(lat.field.tolist()) if c}

    def g(c, centre):
        return f(co.data[c, 3], _angle(p - centre, co.data[c, :3]))

    old_after = None
    if old:
        old_after = com[old] if ci[old, VOLUME] <= 1 else unwrapped(sim, old, lose=tgt).mean(axis=0)
    new_after = unwrapped(sim, new, gain=tgt).mean(axis=0) if new else None
    e = 0.0
    x, y, z = (int(v) for v in p)
    for dx, dy, dz in neighbor_offsets(co.params.neighbor_order, lat.dims, lat.periodic_arr):
        q = []
        for v, d, n, per in zip((x, y, z), (dx, dy, dz), lat.dims, lat.periodic_arr):
            w = v + int(d)
            if per:
                w %= int(n)
            elif not 0 <= w < n:
                break
            q.append(w)
        if len(q) < 3:
            continue
        n = int(lat.field[lat.index(*q)])
        if n == 0:
            continue
        if n != old and old:
            t_old = g(old, com[old]) if ci[old, VOLUME] > 1 else 0.0
            if ci[n, CLUSTER] != ci[old, CLUSTER]:
                e -= t_old + g(n, com[n])
        if n != new and new:
            cn = old_after if n == old else com[n]
            if ci[n, CLUSTER] != ci[new, CLUSTER]:
                e += g(new, new_after) + g(n, cn)
    return e


LAWS = {"default": (None, {}, lambda a, th: a * abs(math.cos(th))),
        "expression": ("Alpha*cos(Theta)^2 + b*Theta", {"b": 0.25},
                       lambda a, th: a * math.cos(th) ** 2 + 0.25 * th)}


@pytest.mark.parametrize("law", list(LAWS))
@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
def test_delta_is_the_change_of_the_angular_contact_terms(geom, law):
    text, variables, f = LAWS[law]
    sim = scene(*geom, co=ContactOrientationParams(neighbor_order=2, angular_expression=text,
                                                   angular_variables=variables))
    co, col = term(sim, "ContactOrientation"), column(sim, "ContactOrientation")
    assert int(co.law[3][0]) == (text is not None)
    rs = np.random.RandomState(17)
    nonzero = 0
    for tgt, new, old in copies(sim, rs, 150):
        _, per = sim.delta_energy(tgt, new)
        exp = reference(sim, co, f, tgt, new, old)
        assert per[col] == pytest.approx(exp, rel=1e-9, abs=1e-9), (tgt, new, old)
        nonzero += exp != 0
        if rs.rand() < 0.5:
            sim.set_pixels([tgt], new)
    assert nonzero > 50


def test_hand_computed_pair_and_the_zero_vector():
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False, co=ContactOrientationParams(neighbor_order=1))
    co, col = term(sim, "ContactOrientation"), column(sim, "ContactOrientation")
    a = sim.create_cell(1)
    b = sim.create_cell(2)
    sim.set_pixels(sim.lattice.box_indices(2, 4, 4, 6, 0, 0), a)     # COM (3, 5)
    sim.set_pixels(sim.lattice.box_indices(5, 7, 4, 6, 0, 0), b)     # COM (6, 5)
    co.data[a] = (1.0, 0.0, 0.0, 2.0)
    co.data[b] = (0.0, 1.0, 0.0, 3.0)
    # b's pixel (5, 5) copied from a: its only foreign first neighbour after the copy is b's (6, 5)
    # (a's (4, 5) is a itself; (5, 4), (5, 6) are b's).  Removed pairs (old b with a's (4, 5)):
    # −[f(3, ∠((5,5)−(6,5), y)) + f(2, ∠((5,5)−(3,5), x))] = −[3·|cos 90°| + 2·|cos 0°|] = −2.
    # Added pairs (new a with b at (6, 5), (5, 4), (5, 6)): a's COM after = (3.2, 5), b's after
    # (b loses (5, 5)) = (6.125, 5): f(2, ∠((1.8, 0), x)) = 2 each; b's terms 3|cos θ| with
    # r = (−1.125, 0): 0 each.  ΔE = −2 + 3·2 = 4.
    _, per = sim.delta_energy(int(sim.lattice.index(5, 5, 0)), a)
    assert per[col] == pytest.approx(4.0, abs=1e-12)
    # a zero orientation vector: θ = 0 (ROOT's Angle), f = α
    co.data[b, :3] = 0.0
    assert co.angular(3.0, 0.0) == 3.0
    _, per = sim.delta_energy(int(sim.lattice.index(5, 5, 0)), a)
    assert per[col] == pytest.approx(-2.0 - 3.0 + 3 * 2.0 + 3 * 3.0, abs=1e-12)
    # one cluster: no pair between a and b counts
    sim.cells.ci[b, CLUSTER] = sim.cells.ci[a, CLUSTER]
    _, per = sim.delta_energy(int(sim.lattice.index(5, 5, 0)), a)
    assert per[col] == 0.0


def test_facade_and_parse(tmp_path):
    from cc3dml.parse import load_model
    from steppables.facades import of
    sim = scene((20, 19, 1), ("NoFlux",) * 3, fill=False)
    f = of(term(sim, "ContactOrientation"))
    c = sim.create_cell(1)
    f.setOriantationVector(c, 1.0, 2.0, 3.0)
    f.setAlpha(c, 0.5)
    assert list(f.getOriantationVector(c)) == [1.0, 2.0, 3.0] and f.getAlpha(c) == 0.5

    xml = tmp_path / "m.xml"
    xml.write_text('<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/></Potts><Plugin Name="CellType">'
                   '<CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>'
                   '<Plugin Name="CenterOfMass"/><Plugin Name="ContactOrientation">'
                   '<Energy Type1="Medium" Type2="Cell">10</Energy><NeighborOrder>3</NeighborOrder>'
                   '<AngularTerm><Variable Name="k" Value="2"/><Expression>k*Alpha*sin(Theta)</Expression>'
                   '</AngularTerm></Plugin></CompuCell3D>')
    m = load_model(str(xml))
    p = m.plugin("ContactOrientation").params
    assert (p.neighbor_order, p.angular_expression, p.angular_variables) == (3, "k*Alpha*sin(Theta)", {"k": 2.0})
    assert any("never reads" in w for w in m.warnings)
    law = compile_angular(p.angular_expression, p.angular_variables)
    from cpm.kernels.expr import evaluate
    assert evaluate(law[0], law[1], law[2], law[2], 1.5, 0.5, 0.0) == pytest.approx(2 * 1.5 * math.sin(0.5))
