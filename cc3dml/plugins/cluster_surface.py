"""<Plugin Name="ClusterSurfaceTracker"> and <Plugin Name="ClusterSurface">: the surface of whole
clusters (compartmental cells) and its energy λ(s·S − |S_T|)² (cpm/energy/cluster_surface.py).

    <Plugin Name="ClusterSurfaceTracker">
        <MaxNeighborOrder>1</MaxNeighborOrder>     or <MaxNeighborDistance>1.1</...> (default order 1)
    </Plugin>
    <Plugin Name="ClusterSurface"/>               each cell's target/lambdaClusterSurface (set from Python)
    <Plugin Name="ClusterSurface">
        <TargetClusterSurface>80</TargetClusterSurface>
        <LambdaClusterSurface>2.0</LambdaClusterSurface>
        <ScaleClusterSurface>1.0</ScaleClusterSurface>     optional
    </Plugin>

ClusterSurface loads ClusterSurfaceTracker in its init, which loads PixelTracker.
"""
from __future__ import annotations

from cpm.model.plugins.cluster_surface import ClusterSurfaceParams, ClusterSurfaceTrackerParams
from .base import ElementParser


def parse_tracker(el, ctx):
    ctx.check_children(el, ("MaxNeighborOrder", "MaxNeighborDistance"), "the ClusterSurfaceTracker plugin")
    params = ClusterSurfaceTrackerParams()
    e = ctx.first(el, "MaxNeighborOrder")
    if e is not None:                    # CompuCell3D: MaxNeighborOrder first, then MaxNeighborDistance
        n = ctx.int_text(e, "ClusterSurfaceTracker MaxNeighborOrder", unsigned=True, minimum=1)
        if n is not None:
            params.neighbor_order = n
    elif (e := ctx.first(el, "MaxNeighborDistance")) is not None:
        d = ctx.float_text(e, "ClusterSurfaceTracker MaxNeighborDistance", positive=True)
        n = ctx.order_from_distance(e, d, "ClusterSurfaceTracker MaxNeighborDistance")
        if n is not None:
            params.neighbor_order = n
    return params


def parse(el, ctx):
    ctx.check_children(el, ("TargetClusterSurface", "LambdaClusterSurface", "ScaleClusterSurface"),
                       "the ClusterSurface plugin")
    params = ClusterSurfaceParams()
    t = ctx.first(el, "TargetClusterSurface")
    if t is not None:
        params.global_ = True
        v = ctx.float_text(t, "ClusterSurface TargetClusterSurface")
        if v is not None:
            params.target = v
        lam = ctx.first(el, "LambdaClusterSurface")
        if lam is None:
            ctx.error(el, "ClusterSurface with <TargetClusterSurface> needs <LambdaClusterSurface> "
                          "(CompuCell3D reads it unchecked)", "add <LambdaClusterSurface>2.0</LambdaClusterSurface>")
        else:
            v = ctx.float_text(lam, "ClusterSurface LambdaClusterSurface")
            if v is not None:
                params.lambda_ = v
    s = ctx.first(el, "ScaleClusterSurface")
    if s is not None:
        v = ctx.float_text(s, "ClusterSurface ScaleClusterSurface")
        if v is not None:
            params.scale = v
    return params


PARSERS = [
    ElementParser(name="ClusterSurfaceTracker", parse=parse_tracker, requires=("PixelTracker",),
                  summary="the surface of every cluster (compartmental cell)"),
    ElementParser(name="ClusterSurface", parse=parse, requires=("ClusterSurfaceTracker",),
                  summary="cluster surface energy λ(S − S_T)²"),
]
