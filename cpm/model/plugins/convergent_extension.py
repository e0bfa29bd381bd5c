"""Descriptor: ConvergentExtension (cpm/model/plugins/__init__.py), and its parameters."""
from dataclasses import dataclass, field
from typing import Optional

from cpm.model.plugins import Plugin


@dataclass
class ConvergentExtensionParams:
    """<Plugin Name="ConvergentExtension">: α per cell type (types not listed take no part)."""
    alpha: dict = field(default_factory=dict)         # {type id: α}
    neighbor_order: int = 1                           # from NeighborOrder or Depth
    depth: Optional[float] = None


PLUGINS = (
    Plugin("ConvergentExtension", "cc3dml.plugins.convergent_extension", term="cpm.energy.convergent_extension"),
)
