"""Issue 17 item 5: file references (PIFName, ConcentrationFileName, the .cc3d file's XMLScript,
PythonScript, Resource, PIFFile) outside the project folder get a warning; a binary or unreadable
referenced file is one error at the reference's file:line; at most one truncated line of a
referenced file's content ever appears in the messages (none for a file outside the project)."""
from __future__ import annotations

import os
import re

import pytest

from cc3dml import ModelErrors, load_model, load_project, parse_xml_string
from cpm.model.excerpt import WIDTH
from cpm.model.pif import PifError, read_pif
from fe_helpers import model_xml

SECRET = "root:$6$Zq8VbS1x$Ka9sLwQ3dTnM0pRy7uVfXc2eHj5gB4iNoPlKmJhGtFrEdCsAxZ:19000:0:99999:7:::"
SECRETS = "".join(f"user{i}:{SECRET[5:]}\n" for i in range(20))


def pif_model(name: str) -> str:
    return model_xml(body=f'\n  <Steppable Type="PIFInitializer">\n    <PIFName>{name}</PIFName>\n  </Steppable>')


def conc_model(name: str) -> str:
    return model_xml(body=('\n  <Steppable Type="DiffusionSolverFE"><DiffusionField Name="F"><DiffusionData>'
                           f'\n    <ConcentrationFileName>{name}</ConcentrationFileName>'
                           '</DiffusionData></DiffusionField></Steppable>'))


def report(text, base) -> tuple[list[str], list[str]]:
    """(error messages, warnings) of parsing ``text`` with project folder ``base``."""
    try:
        m = parse_xml_string(text, str(base), str(base / "model.xml"))
        return [], m.warnings
    except ModelErrors as e:
        return e.messages(), e.warnings


def secret_fragments(lines: list[str]) -> list[str]:
    """Every quoted piece of the secret file found in the messages."""
    return [m for m in lines if "$6$" in m or "Zq8VbS1x" in m]


def test_pif_with_secret_lines_quotes_at_most_one_truncated_line(tmp_path):
    (tmp_path / "cells.piff").write_text(SECRETS)
    errs, _ = report(pif_model("cells.piff"), tmp_path)
    assert len(errs) == 20                                  # every line is reported, by line number
    assert [int(re.search(r"cells\.piff:(\d+):", e).group(1)) for e in errs] == list(range(1, 21))
    quoted = secret_fragments(errs)
    assert len(quoted) == 1
    q = re.search(r"'([^']*)'", quoted[0]).group(1)
    assert len(q) <= WIDTH + 1 and q.endswith("…") and SECRET[20:] not in quoted[0]


def test_pif_outside_the_project_warns_and_quotes_nothing(tmp_path):
    proj, other = tmp_path / "proj", tmp_path / "elsewhere"
    proj.mkdir()
    other.mkdir()
    (other / "shadow").write_text(SECRETS)
    for name in (str(other / "shadow"), "../elsewhere/shadow"):
        errs, warns = report(pif_model(name), proj)
        assert any(f"PIF file {other / 'shadow'} lies outside the project folder {proj}" in w for w in warns), warns
        assert len(errs) == 20 and secret_fragments(errs + warns) == []


def test_symlink_out_of_the_project_counts_as_outside(tmp_path):
    proj, other = tmp_path / "proj", tmp_path / "elsewhere"
    proj.mkdir()
    other.mkdir()
    (other / "cells.piff").write_text("1 Medium 0 1 0 1 0 0\n")
    os.symlink(other / "cells.piff", proj / "cells.piff")
    _, warns = report(pif_model("cells.piff"), proj)
    assert any("lies outside the project folder" in w for w in warns)


