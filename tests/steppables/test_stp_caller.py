"""CC3DCaller (cc3d-semantics §3.3) and ``cpm exec``: batch drivers run unchanged."""
import json
import sys
import textwrap
from pathlib import Path

import pytest

from cpm.cli import main as cli
from steppables import compucellsetup as setup
from steppables.compat import aliases
from tests.steppables.test_stp_project import make_project

ROOT = Path(__file__).resolve().parents[2]

ECHO_STEP = 'self.shared_steppable_vars.setdefault("n", 0)\n        self.shared_steppable_vars["n"] += 1'


def test_caller_returns_result_with_and_without_tag(tmp_path):
    p = make_project(tmp_path / "proj", step_body=ECHO_STEP, steps=4)
    with aliases():
        from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller
        r1 = CC3DCaller(cc3d_sim_fname=str(p), result_identifier_tag="first").run()
        r2 = CC3DCaller(cc3d_sim_fname=str(p), output_dir=str(tmp_path / "o2")).run()
    assert set(r1) == {"tag", "result"} and r1["tag"] == "first"
    assert set(r2) == {"result"}
    for r in (r1, r2):
        assert r["result"]["mcs"] == 3 and r["result"]["T"] == 10.0
    # persistent globals are fresh for every run: the shared dict counted 4 steps each time
    assert setup.persistent_globals.shared_steppable_vars["n"] == 4
    assert (tmp_path / "o2" / "summary.json").exists()             # output_dir: the run folder
    assert json.loads((tmp_path / "o2" / "return_object.json").read_text())["mcs"] == 3
    assert not any(k == "cc3d" or k.startswith("cc3d.") for k in sys.modules)


def test_sim_input_reaches_external_input(tmp_path):
    main = textwrap.dedent('''
        from cc3d import CompuCellSetup
        from cc3d.core.PySteppables import *


        class Echo(SteppableBasePy):
            def finish(self):
                self.external_output = {"got": self.external_input, "steps": self.simulator.getNumSteps()}


        CompuCellSetup.register_steppable(steppable=Echo(frequency=1))
        CompuCellSetup.run()
        ''')
    p = make_project(tmp_path / "proj", main=main, steps=3)
    with aliases():
        from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller
        out = [CC3DCaller(cc3d_sim_fname=str(p), sim_input={"k": k}, result_identifier_tag=k).run() for k in (1, 2)]
    assert out == [{"tag": 1, "result": {"got": {"k": 1}, "steps": 3}},
                   {"tag": 2, "result": {"got": {"k": 2}, "steps": 3}}]


def test_caller_error_exits_with_status_1(tmp_path, capsys):
    p = make_project(tmp_path / "proj", step_body='raise KeyError("nope")', steps=3)
    with aliases():
        from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller
        with pytest.raises(SystemExit) as e:
            CC3DCaller(cc3d_sim_fname=str(p)).run()
    assert e.value.code == 1
    assert "KeyError" in capsys.readouterr().err


def test_cpm_exec_runs_a_driver_with_argv(tmp_path):
    p = make_project(tmp_path / "proj", steps=3)
    driver = tmp_path / "driver.py"
    driver.write_text(textwrap.dedent(f'''
        import json, sys
        from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller
        res = [CC3DCaller(cc3d_sim_fname={str(p)!r}, result_identifier_tag=i).run() for i in range(2)]
        json.dump({{"argv": sys.argv[1:], "res": [{{"tag": r["tag"], "mcs": r["result"]["mcs"]}} for r in res]}},
                  open(sys.argv[1], "w"))
        sys.exit(3)
        '''))
    out = tmp_path / "r.json"
    assert cli(["exec", str(driver), str(out), "--flag"]) == 3
    d = json.loads(out.read_text())
    assert d["argv"] == [str(out), "--flag"] and [r["tag"] for r in d["res"]] == [0, 1]
    assert all(r["mcs"] == 2 for r in d["res"])
    assert "cc3d" not in sys.modules


def test_batch_example(tmp_path, capsys):
    out = tmp_path / "batch"
    assert cli(["exec", str(ROOT / "models" / "batch" / "batch_cellsort.py"), "--out", str(out), "--steps", "21",
                "--temperatures", "2,30"]) == 0
    res = json.loads((out / "batch_results.json").read_text())
    assert [r["tag"] for r in res] == ["T2_r0", "T30_r0"]
    assert [r["result"]["temperature"] for r in res] == [2.0, 30.0]      # steered through the XML
    for r in res:
        s = json.loads((out / r["tag"] / "summary.json").read_text())
        assert s["mcs"] == 21                                             # set_max_mcs from sim_input
    assert "T30_r0" in capsys.readouterr().out


def test_api_run_project(tmp_path):
    from cpm import api
    p = make_project(tmp_path / "proj", steps=4)
    r = api.run_project(p, seed=3, sim_input={"x": 1})
    assert r["mcs"] == 4 and r["result"]["mcs"] == 3 and r["summary"]["sweeps"] == 3
    r = api.run_project(p, out=tmp_path / "o", steps=2)
    assert r["mcs"] == 2 and (tmp_path / "o" / "return_object.json").exists()
