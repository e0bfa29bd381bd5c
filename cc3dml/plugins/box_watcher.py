"""<Steppable Type="BoxWatcher">: the bounding box of the non-frozen cells, with margins.

    <Steppable Type="BoxWatcher">
        <XMargin>5</XMargin> <YMargin>5</YMargin> <ZMargin>5</ZMargin>     unsigned, default 0
    </Steppable>

CompuCell3D reads each margin with ``getUInt`` (a negative or fractional value is an error).
The engine's steppable (cpm/box_watcher.py) recomputes the box at start and every MCS it is
due; what reads the box is described there.
"""
from __future__ import annotations

from dataclasses import dataclass

from cpm.model.spec import SteppableSpec
from .base import ROLE_STEPPABLE, STEPPABLE, ElementParser

NAME = "BoxWatcher"
KNOWN = ("XMargin", "YMargin", "ZMargin")


@dataclass
class BoxWatcherSpec(SteppableSpec):
    margins: tuple[int, int, int] = (0, 0, 0)


def parse(el, ctx):
    ctx.check_children(el, KNOWN, "the BoxWatcher steppable")
    freq = 1
    if el.get("Frequency") is not None:
        f = ctx.int_attr(el, "Frequency", unsigned=True, minimum=1)
        freq = f if f is not None else 1
    margins = [0, 0, 0]
    for i, tag in enumerate(KNOWN):
        e = ctx.first(el, tag)
        if e is not None:
            v = ctx.int_text(e, unsigned=True)
            if v is not None:
                margins[i] = v
    return BoxWatcherSpec(type=NAME, frequency=freq, source=ctx.src(el), margins=tuple(margins))


PARSERS = [ElementParser(name=NAME, parse=parse, kind=STEPPABLE, role=ROLE_STEPPABLE,
                         summary="bounding box of the non-frozen cells (plus margins), every MCS")]
