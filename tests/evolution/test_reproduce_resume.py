"""cpm reproduce through the task runner: each run is kept in DIR/runs/, so a row lost or never
written (a kill after its last run) is rebuilt from the stored runs without running anything, to
the same numbers; a damaged cached row is one message, exit 1.  Tiny real runs (T = 1, K = 2)."""
import json
import os

import pytest

from cpm.cli import main

ARGS = ["reproduce", "--cycles", "1", "--runs", "2", "--rows", "two-cell", "--versions", "4.2.4",
        "--no-violations", "--jobs", "1", "--zone", "64"]


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    out = tmp_path_factory.mktemp("rep") / "r"
    assert main(ARGS + ["--out", str(out)]) == 0
    return out


def test_rows_are_rebuilt_from_stored_runs_without_running(done, tmp_path, monkeypatch, capsys):
    import shutil
    from cpm.protocell import replicates
    out = tmp_path / "r"
    shutil.copytree(done, out)
    (row,) = os.listdir(out / "rows")
    before = json.loads((out / "rows" / row).read_text())
    assert len(os.listdir(out / "runs")) == 2                       # K = 2 runs, one file each
    os.remove(out / "rows" / row)

    def no_runs(task):
        raise AssertionError("a stored run was run again")
    monkeypatch.setattr(replicates, "run_task", no_runs)
    assert main(ARGS + ["--out", str(out)]) == 0
    assert json.loads((out / "rows" / row).read_text()) == before     # timing included: the same runs


def test_damaged_cached_row_is_one_message(done, tmp_path, capsys):
    import shutil
    out = tmp_path / "r"
    shutil.copytree(done, out)
    (row,) = os.listdir(out / "rows")
    (out / "rows" / row).write_text('{"D_um": 1.')
    capsys.readouterr()
    assert main(ARGS + ["--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert str(out / "rows" / row) in err and "delete it (or run with --fresh)" in err
