"""Steppables of the cellsort_python project (CompuCell3D's API only)."""
import random

from cc3d.core.PySteppables import *


class CellSortInitializer(SteppableBasePy):
    """Fills a disc of 5x5 squares with randomly typed cells, through cell_field slices."""

    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)

    def start(self):
        # a batch driver (CC3DCaller(sim_input=...)) may change the run: temperature through the
        # XML (steering, applied at the end of MCS 0), the length with set_max_mcs, the layout
        params = self.external_input or {}
        if "temperature" in params:
            self.get_xml_element("temperature").cdata = params["temperature"]
        if "steps" in params:
            self.set_max_mcs(params["steps"])
        rng = random.Random(params.get("layout_seed", 7))
        side = 5
        cx, cy, r = self.dim.x // 2, self.dim.y // 2, 0.4 * self.dim.x
        for x0 in range(0, self.dim.x - side + 1, side):
            for y0 in range(0, self.dim.y - side + 1, side):
                if (x0 + side / 2 - cx) ** 2 + (y0 + side / 2 - cy) ** 2 > r * r:
                    continue
                cell = self.new_cell(rng.choice([self.CONDENSING, self.NONCONDENSING]))
                self.cell_field[x0:x0 + side, y0:y0 + side, 0] = cell
        self.shared_steppable_vars["initial_cells"] = len(self.cell_list)

    def step(self, mcs):
        pass


class SortingMonitor(SteppableBasePy):
    """Every `frequency` MCS: the fraction of cell-cell contact that is between unlike types."""

    def __init__(self, frequency=50):
        SteppableBasePy.__init__(self, frequency)
        self.history = []

    def start(self):
        self.temperature = float(self.get_xml_element("temperature").cdata)

    def unlike_fraction(self):
        unlike = total = 0
        for cell in self.cell_list:
            for neighbor, area in self.get_cell_neighbor_data_list(cell):
                if neighbor is None:
                    continue
                total += area
                if neighbor.type != cell.type:
                    unlike += area
        return unlike / total if total else 0.0

    def step(self, mcs):
        self.history.append([mcs, self.unlike_fraction()])

    def finish(self):
        self.external_output = {
            "cells": len(self.cell_list),
            "initial_cells": self.shared_steppable_vars["initial_cells"],
            "condensing": len(self.cell_list_by_type(self.CONDENSING)),
            "noncondensing": len(self.cell_list_by_type(self.NONCONDENSING)),
            "temperature": self.temperature,
            "unlike_fraction": self.history,
        }
