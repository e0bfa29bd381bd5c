"""Descriptors: RandomFieldInitializer, RandomBlobInitializer (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("RandomFieldInitializer", "cc3dml.plugins.random_initializers", kind=STEPPABLE, attributes=()),
    Plugin("RandomBlobInitializer", "cc3dml.plugins.random_initializers", kind=STEPPABLE, attributes=()),
)
