"""cpm.model.pif (both formats, errors) and PIF validation against the model."""
from __future__ import annotations

import pytest

from cpm.model.pif import PifBox, PifError, parse_pif_text, read_pif, write_pif
from fe_helpers import errors, model_xml, parse

PLAIN = """# a comment
1 Body 0 4 0 4 0 0

2 Wall 5 9 0 1 0 0
1 Body 5 6 5 6 0 0
"""
CLUSTERS = """Include Clusters
7 1 Body 0 4 0 4 0 0
  # indented comment
7 2 Wall 10 12 10 10 0 0
"""


def test_plain_format():
    boxes = parse_pif_text(PLAIN)
    assert boxes == [PifBox(1, None, "Body", 0, 4, 0, 4, 0, 0, line=2),
                     PifBox(2, None, "Wall", 5, 9, 0, 1, 0, 0, line=4),
                     PifBox(1, None, "Body", 5, 6, 5, 6, 0, 0, line=5)]
    assert boxes[0].n_pixels == 25 and boxes[0].low == (0, 0, 0) and boxes[0].high == (4, 4, 0)


def test_cluster_format():
    boxes = parse_pif_text(CLUSTERS)
    assert [(b.cluster_id, b.cell_id, b.type_name, b.line) for b in boxes] == [(7, 1, "Body", 2), (7, 2, "Wall", 4)]
    assert boxes[1].n_pixels == 3


def test_malformed_lines_all_reported(tmp_path):
    f = tmp_path / "bad.piff"
    f.write_text("1 Body 0 4 0 4 0\n2 Body 0 x 0 4 0 0\n3 Body 0 1 0 1 0 0\n4 Body 0 1 0 1 0 0 9\n")
    with pytest.raises(PifError) as ei:
        read_pif(f)
    e = ei.value
    assert [ln for ln, _ in e.problems] == [1, 2, 4]
    assert str(e).splitlines()[0] == (f"{f}:1: expected 8 fields (cellId typeName xLow xHigh yLow yHigh zLow "
                                      f"zHigh), found 7: '1 Body 0 4 0 4 0'")
    assert str(e).splitlines()[1] == f"{f}:2: not an integer: xHigh"      # only the first line is quoted


def test_write_read_round_trip(tmp_path):
    for text in (PLAIN, CLUSTERS):
        boxes = parse_pif_text(text)
        f = tmp_path / "out.piff"
        write_pif(f, boxes)
        again = read_pif(f)
        assert [(b.cell_id, b.cluster_id, b.type_name, b.low, b.high) for b in again] == \
               [(b.cell_id, b.cluster_id, b.type_name, b.low, b.high) for b in boxes]


def pif_model(tmp_path, text, dim='x="20" y="20" z="1"'):
    (tmp_path / "cells.piff").write_text(text)
    body = '<Steppable Type="PIFInitializer"><PIFName>cells.piff</PIFName></Steppable>'
    return model_xml(body=body, dim=dim)


def test_pif_initializer_reads_and_resolves(tmp_path):
    m = parse(pif_model(tmp_path, PLAIN), base_dir=str(tmp_path))
    (pif,) = m.initializers
    assert pif.path == str(tmp_path / "cells.piff") and len(pif.boxes) == 3
    assert pif.source.xpath == "/CompuCell3D/Steppable[@Type='PIFInitializer']"
    assert m.implicit == ["VolumeTracker"]


def test_pif_box_outside_lattice_and_unknown_type(tmp_path):
    text = "1 Body 0 4 0 4 0 0\n2 Bodi 18 20 0 1 0 0\n3 Wall 5 3 0 1 0 1\n"
    e = errors(pif_model(tmp_path, text), base_dir=str(tmp_path))
    f = tmp_path / "cells.piff"
    assert e.messages() == [
        f"{f}:2: cell 2: box x range 18..20 lies outside the lattice (x must be in 0..19)",
        f"{f}:2: cell 2: unknown cell type 'Bodi' (hint: did you mean 'Body'?)",
        f"{f}:3: cell 3: box x range 5..3 is empty (low > high) (hint: write the low coordinate first)",
        f"{f}:3: cell 3: box z range 0..1 lies outside the lattice (z must be in 0..0)",
    ]


def test_pif_syntax_errors_in_model(tmp_path):
    e = errors(pif_model(tmp_path, "1 Body 0 4 0 4 0\n"), base_dir=str(tmp_path))
    assert e.messages()[0].startswith(f"{tmp_path / 'cells.piff'}:1: PIF: expected 8 fields")


def test_missing_pif_file(tmp_path):
    body = '<Steppable Type="PIFInitializer"><PIFName>Simulation/none.piff</PIFName></Steppable>'
    e = errors(model_xml(body=body), base_dir=str(tmp_path))
    assert e.messages() == [f"model.xml:10: /CompuCell3D/Steppable[@Type='PIFInitializer']/PIFName: "
                            f"PIF file not found: {tmp_path / 'Simulation' / 'none.piff'}"]
    assert "needs <PIFName>" in errors(model_xml(body='<Steppable Type="PIFInitializer"/>')).messages()[0]
