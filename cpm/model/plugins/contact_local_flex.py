"""Descriptor: ContactLocalFlex (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ContactLocalFlex", "cc3dml.plugins.contact_local_flex", term="cpm.energy.contact_local_flex",
           facade="steppables.facades.contact_local_flex:ContactLocalFlexPlugin", specs="ContactLocalFlexPlugin"),
)
