"""<Plugin Name="Connectivity"> (2D local soft penalty, §4.7) and <Plugin Name="ConnectivityGlobal">
(hard constraint).

Connectivity: ``<Penalty>`` is required for CompuCell3D versions before 4.7 (the plugin
reads it unconditionally) and ignored from 4.7 on, which adds a fixed 64.  The plugin
exists only for 2D lattices (one dimension equal to 1).

ConnectivityGlobal: ``<FastAlgorithm/>``, ``<DoNotPrecheckConnectivity/>``, and per type
either ``<Penalty Type="T">value</Penalty>`` (non-zero |value| switches the constraint on;
CompuCell3D counts every violation as 1 whatever the value) or ``<ConnectivityOn Type="T"/>``,
not both.  The first entry for a type wins (CompuCell3D inserts into a map).  Cells can also
be switched on one by one with ``cell.connectivityOn``.
"""
from __future__ import annotations

from cpm.model.versions import parse_version

from cpm.model.spec import ConnectivityGlobalParams, ConnectivityParams
from .base import ElementParser


def _version(ctx):
    try:
        return parse_version(ctx.cc3d_version)
    except ValueError:
        return parse_version(None)


def parse_connectivity(el, ctx):
    ctx.check_children(el, ("Penalty",), "the Connectivity plugin")
    if ctx.dim is not None and all(d > 1 for d in ctx.dim):
        nx, ny, nz = ctx.dim
        ctx.error(el, f"the Connectivity plugin works only on 2D lattices (one dimension equal to 1); "
                      f"this lattice is {nx}x{ny}x{nz}",
                  'use <Plugin Name="ConnectivityGlobal"> in 3D')
    pen_el = ctx.first(el, "Penalty")
    penalty = None
    if pen_el is not None:
        penalty = ctx.float_text(pen_el, "Connectivity Penalty")
    fixed = _version(ctx) >= (4, 7, 0)
    if fixed and pen_el is not None:
        ctx.warn(pen_el, "Connectivity's <Penalty> is ignored: CompuCell3D 4.7+ adds a fixed 64 for a "
                         "violating copy", "run with cc3d_version 4.6 (or older) to use the Penalty value")
    if not fixed and pen_el is None:
        ctx.error(el, "Connectivity needs <Penalty> for CompuCell3D versions before 4.7",
                  "add <Penalty>100000</Penalty>")
    return ConnectivityParams(penalty=penalty)


def parse_connectivity_global(el, ctx):
    ctx.check_children(el, ("FastAlgorithm", "DoNotPrecheckConnectivity", "Penalty", "ConnectivityOn"),
                       "the ConnectivityGlobal plugin")
    params = ConnectivityGlobalParams(fast=ctx.first(el, "FastAlgorithm") is not None,
                                      do_not_precheck=ctx.first(el, "DoNotPrecheckConnectivity") is not None)
    pens = ctx.children(el, "Penalty")
    ons = ctx.children(el, "ConnectivityOn")
    if pens and ons:
        ctx.error(ons[0], "ConnectivityGlobal: <Penalty> and <ConnectivityOn> cannot be used together",
                  "use one convention: <ConnectivityOn Type=.../> per type")
    lines: dict[int, int] = {}
    for e in pens + ons:
        tname = ctx.attr(e, "Type")
        tid = ctx.type_id(e, tname)
        if e.tag == "Penalty":
            v = ctx.float_text(e, f"ConnectivityGlobal Penalty for {tname}")
        else:
            v = 1.0
        if tid is None or v is None:
            continue
        if tid in params.by_type:
            ctx.warn(e, f"ConnectivityGlobal entry for type {tname} given again; the first one (line "
                        f"{lines[tid]}) is used, as CompuCell3D does")
            continue
        params.by_type[tid] = abs(v)
        lines[tid] = e.sourceline
    return params


PARSERS = [
    ElementParser(name="Connectivity", parse=parse_connectivity, summary="2D local connectivity penalty"),
    ElementParser(name="ConnectivityGlobal", parse=parse_connectivity_global,
                  summary="hard connectivity constraint"),
]
