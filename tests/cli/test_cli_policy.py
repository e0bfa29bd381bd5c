"""Issue 17 defects 6 and the policy of docs/cli.md.

* `cpm run` prints the model's warnings (those of `cpm validate`) once, before the progress bar,
  for a plain .xml, an XMLScript project and a Python project (also with --quiet);
* an unexpected error is one line naming the command and pointing at --debug; `cpm --debug`
  (or `--debug` after the command) shows the traceback;
* an error raised in the user's own steppable keeps its traceback, limited to the user's files.
"""
import shutil
import textwrap
from pathlib import Path

import pytest

from cpm.cli import main as cli

ROOT = Path(__file__).resolve().parents[2]
CELLSORT = ROOT / "models" / "cellsort" / "cellsort.xml"
PYTHON_PROJECT = ROOT / "models" / "cellsort_python"


def small_xml(text=None):
    xml = text or CELLSORT.read_text()
    xml = xml.replace('<Dimensions x="100" y="100" z="1"/>', '<Dimensions x="20" y="20" z="1"/>')
    xml = xml.replace('<Center x="50" y="50" z="0"/>', '<Center x="10" y="10" z="0"/>')
    return xml.replace("<Radius>40</Radius>", "<Radius>6</Radius>").replace("<Steps>1000</Steps>", "<Steps>3</Steps>")


def warned_once_before_the_bar(err, fragment):
    lines = [ln for ln in err.replace("\r", "\n").splitlines() if fragment in ln]
    assert len(lines) == 1 and lines[0].startswith("warning: "), err
    bar = err.find("[###")
    assert bar < 0 or err.find(fragment) < bar, err


@pytest.mark.parametrize("edit,fragment", [
    (lambda x: x.replace("<Steps>3</Steps>", "<Steps>3e1</Steps>"), "Steps"),
    (lambda x: x.replace('<Dimensions x="20"', '<Dimensions x="20.7"'), "Dimensions"),
], ids=["steps-1e3", "dimensions-float"])
def test_run_prints_the_model_warnings_once_before_the_progress_bar(tmp_path, capsys, edit, fragment):
    m = tmp_path / "m.xml"
    m.write_text(edit(small_xml()))
    assert cli(["validate", str(m)]) == 0
    validate_err = capsys.readouterr().err
    assert f"warning: {m}" in validate_err and fragment in validate_err
    assert cli(["run", str(m), "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    warned_once_before_the_bar(err, fragment)
    assert validate_err.strip() in err                          # the same warning as cpm validate's
    assert cli(["run", str(m), "--out", str(tmp_path / "q"), "--quiet"]) == 0
    warned_once_before_the_bar(capsys.readouterr().err, fragment)


def test_run_prints_an_unknown_cc3d_version_warning(tmp_path, capsys):
    (tmp_path / "Simulation").mkdir()
    (tmp_path / "Simulation" / "m.xml").write_text(small_xml())
    p = tmp_path / "p.cc3d"
    p.write_text('<Simulation version="four-eight">\n  <XMLScript Type="XMLScript">Simulation/m.xml</XMLScript>\n'
                 '</Simulation>\n')
    assert cli(["run", str(p), "--out", str(tmp_path / "o")]) == 0
    warned_once_before_the_bar(capsys.readouterr().err, "four-eight")


def test_python_project_warnings_are_printed_too(tmp_path, capsys):
    proj = tmp_path / "proj"
    shutil.copytree(PYTHON_PROJECT, proj)
    cc3d = proj / "cellsort_python.cc3d"
    cc3d.write_text(cc3d.read_text().replace('version="4.8.0"', 'version="four-eight"'))
    assert cli(["run", str(cc3d), "--steps", "2", "--out", str(tmp_path / "o"), "--quiet"]) == 0
    warned_once_before_the_bar(capsys.readouterr().err, "four-eight")


def test_unexpected_error_is_one_line_and_debug_shows_the_traceback(tmp_path, capsys, monkeypatch):
    from cpm.cli import validate

    def broken(args):
        raise ZeroDivisionError("division by zero in the checker")
    monkeypatch.setattr(validate, "main", broken)
    assert cli(["validate", str(CELLSORT)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.splitlines()[0] == "cpm validate: unexpected error: ZeroDivisionError: division by zero in the checker"
    assert "--debug" in err and len(err.splitlines()) == 2
    for argv in (["--debug", "validate", str(CELLSORT)], ["validate", str(CELLSORT), "--debug"]):
        assert cli(argv) == 1
        err = capsys.readouterr().err
        assert "Traceback (most recent call last)" in err and "in broken" in err


def test_user_steppable_error_keeps_only_the_users_traceback(tmp_path, capsys):
    proj = tmp_path / "proj"
    shutil.copytree(PYTHON_PROJECT, proj)
    stp = proj / "Simulation" / "cellsort_pythonSteppables.py"
    stp.write_text(stp.read_text() + textwrap.dedent('''

        def _boom(self, mcs):
            if mcs == 2:
                raise ValueError("boom in the user's step")
        for _name, _cls in list(globals().items()):
            if isinstance(_cls, type) and hasattr(_cls, "step") and _cls.__module__ == __name__:
                _cls.step = _boom
        '''))
    assert cli(["run", str(proj / "cellsort_python.cc3d"), "--steps", "10", "--out", str(tmp_path / "o"),
                "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "ValueError: boom in the user's step" in err
    assert "Traceback (most recent call last)" in err and "cellsort_pythonSteppables.py" in err
    assert "/cpm/" not in err and "/steppables/" not in err            # none of cpm's own frames
