"""Descriptor: BiasVectorSteppable (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("BiasVectorSteppable", "cc3dml.plugins.bias_vector_steppable", kind=STEPPABLE, attributes=()),
)
