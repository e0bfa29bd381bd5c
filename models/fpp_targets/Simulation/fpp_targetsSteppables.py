"""Steppables of the fpp_targets project (CompuCell3D's API only)."""
from cc3d.core.PySteppables import *


class VolumeTargets(SteppableBasePy):
    """Every cell gets targetVolume 25 / lambdaVolume 2 at start; Grower cells' targets grow
    by `growth` per MCS up to `cap`."""

    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)
        self.growth, self.cap = 0.05, 45.0

    def start(self):
        params = self.external_input or {}
        self.growth = params.get("growth", self.growth)
        for cell in self.cell_list:
            cell.targetVolume = 25.0
            cell.lambdaVolume = 2.0

    def step(self, mcs):
        for cell in self.cell_list_by_type(self.GROWER):
            cell.targetVolume = min(self.cap, cell.targetVolume + self.growth)


class LinkTightener(SteppableBasePy):
    """Every `frequency` MCS: set every FPP link's target distance and lambda from a ramp
    (target from the XML value down to `final_target`, lambda up to `final_lambda`) and
    record link statistics."""

    def __init__(self, frequency=25):
        SteppableBasePy.__init__(self, frequency)
        self.history = []

    def start(self):
        params = self.external_input or {}
        self.target0 = float(self.get_xml_element("fpp_target").cdata)
        self.lambda0 = float(self.get_xml_element("fpp_lambda").cdata)
        self.final_target = params.get("final_target", 2.5)
        self.final_lambda = params.get("final_lambda", 20.0)
        self.ramp = params.get("ramp", 400)

    def step(self, mcs):
        f = min(1.0, mcs / self.ramp)
        target = self.target0 + f * (self.final_target - self.target0)
        lam = self.lambda0 + f * (self.final_lambda - self.lambda0)
        fpp = self.focalPointPlasticityPlugin
        lengths, targets, lambdas = [], [], []
        for cell in self.cell_list:
            for link in self.get_focal_point_plasticity_data_list(cell):
                other = link.neighborAddress
                if other.id < cell.id:
                    continue                      # each link once
                lengths.append(self.invariant_distance_between_cells(cell, other))
                targets.append(link.targetDistance)
                lambdas.append(link.lambdaDistance)
                fpp.setFocalPointPlasticityParameters(cell, other, lam, target, 0.0)
        growers = self.cell_list_by_type(self.GROWER)
        n = len(lengths)
        self.history.append({
            "mcs": mcs,
            "links": n,
            "mean_length": sum(lengths) / n if n else None,
            "mean_target_before": sum(targets) / n if n else None,
            "mean_lambda_before": sum(lambdas) / n if n else None,
            "target_set": target,
            "lambda_set": lam,
            "grower_volume": sum(c.volume for c in growers) / max(len(growers), 1),
            "grower_target": sum(c.targetVolume for c in growers) / max(len(growers), 1),
        })

    def finish(self):
        self.external_output = {"history": self.history, "cells": len(self.cell_list)}
