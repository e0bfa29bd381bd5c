"""Descriptors: PolarizationVector, CellOrientation (cpm/model/plugins/__init__.py)."""
from cpm.model.plugins import Plugin

PLUGINS = (
    Plugin("PolarizationVector", "cc3dml.plugins.polarization",
           facade="steppables.plugins:PolarizationVectorPlugin"),
    Plugin("CellOrientation", "cc3dml.plugins.polarization", term="cpm.energy.cell_orientation",
           facade="steppables.facades.cell_orientation:CellOrientationPlugin"),
)
