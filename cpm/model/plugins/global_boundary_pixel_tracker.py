"""Descriptor: GlobalBoundaryPixelTracker (cpm/model/plugins/__init__.py), and its parameters.

CompuCell3D's tracker keeps Potts3D's set of all boundary pixels (of every cell and of Medium),
which only ``<MetropolisAlgorithm>BoundaryWalker</MetropolisAlgorithm>`` reads (its copy
attempts start from that set; cpm has no BoundaryWalker sampler yet, cc3dml/potts.py says so).
With any other algorithm the set changes nothing CompuCell3D computes and has no Python API, so
the plugin is accepted and needs no state here: the run is CompuCell3D's.  (cpm's own
``boundary`` sampler keeps its active copy pairs for every model; it is not BoundaryWalker.)
"""
from dataclasses import dataclass
from typing import Optional

from cpm.model.plugins import Plugin


@dataclass
class GlobalBoundaryPixelTrackerParams:
    """<NeighborOrder>n</NeighborOrder> (default 1) or <Depth>d</Depth> (a distance; wins)."""
    neighbor_order: int = 1
    depth: Optional[float] = None


PLUGINS = (
    Plugin("GlobalBoundaryPixelTracker", "cc3dml.plugins.global_boundary_pixel_tracker"),
)
