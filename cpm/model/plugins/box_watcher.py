"""Descriptor: BoxWatcher (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("BoxWatcher", "cc3dml.plugins.box_watcher", kind=STEPPABLE, attributes=()),
)
