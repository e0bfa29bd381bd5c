"""RandomFieldInitializer and RandomBlobInitializer as CompuCell3D 4.8's FieldBuilder.cpp: the engine's
(vectorised) layout equals a literal replay of CompuCell3D's loops written here, draw by draw from the
same MersenneTwister stream (seed 1 for RandomField, the run's seed for RandomBlob)."""
import numpy as np
import pytest

from cpm import rng
from cpm.cells import TYPE, VOLUME
from cpm.model.initializer_specs import type_pool
from tests.engine.test_grid_initializers import sim_of
from tests.engine.test_shape_initializers import model_errors

TYPES_XML = '<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>' \
            '<CellType TypeName="B" TypeId="2"/><CellType TypeName="W" TypeId="3"/></Plugin>'


def cpp_type_vec(n, types, bias=None):
    """FieldBuilder::setTypeVec, transliterated (vector::insert at begin, then the fill-up loop)."""
    vec = []
    if bias is None:
        for t in types:
            for _ in range(int(n / len(types))):
                vec.insert(0, t)
    else:
        total = sum(bias)
        for t, v in zip(types, bias):
            k = int(np.floor(n * v)) if v < 1 or (v == 1 and total == 1) else int(np.floor(v))
            for _ in range(k):
                vec.insert(0, t)
    i = 0
    while len(vec) < n:
        vec.append(types[i])
        i += 1
        if i >= len(types):
            i = 0
    return vec


def test_type_pool_matches_setTypeVec():
    assert type_pool(10, (1, 2)) == [2] * 5 + [1] * 5 == cpp_type_vec(10, (1, 2))
    assert type_pool(7, (1, 2)) == [2, 2, 2, 1, 1, 1, 1] == cpp_type_vec(7, (1, 2))
    assert type_pool(10, (1, 2), (0.4, 0.6)) == [2] * 6 + [1] * 4
    assert type_pool(100, (1, 2), (40, 60)) == [2] * 60 + [1] * 40 == cpp_type_vec(100, (1, 2), (40, 60))
    assert type_pool(5, (1, 2), (0.4, 0.4)) == [2, 2, 1, 1, 1] == cpp_type_vec(5, (1, 2), (0.4, 0.4))
    with pytest.raises(ValueError, match="reads past"):
        type_pool(10, (1, 2), (0.1, 0.1))         # 2 of 10 from the bias; CompuCell3D's fill-up overruns


def cpp_random_field(dims, off, ncells, steps, order, types, bias, seed):
    """RandomFieldInitializer::start on a fresh MT stream: addCell x ncells, growCells(steps)."""
    st = rng.mt_new(seed)
    draw = lambda a, b: int(rng.mt_integer(st, a, b))
    lo = off
    hi = tuple(d - o for d, o in zip(dims, off))
    xl, yl, zl = [], [], []
    if order == 2:
        sub = [[-1, 0, 1] if hi[a] - lo[a] > 1 else [0] for a in range(3)]
        for z in sub[2]:
            for y in sub[1]:
                for x in sub[0]:
                    if (x, y, z) != (0, 0, 0):
                        xl.append(x), yl.append(y), zl.append(z)
    else:
        for a in range(3):
            if hi[a] - lo[a] > 1:
                for s in (-1, 1):
                    v = [0, 0, 0]
                    v[a] = s
                    xl.append(v[0]), yl.append(v[1]), zl.append(v[2])
    vec = cpp_type_vec(ncells, types, bias)
    field = np.zeros(dims, dtype=np.int64)      # [x, y, z]
    ctype = {}
    for cid in range(1, ncells + 1):
        while True:
            p = (draw(lo[0], hi[0] - 1), draw(lo[1], hi[1] - 1), draw(lo[2], hi[2] - 1))
            if field[p] == 0:
                field[p] = cid
                ctype[cid] = vec.pop(draw(0, len(vec) - 1))
                break
    for _ in range(steps):
        grow = {}
        for z in range(lo[2], hi[2]):
            for y in range(lo[1], hi[1]):
                for x in range(lo[0], hi[0]):
                    if field[x, y, z] == 0:
                        r = draw(0, len(xl) - 1)
                        q = (x + xl[r], y + yl[r], z + zl[r])
                        if all(0 <= q[a] < dims[a] for a in range(3)) and field[q]:
                            grow[(x, y, z)] = field[q]
        for p, c in grow.items():
            field[p] = c
    return field, ctype


def field_xml(ncells=6, steps=4, order=1, offset=(2, 2, 0), bias="", extra=""):
    b = f"<bias>{bias}</bias>" if bias else ""
    return (f'<Steppable Type="RandomFieldInitializer"><offset x="{offset[0]}" y="{offset[1]}" z="{offset[2]}"/>'
            f'<types>A,B</types><order>{order}</order><growsteps>{steps}</growsteps><ncells>{ncells}</ncells>'
            f'{b}<showStats/>{extra}</Steppable>')


