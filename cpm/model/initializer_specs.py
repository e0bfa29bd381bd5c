"""Specs of CompuCell3D 4.8's random and shape initializers (C++ steppables run at start).

RandomFieldInitializer / RandomBlobInitializer (Margriet Palm's FieldBuilder), TubeInitializer,
PolygonInitializer, and BlobInitializer's legacy <Engulfment>.  The front end fills these
(type names resolved to ids); ``cpm/io/initializers.py`` (and ``cpm/io/field_builder.py``) lay
the cells out.  Coordinates are lattice pixels; boxes are [min, max) per axis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

from cpm.model.spec import Source


@dataclass(frozen=True)
class Engulfment:
    """<Engulfment BottomType= TopType= EngulfmentCoordinate= EngulfmentCutoff=/> of the legacy
    BlobInitializer: after the blob (and CellSortInit) every cell becomes type 1, then a cell
    takes ``bottom_type`` when its last pixel in x, y, z loop order has coordinate ``axis`` <
    ``cutoff``, else ``top_type``.  ``axis`` None: the coordinate is not x/y/z (types stay 1)."""
    bottom_type: int
    top_type: int
    cutoff: int
    axis: Optional[int]


@dataclass(frozen=True)
class FieldBuilderParams:
    """What RandomField/RandomBlobInitializer share: the box cells may grow in, the Eden growth
    neighbourhood (1: faces, 2: faces+edges+corners), the type pool (``types`` in XML order,
    ``bias`` their shares or counts as CompuCell3D's setTypeVec reads them, None: equal shares)."""
    box_min: tuple[int, int, int]
    box_max: tuple[int, int, int]           # exclusive; CompuCell3D: lattice dimensions - offset
    order: int
    types: tuple[int, ...]
    bias: Optional[tuple[float, ...]]
    growsteps: int
    border_type: Optional[int]              # <borderType>: one cell along the lattice edges


def type_pool(n: int, types, bias=None) -> list[int]:
    """CompuCell3D's ``setTypeVec(n, types[, bias])``: ``floor(n / len(types))`` of each type inserted at
    the front in XML order (the last type ends first), then types 0, 1, ... appended up to ``n``; with
    ``bias``: a value < 1 (or values summing to 1) is a share, ``floor(n * value)`` entries, else a
    count, ``floor(value)`` entries.  ValueError where CompuCell3D's fill-up reads past its list."""
    pool: list[int] = []
    if bias is None:
        for t in types:
            pool[0:0] = [t] * math.floor(n / len(types))
    else:
        total = sum(bias)
        for t, v in zip(types, bias):
            k = math.floor(n * v) if (v < 1 or (v == 1 and total == 1)) else math.floor(v)
            pool[0:0] = [t] * k
    missing = n - len(pool)
    if missing > 0:
        # CompuCell3D cycles through the types (with bias its index runs one past the end: an
        # out-of-range read, so we refuse to guess there)
        if bias is not None and missing > len(types):
            raise ValueError(f"the bias values give {len(pool)} of {n} cells; CompuCell3D's fill-up "
                             f"of the remaining {missing} reads past its list of {len(types)} types")
        pool += [types[i % len(types)] for i in range(missing)]
    return pool


@dataclass
class RandomFieldInitializerSpec:
    """``ncells`` seed pixels at random empty places of the box, then ``growsteps`` Eden steps."""
    builder: FieldBuilderParams
    ncells: int
    source: Source = field(default_factory=Source)


@dataclass
class RandomBlobInitializerSpec:
    """One box cell of ``blob_size`` at ``blob_pos`` (its centre), ``growsteps`` Eden steps, then
    ``ndiv`` rounds in which every cell of volume > 2 divides along its minor axis."""
    builder: FieldBuilderParams
    ndiv: int
    blob_size: tuple[int, int, int]
    blob_pos: tuple[int, int, int]
    source: Source = field(default_factory=Source)


@dataclass(frozen=True)
class TubeRegion:
    from_point: tuple[int, int, int]
    to_point: tuple[int, int, int]
    inner_radius: int
    outer_radius: int
    gap: int = 0
    width: int = 1
    num_slices: int = 8
    cube: bool = False                      # <CellShape>Cube</CellShape>; default: wedges
    types: tuple[int, ...] = ()


@dataclass
class TubeInitializerSpec:
    regions: list[TubeRegion]
    source: Source = field(default_factory=Source)


@dataclass(frozen=True)
class PolygonRegion:
    """Edges (x0, y0, x1, y1) of a polygon in the xy plane, extruded over z layers [z_min, z_max)."""
    edges: tuple[tuple[float, float, float, float], ...]
    z_min: int
    z_max: int
    gap: int = 0
    width: int = 1
    types: tuple[int, ...] = ()


@dataclass
class PolygonInitializerSpec:
    regions: list[PolygonRegion]
    source: Source = field(default_factory=Source)
