"""One place that turns bytes into an lxml tree, safely, keeping line numbers.

The parser never resolves entities, never touches the network and never loads a DTD
(so ``<!ENTITY e SYSTEM "file:///etc/passwd">`` stays an unexpanded reference), and
huge-tree mode is off.  Syntax errors become :class:`ModelError` entries with the
file and line lxml reports.
"""
from __future__ import annotations

import re
from typing import Optional, Union

from lxml import etree

from cpm.model.errors import ModelError

_DECL = re.compile(r"^\s*<\?xml[^>]*\?>", re.IGNORECASE)


def make_parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=False,
        remove_pis=False,
    )


def parse_bytes(data: Union[bytes, str], source: Optional[str]) -> tuple[Optional[etree._Element], list[ModelError]]:
    """Parse a document; returns (root, []) or (None, [errors])."""
    if isinstance(data, str):
        # lxml refuses str input that carries an encoding declaration: drop the declaration
        data = _DECL.sub("", data, count=1).encode("utf-8")
    parser = make_parser()
    try:
        root = etree.fromstring(data, parser, base_url=None)
    except etree.XMLSyntaxError as e:
        errs: list[ModelError] = []
        seen = set()
        for entry in parser.error_log:
            if entry.level < etree.ErrorLevels.ERROR:
                continue
            key = (entry.line, entry.message)
            if key in seen:
                continue
            seen.add(key)
            errs.append(ModelError(source, entry.line or None, "", f"malformed XML: {entry.message.strip()}",
                                   _hint_for(entry.message)))
            if len(errs) >= 5:
                break
        if not errs:
            line = e.lineno if getattr(e, "lineno", None) else None
            errs.append(ModelError(source, line, "", f"malformed XML: {e.msg if hasattr(e, 'msg') else e}"))
        return None, errs
    return root, []


def _hint_for(msg: str) -> Optional[str]:
    m = msg.lower()
    if "mismatch" in m and "tag" in m:
        return "every <Element> needs a matching </Element>, or write it as <Element/>"
    if "premature end" in m:
        return "the file ends before all elements are closed"
    if "attvalue" in m or "attributes construct error" in m:
        return 'attribute values must be quoted: Name="Volume"'
    if "entityref" in m or "xmlparseentityref" in m:
        return "write & as &amp; and < as &lt; inside text"
    return None


def entity_nodes(root) -> list:
    """Entity references left unexpanded in the tree (their text is not read)."""
    return [n for n in root.iter() if isinstance(n, etree._Entity)]
