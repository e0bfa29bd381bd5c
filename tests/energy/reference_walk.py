"""A random walk of copy attempts comparing one term's kernel ΔE with a plain reference, for the
terms without a total energy whose reference gives up where CompuCell3D's rounding decides
(OrientedContact, ConvergentExtension)."""
import numpy as np
import pytest

from cpm.cells import VOLUME
from tests.helpers import random_copy


class Ill(Exception):
    """The reference meets an ill-conditioned case (the term follows CompuCell3D's rounding)."""


def walk(sim, col, reference, seed, n=200, tol=1e-7):
    """Compare ΔE of n attempts (between different cells) with ``reference(tgt, new)``; about half
    of them are applied so the term's incremental state follows.  Returns (checked, ill, nonzero)."""
    rs = np.random.RandomState(seed)
    checked = ill = nonzero = 0
    while checked + ill < n:
        c = random_copy(sim, rs)
        if c is None:
            continue
        src, tgt = c
        new, old = int(sim.lattice.field[src]), int(sim.lattice.field[tgt])
        if new == old:
            continue
        _, per_term = sim.delta_energy(tgt, new)
        try:
            expect = reference(tgt, new)
        except Ill:
            ill += 1
        else:
            assert per_term[col] == pytest.approx(expect, rel=tol, abs=tol), (tgt, new, old)
            checked += 1
            nonzero += expect != 0.0
        if rs.rand() < 0.5 and sim.cells.ci[old, VOLUME] > 1:
            sim.set_pixels([tgt], new)
    return checked, ill, nonzero
