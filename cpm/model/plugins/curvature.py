"""Descriptor: Curvature (cpm/model/plugins/__init__.py), and its parameters."""
from dataclasses import dataclass, field

from cpm.model.plugins import Plugin


@dataclass
class CurvaturePairParams:
    """<InternalParameters Type1= Type2=>: λ of the inverse-curvature energy, and the energy of
    making a junction.  CompuCell3D keeps both as float (float32)."""
    lambda_: float = 0.0
    activation_energy: float = 0.0


@dataclass
class CurvatureTypeParams:
    """<InternalTypeSpecificParameters><Parameters TypeName= MaxNumberOfJunctions= NeighborOrder=/>;
    CompuCell3D's defaults when an attribute is absent: 100 junctions, neighbour order 1."""
    max_junctions: int = 100
    neighbor_order: int = 1


@dataclass
class CurvatureParams:
    """Curvature: junctions between cells of one cluster (compartments), the chain's bending energy."""
    internal: dict = field(default_factory=dict)     # (type a, type b) -> CurvaturePairParams, symmetric
    types: dict = field(default_factory=dict)        # type id -> CurvatureTypeParams


PLUGINS = (
    Plugin("Curvature", "cc3dml.plugins.curvature", term="cpm.energy.curvature"),
)
