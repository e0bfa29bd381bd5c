"""Issue 17 item 7: the front end estimates the memory a run needs and refuses, at load, a model
the machine cannot hold (before anything is allocated); the estimate is checked against the
arrays the engine really allocates (tracemalloc, which numpy reports to).

Tolerances: the persistent state is counted array by array, so it must agree within 2 % + 1 MiB
(small per-type and per-term tables are not counted); the transients (initialisation, cells.csv,
field.png) are fitted coefficients (cpm/model/memory.py), asked to agree within 20 %."""
import tracemalloc

import pytest

from cc3dml import ModelErrors, parse_xml_string
from cpm.model import memory
from cpm.model.memory import MiB, cell_capacity, estimate, neighbour_count

GiB = 1024 ** 3


def xml(nx, ny, nz=1, order=2, init="", extra=""):
    return f'''<CompuCell3D>
<Potts><Dimensions x="{nx}" y="{ny}" z="{nz}"/><Steps>1</Steps><NeighborOrder>{order}</NeighborOrder>
<Temperature>10</Temperature></Potts>
<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
<Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
<Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="A" Type2="Medium">16</Energy>
<Energy Type1="A" Type2="A">2</Energy><NeighborOrder>2</NeighborOrder></Plugin>{extra}
{init}</CompuCell3D>'''


@pytest.fixture
def avail(monkeypatch):
    """Pin the available memory (machine-independent tests)."""
    def set_(n):
        monkeypatch.setenv(memory.ENV_OVERRIDE, str(int(n)))
    set_(64 * GiB)
    return set_


# ------------------------------------------------------------------------------ refusals
@pytest.mark.parametrize("dims", [(100000, 100000, 1), (5000, 5000, 5000)])
def test_huge_lattice_is_refused_at_load_with_the_estimate(avail, dims):
    with pytest.raises(ModelErrors) as ei:
        parse_xml_string(xml(*dims), None, "huge.xml")
    (msg,) = ei.value.messages()
    assert msg.startswith("huge.xml:2: /CompuCell3D/Potts: the model needs about ")
    assert "even with --sampler exact" in msg and "x".join(map(str, dims)) in msg
    assert "more than the 64 GiB available on this machine" in msg
    assert "cell field" in msg                         # the parts are named


def test_without_the_override_the_machine_memory_is_used(monkeypatch):
    monkeypatch.delenv(memory.ENV_OVERRIDE, raising=False)
    avail = memory.available_bytes()
    assert avail is not None and avail > 0
    with pytest.raises(ModelErrors) as ei:
        parse_xml_string(xml(100000, 100000), None, "huge.xml")
    assert "available on this machine" in ei.value.messages()[0]


def test_override_parsing():
    assert memory._parse_size("8G") == 8 * GiB and memory._parse_size("512 MiB") is None
    assert memory._parse_size("512M") == 512 * MiB and memory._parse_size("100") == 100
    assert memory._parse_size("-1") is None and memory._parse_size("banana") is None


def test_only_the_boundary_sampler_too_big_warns_at_load_and_is_refused_before_allocating(avail):
    from cpm.simulation import Simulation
    text = xml(300, 300)
    est = estimate(parse_xml_string(text, None, "m.xml"))
    exact, boundary = est.total("exact"), est.total("boundary")
    assert boundary - exact == est.boundary_pairs > 0
    avail(exact + 1000)
    m = parse_xml_string(text, None, "m.xml")
    (w,) = [w for w in m.warnings if "boundary sampler" in w]
    assert "run it with --sampler exact" in w
    tracemalloc.start()
    try:
        with pytest.raises(ModelErrors) as ei:
            Simulation(m, sampler="boundary", seed=1)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert "the boundary sampler needs about" in str(ei.value) and "--sampler exact" in str(ei.value)
    assert peak < 1 * MiB                              # refused before the lattice was allocated
    Simulation(m, sampler="exact", seed=1)             # what fits is built


# ------------------------------------------------------------------------------ counts
def test_neighbour_counts_match_the_engine():
    from cpm.neighbors import offsets
    for order in range(1, 7):
        assert neighbour_count(order, 2) == len(offsets(order, (50, 50, 1)))
        assert neighbour_count(order, 3) == len(offsets(order, (50, 50, 50)))


def _traced(fn):
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        out = fn()
        cur, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return out, cur - base, peak - base


@pytest.fixture(scope="module")
def warm():
    """Load the kernels once so the traced builds measure arrays, not code loading."""
    from cpm.simulation import Simulation
    for sampler in ("exact", "boundary"):
        Simulation(parse_xml_string(xml(20, 20), None, "m.xml"), sampler=sampler, seed=1)


