"""Descriptors: PlasticityTracker and Plasticity (cpm/model/plugins/__init__.py), and their parameters."""
from dataclasses import dataclass

from cpm.model.plugins import Plugin


@dataclass
class PlasticityTrackerParams:
    """<Plugin Name="PlasticityTracker"><IncludeType>T</IncludeType>...</Plugin>."""
    include_types: tuple = ()
    manual: bool = False                 # (no such option in CompuCell3D: always False)


@dataclass
class PlasticityParams:
    """<Plugin Name="Plasticity"> (alias PlasticityEnergy): <Local/>, or the global
    <LambdaPlasticity> (double), <TargetLengthPlasticity>, <MaxPlasticityLength> (float32)."""
    local: bool = False
    lambda_: float = 0.0
    target: float = 0.0
    max_length: float = 100000000000.0          # CompuCell3D's constructor default


PLUGINS = (
    Plugin("PlasticityTracker", "cc3dml.plugins.plasticity", term="cpm.energy.plasticity",
           facade="steppables.facades.plasticity:tracker_facade"),
    Plugin("Plasticity", "cc3dml.plugins.plasticity", term="cpm.energy.plasticity",
           facade="steppables.facades.plasticity:tracker_facade"),
)
