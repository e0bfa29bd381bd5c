"""ContactLocalFlex (CompuCell3D's per-neighbour contact energies) on the pair template.

1. ΔE equals E(after) − E(before) (E from the lattice and the entries) in 2D and 3D, NoFlux and
   periodic, while entries hold their type-table values (then every pair's J is symmetric and
   CompuCell3D's ΔE is an exact difference).
2. With entries changed through the plugin API: after every copy the kernel's NeighborTracker
   counts equal the common surfaces recounted from the lattice, the entries equal a Python
   replay of CompuCell3D's update rule (only the copy's new and old cell re-synchronised;
   new neighbours get the type table's value; other entries keep theirs), and ΔE equals
   CompuCell3D's changeEnergy evaluated in Python from those entries.
"""
import zlib

import numpy as np
import pytest

from cpm.cells import CLUSTER, TYPE
from cpm.energy.base import neighbor_pairs
from cpm.model.spec import ContactParams, PluginSpec
from cpm.neighbors import offsets as neighbor_offsets
from cpm.simulation import Simulation
from steppables.facades import of
from tests.energy.test_delta_matches_total import GEOMS, _check
from tests.helpers import _random_table, fill_random_cells, make_model, random_copy, volume

GEOM_IDS = [f"{'3D' if g[0][2] > 1 else '2D'}-{'-'.join(b[0] for b in g[1])}" for g in GEOMS]


def clf(n_types=3, neighbor_order=1, weight=False, seed=4):
    return PluginSpec("ContactLocalFlex", ContactParams(energies=_random_table(n_types, seed),
                                                        neighbor_order=neighbor_order, weight_by_distance=weight))


def _sim(geom, plugins, seed_name, clusters):
    dims, bnd = geom
    sim = Simulation(make_model(dims, bnd, plugins, neighbor_order=2), sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=10, seed=zlib.crc32(seed_name.encode()) % 1000, block=3, clusters=clusters)
    return sim


def _term(sim):
    return next(t for t in sim.terms if t.name == "ContactLocalFlex")


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
@pytest.mark.parametrize("case", ["NO1", "NO3-weighted-clusters", "with-volume-NO2"])
def test_delta_energy_equals_total_difference(case, geom):
    plugins = {"NO1": [clf()], "NO3-weighted-clusters": [clf(neighbor_order=3, weight=True)],
               "with-volume-NO2": [volume("by_cell"), clf(neighbor_order=2)]}[case]
    sim = _sim(geom, plugins, case, clusters=(case == "NO3-weighted-clusters"))
    _check(sim, np.random.RandomState(11))


def _common_surfaces(sim):
    """{(cell, neighbour): first-order face count} recounted from the lattice (cells only as owners)."""
    lat = sim.lattice
    off = neighbor_offsets(1, lat.dims).astype(np.int64)
    a, b, _ = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, off)
    m = (a != b) & (a != 0)
    out = {}
    for x, y in zip(a[m].tolist(), b[m].tolist()):
        out[(x, y)] = out.get((x, y), 0) + 1
    return out


def _tracked(term, ids):
    return {(c, int(term.tn[c, i])): int(term.ta[c, i]) for c in ids for i in range(int(term.tcnt[c]))}


def _cc3d_delta(sim, term, tgt, new):
    """CompuCell3D's ContactLocalFlexPlugin::changeEnergy, in Python, from the current entries."""
    lat = sim.lattice
    ci = sim.cells.ci
    old = int(lat.field[tgt])
    x, y, z = (int(v) for v in lat.coords(tgt))
    e = 0.0
    for k, (dx, dy, dz) in enumerate(term.off):
        q = []
        for c, d, n, per in zip((x, y, z), (dx, dy, dz), lat.dims, lat.periodic_arr):
            c2 = c + int(d)
            if per:
                c2 %= n
            elif not 0 <= c2 < n:
                break
            q.append(c2)
        if len(q) < 3:
            continue
        s = int(lat.field[lat.index(*q)])
        for cell, sign in ((old, -1.0), (new, 1.0)):
            if s == cell:
                continue
            if s != 0 and cell != 0 and ci[s, CLUSTER] == ci[cell, CLUSTER]:
                continue
            e += sign * term.pair_energy(cell, s) / term.dist[k]
    return e


@pytest.mark.parametrize("geom", GEOMS, ids=GEOM_IDS)
def test_entries_follow_cc3d_update_rule_and_delta_uses_them(geom):
    sim = _sim(geom, [clf(neighbor_order=2, weight=True)], "entries", clusters=False)
    term = _term(sim)
    api = of(term)
    rs = np.random.RandomState(5)
    ids = [int(c) for c in sim.cells.alive_ids()]
    # every entry gets its own value (asymmetric: J(a→b) ≠ J(b→a)), through CompuCell3D's API
    model = {}
    for c in ids:
        for d in api.getContactDataContainerAccessorPtr().get(c).contactDataContainer:
            d.J = float(rs.uniform(-20, 20))
            n = 0 if d.neighborAddress is None else d.neighborAddress.id
            model[(c, n)] = d.J
    for c in ids:
        assert {(c, n) for n, _ in term.entries(c)} == {k for k in model if k[0] == c}
    Jt = term.Jt
    done = 0
    while done < 120:
        pair = random_copy(sim, rs)
        if pair is None:
            continue
        src, tgt = pair
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old:
            continue
        dE, per_term = sim.delta_energy(tgt, new)
        assert per_term[0] == pytest.approx(_cc3d_delta(sim, term, tgt, new), abs=1e-9), (tgt, new, old)
        sim.set_pixels([tgt], new)
        surf = _common_surfaces(sim)
        assert _tracked(term, ids) == {k: v for k, v in surf.items() if k[0] in ids}
        ci = sim.cells.ci
        for c in (new, old):          # CompuCell3D's updateContactEnergyData(new), (old)
            if c == 0:
                continue
            touching = {n for (a, n) in surf if a == c}
            for n in touching:
                model.setdefault((c, n), float(Jt[ci[n, TYPE], ci[c, TYPE]]))
            for key in [k for k in model if k[0] == c and k[1] not in touching]:
                del model[key]
        got = {(c, n): J for c in ids for n, J in term.entries(c)}
        assert got == model
        done += 1


