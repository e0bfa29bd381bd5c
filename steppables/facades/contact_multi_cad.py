"""``self.contactMultiCadPlugin``: CompuCell3D's ContactMultiCadPlugin methods over
``cpm.energy.contact_multi_cad.ContactMultiCadTerm`` (cadherin levels ``term.vec``, type
energies ``term.E``); per-cell levels through
``getContactMultiCadDataAccessorPtr().get(cell.extraAttribPtr)``."""
from __future__ import annotations

from cpm.energy.contact import set_type_energy

from .cell_data import CellVectorData, DataAccessor, VectorFacade


class ContactMultiCadData(CellVectorData):
    """CompuCell3D's ContactMultiCadData of one cell: ``assignValue``, ``getValue``, ``jVec``."""
    jVec = CellVectorData.vec
    assignValue = CellVectorData.assign_value
    getValue = CellVectorData.get_value


class ContactMultiCadPlugin(VectorFacade):

    def __repr__(self):
        return f"<ContactMultiCadPlugin cadherins={self._t.cadherins}>"

    def getContactMultiCadDataAccessorPtr(self):
        return DataAccessor(self, ContactMultiCadData)

    def setContactEnergy(self, typeName1, typeName2, energy):
        """Sets the type contact energy E of two types (by name), symmetrically."""
        t = self._t
        set_type_energy(t.sim, t.E, typeName1, typeName2, energy)

    def getCadherinNames(self):
        """cpm extension: the cadherin names in index order (sorted, as CompuCell3D orders them)."""
        return list(self._t.cadherins)
