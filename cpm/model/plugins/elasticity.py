"""Descriptors: ElasticityTracker and Elasticity (cpm/model/plugins/__init__.py), and their parameters."""
from dataclasses import dataclass

from cpm.model.plugins import Plugin


@dataclass
class ElasticityTrackerParams:
    """<Plugin Name="ElasticityTracker"><IncludeType>T</IncludeType>...[<ManualInitialization/>]."""
    include_types: tuple = ()
    manual: bool = False


@dataclass
class ElasticityParams:
    """<Plugin Name="Elasticity"> (alias ElasticityEnergy): <Local/>, or the global
    <LambdaElasticity> (double), <TargetLengthElasticity>, <MaxElasticityLength> (float32)."""
    local: bool = False
    lambda_: float = 0.0
    target: float = 0.0
    max_length: float = 100000000000.0          # CompuCell3D's constructor default


PLUGINS = (
    Plugin("ElasticityTracker", "cc3dml.plugins.elasticity", term="cpm.energy.elasticity",
           facade="steppables.facades.elasticity:tracker_facade"),
    Plugin("Elasticity", "cc3dml.plugins.elasticity", term="cpm.energy.elasticity",
           facade="steppables.facades.elasticity:tracker_facade"),
)
