"""Helpers for the front-end tests: build small CC3DML documents and collect errors."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from cc3dml import ModelErrors, parse_xml_string

SHARED = Path(__file__).resolve().parents[2].parent / "shared"
CONFORMANCE = Path(os.environ.get("CPM_SHARED", SHARED)) / "cc3d-conformance"
if not CONFORMANCE.exists():
    CONFORMANCE = SHARED / "cc3d-conformance"

TYPES = """
  <Plugin Name="CellType">
    <CellType TypeName="Medium" TypeId="0"/>
    <CellType TypeName="Body" TypeId="1"/>
    <CellType TypeName="Wall" TypeId="2" Freeze=""/>
  </Plugin>"""


def model_xml(potts: str = "", body: str = "", dim: str = 'x="20" y="20" z="1"', types: str = TYPES) -> str:
    return (f'<CompuCell3D>\n  <Potts>\n    <Dimensions {dim}/>\n    <Steps>10</Steps>{potts}\n  </Potts>'
            f'{types}{body}\n</CompuCell3D>\n')


def parse(xml: str, base_dir=None, name="model.xml", **kw):
    return parse_xml_string(xml, base_dir, name, **kw)


def errors(xml: str, base_dir=None, name="model.xml", **kw) -> ModelErrors:
    with pytest.raises(ModelErrors) as ei:
        parse_xml_string(xml, base_dir, name, **kw)
    return ei.value


def messages(xml: str, **kw) -> list[str]:
    return errors(xml, **kw).messages()


def one_error(xml: str, **kw) -> str:
    msgs = messages(xml, **kw)
    assert len(msgs) == 1, msgs
    return msgs[0]
