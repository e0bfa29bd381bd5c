"""TubeInitializer, PolygonInitializer and BlobInitializer's legacy <Engulfment> lay cells out as
CompuCell3D 4.8's TubeFieldInitializer.cpp, PolygonFieldInitializer.cpp and BlobFieldInitializer.cpp:
expected corners and volumes are computed here from the geometric rule, not from the engine code."""
import math

import numpy as np
import pytest

from cc3dml import ModelErrors, parse_xml_string
from cpm.cells import TYPE, VOLUME
from cpm.io.shape_initializers import inside_polygon
from tests.engine.test_grid_initializers import sim_of

TYPES_XML = '<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>' \
            '<CellType TypeName="B" TypeId="2"/></Plugin>'


def cells(sim):
    ids = sim.cells.alive_ids()
    return ids[ids > 0]


def polygon_xml(edges, width=4, gap=0, extrude="", types="A,B"):
    e = "".join(f'<Edge><From x="{a}" y="{b}"/><To x="{c}" y="{d}"/></Edge>' for a, b, c, d in edges)
    return (f'<Steppable Type="PolygonInitializer"><Region><Gap>{gap}</Gap><Width>{width}</Width>'
            f'<Types>{types}</Types><EdgeList>{e}</EdgeList>{extrude}</Region></Steppable>')


SQUARE = [(10, 20, 40, 20), (40, 20, 40, 60), (40, 60, 10, 60), (10, 60, 10, 20)]


def test_polygon_square_2d_cells_at_the_grid_corners_inside():
    sim = sim_of((64, 64, 1), polygon_xml(SQUARE, width=7))
    # corners k * 7 with 10 <= x <= 40 and 20 <= y <= 60: x 14..35 (4), y 21..56 (6); one layer (zMax = width)
    corners = [(x, y) for y in range(0, 64, 7) for x in range(0, 64, 7) if 10 <= x <= 40 and 20 <= y <= 60]
    assert len(corners) == 24
    f = sim.lattice.field.reshape(64, 64)
    ids = cells(sim)
    assert len(ids) == 24
    for cid, (x, y) in zip(ids, corners):           # created in z, y, x order: ids follow the corners
        assert (f[y:y + 7, x:x + 7] == cid).all()
    assert (sim.cells.ci[ids, VOLUME] == 49).all()
    assert set(sim.cells.ci[ids, TYPE].tolist()) == {1, 2}


def test_polygon_triangle_3d_extrusion_and_ray_rule():
    tri = [(50, 60, 20, 10), (20, 10, 80, 10), (80, 10, 50, 60)]
    sim = sim_of((90, 70, 30), polygon_xml(tri, width=4, extrude='<Extrude zMin="5" zMax="21"/>'))
    # layers z0 = 5 // 4 = 1 .. 21 // 4 = 5 (exclusive): z = 4, 8, 12, 16; the triangle's interior by barycentric sign
    def inside(x, y):
        def s(ax, ay, bx, by):
            return (bx - ax) * (y - ay) - (by - ay) * (x - ax)
        d = [s(50, 60, 20, 10), s(20, 10, 80, 10), s(80, 10, 50, 60)]
        return all(v >= 0 for v in d) or all(v <= 0 for v in d)
    corners = [(x, y) for y in range(0, 70, 4) for x in range(0, 90, 4) if inside(x, y)]
    ids = cells(sim)
    assert len(ids) == 4 * len(corners)
    zs = sorted({int(sim.lattice.coords(np.nonzero(sim.lattice.field == c)[0][0])[2]) for c in ids})
    assert zs == [4, 8, 12, 16]
    assert (sim.cells.ci[ids, VOLUME] == 64).all()


def test_polygon_vertex_nudge_and_gap_in_2d_makes_no_cells():
    # a point level with a vertex is moved up by 1e-5 per such edge before the ray test (CompuCell3D)
    assert inside_polygon(10.0, 20.0, SQUARE) is True       # corner (10, 20): nudged inside
    assert inside_polygon(10.0, 60.0, SQUARE) is False      # corner (10, 60): nudged outside
    # 2D: z layers 0 .. width // (width + gap) = 0 when Gap > 0: CompuCell3D makes no cells
    sim = sim_of((64, 64, 1), polygon_xml(SQUARE, width=4, gap=1))
    assert len(cells(sim)) == 0


