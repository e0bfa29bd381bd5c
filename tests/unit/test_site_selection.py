"""Replay CompuCell3D's pixel-copy site selection from its recorded traces.

For a scene of the shared cc3d-conformance folder we rebuild the initial lattice from its PIF and
then generate CompuCell3D's attempts from the Legacy (Knuth) stream with the scene's seed:
per attempt x, y, z (z drawn even when Nz == 1), skip a frozen source, the neighbour index k
in [0, maxNeighborIndex], skip an off-lattice (NoFlux) target, a same-cell target or a frozen
target; every remaining attempt is one trace row, in order: its (target, source) must equal
the row's, and a ratio is drawn iff the row's acceptance probability is < 1 (the CSV rounds to
6 significant digits; a printed 1 means P >= 1 and no draw).  The row's accepted flag decides
whether we copy (so both lattices stay in step); in addition, whenever the ratio is clearly
away from the printed probability, ``ratio < P`` must agree with the accepted flag.

A trace covers one or more whole sweeps (cellsort: 1 sweep of 10000 attempts; amoebae_2D:
41 sweeps; FocalPointPlasticity: 12), and the replay runs whole sweeps back to back: nothing
between sweeps consumes the Potts stream, and the last sweep has no energy-evaluated attempt
after the last row.  In the ConnectivityGlobal scenes a copy that passed the Metropolis test
can still be vetoed by the hard constraint (its "Connectivity" column is non-zero); the ratio
was drawn all the same.

Only the trace decides acceptance, so this checks the RNG, its 100 warm-up draws, the draw
order, the neighbour table (2D and 3D order) and the boundary handling, without any energy.
The tiny PIF reader and XML reading below are local to this test on purpose.
"""

from __future__ import annotations

import csv
import glob
import math
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from numba import njit

from cpm.neighbors import neighbor_index, offsets, order_for_distance
from cpm.rng import KNUTH_STATE_SIZE, knuth_integer, knuth_new, knuth_ratio, knuth_seed
from tests.conftest import CONFORMANCE

CONF = str(CONFORMANCE)

# scenes whose initial lattice comes from a PIF alone and whose Potts step is the plain
# square-lattice Metropolis; the first three are the ones the brief requires.
SCENES = [
    "cellsort_test_run",
    "amoebae_2D_test_run",
    "FocalPointPlasticity_test_run",
    "AdhesionFlexXML_test_run",
    "AdhesionFlexPython_test_run",
    "amoebae_2D_secretion_test_run",
    "bacterium_macrophage_test_run",
    "bacterium_macrophage_periodic_test_run",
    "chemotaxis_by_cell_id_test_run",
    "CompartmentExample_test_run",
    "CompartmentExampleNewStyle_test_run",
    "ContactLocalProductExample_test_run",
    "ContactLocalProductExampleCustomFunction_test_run",
    "ContactMultiCad_test_run",
    "connectivity_elongation_fast_test_run",
    "connectivity_global_fast_test_run",
    "elongationFlexTest_test_run",
    "elongationTest3D_test_run",
    "ExternalPotential_test_run",
    "FocalPointPlasticityAnchorsPython_test_run",
    "FocalPointPlasticityCompartmentsPython_test_run",
    "FocalPointPlasticityCompartmentsPython3D_test_run",
    "FocalPointPlasticityCustom_test_run",
    "oriented-cellsort_test_run",
]
REQUIRED = {"cellsort_test_run": 1556, "amoebae_2D_test_run": 1105,
            "FocalPointPlasticity_test_run": 541}


# --------------------------------------------------------------------------------------------
# scene loading (minimal, test-local)
# --------------------------------------------------------------------------------------------
def _text(el, default=None):
    return default if el is None or el.text is None else el.text.strip()


