"""VTK XML output of recorded frames, for ParaView: one ``.vti`` (ImageData) per frame and a
``.pvd`` collection naming them with their MCS as time step.

Written by hand (about forty lines) rather than through pyevtk or vtk: the format is small and
documented, and writing it here keeps the run folder exact and dependency-free.  Each lattice
site is one VTK *cell* (``CellData``; extent 0..n on each axis, spacing 1, origin 0, so site
(x, y, z) is the unit voxel [x, x+1] x [y, y+1] x [z, z+1]), values x fastest as VTK orders
them.  Arrays (``format="binary"``: base64 of a UInt64 byte count followed by the raw
little-endian values, uncompressed, so the file is plain XML and values are bit-exact):
``cell_id`` (Int32), ``cell_type`` (Int32) and each chemical field (Float32).
"""
from __future__ import annotations

import base64
import os
from xml.sax.saxutils import quoteattr

import numpy as np

VTK_TYPES = {np.dtype("<i4"): "Int32", np.dtype("<f4"): "Float32", np.dtype("<f8"): "Float64",
             np.dtype("<u1"): "UInt8"}


def _data_array(name: str, values: np.ndarray) -> str:
    a = np.ascontiguousarray(values)
    raw = a.tobytes()
    blob = base64.b64encode(np.array([len(raw)], dtype="<u8").tobytes() + raw).decode("ascii")
    return (f'<DataArray type="{VTK_TYPES[a.dtype]}" Name={quoteattr(name)} NumberOfComponents="1" '
            f'format="binary">{blob}</DataArray>')


def frame_arrays(frame) -> dict:
    """name -> flat little-endian array (x fastest) of one frame."""
    arrays = {"cell_id": np.ravel(frame.cell_id, order="F").astype("<i4"),
              "cell_type": np.ravel(frame.type_field(), order="F").astype("<i4")}
    for name, a in frame.fields.items():
        arrays[name] = np.ravel(a, order="F").astype("<f4")
    return arrays


def write_vti(path: str, frame, dims) -> None:
    nx, ny, nz = (int(d) for d in dims)
    ext = f"0 {nx} 0 {ny} 0 {nz}"
    arrays = frame_arrays(frame)
    parts = ['<?xml version="1.0"?>',
             '<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
             f'<ImageData WholeExtent="{ext}" Origin="0 0 0" Spacing="1 1 1">',
             f'<Piece Extent="{ext}">', '<CellData Scalars="cell_id">']
    parts += [_data_array(n, a) for n, a in arrays.items()]
    parts += ["</CellData>", "</Piece>", "</ImageData>", "</VTKFile>", ""]
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="ascii") as f:
        f.write("\n".join(parts))
    os.replace(tmp, path)


def write_pvd(path: str, entries) -> None:
    """entries: (mcs, file name relative to the .pvd's folder)."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "<Collection>"]
    lines += [f'<DataSet timestep="{int(m)}" group="" part="0" file={quoteattr(f)}/>' for m, f in entries]
    lines += ["</Collection>", "</VTKFile>", ""]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def export_run(run_dir: str, out_dir: str | None = None) -> str:
    """Write ``<out_dir>/frame_<mcs>.vti`` for each frame and ``<out_dir>/run.pvd``; returns the .pvd path."""
    from cpm.io.frames import RunFrames
    rf = RunFrames(run_dir)
    out_dir = out_dir or os.path.join(rf.run_dir, "vtk")
    os.makedirs(out_dir, exist_ok=True)
    entries = []
    for i in range(len(rf)):
        fr = rf.load(i)
        name = f"frame_{fr.mcs:07d}.vti"
        write_vti(os.path.join(out_dir, name), fr, rf.dims)
        entries.append((fr.mcs, name))
    pvd = os.path.join(out_dir, "run.pvd")
    write_pvd(pvd, entries)
    return pvd
