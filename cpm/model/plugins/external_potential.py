"""Descriptor: ExternalPotential (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ExternalPotential", "cc3dml.plugins.external_potential", term="cpm.energy.external_potential",
           specs="ExternalPotentialPlugin"),
)
