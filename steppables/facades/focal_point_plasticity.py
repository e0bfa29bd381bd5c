"""``self.focalPointPlasticityPlugin``: CompuCell3D's FocalPointPlasticity methods
(``FocalPointPlasticityPlugin.h``, the link classes of ``FocalPointPlasticityLinks.h`` and the
inventories of ``FocalPointPlasticityLinkInventory.h``) over the numpy link table of
``cpm.energy.focal_point_plasticity.FocalPointPlasticityTerm`` (``li``, ``lf``, ``head``,
``cnt``; links made and removed by its jitted ``link_add``/``link_remove``).

Cells are given as ids (int) or any object with an ``id`` attribute.  Cells handed back
(``neighborAddress``, ``getObj0()``, ``getOtherCell()``, ``getLinkedCells()``) go through the
facade's cell resolver (:class:`steppables.facades.TermFacade`): int ids until the steppables
layer installs its own (the session's CellG views).

Snapshots: ``getFPPDataVec(cell)`` and friends return lists of
:class:`FocalPointPlasticityTrackerData` *copies* (assigning to them changes nothing, as
in CompuCell3D), ordered by partner id then anchor id.  Link handles
(:class:`FocalPointPlasticityLink`) are live views of one table slot; they raise
``ReferenceError`` once their link is gone.

Semantics kept from CompuCell3D (cc3d-semantics §4.5.5): ``setFocalPointPlasticityParameters``
always sets λ and sets targetDistance / maxDistance only when non-zero; creating an existing
link is a no-op; ``createFocalPointPlasticityLink`` without maxDistance stores 0 (the link
breaks on the next copy of one of its cells); ``isInitiator`` is True seen from the
*initiated* cell.  Values are stored as float32.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from cpm.cells import TYPE
from cpm.energy import focal_point_plasticity as F

from . import TermFacade
from .cell_data import cell_id as _cell_id

KIND_NAMES = {F.K_REG: "REGULAR", F.K_INT: "INTERNAL", F.K_ANC: "ANCHOR"}


def cell_id(c) -> int:
    return _cell_id(c, "FocalPointPlasticity (Medium has no links)")


@dataclass
class FocalPointPlasticityTrackerData:
    """A copy of one link seen from one cell (CompuCell3D's FocalPointPlasticityTrackerData)."""
    neighborAddress: Any = None           # the other cell (through the resolver); None for anchors
    lambdaDistance: float = 0.0
    targetDistance: float = 0.0
    maxDistance: float = 100000.0
    maxNumberOfJunctions: int = 0
    activationEnergy: float = 0.0
    neighborOrder: int = 1
    isInitiator: bool = True              # CompuCell3D's inverted meaning: True when *this* cell was initiated
    initMCS: int = 0
    anchor: bool = False
    anchorId: int = 0
    anchorPoint: list = field(default_factory=lambda: [0.0, 0.0, 0.0])
    neighborId: int = 0                   # the other cell's id (0 for anchors)


class FocalPointPlasticityLink:
    """Live handle of one link (CompuCell3D's FocalPointPlasticityLink / InternalLink / Anchor)."""

    def __init__(self, plugin, slot: int):
        self._plugin = plugin
        self._slot = int(slot)
        self._serial = int(plugin._t.li[slot, F.L_SERIAL])

    # ------------------------------------------------------------ plumbing
    def _row(self):
        t = self._plugin._t
        s = self._slot
        if s >= t.li.shape[0] or not t.li[s, F.L_ALIVE] or t.li[s, F.L_SERIAL] != self._serial:
            raise ReferenceError("this FocalPointPlasticity link no longer exists")
        return t.li, t.lf, s

    @property
    def valid(self) -> bool:
        try:
            self._row()
            return True
        except ReferenceError:
            return False

    def __eq__(self, other):
        return isinstance(other, FocalPointPlasticityLink) and (self._slot, self._serial) == (other._slot, other._serial)

    def __hash__(self):
        return hash((self._slot, self._serial))

    def __repr__(self):
        if not self.valid:
            return "<FocalPointPlasticityLink (deleted)>"
        li, _, s = self._row()
        if li[s, F.L_KIND] == F.K_ANC:
            return f"<FocalPointPlasticityAnchor cell {li[s, F.L_A]} id {li[s, F.L_ANCHOR]}>"
        return f"<FocalPointPlasticity{'Internal' if li[s, F.L_KIND] == F.K_INT else ''}Link {li[s, F.L_A]}->{li[s, F.L_B]}>"

    def _get(self, col):
        _, lf, s = self._row()
        return float(lf[s, col])

    def _set(self, col, v):
        _, lf, s = self._row()
        lf[s, col] = np.float32(v)

    # ------------------------------------------------------------ CompuCell3D's link interface
    def getType(self) -> str:
        li, _, s = self._row()
        return KIND_NAMES[int(li[s, F.L_KIND])]

    def getLambdaDistance(self): return self._get(F.F_LAM)
    def setLambdaDistance(self, v): self._set(F.F_LAM, v)
    def getTargetDistance(self): return self._get(F.F_L0)
    def setTargetDistance(self, v): self._set(F.F_L0, v)
    def getMaxDistance(self): return self._get(F.F_MAXD)
    def setMaxDistance(self, v): self._set(F.F_MAXD, v)
    def getActivationEnergy(self): return self._get(F.F_EA)
    def setActivationEnergy(self, v): self._set(F.F_EA, v)

    def getMaxNumberOfJunctions(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_MAXNJ])

    def setMaxNumberOfJunctions(self, n):
        li, _, s = self._row()
        li[s, F.L_MAXNJ] = int(n)

    def getNeighborOrder(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_NORDER])

    def setNeighborOrder(self, n):
        li, _, s = self._row()
        li[s, F.L_NORDER] = int(n)

    def isAnchor(self) -> bool:
        li, _, s = self._row()
        return bool(li[s, F.L_KIND] == F.K_ANC)

    def getInitMCS(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_MCS])

    def getId0(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_A])

    def getId1(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_ANCHOR] if li[s, F.L_KIND] == F.K_ANC else li[s, F.L_B])

    def getObj0(self):
        li, _, s = self._row()
        return self._plugin.cell(int(li[s, F.L_A]))

    def getObj1(self):
        li, _, s = self._row()
        b = int(li[s, F.L_B])
        return None if b < 0 else self._plugin.cell(b)

    def getCellPair(self):
        return [self.getObj0(), self.getObj1()]

    cellPair = property(getCellPair)
    cell = property(getObj0)

    def getOtherCell(self, c=None):
        li, _, s = self._row()
        a, b = int(li[s, F.L_A]), int(li[s, F.L_B])
        if c is None:
            return self._plugin.cell(a) if b < 0 else None
        cid = cell_id(c)
        if cid == a:
            return None if b < 0 else self._plugin.cell(b)
        if cid == b:
            return self._plugin.cell(a)
        raise ValueError("Cell is not a member of this link")

    def isInitiator(self, c) -> bool:
        """CompuCell3D's inverted test: False for the initiator, True for the initiated cell."""
        li, _, s = self._row()
        cid = cell_id(c)
        if cid == li[s, F.L_A]:
            return False
        if cid == li[s, F.L_B]:
            return True
        raise ValueError("Cell is not a member of this link")

    def getAnchorPoint(self) -> list:
        _, lf, s = self._row()
        return [float(lf[s, F.F_AX]), float(lf[s, F.F_AY]), float(lf[s, F.F_AZ])]

    def setAnchorPoint(self, pt):
        _, lf, s = self._row()
        lf[s, F.F_AX:F.F_AZ + 1] = np.asarray(list(pt)[:3], dtype=np.float32)

    def getAnchorId(self) -> int:
        li, _, s = self._row()
        return int(li[s, F.L_ANCHOR])

    def getDistance(self) -> float:
        """Current length (float32 as CompuCell3D's derived property ``length``)."""
        self._row()
        t = self._plugin._t
        return float(np.float32(t.link_length(t._sim, self._slot)))

    def getTension(self) -> float:
        _, lf, s = self._row()
        return float(lf[s, F.F_LAM] * (np.float32(self.getDistance()) - lf[s, F.F_L0]))

    length = property(getDistance)
    tension = property(getTension)

    def getFPPTrackerData(self, c) -> FocalPointPlasticityTrackerData:
        return self._plugin._data(self._slot, cell_id(c))

    # Python-side data of the link (CompuCell3D's link.dict / link.sbml): kept by the plugin per
    # (slot, serial), so every handle of one link sees the same dict
    @property
    def dict_key(self):
        return (self._slot, self._serial)

    @property
    def dict(self) -> dict:
        self._row()
        return self._plugin.link_dicts.setdefault((self._slot, self._serial), {})

    @property
    def sbml(self):
        from steppables.sbml import LinkSBMLFetcher
        return LinkSBMLFetcher(self.dict)