def test_set_contact_energy_changes_the_table_not_the_entries():
    sim = _sim(GEOMS[0], [clf()], "table", clusters=False)
    term = _term(sim)
    api = of(term)
    c = int(sim.cells.alive_ids()[0])
    n, J = term.entries(c)[0]
    names = {v: k for k, v in sim.type_ids.items()}
    ci = sim.cells.ci
    api.setContactEnergy(names[int(ci[c, TYPE])], names[int(ci[n, TYPE])], 123.0)
    assert api.contactEnergy(c, None if n == 0 else n) == J                  # the entry is kept
    assert api.defaultContactEnergy(c, None if n == 0 else n) == 123.0
    with pytest.raises(ValueError, match="unknown cell type 'Nope'"):
        api.setContactEnergy("Nope", "Medium", 1.0)


XML = """<CompuCell3D>
 <Potts><Dimensions x="12" y="12" z="1"/><Steps>2</Steps><Temperature>10</Temperature>
  <NeighborOrder>2</NeighborOrder></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>
 <Plugin Name="ContactLocalFlex">
  <Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="Medium" Type2="A">12</Energy>
  <Energy Type1="A" Type2="A">3.5</Energy><NeighborOrder>2</NeighborOrder>
 </Plugin>
</CompuCell3D>"""


def test_xml_is_contacts_and_loads_neighbor_tracker():
    from cc3dml.parse import parse_xml_string
    model = parse_xml_string(XML)
    spec = next(p for p in model.plugins if p.name == "ContactLocalFlex")
    assert spec.params.energies[(0, 1)] == spec.params.energies[(1, 0)] == 12.0
    assert spec.params.energies[(1, 1)] == 3.5 and spec.params.neighbor_order == 2
    assert "NeighborTracker" in (model.load_order or ())
    sim = Simulation(model, sampler="exact", seed=1)
    assert _term(sim).Jt[1, 1] == 3.5


def _four_neighbours(width, monkeypatch, order):
    """Cell A touching B (left), C (right), D (top) and Medium, on rows ``width`` wide, placed in ``order``."""
    import cpm.energy.contact_local_flex as clf_mod
    monkeypatch.setattr(clf_mod, "WIDTH", width)
    sim = Simulation(make_model((12, 12, 1), plugins=[clf()], neighbor_order=1), sampler="exact", seed=1)
    lat = sim.lattice
    ids = {}
    for name, x0, y0 in order:
        ids[name] = sim.create_cell(1)
        sim.set_pixels(lat.box_indices(x0, x0 + 2, y0, y0 + 2, 0, 0), ids[name])
    return sim, _term(sim), [ids[n] for n in "abcd"]


A_LAST = (("b", 1, 4), ("c", 7, 4), ("d", 4, 7), ("a", 4, 4))
A_FIRST = (("a", 4, 4), ("b", 1, 4), ("c", 7, 4), ("d", 4, 7))


def test_a_full_row_is_an_error(monkeypatch):
    sim, term, _ = _four_neighbours(2, monkeypatch, A_LAST)
    assert term.flags[0] == 1
    with pytest.raises(RuntimeError, match="touched more than 2 cells"):
        term.before_sweep(sim)


def test_half_full_rows_widen_before_a_sweep_keeping_the_entries(monkeypatch):
    sim, term, (a, b, c, d) = _four_neighbours(4, monkeypatch, A_LAST)
    assert term.flags[0] == 0 and sorted(n for n, _ in term.entries(a)) == [0, b, c, d]
    data = {(x.neighborAddress.id if x.neighborAddress else 0): x
            for x in of(term).getContactDataContainerAccessorPtr().get(a).contactDataContainer}
    data[b].J = 99.0
    term.before_sweep(sim)
    assert term.nb.shape[1] == 8
    assert dict(term.entries(a))[b] == 99.0 and of(term).contactEnergy(a, b) == 99.0
    assert sim.TP[0] is term.P and term.P[0] is term.nb          # the kernel sees the new rows


def test_entries_of_a_cell_that_did_not_change_stay_stale(monkeypatch):
    """A placed first, then its neighbours: A's entries are synchronised only when A changes."""
    sim, term, (a, b, c, d) = _four_neighbours(16, monkeypatch, A_FIRST)
    assert [n for n, _ in term.entries(a)] == [0]
    assert [n for n, _ in term.entries(b)] == [0, a]
    x, y = 4, 5                                   # B takes a pixel of A (A is the old cell)
    sim.set_pixels([int(sim.lattice.index(x, y, 0))], b)
    assert sorted(n for n, _ in term.entries(a)) == [0, b, c, d]      # A changed (old cell): synchronised
