from cc3d.core.PySteppables import *


class GrowthSteppable(SteppableBasePy):
    def start(self):
        for cell in self.cell_list:
            cell.targetVolume = 25
            cell.lambdaVolume = 2.0

    def step(self, mcs):
        for cell in self.cell_list:
            cell.targetVolume += 0.1          # pixels per MCS


class MitosisSteppable(MitosisSteppableBase):
    def __init__(self, frequency=1):
        MitosisSteppableBase.__init__(self, frequency)
        self.divisions = 0

    def step(self, mcs):
        to_divide = [cell for cell in self.cell_list if cell.volume > 50]
        for cell in to_divide:
            if self.divide_cell_random_orientation(cell):
                self.divisions += 1

    def update_attributes(self):
        self.parent_cell.targetVolume /= 2.0      # the parent shares its volume with the child
        self.clone_parent_2_child()               # type, targetVolume, lambdaVolume, ... and the dict


class ColonyMonitor(SteppableBasePy):
    def start(self):
        self.counts = []

    def step(self, mcs):
        self.counts.append((mcs, len(self.cell_list)))
        print(f"MCS {mcs}: {len(self.cell_list)} cells")

    def finish(self):
        self.external_output = {"cell_counts": self.counts}
