"""Descriptor: Volume (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Volume", "cc3dml.plugins.volume", term="cpm.energy.volume", specs="VolumePlugin"),
)
