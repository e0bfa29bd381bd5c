"""Chemotaxis: energy from the concentration of a chemical field at the two pixels of a copy.

CompuCell3D's ``ChemotaxisPlugin`` (4.8).  For a copy of cell ``new`` from the source pixel
(CompuCell3D's flip neighbour) onto the target ``tgt`` (owned by ``old``), with c_s, c_t the
field's concentrations there, each ``<ChemicalField>`` contributes one formula value
f(c_s, c_t) (all float32, as CompuCell3D computes them):

    SimpleChemotaxisFormula              (c_s − c_t) λ
    SaturationChemotaxisFormula          λ (c_s / (s + c_s) − c_t / (s + c_t))
    SaturationLinearChemotaxisFormula    λ (c_s / (s c_s + 1) − c_t / (s c_t + 1))
    SaturationDifferenceChemotaxisFormula λ (c_s − c_t) / (s + c_s − c_t)
    PowerChemotaxisFormula               λ (c_s − c_t)^p   (9e99 λ when p < 0 and c_s = c_t)
    Log10/LogNatDivisionFormula          λ log((1 + c_s) / (1 + c_t))
    Log10/LogNatDifferenceFormula        λ log(c_s − c_t)  (−9e99 λ when c_s ≤ c_t)
    COMLogScaledChemotaxisFormula        (c_s − c_t) λ / (s + c_COM)  (c at the chemotaxing
                                         cell's centre of mass, truncated to a site; s + c = 0 → FLT_EPSILON)

Which data is used (``Algorithm`` Merks, the default): for each field, the first that
applies of (1) ``new``'s per-cell data (``addChemotaxisData`` from Python), (2) ``new``'s type
entry, (3) ``old``'s per-cell data, (4) ``old``'s type entry — Medium has none.  A per-cell
entry applies when it allows the pair (any λ, even 0); a type entry also needs λ ≠ 0.
"Allows": ``ChemotactTowards`` (if given) lists the type of the *other* cell of the pair
(``old`` for (1)(2), ``new`` for (3)(4)), and ``DisallowChemotaxisBetweenCompartments``
excludes two cells of one cluster.  ``Regular``: (1) else (2) only, nothing when ``new``
is Medium.  ``Reciprocated``: (1)-or-(2) plus (3)-or-(4), summed in double, and its COM
formula uses the concentration stored by the last Merks/Regular evaluation, as CompuCell3D.
The per-field values are summed in float32 (Merks, Regular).

There is no total energy of which this is the difference (ΔE depends on the source pixel,
not only on the new configuration); tests check it against hand-computed values.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import CLUSTER, TYPE, VOLUME, XCM, YCM, ZCM
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F4, I8, U1
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS

NAME = "Chemotaxis"
FORMULAS = ("SimpleChemotaxisFormula", "SaturationChemotaxisFormula", "SaturationLinearChemotaxisFormula",
            "SaturationDifferenceChemotaxisFormula", "PowerChemotaxisFormula", "Log10DivisionFormula",
            "LogNatDivisionFormula", "Log10DifferenceFormula", "LogNatDifferenceFormula",
            "COMLogScaledChemotaxisFormula")
F_SIMPLE, F_SAT, F_SATLIN, F_SATDIFF, F_POWER, F_LOG10DIV, F_LNDIV, F_LOG10DIFF, F_LNDIFF, F_COMLOG = range(10)
FORMULA_ID = {n: i for i, n in enumerate(FORMULAS)}
ALGORITHMS = {"merks": 0, "regular": 1, "reciprocated": 2}
FLT_EPS = np.float32(np.finfo(np.float32).eps)
# columns of the float32 tables (per type entry and per cell): λ, saturation coefficient, power, c_COM
LAM, SAT, POW, CCOM = 0, 1, 2, 3
# columns of the int64 tables: has data, formula id, chemotaxis between compartments allowed, towards count
HAS, FID, ALLOW, NTOW = 0, 1, 2, 3


@hot
def formula(fid, lam, sat, power, cs, ct, ccom):
    """CompuCell3D's chemotaxis formulas, float32 in and out."""
    one = np.float32(1.0)
    if fid == F_SIMPLE:
        return (cs - ct) * lam
    if fid == F_SAT:
        return lam * (cs / (sat + cs) - ct / (sat + ct))
    if fid == F_SATLIN:
        return lam * (cs / (sat * cs + one) - ct / (sat * ct + one))
    if fid == F_SATDIFF:
        return lam * (cs - ct) / (sat + cs - ct)
    if fid == F_POWER:
        d = cs - ct
        if power < np.float32(0.0) and d == np.float32(0.0):
            return np.float32(9e99 * np.float64(lam))
        return lam * np.float32(math.pow(np.float64(d), np.float64(power)))
    if fid == F_LOG10DIV:
        return lam * np.float32(math.log10(np.float64((one + cs) / (one + ct))))
    if fid == F_LNDIV:
        return lam * np.float32(math.log(np.float64((one + cs) / (one + ct))))
    if fid == F_LOG10DIFF or fid == F_LNDIFF:
        d = cs - ct
        if d <= np.float32(0.0):
            return np.float32(-9e99 * np.float64(lam))
        if fid == F_LOG10DIFF:
            return lam * np.float32(math.log10(np.float64(d)))
        return lam * np.float32(math.log(np.float64(d)))
    den = sat + ccom
    if den == np.float32(0.0):
        den = FLT_EPS
    return (cs - ct) * lam / den