def load_scene(name):
    root_dir = os.path.join(CONF, name)
    if not os.path.isdir(root_dir):
        pytest.skip(f"conformance scene not found at {root_dir}")
    xml_files = sorted(glob.glob(os.path.join(root_dir, "Simulation", "*.xml")))
    assert len(xml_files) == 1, xml_files
    root = ET.parse(xml_files[0]).getroot()
    potts = root.find("Potts")
    dim_el = potts.find("Dimensions")
    dims = tuple(int(dim_el.get(a, "1")) for a in "xyz")
    # find() returns the first element: CompuCell3D uses the first of duplicated elements
    periodic = tuple(_text(potts.find(f"Boundary_{a}")) == "Periodic" for a in "xyz")
    ratio = float(_text(potts.find("Flip2DimRatio"), "1"))
    seed = int(_text(potts.find("RandomSeed")))
    rng_el = potts.find("RandomNumberGenerator")
    if _text(potts.find("NeighborOrder")) is not None:
        order = int(_text(potts.find("NeighborOrder")))
    elif _text(potts.find("FlipNeighborMaxDistance")) is not None:
        order = order_for_distance(float(_text(potts.find("FlipNeighborMaxDistance"))), dims,
                                   periodic)
    else:
        order = 1
    hard_connectivity = any(p.get("Name") == "ConnectivityGlobal" for p in root.findall("Plugin"))
    types = {"Medium": 0}
    frozen = set()
    for plugin in root.findall("Plugin"):
        if plugin.get("Name") == "CellType":
            for ct in plugin.findall("CellType"):
                types[ct.get("TypeName")] = int(ct.get("TypeId"))
                if ct.get("Freeze") is not None:
                    frozen.add(int(ct.get("TypeId")))
    pif = None
    for st in root.findall("Steppable"):
        if st.get("Type") == "PIFInitializer":
            pif = os.path.join(root_dir, _text(st.find("PIFName")))
    assert pif is not None, "scene has no PIFInitializer"
    grid, cell_type = read_pif(pif, dims, types)
    frozen_type = np.zeros(max(types.values()) + 1, dtype=np.bool_)
    for t in frozen:
        frozen_type[t] = True
    return dict(dims=dims, periodic=periodic, ratio=ratio, seed=seed, order=order,
                rng=None if rng_el is None else rng_el.get("Name"), grid=grid,
                hard_connectivity=hard_connectivity,
                cell_type=cell_type, frozen_type=frozen_type)


def read_pif(path, dims, types):
    """Flat int64 lattice of cell keys (0 = Medium, cells 1..), and the type of each key."""
    nx, ny, nz = dims
    grid = np.zeros(nx * ny * nz, dtype=np.int64)
    with open(path) as fh:
        lines = [ln.split() for ln in fh]
    lines = [ln for ln in lines if ln]
    cluster = len(lines[0]) >= 2 and lines[0][1] == "Clusters"
    if cluster:
        lines = lines[1:]
    key_of = {}
    cell_type = [0]
    for tok in lines:
        if cluster:
            tok = tok[1:]
        cell_id, type_name = int(tok[0]), tok[1]
        x0, x1, y0, y1, z0, z1 = (int(v) for v in tok[2:8])
        if cell_id not in key_of:
            key_of[cell_id] = len(cell_type)
            cell_type.append(types[type_name])
        key = key_of[cell_id]
        for z in range(z0, z1 + 1):
            for y in range(y0, y1 + 1):
                for x in range(x0, x1 + 1):
                    grid[x + nx * (y + ny * z)] = key
    return grid, np.array(cell_type, dtype=np.int64)


def read_trace(name, dims, hard_connectivity=False):
    """Flat target/source indices, ratio-drawn flag, accepted flag, probability, and the
    "vetoed" flag (ConnectivityGlobal's hard constraint rejected an accepted copy)."""
    nx, ny, _ = dims
    tgt, src, drawn, acc, prob, veto = [], [], [], [], [], []
    with open(os.path.join(CONF, name, "potts_data_output.csv")) as fh:
        for row in csv.DictReader(fh):
            t = [int(row[f"change_pixel_{a}"]) for a in "xyz"]
            s = [int(row[f"neighbor_change_pixel_{a}"]) for a in "xyz"]
            tgt.append(t[0] + nx * (t[1] + ny * t[2]))
            src.append(s[0] + nx * (s[1] + ny * s[2]))
            p = float(row["acceptance_function_probability"])
            prob.append(p)
            drawn.append(p < 1.0)
            acc.append(int(row["pixel_copy_accepted"]) == 1)
            veto.append(hard_connectivity and float(row["Connectivity"]) != 0.0)
    return (np.array(tgt, dtype=np.int64), np.array(src, dtype=np.int64),
            np.array(drawn, dtype=np.bool_), np.array(acc, dtype=np.bool_),
            np.array(prob, dtype=np.float64), np.array(veto, dtype=np.bool_))


