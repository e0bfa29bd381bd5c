"""Descriptor: CellType (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("CellType", "cc3dml.plugins.celltype", specs="CellTypePlugin", attributes=()),
)
