"""Descriptor: AdhesionFlex (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("AdhesionFlex", "cc3dml.plugins.adhesion_flex", term="cpm.energy.adhesion_flex",
           facade="steppables.facades.adhesion_flex:AdhesionFlexPlugin", specs="AdhesionFlexPlugin"),
)
