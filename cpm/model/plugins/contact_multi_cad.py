"""Descriptor: ContactMultiCad (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ContactMultiCad", "cc3dml.plugins.contact_multi_cad", term="cpm.energy.contact_multi_cad",
           facade="steppables.facades.contact_multi_cad:ContactMultiCadPlugin"),
)
