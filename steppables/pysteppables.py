"""``cc3d.core.PySteppables`` for this engine: its star-import surface.

``from cc3d.core.PySteppables import *`` gives the steppable base classes, the
iterators (``FocalPointPlasticityDataList``, ``CellList`` ...), ``CompuCellSetup``,
``CompuCell``, ``np`` and the other names CompuCell3D's module exposes that project
scripts rely on.
"""
import itertools
import re
import types
from collections import OrderedDict
from copy import deepcopy
from math import sqrt
from pathlib import Path

import numpy as np

from . import compucell as CompuCell
from . import compucellsetup as CompuCellSetup
from .base import (CellTypeFetcher, MitosisSteppableBase, MitosisSteppableClustersBase, PlotWindowDummy,
                   RunBeforeMCSSteppableBasePy, SecretionBasePy, SteppableBasePy, SteppablePy)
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
