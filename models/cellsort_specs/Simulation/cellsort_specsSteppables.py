"""Steppables of the cellsort_specs project (CompuCell3D's API only)."""
from cc3d.core.PySteppables import *


class SortingMonitor(SteppableBasePy):
    """Every `frequency` MCS: the fraction of cell-cell contact between unlike types.  Half way
    through the run the Condensing-NonCondensing energy is lowered by steering its spec."""

    def __init__(self, frequency=10):
        SteppableBasePy.__init__(self, frequency)
        self.history = []

    def start(self):
        self.steer_at = self.simulator.getNumSteps() // 2      # the run's length (cpm run --steps N too)
        self.energy_before = self.specs.contact["Condensing"]["NonCondensing"].energy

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
        if mcs == self.steer_at:
            self.specs.contact["Condensing"]["NonCondensing"].energy = 8
            self.specs.contact.steer()

    def finish(self):
        self.external_output = {
            "cells": len(self.cell_list),
            "condensing": len(self.cell_list_by_type(self.CONDENSING)),
            "noncondensing": len(self.cell_list_by_type(self.NONCONDENSING)),
            "cell_types": self.specs.cell_type.cell_types,
            "energy_before": self.energy_before,
            "energy_after": self.specs.contact["Condensing"]["NonCondensing"].energy,
            "steered_at": self.steer_at,
            "unlike_fraction": self.history,
        }
