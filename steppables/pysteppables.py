"""``cc3d.core.PySteppables`` for this engine: its star-import surface.

``from cc3d.core.PySteppables import *`` gives the steppable base classes, the
iterators (``FocalPointPlasticityDataList``, ``CellList`` ...), ``CompuCellSetup``,
``CompuCell``, ``np`` and the other names CompuCell3D's module exposes that project
scripts rely on (typing names, ``contextmanager``, the ``cc3d.core.enums`` constants);
the classes of features this engine lacks (service steppables, MaBoSS)
raise NotImplementedError naming the feature when used.
"""
import itertools
import re
import types
from collections import OrderedDict
from contextlib import contextmanager
from copy import deepcopy
from dataclasses import dataclass
from enum import Enum
from math import sqrt
from pathlib import Path
from typing import Literal, Optional, TextIO, Union

import numpy as np

from . import compucell as CompuCell
from . import compucellsetup as CompuCellSetup
from .base import (CellTypeFetcher, MitosisSteppableBase, MitosisSteppableClustersBase, PlotWindowDummy,
                   RunBeforeMCSSteppableBasePy, SecretionBasePy, SteppableBasePy, SteppablePy)
from .cells import not_supported_class
from .compucellsetup import extract_type_names_and_ids
from .iterators import *  # noqa: F401,F403
from .xmlsteer import XMLElemAdapter
from cc3dml.xmlutils import ElementCC3D


def dictionaryToMapStrStr(d):
    return {str(k): str(v) for k, v in d.items()}


d2mss = dictionaryToMapStrStr

BOLD = 0b0000001
ITALIC = 0b0000010
UNDERLINE = 0b0000100
STRIKE = 0b0001000

(CELL_FIELD, CON_FIELD, SCALAR_FIELD, SCALAR_FIELD_CELL_LEVEL, VECTOR_FIELD, VECTOR_FIELD_CELL_LEVEL, SCALAR_FIELD_NPY,
 VECTOR_FIELD_NPY, CUSTOM_FIELD, SHARED_SCALAR_NUMPY_FIELD, SHARED_VECTOR_NUMPY_FIELD) = range(0, 11)


def hill(x, l, n):
    return 1. / (1. + (x / l) ** n)


def mm(x, k, d):
    return k * x / (d + x)


# cc3d.core.enums (star-imported by CompuCell3D's PySteppables)
(LEGACY_FORMAT, CSV_FORMAT) = range(0, 2)
(STOP_STATE, RUN_STATE, STEP_STATE, PAUSE_STATE) = list(range(0, 4))
GRAPHICS_WINDOW_LABEL, PLOT_WINDOW_LABEL, STEERING_PANEL_LABEL, MESSAGE_WINDOW_LABEL = (
    "Graphics", "Plot", "Steering_Panel", "Message")
FIELD_NUMBER_TO_FIELD_TYPE_MAP = {
    CELL_FIELD: "CellField", CON_FIELD: "ConField", SCALAR_FIELD: "ScalarField",
    SCALAR_FIELD_CELL_LEVEL: "ScalarFieldCellLevel", VECTOR_FIELD: "VectorField",
    VECTOR_FIELD_CELL_LEVEL: "VectorFieldCellLevel", SCALAR_FIELD_NPY: "ScalarField",
    VECTOR_FIELD_NPY: "VectorField", CUSTOM_FIELD: "CustomVis", SHARED_SCALAR_NUMPY_FIELD: "ConField",
    SHARED_VECTOR_NUMPY_FIELD: "VectorField",
}


class SimType(Enum):
    AUTOMATED = "Auto"
    THREADED = "Thread"
    SERVICE = "Service"


ServiceSteppableBasePy = not_supported_class("ServiceSteppableBasePy", "service-mode steppables")
CC3DServiceSteppableBasePy = not_supported_class("CC3DServiceSteppableBasePy", "service-mode steppables")
from .extra_fields import ExtraFieldAdapter  # noqa: E402  (extra visualisation fields)
FieldFetcher = not_supported_class("FieldFetcher", "chemical and extra fields (self.field)")
from .sbml import GlobalSBMLFetcher, SBMLSolverHelper  # noqa: E402  (SBML models, steppables/sbml/)
MaBoSSHelper = not_supported_class("MaBoSSHelper", "MaBoSS models")
SteeringParam = not_supported_class("SteeringParam", "the steering panel (add_steering_param works headless)")
