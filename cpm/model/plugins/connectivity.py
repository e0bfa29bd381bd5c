"""Descriptors: Connectivity, ConnectivityGlobal (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("Connectivity", "cc3dml.plugins.connectivity", term="cpm.energy.connectivity",
           specs="ConnectivityPlugin"),
    Plugin("ConnectivityGlobal", "cc3dml.plugins.connectivity", term="cpm.energy.connectivity_global",
           facade="steppables.facades.connectivity_global:ConnectivityGlobalPlugin", specs="ConnectivityGlobalPlugin"),
)