class _CellInventory:
    """One cell's links of one kind (``getCellLinkInventory(cell)``)."""

    def __init__(self, inv, cid):
        self._inv, self._cid = inv, cid

    def getLinkInventorySize(self) -> int:
        return self._inv.getNumberOfJunctions(self._cid)

    def getLinkList(self):
        return self._inv.getCellLinkList(self._cid)

    def __len__(self):
        return self.getLinkInventorySize()

    def __iter__(self):
        return iter(self.getLinkList())


class FPPInventory:
    """CompuCell3D's FPPLinkInventory / FPPInternalLinkInventory / FPPAnchorInventory."""

    def __init__(self, plugin, kind: int):
        self._plugin = plugin
        self.kind = kind

    def _slots_of(self, cid):
        t = self._plugin._t
        if cid >= t.head.shape[0]:
            return []
        out = []
        l = int(t.head[cid, self.kind])
        while l >= 0:
            out.append(l)
            l = int(F._next(t.li, l, cid))
        return out

    def getLinkInventorySize(self) -> int:
        t = self._plugin._t
        return int(np.count_nonzero((t.li[:, F.L_ALIVE] != 0) & (t.li[:, F.L_KIND] == self.kind)))

    def __len__(self):
        return self.getLinkInventorySize()

    def getLinkList(self) -> list:
        t = self._plugin._t
        slots = np.nonzero((t.li[:, F.L_ALIVE] != 0) & (t.li[:, F.L_KIND] == self.kind))[0]
        slots = sorted(slots, key=lambda l: int(t.li[l, F.L_SERIAL]))
        return [FocalPointPlasticityLink(self._plugin, l) for l in slots]

    def __iter__(self):
        return iter(self.getLinkList())

    def getCellLinkList(self, c) -> list:
        return [FocalPointPlasticityLink(self._plugin, l) for l in self._slots_of(cell_id(c))]

    def getCellLinkInventory(self, c) -> _CellInventory:
        return _CellInventory(self, cell_id(c))

    def getNumberOfJunctions(self, c) -> int:
        cid = cell_id(c)
        t = self._plugin._t
        return int(t.cnt[cid, self.kind]) if cid < t.cnt.shape[0] else 0

    def getNumberOfJunctionsByType(self, c, type_id: int) -> int:
        cid = cell_id(c)
        t = self._plugin._t
        ci = t._sim.cells.ci
        return sum(1 for l in self._slots_of(cid) if ci[int(F._other(t.li, l, cid)), TYPE] == int(type_id))

    def getLinkedCells(self, c) -> list:
        cid = cell_id(c)
        t = self._plugin._t
        return [self._plugin.cell(int(F._other(t.li, l, cid))) for l in self._slots_of(cid)
                if self.kind != F.K_ANC]

    def getLinkByCells(self, c0, c1) -> Optional[FocalPointPlasticityLink]:
        if self.kind == F.K_ANC:
            return self.getAnchor(c0, c1)
        l = self._plugin._find(self.kind, cell_id(c0), cell_id(c1))
        return None if l < 0 else FocalPointPlasticityLink(self._plugin, l)

    def getAnchor(self, c, anchor_id: int) -> Optional[FocalPointPlasticityLink]:
        cid = cell_id(c)
        t = self._plugin._t
        if cid >= t.head.shape[0]:
            return None
        l = int(F.anchor_find(t.P, cid, int(anchor_id)))
        return None if l < 0 else FocalPointPlasticityLink(self._plugin, l)

    def getNextAnchorId(self, c) -> int:
        t = self._plugin._t
        ids = [int(t.li[l, F.L_ANCHOR]) for l in self._slots_of(cell_id(c))]
        return max(ids) + 1 if ids else 0

    def getFPPTrackerDataSet(self, c) -> list:
        cid = cell_id(c)
        data = [self._plugin._data(l, cid) for l in self._slots_of(cid)]
        data.sort(key=lambda d: (d.neighborId, d.anchorId))
        return data

    def removeCellLinks(self, c):
        cid = cell_id(c)
        t = self._plugin._t
        if cid < t.head.shape[0]:
            F.remove_cell_links(t.P, cid, self.kind)


