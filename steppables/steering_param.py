"""``cc3d.core.SteeringParam``: one steering-panel parameter (headless: no panel shows it).

CompuCell3D 4.8's rules kept: ``widget_name`` one of lineedit (default), slider, combobox, pull-down
(case-insensitive); for combobox/pull-down ``enum`` is a list whose items share the initial value's
type, the value being put first when the list lacks it (compared as strings); otherwise ``enum`` is
None.  ``val`` reads a copy; ``item_type`` is the type of the last value set; ``dirty_flag`` marks a
change made from the panel (never, headless).  Values live here; ``SteppableBasePy.add_steering_param``
keeps the panel's values in ``CompuCellSetup.persistent_globals.steering_param_dict``.
"""
from __future__ import annotations

import copy

WIDGETS = ("lineedit", "slider", "combobox", "pull-down")
ENUM_WIDGETS = ("combobox", "pull-down")


class SteeringParam:
    def __init__(self, name, val, min_val=None, max_val=None, decimal_precision=3, enum=None, widget_name=None):
        self._name, self._val, self._type = name, None, None
        self.dirty_flag = False
        if val is not None:
            self.val = val
        self._min, self._max = min_val, max_val
        self.decimal_precision = decimal_precision
        if widget_name is None:
            widget_name = "lineedit"
        if not isinstance(widget_name, str) or widget_name.lower() not in WIDGETS:
            raise AssertionError(f"{widget_name} is not supported. We support the following widgets "
                                 f"{','.join(WIDGETS)}")
        self._widget_name = widget_name.lower()
        self._enum = None
        if self._widget_name in ENUM_WIDGETS:
            if enum is not None and not isinstance(enum, list):
                raise AssertionError("enum argument must be a list or None")
            items = list(enum or [])
            kinds = {type(v) for v in [self._val] + items}
            if len(kinds) != 1:
                raise AssertionError("enum list elements (together with initial value) must be of the same type, "
                                     f"got {', '.join(sorted(k.__name__ for k in kinds))}")
            if val is not None and str(self._val) not in [str(v) for v in items]:
                items.insert(0, str(self._val))
            self._enum = items

    @property
    def val(self):
        return copy.deepcopy(self._val)

    @val.setter
    def val(self, value):
        self._val, self._type = value, type(value)

    name = property(lambda self: self._name)
    min = property(lambda self: self._min)
    max = property(lambda self: self._max)
    enum = property(lambda self: self._enum)
    widget_name = property(lambda self: self._widget_name)
    item_type = property(lambda self: self._type)

    def __str__(self):
        return f" name: {self.name} val: {self.val} widget: {self.widget_name}"

    __repr__ = __str__
