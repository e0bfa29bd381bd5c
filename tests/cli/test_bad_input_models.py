"""A corpus of malformed models and projects (issue 17): each gives `cpm validate` (and `cpm run`,
where it is checked) the documented exit status and one clear message, never a traceback through
cpm's own code.  In-process (cpm.cli.main) for speed; a few as real subprocesses at the end.

Exit status of `cpm validate`: 0 valid, 1 problems, 3 needs --exec (XML built in Python)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from cpm.cli import main as cli
from cpm.model.excerpt import WIDTH

ROOT = Path(__file__).resolve().parents[2]
SECRET = "root:$6$Zq8VbS1x$Ka9sLwQ3dTnM0pRy7uVfXc2eHj5gB4iNoPlKmJhGtFrEdCsAxZ:19000:0:99999:7:::"
OWN_FRAME = re.compile(r'File "[^"]*/(cpm|cc3dml|steppables)/')


def xml(dims='x="30" y="30" z="1"', steps="5", potts="", body="", root="CompuCell3D") -> str:
    return f"""<{root}>
  <Potts><Dimensions {dims}/><Steps>{steps}</Steps>{potts}</Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
  <Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>{body}
</{root}>
"""


def pif(name: str) -> str:
    return f'\n  <Steppable Type="PIFInitializer"><PIFName>{name}</PIFName></Steppable>'


def conc(name: str) -> str:
    return ('\n  <Steppable Type="DiffusionSolverFE"><DiffusionField Name="F"><DiffusionData>'
            f'<DiffusionConstant>0.1</DiffusionConstant><ConcentrationFileName>{name}</ConcentrationFileName>'
            '</DiffusionData></DiffusionField></Steppable>')


def cc3d(xml_script="Simulation/model.xml", script=None, version="4.8.0", extra="") -> str:
    parts = [f'<Simulation version="{version}">']
    if xml_script:
        parts.append(f'  <XMLScript Type="XMLScript">{xml_script}</XMLScript>')
    if script:
        parts.append(f'  <PythonScript Type="PythonScript">{script}</PythonScript>')
    return "\n".join(parts + [extra, "</Simulation>\n"])


SPECS = ("from cc3d import CompuCellSetup\nfrom cc3d.core.PyCoreSpecs import PottsCore\n"
         "CompuCellSetup.register_specs(PottsCore(dim_x=20, dim_y=20))\nCompuCellSetup.run()\n")

# name: (files {relative path: text or bytes}, the model to check, validate exit, run exit or None, key words)
CASES = {
    "unclosed tag": ({"m.xml": "<CompuCell3D>\n <Potts>\n  <Steps>10</Step>\n </Potts>\n</CompuCell3D>\n"},
                     "m.xml", 1, 1, ["m.xml:3:", "malformed XML"]),
    "binary xml": ({"m.xml": bytes(range(256)) * 8}, "m.xml", 1, 1, ["m.xml:1:", "malformed XML"]),
    "empty file": ({"m.xml": ""}, "m.xml", 1, 1, ["Document is empty"]),
    "latin-1 bytes declared UTF-8": (
        {"m.xml": ('<?xml version="1.0" encoding="UTF-8"?>\n' + xml(potts="<!-- caf\xe9 -->")).encode("latin-1")},
        "m.xml", 1, 1, ["m.xml:", "encoding"]),
    "unknown encoding": ({"m.xml": '<?xml version="1.0" encoding="klingon-8"?>\n' + xml()}, "m.xml", 1, 1,
                         ["m.xml:1:", "malformed XML"]),
    "wrong root": ({"m.xml": xml(root="Potts")}, "m.xml", 1, 1, ["root element must be <CompuCell3D>"]),
    "negative dimension": ({"m.xml": xml(dims='x="-30" y="30" z="1"')}, "m.xml", 1, 1,
                           ["m.xml:2:", "Dimensions x must be a positive integer"]),
    "fractional dimension": ({"m.xml": xml(dims='x="30.5" y="30" z="1"')}, "m.xml", 0, None,   # as CompuCell3D
                             ["m.xml:2:", "Dimensions x: '30.5' read as 30"]),
    "non-numeric steps": ({"m.xml": xml(steps="many")}, "m.xml", 1, 1, ["m.xml:2:", "Steps"]),
    "infinite temperature": ({"m.xml": xml(potts="<Temperature>inf</Temperature>")}, "m.xml", 1, 1,
                             ["Temperature must be a finite number"]),
    "unknown plugin": ({"m.xml": xml(body='\n  <Plugin Name="Contakt"/>')}, "m.xml", 1, 1,
                       ["m.xml:5:", "unknown plugin 'Contakt'", "Contact"]),
    "plugin declared twice": ({"m.xml": xml(body='\n  <Plugin Name="Volume"><TargetVolume>1</TargetVolume>'
                                                 '<LambdaVolume>1</LambdaVolume></Plugin>')},
                              "m.xml", 1, 1, ["declared twice"]),
    "unknown cell type": ({"m.xml": xml(body='\n  <Plugin Name="Contact"><Energy Type1="A" Type2="B">1</Energy>'
                                             '</Plugin>')}, "m.xml", 1, 1, ["unknown cell type 'B'"]),
    "external entity": ({"m.xml": '<!DOCTYPE m [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n' + xml(steps="&e;")},
                        "m.xml", 1, 1, ["entit"]),
    "missing model file": ({}, "nope.xml", 1, 1, ["nope.xml", "no such file"]),
    "model is a folder": ({"dir.xml/x": ""}, "dir.xml", 1, 1, ["dir.xml", "is a folder"]),
    "missing PIF file": ({"m.xml": xml(body=pif("cells.piff"))}, "m.xml", 1, 1, ["m.xml:5:", "PIF file not found"]),
    "binary PIF file": ({"m.xml": xml(body=pif("cells.piff")), "cells.piff": b"\x89PNG\r\n\x1a\n\x00\x00" * 50},
                        "m.xml", 1, 1, ["m.xml:5:", "is a binary file"]),
    "PIF of secrets": ({"m.xml": xml(body=pif("cells.piff")), "cells.piff": (SECRET + "\n") * 20},
                       "m.xml", 1, 1, ["cells.piff:20:", "expected 8 fields"]),
    "PIF outside the project": ({"proj/m.xml": xml(body=pif("../shadow")), "shadow": (SECRET + "\n") * 20},
                                "proj/m.xml", 1, 1, ["lies outside the project folder", "shadow:1:"]),
    "PIF box outside the lattice": ({"m.xml": xml(body=pif("cells.piff")), "cells.piff": "1 A 0 40 0 4 0 0\n"},
                                    "m.xml", 1, 1, ["cells.piff:1:", "outside the lattice"]),
    "PIF unknown type": ({"m.xml": xml(body=pif("cells.piff")), "cells.piff": "1 Bodyy 0 4 0 4 0 0\n"},
                         "m.xml", 1, 1, ["unknown cell type 'Bodyy'"]),
    "missing concentration file": ({"m.xml": xml(body=conc("F.txt"))}, "m.xml", 1, 1,
                                   ["concentration file not found"]),
    "binary concentration file": ({"m.xml": xml(body=conc("F.txt")), "F.txt": b"\x00\xff" * 300}, "m.xml", 1, 1,
                                  ["is a binary file"]),
    "concentration site outside": ({"m.xml": xml(body=conc("F.txt")), "F.txt": "0 0 0 1\n99 0 0 1\n"},
                                   "m.xml", 1, 1, ["F.txt:2:", "outside the lattice"]),
    "huge 2D lattice": ({"m.xml": xml(dims='x="100000" y="100000" z="1"')}, "m.xml", 1, 1,
                        ["m.xml:2:", "needs about", "available on this machine", "100000x100000x1"]),
    "huge 3D lattice": ({"m.xml": xml(dims='x="5000" y="5000" z="5000"')}, "m.xml", 1, 1,
                        ["needs about", "TiB", "available on this machine"]),
    "cc3d not XML": ({"p.cc3d": b"\x00\x01garbage"}, "p.cc3d", 1, 1, ["p.cc3d:1:", "malformed XML"]),
    "cc3d XMLScript missing": ({"p.cc3d": cc3d()}, "p.cc3d", 1, 1, ["XMLScript not found"]),
    "cc3d names no script": ({"p.cc3d": cc3d(xml_script=None)}, "p.cc3d", 1, 1,
                             ["names neither an XMLScript nor a PythonScript"]),
    "cc3d wrong root": ({"p.cc3d": xml()}, "p.cc3d", 1, 1, ["<Simulation>"]),
    "cc3d bad version": ({"p.cc3d": cc3d(version="banana"), "Simulation/model.xml": xml()}, "p.cc3d", 0, None,
                         ["version 'banana' is not a version number"]),
    "cc3d script outside": ({"proj/p.cc3d": cc3d(script="../evil.py"), "proj/Simulation/model.xml": xml(),
                             "evil.py": "import os\nos._exit(99)\nfrom cc3d import CompuCellSetup\n"
                                        "CompuCellSetup.register_steppable(None)\nCompuCellSetup.run()\n"},
                            "proj/p.cc3d", 0, None, ["lies outside the project folder", "--exec"]),
    "cc3d XML built in Python": ({"p.cc3d": cc3d(xml_script=None, script="Simulation/main.py"),
                                  "Simulation/main.py": SPECS}, "p.cc3d", 3, None,
                                 ["builds its XML in Python", "main.py:3", "cpm validate --exec"]),
    "cc3d script syntax error": ({"p.cc3d": cc3d(script="Simulation/main.py"), "Simulation/model.xml": xml(),
                                  "Simulation/main.py": "def f(:\n"}, "p.cc3d", 1, None,
                                 ["main.py:1: the Python script has a syntax error"]),
    "cc3d script binary": ({"p.cc3d": cc3d(script="Simulation/main.py"), "Simulation/model.xml": xml(),
                            "Simulation/main.py": b"\x00\x01\x02" * 20}, "p.cc3d", 1, None,
                           ["main.py", "null bytes"]),
}


def make(tmp_path: Path, files: dict) -> None:
    for rel, content in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)


def check_clean(err: str, case: str) -> None:
    assert "Traceback" not in err, (case, err)
    assert not OWN_FRAME.search(err), (case, err)
    assert SECRET[WIDTH:] not in err and SECRET[WIDTH - 8:WIDTH + 8] not in err, (case, err)   # truncated


@pytest.fixture(autouse=True)
def fixed_memory(monkeypatch):
    monkeypatch.setenv("CPM_AVAILABLE_MEMORY", "64G")      # the huge lattices are refused on any machine


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 20


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input(case, tmp_path, capsys, monkeypatch):
    files, target, rc_validate, rc_run, words = CASES[case]
    make(tmp_path, files)
    monkeypatch.chdir(tmp_path)
    rc = cli(["validate", target])
    out = capsys.readouterr()
    assert rc == rc_validate, (case, out.err)
    check_clean(out.err, case)
    for w in words:
        assert w in out.err, (case, w, out.err)
    if "secret" in case.lower() or "outside" in case.lower():
        assert sum("$6$" in line for line in out.err.splitlines()) <= 1
    if rc_run is not None:
        rc = cli(["run", target, "--out", str(tmp_path / "out"), "--quiet"])
        err = capsys.readouterr().err
        assert rc == rc_run, (case, err)
        check_clean(err, case)
        assert words[-1] in err, (case, err)


@pytest.mark.parametrize("case", ["binary xml", "huge 2D lattice", "PIF outside the project",
                                  "cc3d XML built in Python"])
def test_bad_input_as_a_subprocess(case, tmp_path):
    files, target, rc_validate, rc_run, words = CASES[case]
    make(tmp_path, files)
    env = dict(os.environ, CPM_AVAILABLE_MEMORY="64G")
    r = subprocess.run([sys.executable, "-m", "cpm.cli", "validate", target], capture_output=True, text=True,
                       cwd=tmp_path, env=env)
    assert r.returncode == rc_validate, r.stderr
    check_clean(r.stderr, case)
    assert all(w in r.stderr for w in words), r.stderr


def test_sources_are_importable_from_a_checkout():
    assert (ROOT / "cpm" / "cli" / "__init__.py").is_file()
