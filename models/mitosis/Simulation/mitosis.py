"""A growing colony: every cell grows, and divides once its volume passes 50 pixels
(CompuCell3D's MitosisSteppableBase, random cleavage planes)."""
from cc3d import CompuCellSetup

from mitosisSteppables import ColonyMonitor, GrowthSteppable, MitosisSteppable

CompuCellSetup.register_steppable(steppable=GrowthSteppable(frequency=1))
CompuCellSetup.register_steppable(steppable=MitosisSteppable(frequency=1))
CompuCellSetup.register_steppable(steppable=ColonyMonitor(frequency=100))
CompuCellSetup.run()
