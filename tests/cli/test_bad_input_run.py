"""A table of bad command lines and run inputs (issue 17 defects 10 and the TestRun part of 11,
and the policy of docs/cli.md): each gives its exit status (2 bad command line, 1 bad model or
input), one message with the key words below, and no traceback through cpm's own files.

Rows run in-process through cpm.cli.main (argparse's exit is caught), in a fresh folder.
"""
import os
import textwrap
from pathlib import Path

import pytest

from cpm.cli import main as cli

ROOT = Path(__file__).resolve().parents[2]
CELLSORT = ROOT / "models" / "cellsort" / "cellsort.xml"
EVOLVE_YAML = ROOT / "models" / "protocell" / "evolve.yaml"
HEADER = ("change_pixel_x,change_pixel_y,change_pixel_z,neighbor_change_pixel_x,neighbor_change_pixel_y,"
          "neighbor_change_pixel_z,motility,pixel_copy_accepted,acceptance_function_probability,Contact,Volume")


def small_model(folder: Path, test_run=False, steps="5") -> Path:
    """cellsort on a 20 x 20 lattice (the same energy terms, so the same compiled kernels)."""
    folder.mkdir(parents=True, exist_ok=True)
    xml = CELLSORT.read_text().replace('<Dimensions x="100" y="100" z="1"/>', '<Dimensions x="20" y="20" z="1"/>')
    xml = xml.replace('<Center x="50" y="50" z="0"/>', '<Center x="10" y="10" z="0"/>')
    xml = xml.replace("<Radius>40</Radius>", "<Radius>6</Radius>")
    xml = xml.replace("<Steps>1000</Steps>", f"<Steps>{steps}</Steps>" + ("<TestRun/>" if test_run else ""))
    (folder / "m.xml").write_text(xml)
    return folder / "m.xml"


def trace(folder: Path, text: str) -> None:
    (folder / "potts_data_output.csv").write_text(text)


ROW = "10,10,0,11,10,0,10.000000,1,0.500000,2.000000,1.000000"


def setup_missing_trace(tmp):
    small_model(tmp / "scene", test_run=True)


def setup_truncated_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    trace(tmp / "scene", HEADER + "\n" + ROW + "\n" + ROW[:17] + "\n")


def setup_bad_header_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    trace(tmp / "scene", "x,y,z\n1,2,3\n")


def setup_empty_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    trace(tmp / "scene", "")


def setup_word_in_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    trace(tmp / "scene", HEADER + "\n" + ROW.replace("0.500000", "half") + "\n")


def setup_header_only_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    trace(tmp / "scene", HEADER + "\n")


def setup_folder_trace(tmp):
    small_model(tmp / "scene", test_run=True)
    (tmp / "scene" / "potts_data_output.csv").mkdir()


def setup_model(tmp):
    small_model(tmp / "scene")


def setup_file(tmp):
    small_model(tmp / "scene")
    (tmp / "afile").write_text("x")


def setup_malformed(tmp):
    (tmp / "broken.xml").write_text("<CompuCell3D>\n <Potts>\n  <Steps>10</Step>\n </Potts>\n</CompuCell3D>\n")


def setup_project_without_xml(tmp):
    (tmp / "p.cc3d").write_text('<Simulation version="4.8.0">\n'
                                '  <XMLScript Type="XMLScript">Simulation/missing.xml</XMLScript>\n</Simulation>\n')


def setup_not_a_project(tmp):
    (tmp / "p.cc3d").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00binary")


def setup_run_folder(tmp):
    small_model(tmp / "scene")
    (tmp / "o").mkdir()
    (tmp / "o" / "summary.json").write_text("{}")


