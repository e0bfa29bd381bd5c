"""Descriptors: ClusterSurfaceTracker and ClusterSurface (cpm/model/plugins/__init__.py), and their parameters."""
from dataclasses import dataclass

from cpm.model.plugins import Plugin


@dataclass
class ClusterSurfaceTrackerParams:
    """<MaxNeighborOrder>n</MaxNeighborOrder> or <MaxNeighborDistance>d</MaxNeighborDistance> (default order 1)."""
    neighbor_order: int = 1


@dataclass
class ClusterSurfaceParams:
    """No children: each cell's targetClusterSurface / lambdaClusterSurface (by cell id); with
    <TargetClusterSurface> (and <LambdaClusterSurface>): global values.  <ScaleClusterSurface> scales
    the cluster surface (default 1)."""
    global_: bool = False
    target: float = 0.0
    lambda_: float = 0.0
    scale: float = 1.0


PLUGINS = (
    Plugin("ClusterSurfaceTracker", "cc3dml.plugins.cluster_surface", term="cpm.energy.cluster_surface",
           facade="steppables.facades.cluster_surface:facade"),
    Plugin("ClusterSurface", "cc3dml.plugins.cluster_surface", term="cpm.energy.cluster_surface",
           facade="steppables.facades.cluster_surface:facade"),
)
