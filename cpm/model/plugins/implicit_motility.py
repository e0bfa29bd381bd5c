"""Descriptor: ImplicitMotility (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ImplicitMotility", "cc3dml.plugins.implicit_motility", term="cpm.energy.implicit_motility",
           attributes=()),
)
