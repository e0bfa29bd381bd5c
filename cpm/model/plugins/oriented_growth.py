"""Descriptor: OrientedGrowth (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("OrientedGrowth", "cc3dml.plugins.oriented_growth", term="cpm.energy.oriented_growth",
           facade="steppables.facades.oriented_growth:OrientedGrowthPlugin"),
)
