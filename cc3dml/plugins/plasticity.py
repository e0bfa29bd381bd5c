"""<Plugin Name="PlasticityTracker"> and <Plugin Name="Plasticity"> (alias PlasticityEnergy):
Elasticity's springs over neighbour pairs that follow the contacts (cpm/energy/plasticity.py).

    <Plugin Name="PlasticityTracker"><IncludeType>Body1</IncludeType></Plugin>
    <Plugin Name="Plasticity">
        <LambdaPlasticity>200.0</LambdaPlasticity>
        <TargetLengthPlasticity>6</TargetLengthPlasticity>
        <MaxPlasticityLength>20</MaxPlasticityLength>     optional (default 1e11)
    </Plugin>
    or <Plugin Name="Plasticity"><Local/></Plugin>

PlasticityTracker loads CenterOfMass in its init and reads NeighborTracker's sets on every copy;
CompuCell3D 4.8 does not load NeighborTracker for it (a model without another plugin loading it
crashes there), cpm loads it.  Plasticity loads PlasticityTracker in its extraInit.
"""
from __future__ import annotations

from cpm.model.plugins.plasticity import PlasticityParams, PlasticityTrackerParams
from .base import ElementParser
from .elasticity import parse_links_energy, parse_tracker


def parse_tracker_el(el, ctx):
    return parse_tracker(el, ctx, "PlasticityTracker", PlasticityTrackerParams(), manual=False)


def parse(el, ctx):
    return parse_links_energy(el, ctx, "Plasticity", PlasticityParams(),
                              ("LambdaPlasticity", "TargetLengthPlasticity", "MaxPlasticityLength"))


PARSERS = [
    ElementParser(name="PlasticityTracker", parse=parse_tracker_el, requires=("CenterOfMass", "NeighborTracker"),
                  summary="neighbour pairs of the included types, following the contacts (for Plasticity)"),
    ElementParser(name="Plasticity", parse=parse, aliases=("PlasticityEnergy",),
                  extra_requires=("PlasticityTracker",),
                  summary="springs between the centres of mass of neighbouring cells, re-linked as they move"),
]
