"""Per-cell targets and FocalPointPlasticity link parameters changed over time from Python.

The model is the XMLScript (fpp_targets.xml); the steppables set every cell's volume
target in start(), let the Grower cells' targets grow, and tighten the FPP links (shorter
target distance, stiffer lambda) along a ramp.  The return object records the history.
"""
from cc3d import CompuCellSetup

from fpp_targetsSteppables import LinkTightener, VolumeTargets

CompuCellSetup.register_steppable(steppable=VolumeTargets(frequency=1))
CompuCellSetup.register_steppable(steppable=LinkTightener(frequency=25))
CompuCellSetup.run()
