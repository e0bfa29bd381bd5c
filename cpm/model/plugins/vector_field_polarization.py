"""Descriptor: VectorFieldPolarization (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("VectorFieldPolarization", "cc3dml.plugins.vector_field_polarization",
           term="cpm.energy.vector_field_polarization"),
)
