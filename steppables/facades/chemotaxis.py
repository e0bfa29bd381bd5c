"""``self.chemotaxisPlugin``: CompuCell3D's Chemotaxis plugin API over
``cpm.energy.chemotaxis.ChemotaxisTerm`` (its per-cell tables ``cfl``, ``cin``, ``cm``).

``self.chemotaxisPlugin.addChemotaxisData(cell, "FGF")`` returns the cell's
:class:`ChemotaxisData` for that field (a new one with λ = 0 and the simple formula, or the
existing one); ``getChemotaxisData(cell, "FGF")`` returns it or None;
``getFieldNamesWithChemotaxisData(cell)`` lists the fields (sorted, as CompuCell3D's map).
The object's setters write straight into the arrays the energy kernel reads (no
recompilation).  Per-cell data wins over the cell type's for that field — even with λ = 0 —
whenever it allows the pair (see ``cpm.energy.chemotaxis``).

Names follow CompuCell3D's SWIG class: ``setLambda/getLambda``, ``setSaturationCoef``
(selects the saturation formula), ``setSaturationLinearCoef``, ``setLogScaledCoef``,
``setChemotaxisFormulaByName``, ``assignChemotactTowardsVectorTypes([type ids])``,
``initializeChemotactTowardsVectorTypes("A,B")``, ``getChemotactTowardsVectorTypes()``,
``setChemotactTowards(str)`` (only stores the string, as in CompuCell3D: call
``initializeChemotactTowardsVectorTypes`` to use it), ``okToChemotact(oldCell, newCell)``,
and the attributes ``lambda`` (``getattr(cd, "lambda")``), ``saturationCoef``,
``powerLevel``, ``formulaName``, ``allowChemotaxisBetweenCompartmentsGlobal``, ``typeName``,
``chemotactTowardsTypesString``, ``concCOM``.  Data for a field name the plugin does not use
is kept (and returned) but never read, as in CompuCell3D.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import CLUSTER, TYPE
from cpm.energy.chemotaxis import ALLOW, CCOM, FID, FORMULA_ID, HAS, LAM, NTOW, POW, SAT, formula_id

from . import TermFacade
from .cell_data import cell_id


class _Detached:
    """Storage for data on a field the plugin does not use (never read by the kernel)."""

    def __init__(self, n_types):
        self.cfl = np.zeros((1, 1, 4), dtype=np.float32)
        self.cin = np.zeros((1, 1, 4), dtype=np.int64)
        self.cm = np.zeros((1, 1, n_types), dtype=np.uint8)


class ChemotaxisData:
    """One cell's chemotaxis data for one field (CompuCell3D's ``ChemotaxisData``)."""

    def __init__(self, plugin, cell_id: int, field_name: str):
        d = self.__dict__
        d["_plugin"] = plugin
        d["_cell"] = cell_id
        d["fieldName"] = field_name
        d["_slot"] = plugin._t.slot.get(field_name)
        d["_detached"] = None if d["_slot"] is not None else _Detached(plugin._t.n_types)
        d["formulaName"] = "SimpleChemotaxisFormula"
        d["typeName"] = ""
        d["chemotactTowardsTypesString"] = ""
        d["_towards"] = []

    # where the numbers live: the term's per-cell tables (re-read: they grow with the cell table)
    def _rows(self):
        if self._slot is None:
            dt = self._detached
            return dt.cfl, dt.cin, dt.cm, 0, 0
        t = self._plugin._t
        return t.cfl, t.cin, t.cm, self._cell, self._slot

    def _f(self, col):
        cfl, _, _, i, j = self._rows()
        return float(cfl[i, j, col])

    def _setf(self, col, v):
        cfl, _, _, i, j = self._rows()
        cfl[i, j, col] = np.float32(v)

    def _seti(self, col, v):
        _, cin, _, i, j = self._rows()
        cin[i, j, col] = int(v)

    # ---------------------------------------------------------------- CompuCell3D's methods
    def setLambda(self, lam):
        self._setf(LAM, lam)

    def getLambda(self):
        return self._f(LAM)

    def setType(self, type_name):
        self.__dict__["typeName"] = str(type_name)

    def setChemotaxisFormulaByName(self, name):
        """The named formula (an unknown name is stored but the formula does not change)."""
        name = str(name)
        self.__dict__["formulaName"] = name
        if name in FORMULA_ID:
            self._seti(FID, FORMULA_ID[name])

    def setSaturationCoef(self, v):
        self._setf(SAT, v)
        self.setChemotaxisFormulaByName("SaturationChemotaxisFormula")

    def setSaturationLinearCoef(self, v):
        self._setf(SAT, v)
        self.setChemotaxisFormulaByName("SaturationLinearChemotaxisFormula")

    def setLogScaledCoef(self, v):
        self._setf(SAT, v)
        self.setChemotaxisFormulaByName("COMLogScaledChemotaxisFormula")

    def setChemotactTowards(self, names):
        """Stores the string only (CompuCell3D does not parse it here)."""
        self.__dict__["chemotactTowardsTypesString"] = str(names)

    def assignChemotactTowardsVectorTypes(self, type_ids):
        ids = [int(t) & 0xFF for t in type_ids]       # CompuCell3D keeps unsigned char
        self.__dict__["_towards"] = ids
        _, cin, cm, i, j = self._rows()
        cm[i, j, :] = 0
        for t in ids:
            if t < cm.shape[2]:
                cm[i, j, t] = 1
        cin[i, j, NTOW] = len(ids)

    def initializeChemotactTowardsVectorTypes(self, names):
        type_ids = self._plugin._t.sim.type_ids
        ids = []
        for n in str(names).split(","):
            n = n.strip()
            if n not in type_ids:
                raise ValueError(f"initializeChemotactTowardsVectorTypes: unknown cell type {n!r} "
                                 f"(known: {', '.join(type_ids)})")
            ids.append(type_ids[n])
        self.assignChemotactTowardsVectorTypes(ids)

    def getChemotactTowardsVectorTypes(self):
        return list(self._towards)

    def okToChemotact(self, oldCell, newCell):
        _, cin, cm, i, j = self._rows()
        ci = self._plugin._t.sim.cells.ci
        a = 0 if oldCell is None else cell_id(oldCell)
        b = 0 if newCell is None else cell_id(newCell)
        if cin[i, j, ALLOW] == 0 and a and b and ci[b, CLUSTER] == ci[a, CLUSTER]:
            return False
        if cin[i, j, NTOW] == 0:
            return True
        t = 0 if a == 0 else int(ci[a, TYPE])
        return bool(cm[i, j, t])

    def outScr(self):
        print(f"ChemotaxisData: field={self.fieldName} lambda={self.getLambda()} saturationCoef={self.saturationCoef} "
              f"formula={self.formulaName} chemotactTowards={self._towards}")

    # ---------------------------------------------------------------- attributes
    _FLOATS = {"lambda": LAM, "saturationCoef": SAT, "powerLevel": POW, "concCOM": CCOM}

    def __getattr__(self, name):
        if name in ChemotaxisData._FLOATS:
            return self._f(ChemotaxisData._FLOATS[name])
        if name == "allowChemotaxisBetweenCompartmentsGlobal":
            _, cin, _, i, j = self._rows()
            return bool(cin[i, j, ALLOW])
        raise AttributeError(f"ChemotaxisData has no attribute {name!r}")

    def __setattr__(self, name, v):
        if name in ChemotaxisData._FLOATS:
            self._setf(ChemotaxisData._FLOATS[name], v)
        elif name == "allowChemotaxisBetweenCompartmentsGlobal":
            self._seti(ALLOW, 1 if v else 0)
        elif name in ("typeName", "chemotactTowardsTypesString"):
            self.__dict__[name] = str(v)
        elif name == "formulaName":
            raise AttributeError("set the formula with setChemotaxisFormulaByName(name)")
        else:
            raise AttributeError(f"ChemotaxisData has no attribute {name!r}")

    def __repr__(self):
        return (f"<ChemotaxisData cell {self._cell} field {self.fieldName}: lambda={self.getLambda():g} "
                f"formula={self.formulaName}>")


class ChemotaxisPlugin(TermFacade):
    """``self.chemotaxisPlugin`` / ``CompuCell.getChemotaxisPlugin()``."""

    def __init__(self, session, term):
        super().__init__(session, term)
        self._data: dict[tuple[int, str], ChemotaxisData] = {}

    def addChemotaxisData(self, cell, field_name):
        c = cell_id(cell, "Chemotaxis data")
        key = (c, str(field_name))
        cd = self._data.get(key)
        if cd is not None:
            return cd
        cd = ChemotaxisData(self, c, str(field_name))
        _, cin, cm, i, j = cd._rows()
        cd._setf(LAM, 0.0)
        cd._setf(SAT, 0.0)
        cd._setf(POW, 0.0)
        cd._setf(CCOM, 0.0)
        cin[i, j, FID] = formula_id("SimpleChemotaxisFormula")
        cin[i, j, ALLOW] = 1
        cin[i, j, NTOW] = 0
        cm[i, j, :] = 0
        cin[i, j, HAS] = 1
        self._data[key] = cd
        return cd

    def getChemotaxisData(self, cell, field_name):
        return self._data.get((cell_id(cell, "Chemotaxis data"), str(field_name)))

    def getFieldNamesWithChemotaxisData(self, cell):
        c = cell_id(cell, "Chemotaxis data")
        return sorted(n for (cid, n) in self._data if cid == c)

    def __repr__(self):
        return f"<ChemotaxisPlugin fields {', '.join(self._t.slot_names)}>"

