"""Descriptor: UniformInitializer (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("UniformInitializer", "cc3dml.plugins.uniform_initializer", kind=STEPPABLE, specs="UniformInitializer",
           attributes=()),
)
