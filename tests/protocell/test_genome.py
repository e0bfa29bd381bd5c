"""Genome strings, named genomes, layouts, scaling, zones and the PIF (cpm.protocell.genome)."""
import numpy as np
import pytest

from cpm.protocell.genome import (CELL_DIAMETER, Genome, GenomeError, build_layout, cell_lines, check_zone,
                                  corner_offset, named_genomes, pif_boxes, resolve_genome, wall_lines)

RIGHT = "4444444444544455555555555"


def test_codes_and_letters_are_the_same_genome():
    g = Genome.parse("4000050000000000000000000")
    assert str(g) == "4000050000000000000000000"
    assert g.letters == "ENNNNLNNNNNNNNNNNNNNNNNNN"
    assert Genome.parse("ENNNN LNNNN NNNNN NNNNN NNNNN") == g
    assert Genome.parse("ennnn/lnnnn/nnnnn/nnnnn/nnnnn") == g
    assert Genome.parse([4, 0, 0, 0, 0, 5] + [0] * 19) == g
    assert Genome.parse(np.array([4, 0, 0, 0, 0, 5] + [0] * 19)) == g
    assert g.side == 5 and g.n_cells == 2
    assert g.counts() == {"no cell": 23, "passive": 0, "early": 1, "late": 1}
    assert Genome.parse("P" * 25).codes == (3,) * 25


@pytest.mark.parametrize("text, words", [
    ("", ["empty genome"]),
    ("   ", ["empty genome"]),
    ("4000050000000000000000009", ["'9' at position 25", "0 (no cell)"]),
    ("40000X000000000000000000Q", ["'X' at position 6", "'Q' at position 25"]),
    ("400005000000000000000000", ["24 symbols", "25 symbols"]),
    ("4000050000000000000000000" + "0", ["26 symbols", "nearest square 25"]),
])
def test_genome_errors_say_what_and_how(text, words):
    with pytest.raises(GenomeError) as e:
        Genome.parse(text)
    for w in words:
        assert w in str(e.value)


def test_codes_outside_the_alphabet_are_rejected_in_sequences():
    with pytest.raises(GenomeError, match="invalid code"):
        Genome.parse([4, 1] + [0] * 23)
    with pytest.raises(GenomeError, match="5×5"):
        Genome.parse("4" * 16, side=5)
    with pytest.raises(GenomeError):
        Genome.parse(12345)


def test_named_genomes_match_the_papers_table():
    n = named_genomes()
    table = {"two-cell": "4000050000000000000000000", "evolved-1": "5350305554554405444054044",
             "evolved-2": "0333550354405444554430044", "evolved-3": "5355535455540454404440444",
             "evolved-4": "5350055444554445544455543", "hand-crafted": "4444444444544455545555555",
             "hand-crafted-right": RIGHT, "hand-crafted-up": "4455544455444554445544555",
             "hand-crafted-left": "5555555555544454444444444", "hand-crafted-down": "5554455444554445544455544"}
    assert {k: str(n[k]["genome"]) for k in table} == table
    for k, v in n.items():                  # the rest are derived: a mirror image of a table entry
        if k in table:
            continue
        src = str(n[v["mirror_of"]]["genome"])
        rows = [src[5 * i:5 * i + 5] for i in range(5)]
        assert str(v["genome"]) == "".join(r[::-1] for r in rows), k      # position j of each row -> 4 - j


def test_the_four_rotations_are_quarter_turns_of_the_right_facing_genome():
    n = named_genomes()
    r = n["hand-crafted-right"]["genome"]
    for k, name in enumerate(("hand-crafted-right", "hand-crafted-up", "hand-crafted-left", "hand-crafted-down")):
        assert r.rotate(k) == n[name]["genome"], name
        assert n[name]["quarter_turns"] == k
    assert r.rotate(4) == r


def test_resolve_accepts_names_and_genomes_and_suggests_names():
    g, name = resolve_genome("Hand_Crafted right")
    assert name == "hand-crafted-right" and str(g) == RIGHT
    g, name = resolve_genome(RIGHT)
    assert name is None
    with pytest.raises(GenomeError, match="did you mean"):
        resolve_genome("two-cel")


def test_placement_follows_the_authors_pif_lines():
    """Cell (i, j) covers x ∈ [x0 + 10 i, x0 + 10 i + 10], y ∈ [y0 + 10 j, y0 + 10 j + 10] (inclusive)."""
    g = Genome.parse("4000050000000000000000000")
    lines = cell_lines(g, (100, 200), first_id=7)
    assert [(l.cell_id, l.type_name, l.x0, l.x1, l.y0, l.y1) for l in lines] == [
        (7, "ProtocellActiveA", 100, 110, 200, 210),        # (0, 0): early
        (8, "ProtocellActiveB", 110, 120, 200, 210)]        # (1, 0): late, next listing row = +x


