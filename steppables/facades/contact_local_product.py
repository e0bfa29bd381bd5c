"""``self.contactLocalProductPlugin``: CompuCell3D's ContactLocalProductPlugin methods over
``cpm.energy.contact_local_product.ContactLocalProductTerm`` (cadherin levels ``term.vec``,
specificity ``term.K``).  Cells are CellG views or ids (Medium has no levels: None raises
TypeError, where CompuCell3D would crash).  Levels are stored as float32."""
from __future__ import annotations

from cpm.energy.contact import set_type_energy

from .cell_data import CellVectorData, DataAccessor, VectorFacade, cell_id


class ContactLocalProductData(CellVectorData):
    """CompuCell3D's ContactLocalProductData of one cell: ``jVec`` (a copy; assign to replace)."""
    jVec = CellVectorData.vec


class ContactLocalProductPlugin(VectorFacade):

    def __repr__(self):
        return "<ContactLocalProductPlugin>"

    def setJVecValue(self, cell, _index, _value):
        c, i = cell_id(cell, "setJVecValue"), int(_index)
        vec = self._t.vec
        if not vec.set(c, i, _value):
            raise IndexError(f"setJVecValue: cell {c}'s cadherin vector has {vec.length(c)} entries, "
                             f"index {i} is outside it (setCadherinConcentrationVec assigns a longer one)")

    def getJVecValue(self, cell, _index):
        c, i = cell_id(cell, "getJVecValue"), int(_index)
        n = self._t.vec.length(c)
        if not 0 <= i < n:
            raise IndexError(f"getJVecValue: cell {c}'s cadherin vector has {n} entries, index {i} is outside it")
        return self.value(c, i)

    def setCadherinConcentration(self, cell, _index, _value):
        self.setJVecValue(cell, _index, _value)

    def getCadherinConcentration(self, cell, _index):
        return self.getJVecValue(cell, _index)

    def setCadherinConcentrationVec(self, cell, _vec):
        self.assign(cell_id(cell, "setCadherinConcentrationVec"), _vec)

    def getCadherinConcentrationVec(self, cell):
        return self.vector(cell_id(cell, "getCadherinConcentrationVec"))

    def setContactEnergy(self, typeName1, typeName2, energy):
        """Sets the specificity K of two types (by name), symmetrically."""
        t = self._t
        set_type_energy(t.sim, t.K, typeName1, typeName2, energy)

    def getContactProductDataAccessorPtr(self):
        return DataAccessor(self, ContactLocalProductData)
