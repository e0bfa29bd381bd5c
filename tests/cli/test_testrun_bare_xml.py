"""<TestRun/> scenes run from their bare Simulation/<model>.xml: the PIF file and the recorded trace
are found in the project folder above Simulation/ (CompuCell3D projects write their paths relative
to it), and a run with no sweep to replay says the trace was not checked instead of passing."""
from __future__ import annotations

import subprocess
import sys

import pytest

from tests.conftest import CONFORMANCE


def _cpm(*args, cwd):
    return subprocess.run([sys.executable, "-m", "cpm.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


def _xml(scene, name):
    p = CONFORMANCE / scene / "Simulation" / name
    if not p.exists():
        pytest.skip(f"conformance scene not found at {p}")
    return p


def test_bare_xml_finds_pif_and_trace_above_simulation_folder(tmp_path):
    xml = _xml("oriented-cellsort_test_run", "oriented-cellsort.xml")
    p = _cpm("run", xml, "--cc3d-version", "4.2.4", "--out", tmp_path / "run", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "TestRun passed: 1546 recorded attempts" in p.stdout


def test_testrun_without_a_sweep_is_reported_not_checked(tmp_path):
    xml = _xml("cellsort_test_run", "cellsort_2D.xml")          # <Steps>1</Steps>; 4.8 skips MCS 0
    p = _cpm("run", xml, "--out", tmp_path / "run", cwd=tmp_path)
    assert p.returncode == 1
    assert "TestRun NOT checked" in p.stderr and "--cc3d-version 4.2.4" in p.stderr
    assert "TestRun passed" not in p.stdout
