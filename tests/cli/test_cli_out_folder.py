"""Issue 17 defects 2, 9 and the --out part of 11: the output folder is checked and prepared
before the first MCS; two runs never mix in one folder.

Policy (docs/cli.md): a new or empty folder is used; a folder holding files is refused unless
--overwrite, which clears it, and only when it is a cpm run folder.  The read-only folder is
made with chmod; as root (which ignores permissions) the command runs under setpriv without
CAP_DAC_OVERRIDE, i.e. as the same user subject to the folder's permissions.
"""
import errno
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from cpm.cli import main as cli

ROOT = Path(__file__).resolve().parents[2]
CELLSORT = ROOT / "models" / "cellsort" / "cellsort.xml"
PYTHON_PROJECT = ROOT / "models" / "cellsort_python" / "cellsort_python.cc3d"


def permission_bound():
    """Command prefix under which folder permissions apply (empty unless running as root)."""
    if os.geteuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    drop = [setpriv, "--bounding-set", "-dac_override,-dac_read_search,-fowner"] if setpriv else None
    if drop is None or subprocess.run(drop + ["true"], capture_output=True).returncode != 0:
        pytest.skip("running as root, which ignores folder permissions, and setpriv cannot drop CAP_DAC_OVERRIDE")
    return drop


def read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    return ro


def run_cpm(prefix, *args, cwd):
    return subprocess.run(prefix + [sys.executable, "-m", "cpm.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


def one_line_error(err):
    assert "Traceback" not in err and "/cpm/" not in err, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize("model", [CELLSORT, PYTHON_PROJECT], ids=["xml", "python-project"])
@pytest.mark.parametrize("where", ["read-only", "inside-read-only"])
def test_unwritable_out_is_refused_before_the_first_mcs(tmp_path, model, where):
    prefix = permission_bound()
    ro = read_only_folder(tmp_path)
    out = ro if where == "read-only" else ro / "sub"
    p = run_cpm(prefix, "run", model, "--steps", "5", "--out", out, cwd=tmp_path)
    assert p.returncode == 1
    line = one_line_error(p.stderr)
    assert str(out) in line and ("not writable" in line or "permission denied" in line)
    assert "script" not in line                     # a .cc3d's folder problem is not blamed on its script
    assert "MCS" not in p.stdout                    # nothing ran
    assert list(ro.iterdir()) == []


@pytest.mark.parametrize("model", [CELLSORT, PYTHON_PROJECT], ids=["xml", "python-project"])
def test_out_under_a_file_or_naming_a_file_is_one_line(tmp_path, capsys, model):
    f = tmp_path / "notes.txt"
    f.write_text("mine")
    assert cli(["run", str(model), "--steps", "3", "--out", str(f / "run")]) == 1
    line = one_line_error(capsys.readouterr().err)
    assert f"{f} is a file" in line
    assert cli(["run", str(model), "--steps", "3", "--out", str(f)]) == 1
    line = one_line_error(capsys.readouterr().err)
    assert "is an existing file, not a folder" in line
    assert f.read_text() == "mine"


def test_measure_out_is_checked_before_measuring(tmp_path):
    prefix = permission_bound()
    ro = read_only_folder(tmp_path)
    p = run_cpm(prefix, "measure", "hand-crafted-right", "--runs", "2", "--cycles", "50", "--jobs", "1",
                "--out", ro / "m", cwd=tmp_path)
    assert p.returncode == 1
    line = one_line_error(p.stderr)
    assert "permission denied" in line and "D = " not in p.stdout


def test_measure_prints_its_result_before_writing_files(tmp_path, capsys, monkeypatch):
    from cpm.cli import measure

    def disk_full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "m" / "measure.json"))
    monkeypatch.setattr(measure, "write_outputs", disk_full)
    rc = cli(["measure", "two-cell", "--runs", "2", "--cycles", "1", "--zone", "64", "--jobs", "1", "-q",
              "--out", str(tmp_path / "m")])
    cap = capsys.readouterr()
    assert rc == 1
    assert "D = " in cap.out and "F = " in cap.out               # the result is not lost
    assert "No space left on device" in cap.err and "the result above is complete" in cap.err
    assert "Traceback" not in cap.err


def test_second_run_into_the_same_out_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli(["run", str(CELLSORT), "--steps", "4", "--out", str(out), "--quiet", "--seed", "3"]) == 0
    first = (out / "summary.json").read_text()
    assert cli(["run", str(CELLSORT), "--steps", "2", "--out", str(out), "--quiet"]) == 1
    line = one_line_error(capsys.readouterr().err)
    assert "--overwrite" in line and "summary.json" in line
    assert (out / "summary.json").read_text() == first             # the first run is untouched


def test_overwrite_clears_the_old_run_so_no_stale_snapshots_remain(tmp_path):
    out = tmp_path / "out"
    assert cli(["run", str(CELLSORT), "--steps", "6", "--png-every", "2", "--out", str(out), "--quiet"]) == 0
    assert len(list((out / "snapshots").iterdir())) == 3
    assert cli(["run", str(CELLSORT), "--steps", "2", "--png-every", "2", "--out", str(out), "--quiet",
                "--overwrite"]) == 0
    assert sorted(f.name for f in (out / "snapshots").iterdir()) == ["field_0000002.png"]
    assert json.loads((out / "summary.json").read_text())["mcs"] == 2


def test_overwrite_never_clears_a_folder_that_is_not_a_run_folder(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("keep me")
    assert cli(["run", str(CELLSORT), "--steps", "2", "--out", str(mine), "--overwrite", "--quiet"]) == 1
    line = one_line_error(capsys.readouterr().err)
    assert "not a cpm run folder" in line
    assert (mine / "thesis.tex").read_text() == "keep me"


def test_measure_refuses_a_folder_with_another_measurement(tmp_path, capsys):
    out = tmp_path / "m"
    out.mkdir()
    (out / "measure.json").write_text("{}")
    assert cli(["measure", "two-cell", "--runs", "1", "--cycles", "1", "--zone", "64", "--jobs", "1",
                "--out", str(out)]) == 1
    cap = capsys.readouterr()
    assert "--overwrite" in one_line_error(cap.err) and "D = " not in cap.out
