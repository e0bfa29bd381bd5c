"""``cpm export --vtk``: the .pvd lists every frame with its MCS and each .vti, parsed back as XML
(base64 of a UInt64 byte count + little-endian values), holds the recorded cell ids, types and
field bit for bit, on the VTK voxel layout (extent 0..n, x fastest).  ``cpm movie``: a GIF with
one picture per frame whose cells have their type's colour.  ``cpm view``: one clear message
for a folder without frames."""
import base64

import numpy as np
import pytest
from lxml import etree

from cpm.io.frames import RunFrames
from tests.viewer.conftest import cpm

DTYPES = {"Int32": "<i4", "Float32": "<f4"}


def read_vti(path):
    root = etree.parse(str(path)).getroot()
    assert root.get("type") == "ImageData" and root.get("header_type") == "UInt64"
    img = root.find("ImageData")
    ext = [int(v) for v in img.get("WholeExtent").split()]
    dims = (ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4])        # voxels = lattice sites
    arrays = {}
    for da in img.find("Piece").find("CellData"):
        assert da.get("format") == "binary"
        raw = base64.b64decode(da.text)
        n = int(np.frombuffer(raw[:8], "<u8")[0])
        assert n == len(raw) - 8
        flat = np.frombuffer(raw[8:], DTYPES[da.get("type")])
        arrays[da.get("Name")] = flat.reshape(dims, order="F")          # x fastest
    return dims, arrays


@pytest.mark.parametrize("which", ["run2d", "run3d"])
def test_vtk_export_holds_the_recorded_arrays_exactly(which, request, tmp_path):
    run = request.getfixturevalue(which)
    p = cpm("export", run.out, "--vtk", "--out", tmp_path / "vtk")
    assert p.returncode == 0, p.stderr
    rf = RunFrames(str(run.out))
    pvd = etree.parse(str(tmp_path / "vtk" / "run.pvd")).getroot()
    assert pvd.get("type") == "Collection"
    sets = pvd.find("Collection").findall("DataSet")
    assert [int(d.get("timestep")) for d in sets] == rf.mcs
    for i, d in enumerate(sets):
        dims, arrays = read_vti(tmp_path / "vtk" / d.get("file"))
        fr = rf.load(i)
        assert dims == rf.dims and set(arrays) == {"cell_id", "cell_type", "F"}
        np.testing.assert_array_equal(arrays["cell_id"], fr.cell_id)
        np.testing.assert_array_equal(arrays["cell_type"], fr.type_field())
        assert arrays["F"].dtype == np.float32
        np.testing.assert_array_equal(arrays["F"].view("<u4"), fr.fields["F"].astype("<f4").view("<u4"))
    # the last one is the simulation's final state
    _, arrays = read_vti(tmp_path / "vtk" / sets[-1].get("file"))
    np.testing.assert_array_equal(arrays["cell_id"], run.final_ids)
    np.testing.assert_array_equal(arrays["F"], run.final_field)


def test_vtk_files_read_back_with_vtk_when_installed(run3d, tmp_path):
    vtk = pytest.importorskip("vtk", reason="the vtk package is optional (ParaView's reader library)")
    from vtk.util.numpy_support import vtk_to_numpy
    from cpm.io.vtk import export_run
    export_run(str(run3d.out), str(tmp_path))
    fr = RunFrames(str(run3d.out)).load(-1)
    r = vtk.vtkXMLImageDataReader()
    r.SetFileName(str(tmp_path / f"frame_{fr.mcs:07d}.vti"))
    r.Update()
    img = r.GetOutput()
    assert img.GetDimensions() == tuple(d + 1 for d in fr.cell_id.shape)      # points = sites + 1
    np.testing.assert_array_equal(vtk_to_numpy(img.GetCellData().GetArray("cell_id")),
                                  np.ravel(fr.cell_id, order="F"))
    np.testing.assert_array_equal(vtk_to_numpy(img.GetCellData().GetArray("F")), np.ravel(fr.fields["F"], order="F"))


def test_movie_gif_has_a_picture_per_frame_in_type_colours(run2d, tmp_path):
    imageio = pytest.importorskip("imageio.v2", reason="cpm movie needs the viewer extra (imageio)")
    from cpm.io.outputs import type_colors
    out = tmp_path / "run.gif"
    p = cpm("movie", run2d.out, "--out", out, "--color", "type", "--scale", "4", "--no-borders")
    assert p.returncode == 0, p.stderr
    pics = imageio.mimread(str(out))
    rf = RunFrames(str(run2d.out))
    assert len(pics) == len(rf)
    fr = rf.load(len(rf) - 1)
    img = np.asarray(pics[-1])[18:, :, :3]                                    # below the 18-px MCS strip
    assert img.shape[:2] == (24 * 4, 32 * 4)
    cols = np.round(type_colors(3) * 255)
    t = fr.type_field()[:, :, 0]
    for x, y in ((3, 3), (10, 12), (20, 5), (30, 22)):
        px = img[(23 - y) * 4 + 1, x * 4 + 1]                                 # y up
        assert px.tolist() == cols[t[x, y]].tolist(), (x, y)     # few colours: the GIF palette is exact


def test_commands_report_bad_input_in_one_message(run2d, tmp_path):
    p = cpm("view", tmp_path)
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "no recorded frames" in p.stderr and "--snapshot-every" in p.stderr
    p = cpm("movie", run2d.out, "--out", tmp_path / "m.avi")
    assert p.returncode == 2 and ".mp4 or .gif" in p.stderr
    p = cpm("movie", run2d.out, "--out", tmp_path / "m.gif", "--color", "role")
    assert p.returncode == 2 and "unknown colouring 'role'" in p.stderr and "Traceback" not in p.stderr
    p = cpm("movie", run2d.out, "--out", tmp_path / "m.gif", "--field", "G")
    assert p.returncode == 2 and "the fields F" in p.stderr
    p = cpm("export", run2d.out)
    assert p.returncode == 2 and "--vtk" in p.stderr
