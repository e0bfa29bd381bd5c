"""Descriptors: ContactInternal, ContactCompartment (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("ContactInternal", "cc3dml.plugins.contact_compartment", term="cpm.energy.contact_internal",
           specs="ContactInternalPlugin", attributes=()),
    Plugin("ContactCompartment", "cc3dml.plugins.contact_compartment", term="cpm.energy.contact_compartment",
           attributes=()),
)
