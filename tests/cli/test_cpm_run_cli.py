"""The cpm command: run writes the run folder with the documented summary keys; bad input
exits 1 with the report (file:line) and no traceback."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "models" / "cellsort" / "cellsort.xml"


def cpm(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "cpm.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


def test_run_writes_summary_cells_and_picture(tmp_path):
    p = cpm("run", MODEL, "--steps", "20", "--out", tmp_path, "--seed", "5")
    assert p.returncode == 0, p.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    for key in ("mcs", "attempts", "accepted", "seconds", "compile_seconds", "attempts_per_second", "seed",
                "sampler", "cc3d_version", "cpm_version"):
        assert key in s, key
    assert s["mcs"] == 20 and s["seed"] == 5 and s["sampler"] == "boundary"
    assert s["attempts"] == 19 * 100 * 100          # 4.8 semantics: no sweep at MCS 0
    rows = (tmp_path / "cells.csv").read_text().splitlines()
    assert rows[0] == "id,type,volume,surface,xCOM,yCOM,zCOM" and len(rows) > 100
    assert (tmp_path / "field.png").stat().st_size > 1000
    assert "MCS 20" in p.stdout


def test_same_seed_same_run(tmp_path):
    a = cpm("run", MODEL, "--steps", "15", "--out", tmp_path / "a", "--quiet")
    b = cpm("run", MODEL, "--steps", "15", "--out", tmp_path / "b", "--quiet")
    assert a.returncode == b.returncode == 0
    assert (tmp_path / "a" / "cells.csv").read_text() == (tmp_path / "b" / "cells.csv").read_text()


def test_bad_model_exits_1_with_located_report_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text(MODEL.read_text().replace('<Dimensions x="100"', '<Dimensions x="-100"')
                   .replace('Type1="NonCondensing" Type2="Medium"', 'Type1="NonCondensin" Type2="Medium"'))
    for cmd in ("run", "validate"):
        p = cpm(cmd, bad, "--out", tmp_path / "o") if cmd == "run" else cpm(cmd, bad)
        assert p.returncode == 1
        assert "Traceback" not in p.stderr
        assert f"{bad}:" in p.stderr
        assert "NonCondensing" in p.stderr            # close-match suggestion
        assert "Dimensions" in p.stderr


def test_malformed_xml_reports_line(tmp_path):
    bad = tmp_path / "broken.xml"
    bad.write_text("<CompuCell3D>\n <Potts>\n  <Steps>10</Step>\n </Potts>\n</CompuCell3D>\n")
    p = cpm("validate", bad)
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert f"{bad}:3" in p.stderr


def test_validate_project_whose_xml_is_built_in_python(tmp_path):
    """With --exec the main script is exec'd up to CompuCellSetup.run() (nothing runs); its XML is checked."""
    import shutil
    proj = ROOT / "models" / "cellsort_python"
    p = cpm("validate", "--exec", proj / "cellsort_python.cc3d")
    assert p.returncode == 0, p.stderr
    assert "lattice 80x80x1" in p.stdout and "Contact" in p.stdout
    bad = tmp_path / "proj"
    shutil.copytree(proj, bad)
    script = bad / "Simulation" / "cellsort_python.py"
    text = script.read_text()
    assert '"Dimensions", {"x": 80' in text
    script.write_text(text.replace('"Dimensions", {"x": 80', '"Dimensions", {"x": -80'))
    p = cpm("validate", "--exec", bad / "cellsort_python.cc3d")
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "Dimensions" in p.stderr and f"{script}:" in p.stderr       # the script that built the XML


def test_run_options_progress_snapshots_and_version_override(tmp_path):
    p = cpm("run", MODEL, "--steps", "6", "--out", tmp_path, "--seed", "2", "--sampler", "exact",
            "--cc3d-version", "3.6.1", "--png-every", "3")
    assert p.returncode == 0, p.stderr
    assert "[##############################] 6/6 MCS" in p.stderr and "MCS/s" in p.stderr   # the final bar
    s = json.loads((tmp_path / "summary.json").read_text())
    assert (s["sampler"], s["rng"], s["cc3d_version"], s["seed"]) == ("exact", "knuth", "3.6.1", 2)
    assert s["attempts"] == 6 * 100 * 100              # before 4.7: a sweep at MCS 0 as well
    assert s["compile_seconds"] >= 0 and s["seconds"] > 0 and s["attempts_per_second"] > 0
    assert sorted(f.name for f in (tmp_path / "snapshots").iterdir()) == ["field_0000003.png",
                                                                         "field_0000006.png"]
    q = cpm("run", MODEL, "--steps", "6", "--out", tmp_path / "q", "--quiet")
    assert q.returncode == 0 and q.stdout == "" and "MCS/s" not in q.stderr
