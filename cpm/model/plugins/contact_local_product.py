"""Descriptor: ContactLocalProduct (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ContactLocalProduct", "cc3dml.plugins.contact_local_product", term="cpm.energy.contact_local_product",
           facade="steppables.facades.contact_local_product:ContactLocalProductPlugin"),
)
