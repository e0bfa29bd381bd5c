"""Shared state and helpers for the element parsers.

A :class:`ParseContext` is handed to every plugin/steppable parser.  It knows the file
being read, the cell types defined so far, the lattice dimensions, and offers small
helpers that read values CompuCell3D's way and record problems (never raise).
"""
from __future__ import annotations

import math
from typing import Any, Iterable, Optional

from cpm.model.errors import Diagnostics, did_you_mean, suggest
from cpm.model.shells import lattice_ndim, order_for_distance
from cpm.model.spec import Source
from .values import ValueProblem, parse_float, parse_int

_MISSING = object()


def is_element(node: Any) -> bool:
    """True for element nodes (lxml also yields comments and processing instructions)."""
    return isinstance(getattr(node, "tag", None), str)


def element_children(el: Any) -> list:
    return [c for c in el if is_element(c)]


def _own_step(node: Any) -> Optional[str]:
    """The step of ``node`` that needs no look at its siblings (Plugin/Steppable by name), else None."""
    tag = node.tag
    if tag == "Plugin" and node.get("Name") is not None:
        return f"{tag}[@Name='{node.get('Name')}']"
    if tag == "Steppable" and node.get("Type") is not None:
        return f"{tag}[@Type='{node.get('Type')}']"
    return None


class XPaths:
    """Readable element paths, ``/CompuCell3D/Plugin[@Name='Contact']/Energy[3]``, with each
    parent's children indexed once: a report of n problems costs O(n x depth), not O(n x siblings).

    Holds the elements it has seen (lxml keeps one proxy per node while it is referenced, so the
    dict keys stay valid); one instance per parse, dropped with it."""

    def __init__(self) -> None:
        self._steps: dict[Any, str] = {}

    def _index(self, parent: Any) -> None:
        kids = element_children(parent)
        count: dict[str, int] = {}
        for c in kids:
            count[c.tag] = count.get(c.tag, 0) + 1
        seen: dict[str, int] = {}
        for c in kids:
            seen[c.tag] = k = seen.get(c.tag, 0) + 1
            step = _own_step(c)
            if step is None:
                step = f"{c.tag}[{k}]" if count[c.tag] > 1 else c.tag
            self._steps[c] = step

    def step(self, node: Any) -> str:
        step = self._steps.get(node)
        if step is None:
            parent = node.getparent()
            if parent is None or not is_element(parent):
                step = _own_step(node) or node.tag
                self._steps[node] = step
            else:
                self._index(parent)
                step = self._steps[node]
        return step

    def __call__(self, el: Any) -> str:
        parts = []
        node = el
        while node is not None and is_element(node):
            parts.append(self.step(node))
            node = node.getparent()
        return "/" + "/".join(reversed(parts))


def xpath_of(el: Any) -> str:
    """Readable path of one element (see :class:`XPaths`; use one XPaths for many elements)."""
    return XPaths()(el)


