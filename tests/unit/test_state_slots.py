"""The engine state tuple S is indexed by the slot names of cpm/kernels/state.py only.

- no numbered index ``S[<digit>]`` is left in cpm/ source (term code, trackers, the template,
  and the strings compose.py generates from);
- the names match ``Simulation.S``: its length and the identity (or content) of every slot;
- compose.state_view resolves the names (also in the jitted helpers a term calls), and a slot
  read but not passed to a term fails to compile instead of reading something else.
"""
import re
import textwrap
from pathlib import Path

import numba
import numpy as np
import pytest
from numba import njit

from cpm.kernels import compose, state
from cpm.kernels.state import (CF, CI, COPY_FLAT, COPY_MARGIN, COPY_OFF, CP, DIMS, FIELD, FROZEN, N_SLOTS,
                               PAIR_COUNT, PAIR_LIST, PAIR_POS, PAIR_ROW_OF, PERIODIC, REV_K, SURF_FLAT, SURF_MARGIN, SURF_OFF)
from cpm.neighbors import flat_table
from cpm.simulation import Simulation
from tests.helpers import contact, make_model, surface, volume

CPM = Path(__file__).resolve().parents[2] / "cpm"
NUMBERED = re.compile(r"\bS\[\s*-?\d")


def test_no_numbered_state_index_in_cpm():
    bad = []
    for p in sorted(CPM.rglob("*.py")):
        rel = p.relative_to(CPM).as_posix()
        for n, line in enumerate(p.read_text().splitlines(), 1):
            if NUMBERED.search(line):
                bad.append(f"cpm/{rel}:{n}: {line.strip()}")
    assert not bad, "index S by the names of cpm/kernels/state.py (S[CI], not a number):\n" + "\n".join(bad)


def test_slot_names_are_the_positions_zero_to_n():
    assert sorted(state.NAMES.values()) == list(range(N_SLOTS))


def test_names_match_simulation_state_tuple():
    # a boundary-sampler scene whose copy (order 1) and surface (order 2) tables differ in size,
    # on a lattice that is not square, so no two slots could be swapped unseen
    model = make_model(dims=(20, 12, 1), boundary=("Periodic", "NoFlux", "NoFlux"),
                       plugins=[volume(), surface(neighbor_order=2), contact()])
    sim = Simulation(model, sampler="boundary", seed=1)
    S = sim.S
    assert len(S) == N_SLOTS
    assert S[FIELD] is sim.lattice.field
    assert S[DIMS] is sim.lattice.dims_arr and list(S[DIMS]) == [20, 12, 1]
    assert S[PERIODIC] is sim.lattice.periodic_arr and list(S[PERIODIC]) == [1, 0, 0]
    ci, cf, cp = sim.cells.arrays()
    assert S[CI] is ci and S[CF] is cf and S[CP] is cp
    assert S[COPY_OFF] is sim.copy_offsets and S[FROZEN] is sim.frozen
    assert S[SURF_OFF] is sim.surface_offsets
    k, m = len(sim.copy_offsets), len(sim.surface_offsets)
    assert k != m
    off = sim.copy_offsets
    assert S[REV_K].shape == (k,)
    assert all((off[S[REV_K][j]] == -off[j]).all() for j in range(k))          # the opposite offset
    ps = sim._bnd                               # the pair set (cpm/kernels/pairset.py)
    assert S[PAIR_POS] is ps.rows and S[PAIR_LIST] is ps.plist and S[PAIR_ROW_OF] is ps.site_row
    assert S[PAIR_POS].shape[1] == k + 2 and S[PAIR_COUNT].shape == (6,)
    assert S[PAIR_ROW_OF].shape == (sim.lattice.field.size,)
    for (f, mg), (flat, margin) in (((COPY_FLAT, COPY_MARGIN), flat_table(off, sim.lattice.dims)),
                                   ((SURF_FLAT, SURF_MARGIN), flat_table(sim.surface_offsets, sim.lattice.dims))):
        assert np.array_equal(S[f], flat) and np.array_equal(S[mg], margin)


def test_state_view_names_the_slots_a_module_and_its_helpers_read():
    # Surface's own code reads CI and CP; the ΔS rule it calls (cpm.trackers.surface) reads the rest
    view = compose.state_view("cpm.energy.surface")
    for name in ("FIELD", "DIMS", "PERIODIC", "CI", "CP", "SURF_OFF", "SURF_FLAT", "SURF_MARGIN"):
        assert f"S[{name}]" in view
    for name in ("CF", "COPY_OFF", "PAIR_LIST"):
        assert f"S[{name}]" not in view
    assert compose.slots_read("cpm.energy.volume") == {CI, CP}


def _module(tmp_path, monkeypatch, name, body):
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(body))
    monkeypatch.syspath_prepend(str(tmp_path))
    return name


def test_state_view_ignores_comments_and_docstrings(tmp_path, monkeypatch):
    m = _module(tmp_path, monkeypatch, "slots_doc_mod", '''
        """Reads S[i][j] of a matrix (prose, not code)."""
        from cpm.kernels.state import CF

        def delta(idx, x, y, z, new, old, S, P):
            return S[CF][new, 0]       # not S[FIELD]
        ''')
    assert compose.state_view(m) == "((), (), (), (), S[CF],)"


def test_state_indexed_by_a_variable_is_passed_whole(tmp_path, monkeypatch):
    m = _module(tmp_path, monkeypatch, "slots_var_mod", '''
        from cpm.kernels.state import CI

        def delta(idx, x, y, z, new, old, S, P):
            k = CI
            return S[k][new, 0]
        ''')
    assert compose.state_view(m) == "S"


def test_slot_names_are_compile_time_constants():
    # a heterogeneous tuple can be indexed only with a constant: this compiles only if S[CI] is static
    @njit
    def read(S):
        return S[CI][1, 0] + S[CF][0, 0]

    S = tuple(np.zeros(1, dtype=np.int32) for _ in range(N_SLOTS))
    S = S[:CI] + (np.array([[0], [7]], dtype=np.int64), np.array([[0.5]]),) + S[CF + 1:]
    assert read(S) == 7.5


def test_a_slot_read_but_not_passed_fails_to_compile():
    @njit
    def read_cp(S):
        return S[CP][0]

    with pytest.raises(numba.core.errors.TypingError):
        read_cp(((), (), (), np.zeros(1)))                        # view ends before CP
    with pytest.raises(numba.core.errors.TypingError):
        read_cp(((), (), (), np.zeros(1), (), (), np.zeros(1)))   # () at CP
