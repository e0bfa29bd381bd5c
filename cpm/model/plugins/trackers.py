"""Descriptors: the trackers (VolumeTracker, CenterOfMass, SurfaceTracker, NeighborTracker, PixelTracker,
BoundaryPixelTracker, MomentOfInertia); steppables answer their queries from the lattice on demand."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("VolumeTracker", "cc3dml.plugins.trackers", facade="steppables.plugins:VolumeTrackerPlugin"),
    Plugin("CenterOfMass", "cc3dml.plugins.trackers", facade="steppables.plugins:CenterOfMassPlugin",
           specs="CenterOfMassPlugin"),
    Plugin("SurfaceTracker", "cc3dml.plugins.trackers", specs="SurfaceTrackerPlugin", attributes=()),
    Plugin("NeighborTracker", "cc3dml.plugins.trackers", facade="steppables.plugins:NeighborTrackerPlugin",
           specs="NeighborTrackerPlugin"),
    Plugin("PixelTracker", "cc3dml.plugins.trackers", facade="steppables.plugins:PixelTrackerPlugin",
           specs="PixelTrackerPlugin"),
    Plugin("BoundaryPixelTracker", "cc3dml.plugins.trackers",
           facade="steppables.plugins:BoundaryPixelTrackerPlugin", specs="BoundaryPixelTrackerPlugin"),
    Plugin("MomentOfInertia", "cc3dml.plugins.trackers", facade="steppables.plugins:MomentOfInertiaPlugin",
           specs="MomentOfInertiaPlugin"),
)
