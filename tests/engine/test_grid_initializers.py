"""UniformInitializer and BlobInitializer place cells as cc3d-semantics §6.6 describes:
Width² squares (Width³ cubes in 3D) with corners at boxMin + k·(Width+Gap) inside the box
(BoxMax exclusive), clipped to the lattice; Blob: the same grid from 0, a square only where its
corner is closer than Radius to the Center; automatic ids 1, 2, ...; types from <Types>."""
import numpy as np

from cc3dml import parse_xml_string
from cpm.cells import VOLUME
from cpm.simulation import Simulation

TYPES = """<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/>
  <CellType TypeName="A" TypeId="1"/><CellType TypeName="B" TypeId="2"/></Plugin>
  <Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>"""


def sim_of(dims, steppable, seed=3):
    x, y, z = dims
    xml = (f'<CompuCell3D><Potts><Dimensions x="{x}" y="{y}" z="{z}"/><Steps>1</Steps>'
           f'<RandomSeed>{seed}</RandomSeed></Potts>{TYPES}{steppable}</CompuCell3D>')
    sim = Simulation(parse_xml_string(xml), sampler="exact")
    sim.initialize()
    return sim


def test_uniform_grid_corners_width_gap_and_exclusive_box_max():
    sim = sim_of((20, 20, 1), '<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="2" z="0"/>'
                              '<BoxMax x="11" y="9" z="1"/><Gap>1</Gap><Width>3</Width>'
                              '<Types>A,B</Types></Region></Steppable>')
    f = sim.lattice.field.reshape(20, 20)          # [y, x]
    # corners x in {0, 4, 8} (12 is outside [0, 11)), y in {2, 6}; loops z, y, x -> ids row by row
    ids = sorted(sim.cells.alive_ids().tolist())
    assert ids == [1, 2, 3, 4, 5, 6]
    k = 0
    for y0 in (2, 6):
        for x0 in (0, 4, 8):
            k += 1
            assert (f[y0:y0 + 3, x0:x0 + 3] == k).all()
    assert (sim.cells.ci[ids, VOLUME] == 9).all()
    assert int((f != 0).sum()) == 54                 # gaps stay Medium
    assert set(sim.cells.ci[ids, 0].tolist()) <= {1, 2}


def test_uniform_cells_clipped_to_the_lattice_not_the_box():
    sim = sim_of((12, 12, 1), '<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/>'
                              '<BoxMax x="12" y="5" z="1"/><Width>5</Width><Types>A</Types></Region></Steppable>')
    V = sorted(sim.cells.ci[sim.cells.alive_ids(), VOLUME].tolist())
    assert V == [10, 25, 25]                          # corners x 0, 5, 10: the last one 2 px wide


def test_uniform_3d_cubes():
    sim = sim_of((8, 8, 8), '<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/>'
                            '<BoxMax x="8" y="8" z="8"/><Width>4</Width><Types>B</Types></Region></Steppable>')
    ids = sim.cells.alive_ids()
    assert len(ids) == 8 and (sim.cells.ci[ids, VOLUME] == 64).all() and (sim.cells.ci[ids, 0] == 2).all()


def test_blob_keeps_the_squares_whose_corner_is_inside_the_radius():
    sim = sim_of((30, 30, 1), '<Steppable Type="BlobInitializer"><Region><Center x="15" y="15" z="0"/>'
                              '<Radius>7</Radius><Width>3</Width><Types>A,B</Types></Region></Steppable>')
    corners = [(x0, y0) for y0 in range(0, 30, 3) for x0 in range(0, 30, 3)
               if (x0 - 15) ** 2 + (y0 - 15) ** 2 < 49]
    f = sim.lattice.field.reshape(30, 30)
    assert len(sim.cells) == len(corners)
    for k, (x0, y0) in enumerate(corners, start=1):
        assert (f[y0:y0 + 3, x0:x0 + 3] == k).all(), (k, x0, y0)
    assert int((f != 0).sum()) == 9 * len(corners)
    types = sim.cells.ci[sim.cells.alive_ids(), 0]
    assert set(types.tolist()) == {1, 2}             # both types drawn (len(corners) squares)
    assert np.array_equal(sim_of((30, 30, 1), '<Steppable Type="BlobInitializer"><Region><Center x="15" '
                                              'y="15" z="0"/><Radius>7</Radius><Width>3</Width><Types>A,B'
                                              '</Types></Region></Steppable>').lattice.field, sim.lattice.field)


def test_legacy_blob_form_centres_the_blob_and_sorts_types_at_random():
    # top-level Radius/Width/Gap: one blob at the lattice centre, cells of type 1 ...
    legacy = '<Steppable Type="BlobInitializer"><Gap>0</Gap><Width>3</Width><Radius>7</Radius>{}</Steppable>'
    ref = sim_of((30, 30, 1), '<Steppable Type="BlobInitializer"><Region><Center x="15" y="15" z="0"/>'
                              '<Radius>7</Radius><Width>3</Width><Types>A</Types></Region></Steppable>')
    sim = sim_of((30, 30, 1), legacy.format(""))
    assert np.array_equal(sim.lattice.field, ref.lattice.field)
    assert set(sim.cells.ci[sim.cells.alive_ids(), 0].tolist()) == {1}
    # ... and with CellSortInit each cell becomes type 1 or 2 (a coin per cell, fixed by the seed)
    srt = sim_of((30, 30, 1), legacy.format("<CellSortInit>yes</CellSortInit>"))
    assert np.array_equal(srt.lattice.field, ref.lattice.field)
    types = srt.cells.ci[srt.cells.alive_ids(), 0].tolist()
    n = len(types)
    assert set(types) == {1, 2}
    assert abs(types.count(1) - n / 2) <= 3 * (n / 4) ** 0.5       # binomial(n, 1/2) within 3 sd
    again = sim_of((30, 30, 1), legacy.format("<CellSortInit>yes</CellSortInit>"))
    assert again.cells.ci[again.cells.alive_ids(), 0].tolist() == types
