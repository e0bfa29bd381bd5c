"""Descriptor: BoundaryMonitor (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("BoundaryMonitor", "cc3dml.plugins.boundary_monitor", term="cpm.trackers.boundary_monitor",
           facade="steppables.facades.boundary_monitor:BoundaryMonitorPlugin"),
)
