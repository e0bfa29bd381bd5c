"""``self.clusterSurfacePlugin`` and ``self.clusterSurfaceTrackerPlugin``: CompuCell3D's
ClusterSurface / ClusterSurfaceTracker methods over the per-cell cluster surfaces of the term that
keeps them (``cpm.energy.cluster_surface``: the ClusterSurface term, or the ClusterSurfaceTracker
term when ClusterSurface is not declared).  One object serves both names (the two CompuCell3D
plugins' methods do not overlap).  The CellG members ``clusterSurface``,
``targetClusterSurface``, ``lambdaClusterSurface`` and ``clusterSurfaceTension`` are
steppables/cells.py's (through :func:`cell_values`)."""
from __future__ import annotations

from . import TermFacade
from .cell_data import cell_id

TERM_NAMES = ("ClusterSurface", "ClusterSurfaceTracker")


class ClusterSurfaceFacade(TermFacade):
    # ---------------------------------------------------------------- ClusterSurfacePlugin
    def setTargetAndLambdaClusterSurface(self, cell, targetClusterSurface, lambdaClusterSurface):
        """Every compartment of the cell's cluster gets the target and λ (float32)."""
        self._t.set_target_and_lambda(cell_id(cell, "setTargetAndLambdaClusterSurface"),
                                      float(targetClusterSurface), float(lambdaClusterSurface))

    def getTargetAndLambdaVolume(self, cell):
        """(targetClusterSurface, lambdaClusterSurface) of the cell (CompuCell3D's name)."""
        c = cell_id(cell, "getTargetAndLambdaVolume")
        t = self._t
        return float(t.tcs[c]), float(t.lcs[c])

    # ---------------------------------------------------------------- ClusterSurfaceTrackerPlugin
    def updateClusterSurface(self, clusterId):
        """Recompute one cluster's surface from its pixels (every member gets it)."""
        self._t.update_cluster_surface(int(clusterId))

    def getMaxNeighborIndex(self):
        return len(self._t.off) - 1


def owner_term(sim):
    return next((t for t in getattr(sim, "terms", ()) if t.name in TERM_NAMES), None)


def facade(session, term):
    """The descriptors' facade for both plugin names."""
    if term is None:
        from . import of
        owner = owner_term(session.sim)
        if owner is None:
            raise LookupError("ClusterSurfaceTracker: no term keeps the cluster surfaces in this simulation")
        return of(owner, session)
    return ClusterSurfaceFacade(session, term)


def cell_values(sim, c: int):
    """(clusterSurface, targetClusterSurface, lambdaClusterSurface) of cell c, or None without the plugin."""
    t = owner_term(sim)
    if t is None:
        return None
    return t, c