class ParseContext:
    def __init__(self, diag: Diagnostics, source_file: Optional[str], base_dir: Optional[str],
                 cc3d_version: Optional[str] = None):
        self.diag = diag
        self.source_file = source_file
        self.base_dir = base_dir
        self.cc3d_version = cc3d_version
        self.types: dict[str, int] = {}          # type name -> id
        self.has_celltype_plugin = False
        self.dim: Optional[tuple[int, int, int]] = None
        self.declared: list[str] = []            # canonical plugin names seen so far, XML order
        self.extra: dict[str, Any] = {}          # parser-to-parser notes
        self.xpath = XPaths()                    # element paths for messages, siblings indexed once

    # ------------------------------------------------------------------ locations
    def src(self, el: Any) -> Source:
        line = getattr(el, "sourceline", None)
        return Source(self.source_file, line, self.xpath(el))

    def error(self, el: Any, message: str, hint: Optional[str] = None) -> None:
        self.diag.error(self.src(el), message, hint)

    def warn(self, el: Any, message: str, hint: Optional[str] = None) -> None:
        self.diag.warn(self.src(el), message, hint)

    def not_implemented(self, el: Any, feature: str, message: Optional[str] = None,
                        hint: Optional[str] = None) -> None:
        self.diag.not_implemented(self.src(el), feature, message, hint)

    # ------------------------------------------------------------------ structure
    def children(self, el: Any, tag: str) -> list:
        return [c for c in el if is_element(c) and c.tag == tag]

    def first(self, el: Any, tag: str, warn_repeats: bool = True) -> Any:
        """First child named ``tag`` (CompuCell3D's ``getFirstElement``); repeats get a warning."""
        found = self.children(el, tag)
        if not found:
            return None
        if warn_repeats and len(found) > 1:
            lines = ", ".join(str(c.sourceline) for c in found[1:] if c.sourceline is not None)
            extra = f" (ignored: line {lines})" if lines else ""
            self.warn(found[0], f"<{tag}> is given {len(found)} times; the first one is used, "
                                f"as CompuCell3D does{extra}")
        return found[0]

    def check_children(self, el: Any, known: Iterable[str], where: str = "",
                       ignored: Iterable[str] = ()) -> None:
        """Warn about child elements CompuCell3D would silently ignore (with a close match)."""
        known = list(known)
        ignored = set(ignored)
        hints: dict[str, Optional[str]] = {}     # one close-match search per distinct tag
        for c in element_children(el):
            if c.tag in known or c.tag in ignored:
                continue
            if c.tag not in hints:
                hints[c.tag] = did_you_mean(c.tag, known)
            hint = hints[c.tag]
            label = where or el.tag
            self.warn(c, f"unknown element <{c.tag}> in {label} is ignored", hint)

    # ------------------------------------------------------------------ values
    @staticmethod
    def text(el: Any) -> str:
        return "" if el.text is None else el.text

    def _report(self, el: Any, label: str, p: ValueProblem) -> None:
        self.error(el, f"{label}: {p.message}", p.hint)

    def _int(self, el: Any, raw: Optional[str], label: str, unsigned: bool,
             minimum: Optional[int], maximum: Optional[int] = None) -> Optional[int]:
        try:
            v, note = parse_int(raw, unsigned=unsigned)
        except ValueProblem as p:
            self._report(el, label, p)
            return None
        if note:
            self.warn(el, f"{label}: {note}")
        if minimum is not None and v < minimum:
            self.error(el, f"{label} must be >= {minimum}, got {v}")
            return None
        if maximum is not None and v > maximum:
            self.error(el, f"{label} must be <= {maximum}, got {v}")
            return None
        return v

    def _float(self, el: Any, raw: Optional[str], label: str, minimum: Optional[float],
               positive: bool, finite: bool) -> Optional[float]:
        try:
            v, note = parse_float(raw)
        except ValueProblem as p:
            self._report(el, label, p)
            return None
        if note:
            self.warn(el, f"{label}: {note}")
        if finite and not math.isfinite(v):
            self.error(el, f"{label} must be a finite number, got {raw.strip() if raw else raw!r}")
            return None
        if positive and not v > 0:
            self.error(el, f"{label} must be > 0, got {v:g}")
            return None
        if minimum is not None and v < minimum:
            self.error(el, f"{label} must be >= {minimum:g}, got {v:g}")
            return None
        return v

    def int_text(self, el: Any, label: Optional[str] = None, *, unsigned: bool = False,
                 minimum: Optional[int] = None, maximum: Optional[int] = None) -> Optional[int]:
        return self._int(el, self.text(el), label or el.tag, unsigned, minimum, maximum)

    def float_text(self, el: Any, label: Optional[str] = None, *, minimum: Optional[float] = None,
                   positive: bool = False, finite: bool = True) -> Optional[float]:
        return self._float(el, self.text(el), label or el.tag, minimum, positive, finite)

    def attr(self, el: Any, name: str, required: bool = True) -> Optional[str]:
        v = el.get(name)
        if v is None and required:
            have = list(el.attrib.keys())
            close = suggest(name, have)
            hint = None
            if close:
                same_case = close[0].lower() == name.lower()
                hint = (f"attribute names are case-sensitive: write {name}= instead of {close[0]}="
                        if same_case else f"write {name}= instead of {close[0]}=")
            self.error(el, f"<{el.tag}> needs the attribute {name}=", hint)
        return v

    def int_attr(self, el: Any, name: str, *, required: bool = True, default: Any = None,
                 unsigned: bool = False, minimum: Optional[int] = None,
                 maximum: Optional[int] = None) -> Optional[int]:
        raw = self.attr(el, name, required)
        if raw is None:
            return default
        return self._int(el, raw, f"{el.tag} {name}", unsigned, minimum, maximum)

    def float_attr(self, el: Any, name: str, *, required: bool = True, default: Any = None,
                   minimum: Optional[float] = None, positive: bool = False,
                   finite: bool = True) -> Optional[float]:
        raw = self.attr(el, name, required)
        if raw is None:
            return default
        return self._float(el, raw, f"{el.tag} {name}", minimum, positive, finite)

    # ------------------------------------------------------------------ cell types
    def type_id(self, el: Any, name: Optional[str], label: str = "cell type") -> Optional[int]:
        """Resolve a type name to its id, or record an error with a close-match hint."""
        if name is None:
            return None
        if name in self.types:
            return self.types[name]
        if not self.has_celltype_plugin:
            self.error(el, f"unknown {label} '{name}': the model has no CellType plugin",
                       "add <Plugin Name=\"CellType\"> with a <CellType TypeName=.../> per type")
            return None
        self.error(el, f"unknown {label} '{name}'", did_you_mean(name, self.types, "cell types"))
        return None

    def type_list(self, el: Any, text: str, label: str = "cell type") -> Optional[tuple[int, ...]]:
        names = [t.strip() for t in text.split(",")]
        names = [t for t in names if t]
        if not names:
            self.error(el, f"<{el.tag}> lists no cell types", "write type names separated by commas")
            return None
        ids = [self.type_id(el, n, label) for n in names]
        if any(i is None for i in ids):
            return None
        return tuple(ids)  # type: ignore[arg-type]

    # ------------------------------------------------------------------ neighbours
    def order_from_distance(self, el: Any, d: Optional[float], label: str) -> Optional[int]:
        if d is None:
            return None
        ndim = lattice_ndim(self.dim) if self.dim else 2
        n = order_for_distance(d, ndim)
        if n < 1:
            self.error(el, f"{label} {d:g} selects no neighbours (the nearest neighbours are at distance 1)",
                       "use a distance >= 1, or NeighborOrder")
            return None
        return n
