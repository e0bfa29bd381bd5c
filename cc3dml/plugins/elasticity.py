"""<Plugin Name="ElasticityTracker"> and <Plugin Name="Elasticity"> (alias ElasticityEnergy):
springs between the centres of mass of touching cells (cpm/energy/elasticity.py).

    <Plugin Name="ElasticityTracker">
        <IncludeType>Body1</IncludeType>       types whose touching cells are linked at MCS 0
        <ManualInitialization/>                optional: no automatic links (Python makes them)
    </Plugin>
    <Plugin Name="Elasticity">
        <LambdaElasticity>200.0</LambdaElasticity>
        <TargetLengthElasticity>6</TargetLengthElasticity>
        <MaxElasticityLength>20</MaxElasticityLength>     optional (default 1e11)
    </Plugin>
    or <Plugin Name="Elasticity"><Local/></Plugin>: each link's own λ, L0 (set from Python).

ElasticityTracker loads CenterOfMass in its init; Elasticity loads ElasticityTracker in its
extraInit (CompuCell3D then reads the tracker's XML, so Elasticity without a declared
ElasticityTracker is an error there).
"""
from __future__ import annotations

from cpm.model.plugins.elasticity import ElasticityParams, ElasticityTrackerParams
from .base import ElementParser


def parse_tracker(el, ctx, name, params, manual=True):
    """IncludeType names (CompuCell3D: a std::set of names, each resolved with getTypeId) and, when
    the tracker reads it, ManualInitialization, into ``params`` (include_types / manual)."""
    ctx.check_children(el, ("IncludeType", "ManualInitialization") if manual else ("IncludeType",),
                       f"the {name} plugin")
    ids = []
    for e in ctx.children(el, "IncludeType"):
        t = ctx.type_id(e, ctx.text(e).strip(), f"{name} IncludeType")
        if t is not None and t not in ids:
            ids.append(t)
    params.include_types = tuple(sorted(ids))
    if manual:
        params.manual = ctx.first(el, "ManualInitialization") is not None
    return params


def parse_links_energy(el, ctx, name, params, tags):
    """``<Local/>`` or the global (λ, L0, maxLength) elements ``tags`` into ``params``."""
    ctx.check_children(el, ("Local",) + tags, f"the {name} plugin")
    if ctx.first(el, "Local") is not None:
        params.local = True
        return params
    for tag, field in zip(tags, ("lambda_", "target", "max_length")):
        e = ctx.first(el, tag)
        if e is not None:
            v = ctx.float_text(e, f"{name} {tag}")
            if v is not None:
                setattr(params, field, v)
    return params


def parse_tracker_el(el, ctx):
    return parse_tracker(el, ctx, "ElasticityTracker", ElasticityTrackerParams())


def parse(el, ctx):
    return parse_links_energy(el, ctx, "Elasticity", ElasticityParams(),
                              ("LambdaElasticity", "TargetLengthElasticity", "MaxElasticityLength"))


PARSERS = [
    ElementParser(name="ElasticityTracker", parse=parse_tracker_el, requires=("CenterOfMass",),
                  summary="neighbour pairs of the included types (for Elasticity)"),
    ElementParser(name="Elasticity", parse=parse, aliases=("ElasticityEnergy",),
                  extra_requires=("ElasticityTracker",),
                  summary="springs between the centres of mass of neighbouring cells"),
]
