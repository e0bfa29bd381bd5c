"""Descriptor: Chemotaxis (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Chemotaxis", "cc3dml.plugins.chemotaxis", term="cpm.energy.chemotaxis",
           facade="steppables.facades.chemotaxis:ChemotaxisPlugin", specs="ChemotaxisPlugin"),
)