class FocalPointPlasticityPlugin(TermFacade):
    """The object a steppable sees as ``self.focalPointPlasticityPlugin``."""

    def __init__(self, session, term):
        super().__init__(session, term)
        self._inv = {k: FPPInventory(self, k) for k in (F.K_REG, F.K_INT, F.K_ANC)}
        self.link_dicts: dict = {}        # link.dict per (slot, serial); steppables.sbml releases dead ones

    def __repr__(self):
        return "<FocalPointPlasticityPlugin>"

    # ------------------------------------------------------------ internals
    def _check_cell(self, cid: int):
        cells = self._t._sim.cells
        if not cells.is_alive(cid):
            raise ValueError(f"cell {cid} does not exist")

    def _find(self, kind, a, b) -> int:
        t = self._t
        if max(a, b) >= t.head.shape[0] or a <= 0 or b <= 0:
            return -1
        return int(F.link_find(t.P, kind, a, b))

    def _data(self, slot, cid) -> FocalPointPlasticityTrackerData:
        t = self._t
        li, lf = t.li[slot], t.lf[slot]
        kind = int(li[F.L_KIND])
        if kind == F.K_ANC:
            other, initiated = 0, False
        else:
            other = int(li[F.L_B] if li[F.L_A] == cid else li[F.L_A])
            initiated = bool(li[F.L_B] == cid)
        return FocalPointPlasticityTrackerData(
            neighborAddress=None if kind == F.K_ANC else self.cell(other),
            lambdaDistance=float(lf[F.F_LAM]), targetDistance=float(lf[F.F_L0]),
            maxDistance=float(lf[F.F_MAXD]), maxNumberOfJunctions=int(li[F.L_MAXNJ]),
            activationEnergy=float(lf[F.F_EA]), neighborOrder=int(li[F.L_NORDER]), isInitiator=initiated,
            initMCS=int(li[F.L_MCS]), anchor=kind == F.K_ANC, anchorId=int(li[F.L_ANCHOR]) if kind == F.K_ANC else 0,
            anchorPoint=[float(lf[F.F_AX]), float(lf[F.F_AY]), float(lf[F.F_AZ])], neighborId=other)

    def _create(self, kind, c1, c2, lam, target, maxd):
        a, b = cell_id(c1), cell_id(c2)
        if a == b:
            raise ValueError("a FocalPointPlasticity link needs two different cells")
        self._check_cell(a)
        self._check_cell(b)
        t = self._t
        t.ensure_capacity(extra=1)
        if self._find(kind, a, b) >= 0:
            return None                      # CompuCell3D's inventory insert keeps the existing link
        ci = t._sim.cells.ci
        ta, tb = int(ci[a, TYPE]), int(ci[b, TYPE])
        ea = t.tabf[kind, ta, tb, F.T_EA]
        n = int(t.tabi[kind, ta, tb, F.T_N])
        l = int(F.link_add(t.P, kind, a, b, np.float32(lam), np.float32(target), np.float32(maxd), ea, n, 1, 0,
                           np.float32(0), np.float32(0), np.float32(0), int(t._sim.mcs)))
        return FocalPointPlasticityLink(self, l) if l >= 0 else None

    def _set_params(self, kind, c1, c2, lam, target, maxd):
        l = self._find(kind, cell_id(c1), cell_id(c2))
        if l < 0:
            return
        lf = self._t.lf
        lf[l, F.F_LAM] = np.float32(lam)
        if target != 0.0:
            lf[l, F.F_L0] = np.float32(target)
        if maxd != 0.0:
            lf[l, F.F_MAXD] = np.float32(maxd)

    # ------------------------------------------------------------ CompuCell3D's plugin methods
    def setFocalPointPlasticityParameters(self, cell1, cell2, lam, targetDistance=0.0, maxDistance=0.0):
        self._set_params(F.K_REG, cell1, cell2, lam, targetDistance, maxDistance)

    def setInternalFocalPointPlasticityParameters(self, cell1, cell2, lam, targetDistance=0.0, maxDistance=0.0):
        self._set_params(F.K_INT, cell1, cell2, lam, targetDistance, maxDistance)

    def getPlasticityParametersLambdaDistance(self, cell1, cell2) -> float:
        l = self._find(F.K_REG, cell_id(cell1), cell_id(cell2))
        return 0.0 if l < 0 else float(self._t.lf[l, F.F_LAM])

    def getPlasticityParametersTargetDistance(self, cell1, cell2) -> float:
        l = self._find(F.K_REG, cell_id(cell1), cell_id(cell2))
        return 0.0 if l < 0 else float(self._t.lf[l, F.F_L0])

    def deleteFocalPointPlasticityLink(self, cell1, cell2):
        l = self._find(F.K_REG, cell_id(cell1), cell_id(cell2))
        if l >= 0:
            F.link_remove(self._t.P, l)

    def deleteInternalFocalPointPlasticityLink(self, cell1, cell2):
        l = self._find(F.K_INT, cell_id(cell1), cell_id(cell2))
        if l >= 0:
            F.link_remove(self._t.P, l)

    def createFocalPointPlasticityLink(self, cell1, cell2, lam, targetDistance=0.0, maxDistance=0.0):
        """cell1 is the initiator.  Returns the new link handle (None if the pair was already linked)."""
        return self._create(F.K_REG, cell1, cell2, lam, targetDistance, maxDistance)

    def createInternalFocalPointPlasticityLink(self, cell1, cell2, lam, targetDistance=0.0, maxDistance=0.0):
        return self._create(F.K_INT, cell1, cell2, lam, targetDistance, maxDistance)

    def getLinkInventory(self) -> FPPInventory:
        return self._inv[F.K_REG]

    def getInternalLinkInventory(self) -> FPPInventory:
        return self._inv[F.K_INT]

    def getAnchorInventory(self) -> FPPInventory:
        return self._inv[F.K_ANC]

    def getFPPDataVec(self, cell) -> list:
        return self._inv[F.K_REG].getFPPTrackerDataSet(cell)

    def getInternalFPPDataVec(self, cell) -> list:
        return self._inv[F.K_INT].getFPPTrackerDataSet(cell)

    def getAnchorFPPDataVec(self, cell) -> list:
        return self._inv[F.K_ANC].getFPPTrackerDataSet(cell)

    def insertFPPData(self, cell, fpptd):
        a, b = cell_id(cell), cell_id(fpptd.neighborAddress)
        if not fpptd.isInitiator:          # CompuCell3D: isInitiator True → cell is the first argument
            a, b = b, a
        if self._find(F.K_REG, a, b) < 0:
            self._create(F.K_REG, a, b, fpptd.lambdaDistance, fpptd.targetDistance, fpptd.maxDistance)

    def insertInternalFPPData(self, cell, fpptd):
        a, b = cell_id(cell), cell_id(fpptd.neighborAddress)
        if not fpptd.isInitiator:
            a, b = b, a
        if self._find(F.K_INT, a, b) < 0:
            self._create(F.K_INT, a, b, fpptd.lambdaDistance, fpptd.targetDistance, fpptd.maxDistance)

    def insertAnchorFPPData(self, cell, fpptd):
        if self._inv[F.K_ANC].getAnchor(cell, fpptd.anchorId) is None:
            p = list(fpptd.anchorPoint) + [0.0] * 3
            self.createAnchor(cell, fpptd.lambdaDistance, fpptd.targetDistance, fpptd.maxDistance, p[0], p[1], p[2])

    def createAnchor(self, cell, lam, targetDistance=0.0, maxDistance=100000.0, x=0.0, y=0.0, z=0.0) -> int:
        """A link from ``cell`` to the fixed point (x, y, z); returns its anchor id (0, 1, ... per cell)."""
        cid = cell_id(cell)
        self._check_cell(cid)
        t = self._t
        t.ensure_capacity(extra=1)
        aid = self._inv[F.K_ANC].getNextAnchorId(cid)
        F.link_add(t.P, F.K_ANC, cid, -1, np.float32(lam), np.float32(targetDistance), np.float32(maxDistance),
                   np.float32(0), 0, 0, aid, np.float32(x), np.float32(y), np.float32(z), int(t._sim.mcs))
        return aid

    def deleteAnchor(self, cell, anchorId):
        cid = cell_id(cell)
        t = self._t
        if cid < t.head.shape[0]:
            l = int(F.anchor_find(t.P, cid, int(anchorId)))
            if l >= 0:
                F.link_remove(t.P, l)

    def setAnchorParameters(self, cell, anchorId, lam, targetDistance=0.0, maxDistance=100000.0,
                            x=-1.0, y=-1.0, z=-1.0):
        a = self._inv[F.K_ANC].getAnchor(cell, anchorId)
        if a is None:
            return
        a.setLambdaDistance(lam)
        if targetDistance != 0.0:
            a.setTargetDistance(targetDistance)
        if maxDistance != 0.0:
            a.setMaxDistance(maxDistance)
        p = a.getAnchorPoint()
        for i, v in enumerate((x, y, z)):
            if v != -1:
                p[i] = v
        a.setAnchorPoint(p)

    # ------------------------------------------------------------ counts (PySteppables-style helpers)
    def getNumberOfFocalPointPlasticityLinks(self, cell=None) -> int:
        inv = self._inv[F.K_REG]
        return inv.getLinkInventorySize() if cell is None else inv.getNumberOfJunctions(cell)

    def getNumberOfInternalFocalPointPlasticityLinks(self, cell=None) -> int:
        inv = self._inv[F.K_INT]
        return inv.getLinkInventorySize() if cell is None else inv.getNumberOfJunctions(cell)

    def getNumberOfAnchors(self, cell=None) -> int:
        inv = self._inv[F.K_ANC]
        return inv.getLinkInventorySize() if cell is None else inv.getNumberOfJunctions(cell)

    def steerableName(self) -> str:
        return "FocalPointPlasticity"

    toString = steerableName
