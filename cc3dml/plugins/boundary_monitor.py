"""<Plugin Name="BoundaryMonitor"/>: per-site boundary flags (cpm/trackers/boundary_monitor.py).

CompuCell3D's plugin reads nothing from its element; children are reported as unknown.
"""
from __future__ import annotations

from .base import ElementParser

NAME = "BoundaryMonitor"


def parse(el, ctx):
    ctx.check_children(el, (), "the BoundaryMonitor plugin")
    return None


PARSERS = [ElementParser(name=NAME, parse=parse, summary="per-site boundary flags, kept on every copy")]
