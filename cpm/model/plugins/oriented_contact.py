"""Descriptor: OrientedContact (cpm/model/plugins/__init__.py), and its parameters."""
from dataclasses import dataclass, field
from typing import Optional

from cpm.model.plugins import Plugin


@dataclass
class OrientedContactParams:
    """<Plugin Name="OrientedContact">: Contact's type table plus CompuCell3D's orientation terms."""
    energies: dict = field(default_factory=dict)      # {(a, b): J}, symmetric; unlisted pairs 0
    neighbor_order: int = 1                           # from NeighborOrder or Depth
    depth: Optional[float] = None
    alpha: float = 1.0                                # <Alpha>: scales the Medium-pair orientation factor
    missing_pairs: list = field(default_factory=list)


PLUGINS = (
    Plugin("OrientedContact", "cc3dml.plugins.oriented_contact", term="cpm.energy.oriented_contact"),
)
