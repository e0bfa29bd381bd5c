"""Descriptor: Secretion (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Secretion", "cc3dml.plugins.secretion", specs="SecretionPlugin"),
)