# --------------------------------------------------------------------------------------------
# the replay (njit: also checks that the rng and neighbour helpers work inside numba code)
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def replay(state, grid, cell_type, frozen_type, offs, nx, ny, nz, px, py, pz, n_attempts,
           max_sweeps, tgt, src, drawn, acc, prob, veto):
    """Run whole sweeps until the trace is used up.

    Returns (rows matched, first mismatching row or -1, energy attempts in the last sweep
    after the last row, acceptance inconsistencies, sweeps run).
    """
    max_idx = offs.shape[0] - 1
    n_rows = tgt.shape[0]
    r = 0
    inconsistent = 0
    extra = 0
    sweeps = 0
    while r < n_rows and sweeps < max_sweeps:
        sweeps += 1
        for _a in range(n_attempts):
            x = knuth_integer(state, 0, nx - 1)
            y = knuth_integer(state, 0, ny - 1)
            z = knuth_integer(state, 0, nz - 1)  # drawn even when nz == 1
            s_idx = x + nx * (y + ny * z)
            new_cell = grid[s_idx]
            if new_cell != 0 and frozen_type[cell_type[new_cell]]:
                continue  # frozen source: no neighbour draw
            k = knuth_integer(state, 0, max_idx)
            t_idx = neighbor_index(x, y, z, offs[k, 0], offs[k, 1], offs[k, 2],
                                   nx, ny, nz, px, py, pz)
            if t_idx < 0:
                continue
            old_cell = grid[t_idx]
            if old_cell == new_cell:
                continue
            if old_cell != 0 and frozen_type[cell_type[old_cell]]:
                continue
            if r >= n_rows:
                extra += 1
                continue
            if tgt[r] != t_idx or src[r] != s_idx:
                return r, r, extra, inconsistent, sweeps
            passes = True
            if drawn[r]:
                u = knuth_ratio(state)
                p = prob[r]
                # the CSV rounds P to 6 digits: judge only when u is clearly on one side
                if abs(u - p) > 1e-5 * p:
                    passes = u < p
                else:
                    passes = acc[r] or veto[r]
            if (passes and not veto[r]) != acc[r]:
                inconsistent += 1
            if acc[r]:
                grid[t_idx] = new_cell
            r += 1
    return r, -1, extra, inconsistent, sweeps


def _run(name, *, warmup=True, with_z=True):
    sc = load_scene(name)
    nx, ny, nz = sc["dims"]
    px, py, pz = sc["periodic"]
    offs = offsets(sc["order"], sc["dims"], sc["periodic"])
    trace = read_trace(name, sc["dims"], sc["hard_connectivity"])
    if warmup:
        state = knuth_new(sc["seed"])
    else:
        state = np.zeros(KNUTH_STATE_SIZE, dtype=np.int64)
        knuth_seed(state, sc["seed"], 0)  # seeded, but no warm-up draws
    n_attempts = int(nx * ny * nz * sc["ratio"])
    res = replay(state, sc["grid"].copy(), sc["cell_type"], sc["frozen_type"], offs,
                 nx, ny, nz, px, py, pz, n_attempts, 10_000, *trace)
    return sc, trace, res


@pytest.mark.parametrize("name", SCENES)
def test_site_selection_replay(name):
    sc, (tgt, src, *_), (matched, bad, extra, inconsistent, sweeps) = _run(name)
    assert sc["rng"] in (None, "Legacy")  # the traces were recorded with the Legacy stream
    if name in REQUIRED:
        assert len(tgt) == REQUIRED[name]
    nx, ny, nz = sc["dims"]
    assert bad == -1, (f"{name}: row {bad} (0-based) differs: expected target "
                       f"{np.unravel_index(tgt[bad], (nz, ny, nx))[::-1]} source "
                       f"{np.unravel_index(src[bad], (nz, ny, nx))[::-1]}")
    assert matched == len(tgt)
    # the trace ends with a whole sweep: no energy-evaluated attempt is left over
    assert extra == 0, f"{name}: {extra} energy attempts after the last trace row"
    assert inconsistent == 0, f"{name}: {inconsistent} rows where ratio < P disagrees"
    if name == "cellsort_test_run":
        assert sweeps == 1  # 1556 rows = one sweep of 10000 attempts


def test_without_warmup_fails_at_once():
    """The 100 warm-up draws after seeding are real: without them row 0 is not reproduced."""
    _, _, (matched, bad, *_rest) = _run("cellsort_test_run", warmup=False)
    assert bad == 0 and matched == 0


def test_without_z_draw_fails_at_first_row():
    """The z draw is real (cc3d-semantics §11): leaving it out breaks row 0."""
    name = "cellsort_test_run"
    sc = load_scene(name)
    nx, ny, nz = sc["dims"]
    offs = offsets(sc["order"], sc["dims"])
    tgt, src, *_ = read_trace(name, sc["dims"])
    state = knuth_new(sc["seed"])
    grid = sc["grid"]
    while True:
        x = knuth_integer(state, 0, nx - 1)
        y = knuth_integer(state, 0, ny - 1)
        k = knuth_integer(state, 0, len(offs) - 1)
        t = neighbor_index(x, y, 0, *offs[k], nx, ny, nz, False, False, False)
        if t >= 0 and grid[t] != grid[x + nx * y]:
            break
    assert (t, x + nx * y) != (tgt[0], src[0])