@hot
def ok_to_chemotact(ti, mask, i, j, a, b, ci):
    """CompuCell3D's okToChemotact(_oldCell=a, _newCell=b) for the data in row (i, j)."""
    if ti[i, j, ALLOW] == 0 and a != 0 and b != 0 and ci[b, CLUSTER] == ci[a, CLUSTER]:
        return False
    if ti[i, j, NTOW] == 0:
        return True
    t = 0 if a == 0 else ci[a, TYPE]
    return mask[i, j, t] != 0


@hot
def conc_at_com(conc, row, c, ci, cf, nx, ny, nz, NX, NY):
    """The field at Point3D(xCOM, yCOM, zCOM) (double -> short: truncation)."""
    V = np.float64(ci[c, VOLUME])
    x = int(cf[c, XCM] / V)
    y = int(cf[c, YCM] / V)
    z = int(cf[c, ZCM] / V)
    x = min(max(x, -1), nx)
    y = min(max(y, -1), ny)
    z = min(max(z, -1), nz)
    return conc[row, (x + 1) + NX * ((y + 1) + NY * (z + 1))]


@hot
def value(fl, ti, i, j, cell, row, cs, ct, conc, ci, cf, dims, NX, NY, store_com):
    fid = ti[i, j, FID]
    if fid == F_COMLOG and store_com:
        fl[i, j, CCOM] = conc_at_com(conc, row, cell, ci, cf, dims[0], dims[1], dims[2], NX, NY)
    return formula(fid, fl[i, j, LAM], fl[i, j, SAT], fl[i, j, POW], cs, ct, fl[i, j, CCOM])


