"""Descriptor: ContactOrientation (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ContactOrientation", "cc3dml.plugins.contact_orientation", term="cpm.energy.contact_orientation",
           facade="steppables.facades.contact_orientation:ContactOrientationPlugin"),
)
