"""cpm measure and cpm reproduce end to end, on tiny runs."""
import json
import os

import pytest

from cpm.cli import main


def test_measure_json(capsys):
    rc = main(["measure", "two-cell", "--runs", "2", "--cycles", "1", "--zone", "64", "--jobs", "1", "--json"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("D_um", "sigma_deg", "sigma_circular_deg", "F", "mean_direction_deg", "vectors", "seconds", "runs",
              "cycles"):
        assert k in d, k
    assert d["runs"] == 2 and d["cycles"] == 1 and len(d["vectors"]) == 2
    assert d["F"] <= d["D_um"] + 1e-12
    assert d["cc3d_version"] == "4.2.4"


def test_measure_text_and_outputs(tmp_path, capsys):
    out = tmp_path / "m"
    rc = main(["measure", "ENNNNLNNNNNNNNNNNNNNNNNNN", "--runs", "2", "--cycles", "1", "--zone", "64", "--jobs", "1",
               "--cc3d-version", "4.8", "--out", str(out), "-q"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "D = " in text and "σ = " in text and "F = " in text and "time " in text and "4.8" in text
    for f in ("measure.json", "vectors.csv", "tracks.csv", "fig4_vectors.png", "fig11_sector.png"):
        assert (out / f).stat().st_size > 0, f
    d = json.loads((out / "measure.json").read_text())
    assert d["cc3d_version"] == "4.8" and len(d["tracks"]) == 2 and d["track_mcs"] == [0, 400]


def test_measure_run_figures_one_picture_per_run(tmp_path, capsys):
    out = tmp_path / "m"
    rc = main(["measure", "two-cell", "--runs", "2", "--cycles", "1", "--zone", "60", "--jobs", "1",
               "--out", str(out), "--run-figures", "-q"])
    assert rc == 0
    assert sorted(f.name for f in (out / "runs").iterdir()) == ["run_00.png", "run_01.png"]
    assert all((out / "runs" / f).stat().st_size > 0 for f in ("run_00.png", "run_01.png"))
    assert not (tmp_path / "n").exists()
    assert main(["measure", "two-cell", "--runs", "1", "--cycles", "1", "--zone", "60", "--jobs", "1",
                 "--out", str(tmp_path / "n"), "-q"]) == 0
    assert not (tmp_path / "n" / "runs").exists()             # only when asked


def test_measure_errors(capsys):
    assert main(["measure", "4000050000000000000000009", "--jobs", "1"]) == 2
    assert "invalid symbol" in capsys.readouterr().err
    assert main(["measure", "--list"]) == 0
    assert "hand-crafted-right" in capsys.readouterr().out


def test_reproduce_tiny_and_resume(tmp_path, capsys):
    out = tmp_path / "r"
    args = ["reproduce", "--cycles", "1", "--runs", "2", "--rows", "two-cell", "--versions", "4.2.4,4.8",
            "--no-violations", "--jobs", "1", "--zone", "64", "--out", str(out)]
    assert main(args) == 0
    first = capsys.readouterr().out
    assert "two-cell" in first and "report:" in first
    report = (out / "report.md").read_text()
    assert "| two-cell (E beside L) |" in report and "4.8" in report and "![comparison]" in report
    cached = sorted(os.listdir(out / "rows"))
    assert len(cached) == 2
    mtimes = [os.path.getmtime(out / "rows" / f) for f in cached]
    assert main(args) == 0                                   # resumes: nothing recomputed
    assert [os.path.getmtime(out / "rows" / f) for f in cached] == mtimes
    assert capsys.readouterr().out.splitlines()[-2:] == first.splitlines()[-2:]
    assert (out / "figures" / "comparison.png").exists()
