"""Descriptor: PIFInitializer (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("PIFInitializer", "cc3dml.plugins.pif_initializer", kind=STEPPABLE, specs="PIFInitializer",
           attributes=()),
)