def tube_xml(shape="", inner=3, outer=8, width=2, gap=0, slices=6, f=(15, 40, 15), t=(15, 5, 15)):
    return (f'<Steppable Type="TubeInitializer"><Region><InnerRadius>{inner}</InnerRadius>'
            f'<OuterRadius>{outer}</OuterRadius><Gap>{gap}</Gap><Width>{width}</Width><Types>A,B</Types>'
            f'<NumSlices>{slices}</NumSlices>{shape}<Extrude><From x="{f[0]}" y="{f[1]}" z="{f[2]}"/>'
            f'<To x="{t[0]}" y="{t[1]}" z="{t[2]}"/></Extrude></Region></Steppable>')


def test_tube_cubes_corners_by_distance_to_the_axis():
    sim = sim_of((30, 45, 30), tube_xml("<CellShape>Cube</CellShape>", inner=3, outer=9, width=3))
    f, t = np.array([15, 40, 15]), np.array([15, 5, 15])
    length = np.linalg.norm(f - t)
    hyp = math.hypot(9, length)
    expect = []
    for z in range(0, 30, 3):
        for y in range(0, 45, 3):
            for x in range(0, 30, 3):
                p = np.array([x, y, z])
                d = np.linalg.norm(np.cross(t - f, p - f)) / length
                if 3 <= d <= 9 and max(np.linalg.norm(p - f), np.linalg.norm(p - t)) <= hyp:
                    expect.append((x, y, z))
    ids = cells(sim)
    assert len(ids) == len(expect) > 0
    assert (sim.cells.ci[ids, VOLUME] == 27).all()
    g = sim.lattice.grid
    for cid, (x, y, z) in zip(ids, expect):
        assert (g[x:x + 3, y:y + 3, z:z + 3] == cid).all()


def test_tube_wedges_rings_along_the_axis():
    sim = sim_of((30, 45, 30), tube_xml(inner=3, outer=8, width=2, slices=6))
    ids = cells(sim)
    # 35 axis pixels: rings at 0, 2, ..., 34 (18), 6 slices each, all inside the lattice
    assert len(ids) == 18 * 6
    idx = np.nonzero(sim.lattice.field)[0]
    x, y, z = sim.lattice.coords(idx)
    r = np.hypot(x - 15, z - 15)
    assert r.max() <= 8.5 and r.min() >= 2.5              # radii 3 .. 7.5 rounded to pixels
    # axis steps of 35 / 34 px, ring k * 2 .. k * 2 + 1 for k < 18: the last ring's centre y = short(40 - 35 * 35 / 34)
    assert y.max() == 40 and y.min() == int(40 - 35 * 35 / 34) == 3
    assert set(sim.cells.ci[ids, TYPE].tolist()) == {1, 2}
    # the same seed gives the same tube
    again = sim_of((30, 45, 30), tube_xml(inner=3, outer=8, width=2, slices=6))
    assert np.array_equal(again.lattice.field, sim.lattice.field)


def test_engulfment_types_by_the_cells_last_pixel():
    legacy = ('<Steppable Type="BlobInitializer"><Width>3</Width><Radius>10</Radius>'
              '<Engulfment BottomType="A" TopType="B" EngulfmentCoordinate="y" EngulfmentCutoff="16"/></Steppable>')
    sim = sim_of((32, 32, 1), legacy)
    f = sim.lattice.field.reshape(32, 32)
    ids = cells(sim)
    assert len(ids) > 10
    for cid in ids:
        ys = np.nonzero(f == cid)[0]
        want = 1 if ys.max() < 16 else 2             # the last pixel visited has the cell's largest y
        assert sim.cells.ci[cid, TYPE] == want
    assert {1, 2} == set(sim.cells.ci[ids, TYPE].tolist())


def model_errors(body, dims=(40, 40, 1), types_xml=TYPES_XML):
    """The rendered ModelErrors of a model whose initializer (``body``) sits on line 3 of m.xml."""
    xml = (f'<CompuCell3D><Potts><Dimensions x="{dims[0]}" y="{dims[1]}" z="{dims[2]}"/><Steps>1</Steps></Potts>\n'
           f'{types_xml}\n{body}\n</CompuCell3D>')
    with pytest.raises(ModelErrors) as ei:
        parse_xml_string(xml, None, "m.xml")
    return ei.value.render()


def test_bad_shape_input_names_file_and_line():
    out = model_errors(polygon_xml(SQUARE[:2]))
    assert "m.xml:3" in out and "at least 3 edges" in out
    out = model_errors(tube_xml(f=(5, 5, 5), t=(5, 5, 5)), dims=(20, 20, 20))
    assert "m.xml:3" in out and "same point" in out
    out = model_errors('<Steppable Type="BlobInitializer"><Radius>5</Radius>'
                  '<Engulfment BottomType="A" TopType="C" EngulfmentCoordinate="y" EngulfmentCutoff="3"/></Steppable>')
    assert "m.xml:3" in out and "unknown TopType cell type 'C'" in out