def test_zone_walls_offset_and_lattice():
    g = Genome.parse(RIGHT)
    assert corner_offset(400, g) == int((400 - 2 - 50) / 2) + 1 == 175
    walls = wall_lines((0, 0), 400, 1)
    cover = np.zeros((400, 400), dtype=int)
    for w in walls:
        cover[w.x0:w.x1 + 1, w.y0:w.y1 + 1] += 1
    ring = np.ones((400, 400), dtype=bool)
    ring[1:-1, 1:-1] = False
    assert (cover[ring] == 1).all() and (cover[~ring] == 0).all()     # the outermost pixels, once each
    lay = build_layout(g, 400, zones_per_lattice=4)
    assert lay.dims == (800, 800, 1)
    assert sum(1 for l in lay.lines if l.type_name == "Wall") == 16
    cells = [l for l in lay.lines if l.type_name != "Wall"]
    assert len(cells) == 100
    # zone k at grid (k // 2, k % 2): its first cell at the zone corner + offset
    for k in range(4):
        first = [l for l in cells if l.zone == k][0]
        assert (first.x0, first.y0) == ((k // 2) * 400 + 175, (k % 2) * 400 + 175)
    with pytest.raises(GenomeError, match="zones per lattice"):
        build_layout(g, 400, zones_per_lattice=3)
    with pytest.raises(GenomeError, match="too small"):
        check_zone(40, g)


def test_scaling_expands_each_gene_into_a_block():
    g = Genome.parse(RIGHT)
    for s in (2, 3):
        lines = cell_lines(g, (0, 0), 1, scale=s)
        assert len(lines) == 25 * s * s
        a = g.grid()
        for l in lines:                      # the block of gene (i, j) covers cells (s i + p, s j + q)
            xx, yy = l.x0 // CELL_DIAMETER, l.y0 // CELL_DIAMETER
            code = {"ProtocellActiveA": 4, "ProtocellActiveB": 5}[l.type_name]
            assert a[xx // s, yy // s] == code
    with pytest.raises(GenomeError):
        cell_lines(g, (0, 0), 1, scale=4)


def test_hex_layout_shifts_every_odd_column_by_half_a_cell():
    g = Genome.parse("4" * 25)
    car = cell_lines(g, (0, 0), 1)
    hexa = cell_lines(g, (0, 0), 1, layout="hex")
    for c, h in zip(car, hexa):
        j = c.y0 // 10
        assert h.x0 - c.x0 == (5 if j % 2 else 0) and h.y0 == c.y0
    h2 = cell_lines(g, (0, 0), 1, scale=2, layout="hex")
    assert {l.x0 % 20 for l in h2} == {0, 10} and max(l.x0 for l in h2) == 90 + 10
    with pytest.raises(GenomeError, match="layout"):
        cell_lines(g, (0, 0), 1, layout="triangular")


def test_pif_applies_with_the_authors_overlaps():
    """Boxes overlap by one pixel; later lines win: volumes 100, 110 (last row or column), 121 (corner)."""
    from cc3dml.parse import parse_xml_string
    from cpm.io.initializers import apply_pif_boxes
    from cpm.simulation import Simulation
    xml = """<CompuCell3D><Potts><Dimensions x="120" y="120" z="1"/><Steps>1</Steps></Potts>
      <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Wall" Freeze=""/>
      <CellType TypeId="2" TypeName="Protocell"/><CellType TypeId="3" TypeName="ProtocellPassive"/>
      <CellType TypeId="4" TypeName="ProtocellActiveA"/><CellType TypeId="5" TypeName="ProtocellActiveB"/></Plugin>
      </CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml), seed=1)
    lay = build_layout("4" * 25, zone=120)
    ids = apply_pif_boxes(sim, pif_boxes(lay))
    vols = sorted(int(sim.cells.ci[ids[l.cell_id], 3]) for l in lay.lines if l.type_name != "Wall")
    assert vols == [100] * 16 + [110] * 8 + [121]
    walls = [ids[l.cell_id] for l in lay.lines if l.type_name == "Wall"]
    assert sum(int(sim.cells.ci[w, 3]) for w in walls) == 4 * 119
    assert "ProtocellActiveA" in lay.pif_text()
