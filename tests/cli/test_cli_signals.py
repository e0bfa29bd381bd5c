"""Issue 17 defect 1: Ctrl-C (SIGINT) or SIGTERM during `cpm run` (plain .xml, a .cc3d with only
an XMLScript, a .cc3d with Python steppables) and `cpm measure` ends cleanly.

The real signal is sent to a real `cpm` process once it is simulating: the test waits for the
progress bar ("MCS/s" on stderr, shown after 2 s of MCS loop) or, for `cpm measure`, for the
first finished run ("runs 1/"), never for a fixed time.  A run must then stop at an MCS, write
summary.json with "interrupted": true, the MCS reached and the signal, cells.csv and
field.png, and exit 128 + the signal number, without a traceback.
"""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CELLSORT = ROOT / "models" / "cellsort" / "cellsort.xml"
PYTHON_PROJECT = ROOT / "models" / "cellsort_python" / "cellsort_python.cc3d"
STEPS = 10_000_000          # never reached: the signal comes first
WAIT_S = 600                # generous: the machine may be shared; the wait ends at the marker


def start(args, tmp_path):
    err = open(tmp_path / "stderr.txt", "w")
    out = open(tmp_path / "stdout.txt", "w")
    p = subprocess.Popen([sys.executable, "-m", "cpm.cli", *map(str, args)], stdout=out, stderr=err, cwd=tmp_path)
    return p


def wait_for(p, tmp_path, marker):
    t0 = time.monotonic()
    while time.monotonic() - t0 < WAIT_S:
        if marker in (tmp_path / "stderr.txt").read_text():
            return
        if p.poll() is not None:
            pytest.fail(f"cpm ended (exit {p.returncode}) before {marker!r}: {(tmp_path / 'stderr.txt').read_text()}")
        time.sleep(0.2)
    p.kill()
    pytest.fail(f"no {marker!r} within {WAIT_S} s")


def interrupt(p, tmp_path, sig, marker="MCS/s"):
    wait_for(p, tmp_path, marker)
    p.send_signal(sig)
    rc = p.wait(timeout=WAIT_S)
    return rc, (tmp_path / "stderr.txt").read_text(), (tmp_path / "stdout.txt").read_text()


def check_run_folder(out, sig):
    s = json.loads((out / "summary.json").read_text())
    assert s["interrupted"] is True and s["signal"] == sig.name
    assert 0 < s["mcs"] < STEPS
    rows = (out / "cells.csv").read_text().splitlines()
    assert rows[0].startswith("id,type,volume") and len(rows) > 10
    assert (out / "field.png").stat().st_size > 1000
    return s


def xml_only_project(tmp_path):
    proj = tmp_path / "proj"
    (proj / "Simulation").mkdir(parents=True)
    (proj / "Simulation" / "cellsort.xml").write_text(CELLSORT.read_text())
    (proj / "xmlonly.cc3d").write_text('<Simulation version="4.8.0">\n'
                                       '  <XMLScript Type="XMLScript">Simulation/cellsort.xml</XMLScript>\n'
                                       '</Simulation>\n')
    return proj / "xmlonly.cc3d"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_plain_xml_run_keeps_the_run_folder(tmp_path, sig):
    out = tmp_path / "out"
    p = start(["run", CELLSORT, "--steps", STEPS, "--out", out, "--seed", "1"], tmp_path)
    rc, err, stdout = interrupt(p, tmp_path, sig)
    assert rc == 128 + sig, err
    assert "Traceback" not in err
    s = check_run_folder(out, sig)
    assert f"interrupted by {sig.name} after {s['mcs']} of {STEPS} MCS" in err
    assert f"MCS {s['mcs']} " in stdout                 # the summary is still printed


def test_sigterm_during_xml_only_cc3d_run_keeps_the_run_folder(tmp_path):
    out = tmp_path / "out"
    p = start(["run", xml_only_project(tmp_path), "--steps", STEPS, "--out", out], tmp_path)
    rc, err, _ = interrupt(p, tmp_path, signal.SIGTERM)
    assert rc == 143 and "Traceback" not in err
    check_run_folder(out, signal.SIGTERM)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_during_python_project_run_keeps_the_run_folder(tmp_path, sig):
    out = tmp_path / "out"
    p = start(["run", PYTHON_PROJECT, "--steps", STEPS, "--out", out, "--seed", "2"], tmp_path)
    rc, err, _ = interrupt(p, tmp_path, sig)
    assert rc == 128 + sig, err
    assert "Traceback" not in err
    s = check_run_folder(out, sig)
    assert s["steppables"] and "error" not in s            # not reported as an error of the script
    assert (out / "return_object.json").exists()


@pytest.mark.parametrize("sig,jobs", [(signal.SIGINT, 2), (signal.SIGTERM, 1)], ids=["SIGINT-2-workers",
                                                                                     "SIGTERM-inline"])
def test_signal_during_measure_exits_cleanly(tmp_path, sig, jobs):
    out = tmp_path / "m"
    # 4 short runs: the signal comes after the first finished one, while others are in flight
    p = start(["measure", "hand-crafted-right", "--runs", "4", "--cycles", "15", "--zone", "100", "--jobs", jobs,
               "--out", out], tmp_path)
    rc, err, stdout = interrupt(p, tmp_path, sig, marker="runs 1/4")
    assert rc == 128 + sig, err
    assert "Traceback" not in err
    assert f"interrupted by {sig.name} after" in err and "no metrics written" in err
    assert not (out / "measure.json").exists() and "D = " not in stdout


def test_library_ctrl_c_in_a_project_keeps_the_run_folder(tmp_path):
    """Without the cpm command's handler (cpm.api, CC3DCaller) Python's own KeyboardInterrupt
    becomes RunInterrupted carrying the MCS reached, and the run folder is written."""
    import shutil
    from cpm import api
    from cpm.interrupts import RunInterrupted
    proj = tmp_path / "proj"
    shutil.copytree(PYTHON_PROJECT.parent, proj)
    stp = proj / "Simulation" / "cellsort_pythonSteppables.py"
    stp.write_text(stp.read_text() + (
        "\n\ndef _ctrl_c(self, mcs):\n"
        "    if mcs == 3:\n"
        "        raise KeyboardInterrupt\n"
        "for _cls in [c for c in list(globals().values()) if isinstance(c, type) and c.__module__ == __name__]:\n"
        "    if hasattr(_cls, 'step'):\n"
        "        _cls.step = _ctrl_c\n"))
    out = tmp_path / "out"
    with pytest.raises(RunInterrupted) as info:
        api.run_project(str(proj / "cellsort_python.cc3d"), out=str(out), steps=50, seed=1)
    assert info.value.name == "SIGINT" and info.value.result.mcs == 3
    s = json.loads((out / "summary.json").read_text())
    assert s["interrupted"] is True and s["signal"] == "SIGINT" and s["mcs"] == 3 and "error" not in s
    assert (out / "cells.csv").exists() and (out / "field.png").exists()