@hot
def delta(idx, x, y, z, src, new, old, S, P):
    dims, ci, cf, conc, ent, geo, tf, ti, tm = S[DIMS], S[CI], S[CF], P[0], P[1], P[2], P[3], P[4], P[5]
    cfl, cin, cm = P[6], P[7], P[8]
    nx = dims[0]
    ny = dims[1]
    NX = geo[0]
    NY = geo[1]
    alg = geo[2]
    sx = src % nx
    sy = (src // nx) % ny
    sz = src // (nx * ny)
    ps = (sx + 1) + NX * ((sy + 1) + NY * (sz + 1))
    pt = (x + 1) + NX * ((y + 1) + NY * (z + 1))
    zero = np.float32(0.0)
    if alg == 2:                                     # Reciprocated: double sum, stored c_COM
        ed = 0.0
        for e in range(ent.shape[0]):
            row = ent[e, 0]
            slot = ent[e, 1]
            cs = conc[row, ps]
            ct = conc[row, pt]
            if new != 0:
                if cin[new, slot, HAS] != 0 and ok_to_chemotact(cin, cm, new, slot, old, new, ci):
                    ed += value(cfl, cin, new, slot, new, row, cs, ct, conc, ci, cf, dims, NX, NY, False)
                else:
                    t = ci[new, TYPE]
                    if ti[e, t, HAS] != 0 and ok_to_chemotact(ti, tm, e, t, old, new, ci) and tf[e, t, LAM] != zero:
                        ed += value(tf, ti, e, t, new, row, cs, ct, conc, ci, cf, dims, NX, NY, False)
            if old != 0:
                if cin[old, slot, HAS] != 0 and ok_to_chemotact(cin, cm, old, slot, new, old, ci):
                    ed += value(cfl, cin, old, slot, old, row, cs, ct, conc, ci, cf, dims, NX, NY, False)
                else:
                    t = ci[old, TYPE]
                    if ti[e, t, HAS] != 0 and ok_to_chemotact(ti, tm, e, t, new, old, ci) and tf[e, t, LAM] != zero:
                        ed += value(tf, ti, e, t, old, row, cs, ct, conc, ci, cf, dims, NX, NY, False)
        return ed
    if alg == 1 and new == 0:                        # Regular: only non-Medium cells chemotax
        return 0.0
    energy = np.float32(0.0)
    for e in range(ent.shape[0]):
        row = ent[e, 0]
        slot = ent[e, 1]
        cs = conc[row, ps]
        ct = conc[row, pt]
        done = False
        if new != 0 and cin[new, slot, HAS] != 0 and ok_to_chemotact(cin, cm, new, slot, old, new, ci):
            energy += value(cfl, cin, new, slot, new, row, cs, ct, conc, ci, cf, dims, NX, NY, True)
            done = True
        if not done and new != 0:
            t = ci[new, TYPE]
            if ti[e, t, HAS] != 0 and ok_to_chemotact(ti, tm, e, t, old, new, ci) and tf[e, t, LAM] != zero:
                energy += value(tf, ti, e, t, new, row, cs, ct, conc, ci, cf, dims, NX, NY, True)
                done = True
        if alg == 1:
            continue
        if not done and old != 0 and cin[old, slot, HAS] != 0 and ok_to_chemotact(cin, cm, old, slot, new, old, ci):
            energy += value(cfl, cin, old, slot, old, row, cs, ct, conc, ci, cf, dims, NX, NY, True)
            done = True
        if not done and old != 0:
            t = ci[old, TYPE]
            if ti[e, t, HAS] != 0 and ok_to_chemotact(ti, tm, e, t, new, old, ci) and tf[e, t, LAM] != zero:
                energy += value(tf, ti, e, t, old, row, cs, ct, conc, ci, cf, dims, NX, NY, True)
    return np.float64(energy)


def formula_id(name: str) -> int:
    """A formula name's id; names CompuCell3D does not know (and "none") give the simple formula."""
    return FORMULA_ID.get(name, F_SIMPLE)


class ChemotaxisTerm(Term):
    """Per-type tables from the XML, per-cell tables for ``addChemotaxisData`` (one slot per
    distinct field name of the plugin; CompuCell3D's plugin API over them:
    steppables/facades/chemotaxis.py)."""
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, sim):
        self.params = params
        self.sim = sim
        self.n_types = sim.n_types
        fields = sim.fields
        self.entries = [cf for cf in params.fields if cf.name in fields]
        self.slot_names: list[str] = list(dict.fromkeys(cf.name for cf in self.entries))
        self.slot = {n: i for i, n in enumerate(self.slot_names)}
        n_e, n_t = len(self.entries), self.n_types
        self.ent = np.array([(fields.index[cf.name], self.slot[cf.name]) for cf in self.entries],
                            dtype=np.int64).reshape(n_e, 2)
        self.geo = np.array([fields.padded_dims[0], fields.padded_dims[1], ALGORITHMS[params.algorithm]],
                            dtype=np.int64)
        self.tf = np.zeros((n_e, n_t, 4), dtype=np.float32)
        self.ti = np.zeros((n_e, n_t, 4), dtype=np.int64)
        self.tm = np.zeros((n_e, n_t, n_t), dtype=np.uint8)
        for e, cf in enumerate(self.entries):
            for t, cd in cf.by_type.items():
                self.tf[e, t] = (cd.lambda_, cd.saturation, cd.power, 0.0)
                self.ti[e, t] = (1, formula_id(cd.formula), 1 if cd.allow_between_compartments else 0,
                                 len(cd.towards))
                for u in cd.towards:
                    if 0 <= u < n_t:
                        self.tm[e, t, u] = 1
        cap = sim.cells.capacity
        n_s = len(self.slot_names)
        self.cfl = np.zeros((cap, n_s, 4), dtype=np.float32)
        self.cin = np.zeros((cap, n_s, 4), dtype=np.int64)
        self.cm = np.zeros((cap, n_s, n_t), dtype=np.uint8)
        self.P = None

    def _pack(self):
        return (self.sim.fields.storage, self.ent, self.geo, self.tf, self.ti, self.tm, self.cfl, self.cin,
                self.cm)

    def kernel(self, sim) -> TermKernel:
        self.P = self._pack()
        return TermKernel(NAME, __name__, "delta", self.P, trackers=frozenset({"com"}), owner=self,
                          source=True, total=None)

    def resize(self, sim):
        """The cell table grew: grow the per-cell tables with it (Simulation._on_cells_grown)."""
        cap = sim.cells.capacity
        if self.cfl.shape[0] < cap:
            for name in ("cfl", "cin", "cm"):
                old = getattr(self, name)
                new = np.zeros((cap,) + old.shape[1:], dtype=old.dtype)
                new[: old.shape[0]] = old
                setattr(self, name, new)
            self.P = self._pack()
        return self.P

    # ---------------------------------------------------------------- reference (tests)
    def reference_delta(self, tgt: int, src: int, new: int, old: int) -> float:
        """ΔE from the tables in plain Python (float32 via numpy): what ``delta`` computes."""
        sim = self.sim
        ci, cf = sim.cells.ci, sim.cells.cf
        st = sim.fields.storage
        NX, NY, _ = sim.fields.padded_dims
        nx, ny, nz = sim.lattice.dims

        def pidx(i):
            x, y, z = i % nx, (i // nx) % ny, i // (nx * ny)
            return (x + 1) + NX * ((y + 1) + NY * (z + 1))

        ps, pt = pidx(src), pidx(tgt)
        alg = int(self.geo[2])
        f32 = np.float32

        def ok(ti, mask, i, j, a, b):
            if ti[i, j, ALLOW] == 0 and a and b and ci[b, CLUSTER] == ci[a, CLUSTER]:
                return False
            if ti[i, j, NTOW] == 0:
                return True
            return bool(mask[i, j, 0 if a == 0 else ci[a, TYPE]])

        def val(fl, ti, i, j, cell, row, cs, ct, store):
            fid = int(ti[i, j, FID])
            if fid == F_COMLOG and store:
                V = float(ci[cell, VOLUME])
                p = [min(max(int(cf[cell, k] / V), -1), n) for k, n in zip((XCM, YCM, ZCM), (nx, ny, nz))]
                fl[i, j, CCOM] = st[row, (p[0] + 1) + NX * ((p[1] + 1) + NY * (p[2] + 1))]
            return f32(formula.py_func(fid, fl[i, j, LAM], fl[i, j, SAT], fl[i, j, POW], cs, ct, fl[i, j, CCOM]))

        total32, total64 = f32(0.0), 0.0
        for e in range(len(self.entries)):
            row, slot = int(self.ent[e, 0]), int(self.ent[e, 1])
            cs, ct = st[row, ps], st[row, pt]
            parts = []
            if alg == 1 and new == 0:
                return 0.0
            sides = [(new, old)] if alg == 1 else [(new, old), (old, new)]
            done = False
            for cell, other in sides:
                if alg == 2:
                    done = False
                if done or cell == 0:
                    continue
                t = ci[cell, TYPE]
                if self.cin[cell, slot, HAS] and ok(self.cin, self.cm, cell, slot, other, cell):
                    parts.append(val(self.cfl, self.cin, cell, slot, cell, row, cs, ct, alg != 2))
                    done = True
                elif self.ti[e, t, HAS] and ok(self.ti, self.tm, e, t, other, cell) and self.tf[e, t, LAM] != 0:
                    parts.append(val(self.tf, self.ti, e, t, cell, row, cs, ct, alg != 2))
                    done = True
            for v in parts:
                total32 = f32(total32 + v)
                total64 += float(v)
        return total64 if alg == 2 else float(total32)


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F4, 2), (I8, 2), (I8, 1), (F4, 3), (I8, 3), (U1, 3), (F4, 3), (I8, 3),
                                         (U1, 3)), source=True),)


def make_term(p, sim) -> ChemotaxisTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ChemotaxisTerm(p.params, sim)