MODEL = "{tmp}/scene/m.xml"
#   id, argv, setup, exit status, key words of the message (stderr)
TABLE = [
    # command-line values the XML would refuse (defect 10): exit 2, one line naming the option
    ("steps-negative", ["run", str(CELLSORT), "--steps", "-5"], None, 2, ["--steps", ">= 0", "-5"]),
    ("steps-float", ["run", str(CELLSORT), "--steps", "1e3"], None, 2, ["--steps", "write it as 1000"]),
    ("steps-word", ["run", str(CELLSORT), "--steps", "many"], None, 2, ["--steps", "whole number"]),
    ("seed-negative", ["run", str(CELLSORT), "--seed", "-7"], None, 2, ["--seed", "unsigned 32-bit", "-7"]),
    ("seed-too-big", ["run", str(CELLSORT), "--seed", str(2 ** 32)], None, 2, ["--seed", "4294967295"]),
    ("snapshot-every-negative", ["run", str(CELLSORT), "--snapshot-every", "-1"], None, 2, ["--snapshot-every"]),
    ("png-every-negative", ["run", str(CELLSORT), "--png-every", "-2"], None, 2, ["--png-every"]),
    ("cc3d-version-banana", ["run", str(CELLSORT), "--cc3d-version", "banana"], None, 2,
     ["--cc3d-version", "banana", "4.2.4", "4.8.0"]),
    ("sampler-unknown", ["run", str(CELLSORT), "--sampler", "fast"], None, 2, ["--sampler", "exact", "boundary"]),
    ("measure-zone-0", ["measure", "two-cell", "--zone", "0"], None, 2, ["--zone", ">= 1"]),
    ("measure-zone-negative", ["measure", "two-cell", "--zone", "-64"], None, 2, ["--zone", ">= 1"]),
    ("measure-jobs-negative", ["measure", "two-cell", "--jobs", "-1"], None, 2, ["--jobs", ">= 1"]),
    ("measure-jobs-0", ["measure", "two-cell", "--jobs", "0"], None, 2, ["--jobs", ">= 1"]),
    ("measure-runs-0", ["measure", "two-cell", "--runs", "0"], None, 2, ["--runs", ">= 1"]),
    ("measure-cycles-0", ["measure", "two-cell", "--cycles", "0"], None, 2, ["--cycles", ">= 1"]),
    ("measure-seed-negative", ["measure", "two-cell", "--seed", "-1"], None, 2, ["--seed"]),
    ("measure-cc3d-version", ["measure", "two-cell", "--cc3d-version", "banana"], None, 2, ["--cc3d-version"]),
    ("evolve-workers-0", ["evolve", str(EVOLVE_YAML), "--workers", "0"], None, 2, ["--workers", ">= 1"]),
    ("evolve-workers-negative", ["evolve", str(EVOLVE_YAML), "--workers", "-3"], None, 2, ["--workers", ">= 1"]),
    ("reproduce-jobs-0", ["reproduce", "--jobs", "0"], None, 2, ["--jobs", ">= 1"]),
    ("exec-seed-negative", ["exec", "--seed", "-1", "x.py"], None, 2, ["--seed"]),
    ("validate-cc3d-version", ["validate", str(CELLSORT), "--cc3d-version", "4.x"], None, 2, ["--cc3d-version"]),
    ("unknown-command", ["frobnicate"], None, 2, ["invalid choice", "frobnicate"]),
    ("unknown-option", ["run", str(CELLSORT), "--stpes", "5"], None, 2, ["unrecognized arguments", "--stpes"]),
    # bad models and inputs: exit 1, the file named
    ("model-missing", ["run", "{tmp}/nothing.xml"], None, 1, ["nothing.xml", "no such file"]),
    ("model-is-a-folder", ["run", "{tmp}"], None, 1, ["is a folder"]),
    ("model-malformed", ["run", "{tmp}/broken.xml"], setup_malformed, 1, ["broken.xml:3"]),
    ("project-xml-missing", ["run", "{tmp}/p.cc3d"], setup_project_without_xml, 1, ["missing.xml"]),
    ("project-binary", ["run", "{tmp}/p.cc3d"], setup_not_a_project, 1, ["p.cc3d"]),
    # the output folder (defects 2, 9, 11)
    ("out-is-a-file", ["run", MODEL, "--out", "{tmp}/afile"], setup_file, 1, ["afile", "existing file"]),
    ("out-under-a-file", ["run", MODEL, "--out", "{tmp}/afile/run"], setup_file, 1, ["afile is a file"]),
    ("out-holds-a-run", ["run", MODEL, "--out", "{tmp}/o"], setup_run_folder, 1, ["--overwrite", "summary.json"]),
    # <TestRun/> with a broken trace (defect 11): exit 1, the trace file named, before any MCS
    ("testrun-trace-missing", ["run", MODEL, "--out", "{tmp}/o"], setup_missing_trace, 1,
     ["potts_data_output.csv", "TestRun"]),
    ("testrun-trace-truncated", ["run", MODEL, "--out", "{tmp}/o"], setup_truncated_trace, 1,
     ["potts_data_output.csv:3", "the header has 11 columns"]),
    ("testrun-trace-bad-header", ["run", MODEL, "--out", "{tmp}/o"], setup_bad_header_trace, 1,
     ["potts_data_output.csv:1", "header"]),
    ("testrun-trace-empty", ["run", MODEL, "--out", "{tmp}/o"], setup_empty_trace, 1,
     ["potts_data_output.csv:1", "empty"]),
    ("testrun-trace-word", ["run", MODEL, "--out", "{tmp}/o"], setup_word_in_trace, 1,
     ["potts_data_output.csv:2", "'half' is not a number"]),
    ("testrun-trace-header-only", ["run", MODEL, "--out", "{tmp}/o"], setup_header_only_trace, 1,
     ["potts_data_output.csv", "no recorded attempts"]),
    ("testrun-trace-is-a-folder", ["run", MODEL, "--out", "{tmp}/o"], setup_folder_trace, 1,
     ["potts_data_output.csv", "is a folder"]),
]


def call(argv):
    try:
        return cli(argv)
    except SystemExit as e:                      # argparse's own exit
        return e.code


@pytest.mark.parametrize("row", TABLE, ids=[r[0] for r in TABLE])
def test_bad_input(row, tmp_path, monkeypatch, capsys):
    name, argv, setup, status, words = row
    monkeypatch.chdir(tmp_path)
    if setup:
        setup(tmp_path)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    rc = call(argv)
    err = capsys.readouterr().err
    assert rc == status, err
    assert "Traceback" not in err and "/cpm/" not in err, err
    for w in words:
        assert w in err, (w, err)
    if status == 2:
        assert len(err.strip().splitlines()) == 1, err          # one line
    if name.startswith("testrun"):
        assert not (tmp_path / "o" / "summary.json").exists()   # refused before the first MCS


def test_table_is_large_enough():
    assert len(TABLE) >= 20