def test_binary_pif_is_one_error_at_the_reference(tmp_path):
    (tmp_path / "cells.piff").write_bytes(bytes(range(256)) * 40)
    errs, _ = report(pif_model("cells.piff"), tmp_path)
    assert errs == [f"{tmp_path / 'model.xml'}:12: /CompuCell3D/Steppable[@Type='PIFInitializer']/PIFName: PIF file "
                    f"{tmp_path / 'cells.piff'} is a binary file, not text (hint: a PIF file has lines 'cellId "
                    f"typeName xLow xHigh yLow yHigh zLow zHigh')"]
    with pytest.raises(PifError) as ei:                     # the engine's reader: one line, no content
        read_pif(tmp_path / "cells.piff")
    assert len(str(ei.value).splitlines()) == 1 and "binary" in str(ei.value)


def test_unreadable_pif_is_named_at_the_reference(tmp_path, monkeypatch):
    import cpm.model.pif as pifmod
    (tmp_path / "cells.piff").write_text(SECRETS)
    real_open = open

    def no_read(path, *a, **k):
        if str(path).endswith("cells.piff"):
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, *a, **k)

    monkeypatch.setattr(pifmod, "open", no_read, raising=False)
    errs, _ = report(pif_model("cells.piff"), tmp_path)
    assert errs == [f"{tmp_path / 'model.xml'}:12: /CompuCell3D/Steppable[@Type='PIFInitializer']/PIFName: cannot "
                    f"read PIF file {tmp_path / 'cells.piff'}: Permission denied"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads files whatever their permissions")
def test_unreadable_pif_by_permissions(tmp_path):
    f = tmp_path / "cells.piff"
    f.write_text("1 Medium 0 1 0 1 0 0\n")
    f.chmod(0)
    errs, _ = report(pif_model("cells.piff"), tmp_path)
    assert len(errs) == 1 and "model.xml:12:" in errs[0] and "Permission denied" in errs[0]


def test_concentration_file_secret_binary_and_outside(tmp_path):
    proj, other = tmp_path / "proj", tmp_path / "elsewhere"
    proj.mkdir()
    other.mkdir()
    (proj / "c.txt").write_text(SECRETS)
    errs, _ = report(conc_model("c.txt"), proj)
    assert len(errs) == 20 and len(secret_fragments(errs)) == 1
    (proj / "b.bin").write_bytes(b"\x00\x01\x02" * 100)
    errs, _ = report(conc_model("b.bin"), proj)
    assert len(errs) == 1 and "model.xml:12:" in errs[0] and "is a binary file" in errs[0]
    (other / "c.txt").write_text(SECRETS)
    errs, warns = report(conc_model("../elsewhere/c.txt"), proj)
    assert any("concentration file" in w and "outside the project folder" in w for w in warns)
    assert len(errs) == 20 and secret_fragments(errs) == []


def test_project_files_outside_the_folder_warn(tmp_path):
    proj, other = tmp_path / "proj", tmp_path / "elsewhere"
    (proj / "Simulation").mkdir(parents=True)
    other.mkdir()
    (other / "evil.py").write_text("raise SystemExit('ran')\n")
    (other / "model.xml").write_text(model_xml())
    (other / "res.py").write_text("")
    (proj / "p.cc3d").write_text(f"""<Simulation version="4.8.0">
  <XMLScript Type="XMLScript">../elsewhere/model.xml</XMLScript>
  <PythonScript Type="PythonScript">{other / 'evil.py'}</PythonScript>
  <Resource Type="Python">../elsewhere/res.py</Resource>
</Simulation>""")
    spec = load_project(proj / "p.cc3d")
    text = "\n".join(spec.warnings)
    for what, path in (("XMLScript", "model.xml"), ("PythonScript", "evil.py"), ("Resource", "res.py")):
        assert f"{what} {other / path} lies outside the project folder {proj}" in text, text
    assert "does not run a project's Python unless asked (--exec)" in text
    m = load_model(proj / "p.cc3d")                    # the XML is still read (with the warnings)
    assert any("XMLScript" in w and "outside" in w for w in m.warnings)


def test_references_inside_the_project_give_no_warning(tmp_path):
    (tmp_path / "Simulation").mkdir()
    (tmp_path / "Simulation" / "cells.piff").write_text("1 Medium 0 1 0 1 0 0\n")
    _, warns = report(pif_model("Simulation/cells.piff"), tmp_path)
    assert not any("outside" in w for w in warns)
