"""AdhesionFlex: contact energy from per-cell adhesion-molecule densities (CompuCell3D
``plugins/AdhesionFlex``).

ΔE of the copy tgt: old → new sums, over the plugin's neighbours q of tgt (its own
NeighborOrder/Depth), ``−J(old, σq)`` where σq ≠ old and ``+J(new, σq)`` where σq ≠ new,
skipping pairs of two cells of one cluster, each divided by the distance with
WeightEnergyByDistance — the loop of Contact — with the pair energy

    J(a, b) = −Σ_i Σ_j F(d_a[i], d_b[j]) · B[i][j]

where ``a`` is the non-Medium cell of the pair (a Medium first argument is swapped, as
CompuCell3D does), d the density vectors (float32; Medium has its own vector, row 0 here),
B the symmetric binding matrix (double) and F the BindingFormula of (Molecule1, Molecule2),
evaluated in double by the compiled postfix program shared with FocalPointPlasticity's
LinkConstituentLaw.  With a formula that is not symmetric in its two variables J(a, b) ≠
J(b, a); ``total`` then takes ½ Σ over ordered neighbour pairs, of which CompuCell3D's ΔE is
not exactly a difference (it has no total energy).

Densities (CompuCell3D's semantics, reproduced because its recorded AdhesionFlexPython trace
shows them): every cell starts with a one-element vector [0]; Medium with zeros, one per
molecule.  **At the first energy evaluation** (the first sweep, replay or Python ΔE: this
term's ``before_sweep``) every live cell's vector is replaced by its type's
``<AdhesionMoleculeDensity>`` values (zeros for a type without any) and Medium's by Medium's
row if the XML has one — overwriting whatever a steppable's ``start()`` set, unless it called
``overrideInitialization()``.  CompuCell3D's recorded AdhesionFlexPython run is identical,
row for row, to AdhesionFlexXML although its steppable sets new densities in ``start()``.
Cells created later keep the one-element [0] (CompuCell3D reads past its end for the other
molecules, undefined behaviour; here they read 0).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE
from cpm.energy.cell_vectors import VectorContactTerm
from cpm.kernels.generic import Slot, F4, F8, I8
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import hot, term
from cpm.kernels.pair import OTHER_CLUSTERS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC

NAME = "AdhesionFlex"
ERROR_DENSITY = -1000000.0          # CompuCell3D's errorDensity for a missing cell or molecule


@hot
def pair_energy(a, b, D, B, nmol, code, consts, stack):
    """J(a, b); a and b are never both Medium."""
    if a == 0:
        a, b = b, a
    e = 0.0
    for i in range(nmol):
        m1 = np.float64(D[a, i])
        for j in range(nmol):
            e -= evaluate(code, consts, stack, stack, m1, np.float64(D[b, j]), 0.0) * B[i, j]
    return e


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """pair_energy(a, b) / dist[k]; pp = (D, B, dist, code, consts, stack, nmol[1])."""
    return pair_energy(a, b, pp[0], pp[1], pp[6][0], pp[3], pp[4], pp[5]) / pp[2][k]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[2], P[4], P[5],
                      OTHER_CLUSTERS, pair, (P[0], P[1], P[3], P[6], P[7], P[8], P[9]))


def _program(formula: str, variables=("Molecule1", "Molecule2")):
    from cpm.model.expr import compile_law
    prog, consts, depth = compile_law(formula, builtins=tuple(variables))
    return (np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(consts + [0.0], dtype=np.float64),
            np.zeros(depth + 1, dtype=np.float64), prog, consts)


class AdhesionFlexTerm(VectorContactTerm):
    name = NAME
    hooks = VectorContactTerm.hooks | frozenset({"before_sweep"})

    def __init__(self, params, sim, column: str = NAME):
        self.molecules = list(params.molecules)
        self.nmol = len(self.molecules)
        super().__init__(params, sim, min_width=max(self.nmol, 1), default_length=1, column=column)
        self.index = {m: i for i, m in enumerate(self.molecules)}
        self.B = np.zeros((max(self.nmol, 1), max(self.nmol, 1)), dtype=np.float64)
        for (i, j), v in params.binding.items():
            self.B[i, j] = v
        self.type_densities = {int(t): [float(np.float32(v)) for v in d] for t, d in params.densities.items()}
        self.code, self.consts, self.stack, self._prog, self._consts = _program(params.formula)
        self.cfg = np.array([self.nmol], dtype=np.int64)
        self.vec.assign(0, [0.0] * self.nmol)          # Medium: zeros, one per molecule (update())
        self.initialized = False

    def _pack(self):
        return (self.vec.values, self.B, self.off, self.dist, self.flat, self.margin, self.code, self.consts,
                self.stack, self.cfg)

    # ---------------------------------------------------------------- CompuCell3D's deferred initialisation
    def _initial_rows(self, sim):
        """(cell id, density vector) pairs the deferred initialisation writes."""
        ci = sim.cells.ci
        zeros = [0.0] * self.nmol
        rows = [(int(c), self.type_densities.get(int(ci[c, TYPE]), zeros)) for c in sim.cells.alive_ids()]
        if 0 in self.type_densities:
            rows.append((0, self.type_densities[0]))
        return rows

    def initialize_densities(self, sim):
        """``initializeAdhesionMoleculeDensityVector``: type densities to every live cell and Medium."""
        if self.initialized:
            return
        grown = False
        for c, d in self._initial_rows(sim):
            grown |= self.vec.assign(c, d)
        self.initialized = True
        self.repack(grown)

    def before_sweep(self, sim):
        self.initialize_densities(sim)

    def effective_values(self, sim):
        if self.initialized:
            return self.vec.values
        v = self.vec.values.copy()
        for c, d in self._initial_rows(sim):
            v[c, :] = 0.0
            v[c, : len(d)] = d
        return v

    # ---------------------------------------------------------------- reference pair energy (Python)
    def formula_value(self, m1: float, m2: float) -> float:
        from cpm.model.expr import evaluate_law
        return float(evaluate_law(self._prog, self._consts, m1, m2, 0.0))

    def pair_energy(self, a, b, values) -> float:
        if a == 0:
            a, b = b, a
        e = 0.0
        for i in range(self.nmol):
            for j in range(self.nmol):
                e -= self.formula_value(float(values[a, i]), float(values[b, j])) * self.B[i, j]
        return e


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F4, 2), (F8, 2), (I8, 2), (F8, 1), (I8, 1), (I8, 1), (I8, 2), (F8, 1),
                                         (F8, 1), (I8, 1))),)


def make_term(p, sim) -> AdhesionFlexTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return AdhesionFlexTerm(p.params, sim, column=p.xml_name or "AdhesionFlex")
