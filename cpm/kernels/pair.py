"""Pair-energy template: the contact family's neighbour loop, written once.

Every contact-family term (Contact, ContactInternal, ContactCompartment, AdhesionFlex,
ContactLocalProduct, ContactMultiCad, ContactLocalFlex) has the energy

    E = Σ_{unordered neighbour pairs (p, q), σp ≠ σq, counted by the term's rule} J(σp, σq, k)

and the ΔE of copying cell ``new`` onto site ``idx`` (currently ``old``) is, over the term's
own neighbours q of idx (offset row k):  −J(old, σq, k) where σq ≠ old, +J(new, σq, k) where
σq ≠ new, each only where the rule counts the pair.  ``pair_delta`` is that loop; a term
passes its pair function and the tuple of its pair parameters:

    pair(a, b, ta, tb, same, k, ci, pp) -> float64
        J of cell a (the copy's old or new cell) and its neighbour b at offset row k, distance
        weighting included; ta, tb their types; ``same``: a and b are two cells of one cluster
        (compartments of one cell)

Rules (which pairs with σq ≠ the moving cell are counted):
    OTHER_CLUSTERS  all but two cells of one cluster (Contact and the cadherin terms)
    SAME_CLUSTER    only two cells of one cluster; Medium never (ContactInternal)
    ALL_PAIRS       every pair; the pair function reads ``same`` (ContactCompartment)

Mechanism (chosen by measurement, docs/engine-internals.md "Pair template"): ``pair_delta``
is an ordinary ``term`` function (IR-inlined) taking the pair function as a first-class
dispatcher argument and the rule as an integer constant.  numba types each pair function as
its own dispatcher type and the rule as a literal, so every term gets its own specialised
loop: the pair function is IR-inlined too (``inline="always"``), the rule's branches fold
away, and the float64 operations are the hand-written loops' own, in the same order
(bit-identical).  Works with numba's disk cache (the generated kernels' entry points are
cached whole) and with ``CPM_INLINE_TERMS=0`` (then a cached call per term).

Medium's row of the cell table holds cluster 0 and every cell a cluster >= 1, so "two cells
of one cluster" is ``cluster(a) == cluster(b) != 0``.
"""
from __future__ import annotations

from cpm.cells import CLUSTER, TYPE
from cpm.kernels.jit import term
from cpm.neighbors import interior, neighbor_at

OTHER_CLUSTERS = 0
SAME_CLUSTER = 1
ALL_PAIRS = 2


@term
def counted(rule, same):
    """Whether ``rule`` counts a pair (σq differing from the moving cell) with this ``same``."""
    if rule == OTHER_CLUSTERS:
        return not same
    if rule == SAME_CLUSTER:
        return same
    return True


@term
def pair_delta(idx, x, y, z, new, old, field, dims, per, ci, off, flat, margin, rule, pair, pp):
    """ΔE of the copy old → new at site idx; neighbours: the term's offsets ``off`` with their
    flat table ``flat`` valid inside ``margin`` (cpm.neighbors.flat_table)."""
    inner = interior(x, y, z, margin, dims)
    tn = ci[new, TYPE]            # loaded once per call and once per neighbour, as the hand-written
    to = ci[old, TYPE]            # loops did (unused types cost nothing: LLVM drops the loads)
    cn = ci[new, CLUSTER]
    co = ci[old, CLUSTER]
    e = 0.0
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        s = field[q]
        ts = ci[s, TYPE]
        cs = ci[s, CLUSTER]
        same_old = cs == co and cs != 0
        same_new = cs == cn and cs != 0
        if s != old and counted(rule, same_old):
            e -= pair(old, s, to, ts, same_old, k, ci, pp)
        if s != new and counted(rule, same_new):
            e += pair(new, s, tn, ts, same_new, k, ci, pp)
    return e
