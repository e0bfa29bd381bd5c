"""The exact sampler reproduces CompuCell3D's recorded attempt stream row for row.

cellsort_test_run was recorded by CompuCell3D (Legacy Knuth generator, seed 1, one sweep
at MCS 0 as its project version 3.6.1 implies).  With <TestRun/> switched to
<TestOutputGenerate/>, ``--sampler exact`` must write a potts_data_output.csv with the
same attempted sites, per-term ΔE, probabilities and outcomes.
"""
import shutil

import numpy as np
import pytest

from cpm import api
from cpm.io.trace import read_trace
from tests.conftest import CONFORMANCE


def regenerate(tmp_path, scene_name):
    src = CONFORMANCE / scene_name
    if not src.exists():
        pytest.skip(f"conformance data not found at {src}")
    dst = tmp_path / scene_name
    shutil.copytree(src, dst)
    (dst / "potts_data_output.csv").rename(dst / "recorded.csv")
    for xml in (dst / "Simulation").glob("*.xml"):
        xml.write_text(xml.read_text().replace("<TestRun/>", "<TestOutputGenerate/>"))
    project = next(dst.glob("*.cc3d"))
    out = tmp_path / "out"
    sim = api.simulation(str(project), sampler="exact", output_dir=str(out))
    res = api.run(sim, out=str(out))
    return read_trace(dst / "recorded.csv"), read_trace(out / "potts_data_output.csv"), res


def compare_traces(rec, ours, energy_atol=1e-6):
    assert ours.energy_columns == rec.energy_columns
    assert ours.n_rows == rec.n_rows
    a, b = rec.data, ours.data
    assert np.array_equal(a[:, :6], b[:, :6]), "attempted sites differ"
    assert np.array_equal(a[:, 7], b[:, 7]), "outcomes differ"
    # the recorded file rounds to 6 significant digits
    np.testing.assert_allclose(b[:, 8], a[:, 8], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(b[:, 9:], a[:, 9:], rtol=1e-5, atol=energy_atol)
    np.testing.assert_allclose(b[:, 6], a[:, 6], rtol=1e-6)


def test_cellsort_exact_sampler_reproduces_compucell3d_trace(tmp_path):
    rec, ours, res = regenerate(tmp_path, "cellsort_test_run")
    assert rec.n_rows == 1556
    compare_traces(rec, ours)
