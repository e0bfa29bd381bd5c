"""Descriptor: BlobInitializer (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("BlobInitializer", "cc3dml.plugins.blob_initializer", kind=STEPPABLE, specs="BlobInitializer",
           attributes=()),
)
