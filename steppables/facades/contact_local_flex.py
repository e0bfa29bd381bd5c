"""``self.contactLocalFlexPlugin``: CompuCell3D's ContactLocalFlexPlugin methods over
``cpm.energy.contact_local_flex.ContactLocalFlexTerm`` (per-cell entries ``term.entries(c)``,
``term.Jl``; type table ``term.Jt``).  Cells are CellG views or ids; ``None`` is Medium."""
from __future__ import annotations

from cpm.cells import TYPE
from cpm.energy.contact import set_type_energy

from . import TermFacade
from .cell_data import DataAccessor, ExtraAttribPtr, cell_id


def _id(cell) -> int:
    return 0 if cell is None else cell_id(cell)


class ContactLocalFlexPlugin(TermFacade):

    def __repr__(self):
        return "<ContactLocalFlexPlugin>"

    def unresolved(self, cid):
        return ExtraAttribPtr(cid)

    def contactEnergy(self, cell1, cell2):
        """The J the energy uses for this pair: the non-Medium cell's entry, else the type table."""
        return self._t.pair_energy(_id(cell1), _id(cell2))

    def defaultContactEnergy(self, cell1, cell2):
        t = self._t
        ci = t.sim.cells.ci
        return float(t.Jt[int(ci[_id(cell1), TYPE]), int(ci[_id(cell2), TYPE])])

    def setContactEnergy(self, typeName1, typeName2, energy):
        """Sets the type table of two types (by name), symmetrically; existing entries keep their values."""
        t = self._t
        set_type_energy(t.sim, t.Jt, typeName1, typeName2, energy)

    def getContactDataContainerAccessorPtr(self):
        return DataAccessor(self, ContactLocalFlexDataContainer)


class ContactLocalFlexDataContainer:
    """CompuCell3D's ContactLocalFlexDataContainer of one cell: ``contactDataContainer``, its
    entries (a list by neighbour id, each a live :class:`ContactLocalFlexData`)."""

    def __init__(self, facade, c):
        self._f, self._c = facade, c

    @property
    def contactDataContainer(self):
        return [ContactLocalFlexData(self._f, self._c, n) for n, _ in self._f._t.entries(self._c)]


class ContactLocalFlexData:
    """One entry: ``neighborAddress`` (CellG view, None for Medium) and ``J`` (assignable)."""

    def __init__(self, facade, c, n):
        self._f, self._c, self._n = facade, c, n

    def __repr__(self):
        return f"<ContactLocalFlexData cell {self._c} neighbour {self._n} J={self.J}>"

    @property
    def neighborAddress(self):
        return None if self._n == 0 else self._f.cell(self._n)

    def _slot(self) -> int:
        i = self._f._t.entry_index(self._c, self._n)
        if i < 0:
            raise KeyError(f"cell {self._c} no longer holds an entry for neighbour {self._n} "
                           "(they stopped touching since this entry was read)")
        return i

    @property
    def J(self):
        return float(self._f._t.Jl[self._c, self._slot()])

    @J.setter
    def J(self, value):
        self._f._t.Jl[self._c, self._slot()] = float(value)
