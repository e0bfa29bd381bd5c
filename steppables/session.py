"""One running simulation as the Python layer sees it, and CompuCell3D's engine facades.

A :class:`Session` bundles the engine ``Simulation`` with the views steppables use: the
cell inventory (one :class:`~steppables.cells.CellG` view per id), the cell field, the
plugin handles, the XML id index and the Runner.  :class:`SimulatorFacade`,
:class:`PottsFacade` and :class:`InventoryFacade` offer the parts of CompuCell3D's
``Simulator``, ``Potts3D`` and ``CellInventory`` that steppables call; anything else
raises NotImplementedError naming the method.
"""
from __future__ import annotations

from .cells import CellInventory, NotSupportedYet, cell_id_of
from .field import CellField, Dim3D
from .xmlsteer import Steering, XMLIdLocator


class _Facade:
    _what = "object"

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        raise NotSupportedYet(f"{self._what}.{attr} is not supported yet by cpm's CompuCell3D layer")


class Session:
    def __init__(self, sim):
        self.sim = sim
        self.inventory = CellInventory(sim)
        self.cell_field = CellField(self)
        self.plugin_cache: dict = {}
        self.xml_id_locator = XMLIdLocator(getattr(sim.model, "xml_root", None))
        self.runner = None
        self.steering = Steering(self)
        self.simulator = SimulatorFacade(self)
        self.inventory_facade = InventoryFacade(self)
        from .energy_records import install
        self.energy_recorder = install(sim)      # <EnergyFunctionCalculator Type="Statistics"/> records


class SimulatorFacade(_Facade):
    _what = "simulator"

    def __init__(self, session):
        self.__dict__["_session"] = session

    def getPotts(self):
        return PottsFacade(self._session)

    def getNumSteps(self):
        r = self._session.runner
        return r.steps if r is not None else self._session.sim.model.potts.steps

    def setNumSteps(self, n):
        r = self._session.runner
        if r is None:
            raise RuntimeError("setNumSteps: the simulation is not running")
        r.set_max_mcs(int(n))

    def getStep(self):
        return self._session.sim.mcs

    def getBasePath(self):
        m = self._session.sim.model
        return m.project.folder if m.project is not None else None

    def getOutputDirectory(self):
        from . import compucellsetup
        return compucellsetup.persistent_globals.output_directory


class PottsFacade(_Facade):
    _what = "potts"

    def __init__(self, session):
        self.__dict__["_session"] = session

    def getCellFieldG(self):
        return self._session.cell_field

    def getCellInventory(self):
        return self._session.inventory_facade

    def getTemperature(self):
        return float(self._session.sim.acc[0])

    def setTemperature(self, t):
        self._session.sim.acc[0] = float(t)

    def getNumberOfAttempts(self):
        return self._session.sim.n_attempts

    def getNumberOfAcceptedSpinFlips(self):
        return self._session.sim.stats.accepted

    def getDim(self):
        return Dim3D(*self._session.sim.lattice.dims)

    def createCell(self, cluster_id=0):
        s = self._session
        cid = s.sim.create_cell(0, cluster_id=cluster_id if cluster_id > 0 else None)
        s.inventory.created(cid)
        return s.inventory.view(cid)


class InventoryFacade(_Facade):
    _what = "inventory"

    def __init__(self, session):
        self.__dict__["_session"] = session

    def getSize(self):
        return len(self._session.inventory)

    def attemptFetchingCellById(self, cell_id):
        return self._session.inventory.fetch(cell_id)

    def reassignClusterId(self, cell, cluster_id):
        sim = self._session.sim
        cid = cell_id_of(cell, "reassignClusterId")
        if cid == 0:
            raise ValueError("reassignClusterId: Medium has no cluster")
        cluster_id = int(cluster_id)
        sim.cells.ci[cid, 1] = cluster_id
        sim.cells.next_cluster = max(sim.cells.next_cluster, cluster_id + 1)

    def getClusterInventory(self):
        return ClusterInventoryFacade(self._session)

    def __len__(self):
        return self.getSize()


class ClusterInventoryFacade(_Facade):
    _what = "clusterInventory"

    def __init__(self, session):
        self.__dict__["_session"] = session

    def getClusterCells(self, cluster_id):
        from .iterators import ClusterCellList
        inv = self._session.inventory
        ids = inv.alive_ids()
        return ClusterCellList(inv, ids[inv.sim.cells.ci[ids, 1] == int(cluster_id)].tolist(), int(cluster_id))

    def getNumberOfClusters(self):
        inv = self._session.inventory
        return len(set(inv.sim.cells.ci[inv.alive_ids(), 1].tolist()))
