"""Frames recorded by ``--snapshot-every``: what the run folder holds is the simulation's state
(cell field, chemical fields, cell table, scalar cell.dict entries), every frame is complete
even when the run is interrupted, and the PNG snapshots moved to ``--png-every``."""
import json
import textwrap

import numpy as np
import pytest

from cpm import api
from cpm.io.frames import FramesError, RunFrames, lattice_surfaces
from tests.viewer.conftest import cpm, model_xml


def test_frames_at_every_n_and_the_last_one_match_the_simulation(run2d):
    rf = RunFrames(str(run2d.out))
    assert rf.mcs == [3, 6, 9, 10]                      # every 3 MCS, then the end of the 10-MCS run
    assert [e["mcs"] for e in map(json.loads, (run2d.out / "frames" / "index.jsonl").read_text().splitlines())] == rf.mcs
    last = rf.load(-1)
    assert last.mcs == 10 and last.cell_id.shape == (32, 24, 1)
    np.testing.assert_array_equal(last.cell_id, run2d.final_ids)
    assert last.fields["F"].dtype == np.float32
    np.testing.assert_array_equal(last.fields["F"], run2d.final_field)
    assert last.fields["F"].max() > 0                   # A cells secreted
    rows = run2d.final_rows                             # what cells.csv writes
    assert last.cells["id"].tolist() == [r[0] for r in rows]
    assert [rf.type_names[t] for t in last.cells["type"]] == [r[1] for r in rows]
    assert last.cells["volume"].tolist() == [r[2] for r in rows]
    assert last.cells["surface"].tolist() == [r[3] for r in rows]
    np.testing.assert_allclose(last.cells["com"], [r[4:7] for r in rows], rtol=0, atol=1e-12)
    # frames differ over time (the run moved), and the recorded types are those of the cells
    assert not np.array_equal(rf.load(0).cell_id, last.cell_id)
    t = last.type_field()
    assert set(np.unique(t)) <= {0, 1, 2} and np.all((t == 0) == (last.cell_id == 0))


def test_lattice_surface_count_equals_the_engine_pair_count(run3d):
    from cpm.energy.base import surfaces_from_lattice
    sim = run3d.sim
    lat = sim.lattice
    ref = surfaces_from_lattice(lat.field, lat.dims, lat.periodic_arr, sim.surface_offsets, sim.cells.capacity)
    np.testing.assert_array_equal(lattice_surfaces(sim), ref)


def test_interrupted_run_keeps_only_complete_frames(tmp_path):
    (tmp_path / "m.xml").write_text(model_xml((20, 20, 1), 4))
    sim = api.simulation(str(tmp_path / "m.xml"), seed=3)

    class CtrlC:                                        # a Ctrl-C arriving during MCS 7
        frequency, runBeforeMCS = 1, 0

        def start(self):
            pass

        def step(self, mcs):
            if mcs == 7:
                raise KeyboardInterrupt

        def finish(self):
            pass

    with pytest.raises(KeyboardInterrupt):
        api.run(sim, steps=20, out=str(tmp_path / "run"), steppables=[CtrlC()], snapshot_every=2)
    names = sorted(p.name for p in (tmp_path / "run" / "frames").iterdir())
    assert not [n for n in names if n.endswith(".tmp")]
    rf = RunFrames(str(tmp_path / "run"))
    assert rf.mcs[:3] == [2, 4, 6] and all(m <= 8 for m in rf.mcs)
    for fr in rf:                                       # each one loads completely
        assert fr.cell_id.shape == (20, 20, 1) and len(fr.cells["id"]) > 0


def test_scalar_cell_dict_entries_become_columns(tmp_path):
    proj = tmp_path / "proj"
    (proj / "Simulation").mkdir(parents=True)
    (proj / "Simulation" / "m.xml").write_text(model_xml((24, 24, 1), 4))
    (proj / "Simulation" / "steps.py").write_text(textwrap.dedent("""
        from cc3d.core.PySteppables import *

        class Roles(SteppableBasePy):
            def step(self, mcs):
                for cell in self.cell_list:
                    cell.dict["role"] = "left" if cell.xCOM < 9 else "mid" if cell.xCOM < 15 else "right"
                    cell.dict["score"] = cell.id * 0.5
                    cell.dict["big"] = cell.volume > 16
                    cell.dict["history"] = [mcs]          # not a scalar: not recorded
                    if cell.id == 1:
                        cell.dict["only_one"] = 3
        """))
    (proj / "Simulation" / "main.py").write_text(textwrap.dedent("""
        from cc3d import CompuCellSetup
        from steps import Roles
        CompuCellSetup.register_steppable(steppable=Roles(frequency=1))
        CompuCellSetup.run()
        """))
    (proj / "p.cc3d").write_text('<Simulation version="4.8.0"><XMLScript Type="XMLScript">Simulation/m.xml'
                                 '</XMLScript><PythonScript Type="PythonScript">Simulation/main.py</PythonScript>'
                                 '<Resource Type="Python">Simulation/steps.py</Resource></Simulation>')
    api.run_project(str(proj / "p.cc3d"), out=str(tmp_path / "run"), steps=4, snapshot_every=2, seed=1)
    fr = RunFrames(str(tmp_path / "run")).load(-1)
    assert set(fr.columns) == {"role", "score", "big", "only_one"}
    ids = fr.cells["id"]
    kind, role = fr.columns["role"]
    assert kind == "cat"
    x = fr.cells["com"][:, 0]
    np.testing.assert_array_equal(role, np.where(x < 9, "left", np.where(x < 15, "mid", "right")))
    # the run's picture is coloured by the role (tab10's third colour, green, for "right": the
    # two types alone would draw only the first two)
    import matplotlib.image
    png = (matplotlib.image.imread(str(tmp_path / "run" / "field.png"))[..., :3] * 255).round().astype(int)
    assert (np.abs(png - [44, 160, 44]).sum(axis=2) == 0).sum() > 100
    assert fr.columns["score"][0] == "num"
    np.testing.assert_array_equal(fr.columns["score"][1], ids * 0.5)
    np.testing.assert_array_equal(fr.columns["big"][1], (fr.cells["volume"] > 16).astype(float))
    only = fr.columns["only_one"][1]
    assert only[0] == 3 and np.isnan(only[1:]).all()


def test_png_every_writes_pictures_and_no_frames(tmp_path):
    (tmp_path / "m.xml").write_text(model_xml((20, 20, 1), 4))
    p = cpm("run", tmp_path / "m.xml", "--steps", "4", "--png-every", "2", "--out", tmp_path / "run", "--quiet")
    assert p.returncode == 0, p.stderr
    assert sorted(f.name for f in (tmp_path / "run" / "snapshots").iterdir()) == ["field_0000002.png",
                                                                                  "field_0000004.png"]
    assert not (tmp_path / "run" / "frames").exists()
    with pytest.raises(FramesError, match="--snapshot-every N"):
        RunFrames(str(tmp_path / "run"))
