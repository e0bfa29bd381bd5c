"""Descriptor: Viscosity (cpm/model/plugins/__init__.py), and its parameters."""
from dataclasses import dataclass

from cpm.model.plugins import Plugin


@dataclass
class ViscosityParams:
    """<Plugin Name="Viscosity"><LambdaViscosity>λ</LambdaViscosity></Plugin>."""
    lambda_: float = 0.0


PLUGINS = (
    Plugin("Viscosity", "cc3dml.plugins.viscosity", term="cpm.energy.viscosity"),
)
