"""``ElementCC3D``: build CC3DML from Python (cc3d-semantics §6.3).

Behaves like ``cc3d.core.XMLUtils.ElementCC3D``: every attribute value and the cdata
are converted with ``str()`` (3.0 -> "3.0", True -> "True"); ``elem.ElementCC3D(name,
attrs, cdata)`` appends a child and returns it.  ``.CC3DXMLElement`` is the underlying
lxml element, which :func:`cc3dml.parse.parse_element` accepts.
"""
from __future__ import annotations

from typing import Any, Optional

from lxml import etree


def _attrs(attributes: Optional[dict]) -> dict[str, str]:
    return {str(k): str(v) for k, v in (attributes or {}).items()}


class ElementCC3D:
    def __init__(self, name: str, attributes: Optional[dict] = None, cdata: Any = "") -> None:
        self.CC3DXMLElement = etree.Element(str(name), _attrs(attributes))
        text = str(cdata)
        if text != "":
            self.CC3DXMLElement.text = text
        self._commented = False

    # -- building -----------------------------------------------------------------
    def ElementCC3D(self, name: str, attributes: Optional[dict] = None, cdata: Any = "") -> "ElementCC3D":
        child = ElementCC3D(name, attributes, cdata)
        self.CC3DXMLElement.append(child.CC3DXMLElement)
        return child

    def add_child(self, child: "ElementCC3D") -> "ElementCC3D":
        if child._commented:
            self.CC3DXMLElement.append(etree.Comment(child._comment_text()))
        else:
            self.CC3DXMLElement.append(child.CC3DXMLElement)
        return child

    addChild = add_child

    def addComment(self, comment: Any) -> None:
        self.CC3DXMLElement.append(etree.Comment(" " + str(comment).replace("--", "- -") + " "))

    add_comment = addComment

    def commentOutElement(self) -> None:
        """Turn this element into a comment: it stays visible in the text but is not parsed."""
        if self._commented:
            return
        self._commented = True
        el = self.CC3DXMLElement
        parent = el.getparent()
        if parent is not None:
            comment = etree.Comment(self._comment_text())
            comment.tail = el.tail
            parent.replace(el, comment)

    comment_out_element = commentOutElement

    def _comment_text(self) -> str:
        text = etree.tostring(self.CC3DXMLElement, encoding="unicode", with_tail=False)
        return " " + text.replace("--", "- -") + " "

    # -- reading ------------------------------------------------------------------
    def getCC3DXMLElementString(self) -> str:
        if self._commented:
            return "<!--" + self._comment_text() + "-->"
        el = self.CC3DXMLElement
        copy = etree.fromstring(etree.tostring(el))
        etree.indent(copy, space="    ")
        return etree.tostring(copy, encoding="unicode", pretty_print=True)

    get_cc3d_xml_element_string = getCC3DXMLElementString

    @property
    def name(self) -> str:
        return self.CC3DXMLElement.tag

    @property
    def attributes(self) -> dict[str, str]:
        return dict(self.CC3DXMLElement.attrib)

    @property
    def cdata(self) -> str:
        return self.CC3DXMLElement.text or ""

    def __repr__(self) -> str:
        return f"ElementCC3D({self.name!r}, {self.attributes!r}, {self.cdata!r})"

    def __str__(self) -> str:
        return self.getCC3DXMLElementString()
