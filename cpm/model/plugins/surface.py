"""Descriptor: Surface (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Surface", "cc3dml.plugins.surface", term="cpm.energy.surface", specs="SurfacePlugin"),
)