@pytest.mark.parametrize("dims,order,offset,bias", [((16, 14, 1), 1, (2, 2, 0), ""),
                                                     ((16, 14, 1), 2, (3, 1, 0), "0.4,0.6"),
                                                     ((9, 8, 7), 2, (1, 1, 1), "2,4")])
def test_random_field_equals_a_replay_of_compucell3d(dims, order, offset, bias):
    sim = sim_of(dims, field_xml(order=order, offset=offset, bias=bias), seed=17)
    want, ctype = cpp_random_field(dims, offset, 6, 4, order, (1, 2),
                                   tuple(float(v) for v in bias.split(",")) if bias else None, seed=1)
    assert np.array_equal(np.asarray(sim.lattice.grid), want)
    ids = sim.cells.alive_ids()
    ids = ids[ids > 0]
    assert {int(c): int(sim.cells.ci[c, TYPE]) for c in ids} == ctype
    assert [int(sim.cells.ci[c, VOLUME]) for c in ids] == [int((want == c).sum()) for c in ids]
    # the run's seed does not matter (CompuCell3D reseeds this initializer's generator with 1)
    assert np.array_equal(np.asarray(sim_of(dims, field_xml(order=order, offset=offset, bias=bias),
                                            seed=5).lattice.grid), want)


def test_random_field_border_cell_frames_a_2d_lattice():
    sim = sim_of((12, 10, 1), field_xml(ncells=3, steps=2, extra="<borderType>B</borderType>"))
    g = np.asarray(sim.lattice.grid)[:, :, 0]
    border = int(g[0, 0])
    assert sim.cells.ci[border, TYPE] == 2 and border == 4        # made after the 3 seeded cells
    frame = np.zeros_like(g, dtype=bool)
    frame[0, :] = frame[-1, :] = frame[:, 0] = frame[:, -1] = True
    assert (g[frame] == border).all() and not (g[~frame] == border).any()


def blob_xml(size=(8, 2, 1), pos=(10, 10, 0), steps=0, ndiv=1, bias="0.5,0.5"):
    return (f'<Steppable Type="RandomBlobInitializer"><types>A,B</types><order>2</order><growsteps>{steps}'
            f'</growsteps><bias>{bias}</bias><ndiv>{ndiv}</ndiv><initBlobSize x="{size[0]}" y="{size[1]}" '
            f'z="{size[2]}"/><blobPos x="{pos[0]}" y="{pos[1]}" z="{pos[2]}"/></Steppable>')


def test_random_blob_divides_an_axis_aligned_blob_lengthwise():
    # an 8 x 2 blob (corner = blobPos - size // 2): its inertia tensor is diagonal, so CompuCell3D's 2D rule
    # takes the branch whose "minor axis" is the long axis, and the cell splits into two 8 x 1 rows
    sim = sim_of((20, 20, 1), blob_xml())
    g = np.asarray(sim.lattice.grid)[:, :, 0]
    ids = sim.cells.alive_ids()
    ids = ids[ids > 0]
    assert len(ids) == 2
    block = g[6:14, 9:11]
    assert int((g != 0).sum()) == 16 and (block != 0).all()
    assert len(np.unique(block[:, 0])) == 1 and len(np.unique(block[:, 1])) == 1 and block[0, 0] != block[0, 1]
    assert sorted(sim.cells.ci[ids, TYPE].tolist()) == [1, 2]          # a pool of 2: one A, one B


def test_random_blob_growth_and_divisions_keep_the_pixels():
    grown = sim_of((24, 24, 1), blob_xml(size=(3, 3, 1), pos=(12, 12, 0), steps=3, ndiv=0, bias="1,0"), seed=9)
    sim = sim_of((24, 24, 1), blob_xml(size=(3, 3, 1), pos=(12, 12, 0), steps=3, ndiv=3), seed=9)
    # the same growth (same seeded stream) then three rounds of divisions of every cell of volume > 2
    assert np.array_equal(np.asarray(grown.lattice.grid) != 0, np.asarray(sim.lattice.grid) != 0)
    ids = sim.cells.alive_ids()
    ids = ids[ids > 0]
    assert 4 < len(ids) <= 8
    assert int(sim.cells.ci[ids, VOLUME].sum()) == int((sim.lattice.field != 0).sum())


def test_bad_random_initializer_input_names_file_and_line():
    def _errors(body):
        return model_errors(body, types_xml=TYPES_XML)
    out = _errors('<Steppable Type="RandomFieldInitializer"><types>A</types></Steppable>')
    assert "m.xml:3" in out and "needs <ncells>" in out
    out = _errors(field_xml(offset=(2, 2, 1)))
    assert "m.xml:3" in out and "leaves no box" in out
    out = _errors(field_xml(extra="<borderType>Q</borderType>"))
    assert "m.xml:3" in out and "unknown borderType cell type 'Q'" in out
    out = _errors(field_xml(ncells=10, bias="0.1,0.1"))
    assert "m.xml:3" in out and "reads past" in out
    out = _errors(blob_xml(size=(10, 4, 1), pos=(38, 20, 0)))
    assert "m.xml:3" in out and "leaves the lattice" in out
