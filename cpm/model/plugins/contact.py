"""Descriptor: Contact (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Contact", "cc3dml.plugins.contact", term="cpm.energy.contact", specs="ContactPlugin"),
)
