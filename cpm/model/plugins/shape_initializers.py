"""Descriptors: TubeInitializer, PolygonInitializer (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import STEPPABLE, Plugin

PLUGINS = (
    Plugin("TubeInitializer", "cc3dml.plugins.shape_initializers", kind=STEPPABLE, attributes=()),
    Plugin("PolygonInitializer", "cc3dml.plugins.shape_initializers", kind=STEPPABLE, attributes=()),
)
