"""``self.adhesionFlexPlugin``: CompuCell3D's AdhesionFlexPlugin methods over
``cpm.energy.adhesion_flex.AdhesionFlexTerm`` (its densities ``term.vec``, binding matrix
``term.B``, molecule names ``term.molecules``/``term.index``).

Cells are CellG views or ids; ``None`` is Medium only where CompuCell3D accepts it (getters give
``ERROR_DENSITY``, setters do nothing).  Densities are stored as float32.  Where CompuCell3D
reads or writes past the end of a cell's vector (undefined behaviour there):
``setAdhesionMoleculeDensity`` by name grows the vector with zeros and
``getAdhesionMoleculeDensity`` by name reads 0; the by-index and whole-vector methods keep
CompuCell3D's checks (ignored write, ``ERROR_DENSITY``, same-size-only assignment).
"""
from __future__ import annotations

from cpm.energy.adhesion_flex import ERROR_DENSITY

from .cell_data import CellVectorData, DataAccessor, VectorFacade, cell_id


class AdhesionFlexData(CellVectorData):
    """CompuCell3D's AdhesionFlexData of one cell: a live view of its density vector."""
    adhesionMoleculeDensityVec = CellVectorData.vec
    assignValue = CellVectorData.assign_value
    getValue = CellVectorData.get_value

    def assignAdhesionMoleculeDensityVector(self, _adhesionVector):
        self.adhesionMoleculeDensityVec = _adhesionVector


class AdhesionFlexPlugin(VectorFacade):

    def __repr__(self):
        return f"<AdhesionFlexPlugin molecules={self._t.molecules}>"

    def _index(self, name):
        return self._t.index.get(str(name))

    # ---- molecule names and binding parameters
    def getAdhesionMoleculeNameVec(self):
        return list(self._t.molecules)

    def getBindingParameterArray(self):
        t = self._t
        return [[float(t.B[i, j]) for j in range(t.nmol)] for i in range(t.nmol)]

    def setBindingParameterDirect(self, moleculeName1, moleculeName2, parameter):
        i, j = self._index(moleculeName1), self._index(moleculeName2)
        for name, k in ((moleculeName1, i), (moleculeName2, j)):
            if k is None:
                raise ValueError(f"setBindingParameterDirect: molecule name:{name} not found! "
                                 f"(molecules: {', '.join(self._t.molecules)})")
        self.setBindingParameterByIndexDirect(i, j, parameter)

    def setBindingParameterByIndexDirect(self, _idx1, _idx2, parameter):
        i, j = int(_idx1), int(_idx2)
        t = self._t
        if not (0 <= i < t.nmol and 0 <= j < t.nmol):
            raise IndexError(f"setBindingParameterByIndexDirect: molecule indices must be in 0..{t.nmol - 1}, "
                             f"got {i}, {j}")
        t.B[i, j] = float(parameter)
        t.B[j, i] = float(parameter)

    # ---- per-cell densities
    def setAdhesionMoleculeDensity(self, cell, moleculeName, density):
        if cell is None:
            return
        k = self._index(moleculeName)
        if k is not None:           # an unknown molecule name is ignored, as in CompuCell3D
            self.assign_value(cell_id(cell), k, density)

    def setAdhesionMoleculeDensityByIndex(self, cell, _idx, density):
        if cell is None:
            return
        self._t.vec.set(cell_id(cell), int(_idx), density)     # outside the vector: ignored

    def setAdhesionMoleculeDensityVector(self, cell, _denVec):
        c = cell_id(cell, "setAdhesionMoleculeDensityVector")
        vec = list(_denVec)
        if len(vec) == self._t.vec.length(c):   # only a vector of the same size is assigned
            self.assign(c, vec)

    def assignNewAdhesionMoleculeDensityVector(self, cell, _denVec):
        self.assign(cell_id(cell, "assignNewAdhesionMoleculeDensityVector"), _denVec)

    def getAdhesionMoleculeDensity(self, cell, moleculeName):
        k = self._index(moleculeName)
        if cell is None or k is None:
            return ERROR_DENSITY
        return self.value(cell_id(cell), k)

    def getAdhesionMoleculeDensityByIndex(self, cell, _idx):
        if cell is None:
            return ERROR_DENSITY
        return self.value(cell_id(cell), _idx, ERROR_DENSITY)

    def getAdhesionMoleculeDensityVector(self, cell):
        if cell is None:
            return [ERROR_DENSITY]
        return self.vector(cell_id(cell))

    # ---- Medium (row 0)
    def setMediumAdhesionMoleculeDensity(self, moleculeName, density):
        k = self._index(moleculeName)
        if k is not None:
            self.assign_value(0, k, density)

    def setMediumAdhesionMoleculeDensityByIndex(self, _idx, density):
        self._t.vec.set(0, int(_idx), density)

    def setMediumAdhesionMoleculeDensityVector(self, _denVec):
        vec = list(_denVec)
        if len(vec) == self._t.vec.length(0):
            self.assign(0, vec)

    def assignNewMediumAdhesionMoleculeDensityVector(self, _denVec):
        self.assign(0, _denVec)

    def getMediumAdhesionMoleculeDensity(self, moleculeName):
        k = self._index(moleculeName)
        return ERROR_DENSITY if k is None else self.value(0, k)

    def getMediumAdhesionMoleculeDensityByIndex(self, _idx):
        return self.value(0, _idx, ERROR_DENSITY)

    def getMediumAdhesionMoleculeDensityVector(self):
        return self.vector(0)

    def overrideInitialization(self):
        """Skip the deferred initialisation from the type densities (keeps what Python set)."""
        self._t.initialized = True

    # ---- the data accessor (``accessor.get(cell.extraAttribPtr).adhesionMoleculeDensityVec``)
    def getAdhesionFlexDataAccessorPtr(self):
        return DataAccessor(self, AdhesionFlexData)
