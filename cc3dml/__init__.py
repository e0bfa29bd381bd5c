"""CC3DML front end: CompuCell3D model files -> frozen ``cpm.model.spec`` dataclasses.

No numba here: this package only reads and checks models.
"""
from cpm.model.errors import ModelError, ModelErrors  # noqa: F401
from .parse import load_model, parse_element, parse_file, parse_xml_string  # noqa: F401
from .project import load_project  # noqa: F401
from .xmlutils import ElementCC3D  # noqa: F401

__all__ = ["load_model", "parse_xml_string", "parse_element", "parse_file", "load_project",
           "ModelError", "ModelErrors", "ElementCC3D"]