def test_persistent_state_matches_tracemalloc(warm, tmp_path):
    from cpm.simulation import Simulation
    (tmp_path / "c.piff").write_text("1 A 0 599 0 199 0 0\n")
    m = parse_xml_string(xml(600, 600, init='<Steppable Type="PIFInitializer"><PIFName>c.piff</PIFName>'
                                              '</Steppable>'), str(tmp_path), "m.xml")
    est = estimate(m)
    for sampler in ("exact", "boundary"):
        sim, cur, _ = _traced(lambda: Simulation(m, sampler=sampler, seed=1))
        want = sum(est.persistent.values()) + (est.boundary_pairs if sampler == "boundary" else 0)
        assert abs(cur - want) <= 0.02 * want + MiB, (sampler, cur, want)
    _, _, peak = _traced(sim.initialize)               # one 600 x 200 PIF box
    want = est.transients["initialisation"]
    assert abs(peak - want) <= 0.2 * want, (peak, want)


@pytest.mark.parametrize("layout", ["dense", "compact"])
def test_boundary_sampler_estimate_follows_the_cells_boundary(warm, layout, monkeypatch):
    # cpm/kernels/pairset.py: dense below its DENSE_LIMIT (counted exactly), else compact, growing
    # with the boundary: there the estimate (the initial boundary doubled for a run's roughening)
    # is at least what initialising allocates and at most 8 times it (capacities double as the
    # set grows: an allocation is 1 to 2 times what is in use)
    from cpm.kernels import pairset
    from cpm.simulation import Simulation
    if layout == "compact":                            # the layout of lattices past the limit
        monkeypatch.setattr(pairset, "DENSE_LIMIT", 0)
        monkeypatch.setattr(memory, "PAIR_DENSE_LIMIT", 0)
    init = ('<Steppable Type="UniformInitializer"><Region><BoxMin x="20" y="20" z="0"/><BoxMax x="180" y="180" z="1"/>'
            '<Gap>0</Gap><Width>5</Width><Types>A</Types></Region></Steppable>')
    m = parse_xml_string(xml(200, 200, init=init), None, "m.xml")
    sim = Simulation(m, sampler="boundary", seed=1)
    sim.initialize()
    assert sim._bnd.dense == (layout == "dense")
    got, want = sim._bnd.nbytes(), estimate(m).boundary_pairs
    if layout == "dense":
        assert abs(got - want) <= 64, (got, want)
    else:
        assert got <= want <= 8 * got, (got, want)


def test_cell_table_capacity(warm):
    from cpm.simulation import Simulation
    init = ('<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/><BoxMax x="300" y="300" z="1"/>'
            '<Gap>1</Gap><Width>4</Width><Types>A</Types></Region></Steppable>')
    m = parse_xml_string(xml(300, 300, init=init), None, "m.xml")
    sim = Simulation(m, sampler="exact", seed=1)
    sim.initialize()
    assert len(sim.cells) == 60 * 60
    assert estimate(m).persistent["cell table"] == memory.CELL_ROW_BYTES * sim.cells.capacity
    assert cell_capacity(3600) == sim.cells.capacity


@pytest.mark.parametrize("dims", [(700, 700, 1), (70, 70, 70)])
def test_cells_csv_transient_matches_tracemalloc(warm, tmp_path, dims):
    from cpm.io import outputs
    from cpm.simulation import Simulation
    m = parse_xml_string(xml(*dims, order=1), None, "m.xml")
    sim = Simulation(m, sampler="exact", seed=1)
    _, _, peak = _traced(lambda: outputs.write_cells_csv(sim, str(tmp_path / "cells.csv")))
    want = estimate(m).transients["writing cells.csv"]
    assert abs(peak - want) <= 0.2 * want, (peak, want)


def test_field_png_transient_matches_tracemalloc(warm, tmp_path):
    from cpm.io import outputs
    from cpm.simulation import Simulation
    small = Simulation(parse_xml_string(xml(20, 20), None, "m.xml"), sampler="exact", seed=1)
    outputs.render_field(small, str(tmp_path / "warm.png"))   # matplotlib's imports and caches, untraced
    m = parse_xml_string(xml(801, 801), None, "m.xml")         # scale 1: one image pixel per site
    sim = Simulation(m, sampler="exact", seed=1)
    _, _, peak = _traced(lambda: outputs.render_field(sim, str(tmp_path / "f.png")))
    want = estimate(m).transients["drawing field.png"]
    assert abs(peak - want) <= 0.2 * want, (peak, want)


def test_fields_and_connectivity_are_counted():
    m = parse_xml_string(xml(100, 50, extra='<Plugin Name="ConnectivityGlobal"><Penalty Type="A">1</Penalty></Plugin>'
                                              '<Steppable Type="DiffusionSolverFE"><DiffusionField Name="F">'
                                              '<DiffusionData><FieldName>F</FieldName><DiffusionConstant>0.1'
                                              '</DiffusionConstant></DiffusionData></DiffusionField>'
                                              '</Steppable>'), None, "m.xml")
    p = estimate(m).persistent
    padded = 102 * 52 * 3
    assert p["chemical fields"] == 4 * padded and p["PDE solver arrays"] == 6 * padded
    assert p["ConnectivityGlobal search"] == 12 * 100 * 50
