"""Descriptor: FocalPointPlasticity (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("FocalPointPlasticity", "cc3dml.plugins.focal_point_plasticity",
           term="cpm.energy.focal_point_plasticity",
           facade="steppables.facades.focal_point_plasticity:FocalPointPlasticityPlugin",
           specs="FocalPointPlasticityPlugin"),
)
