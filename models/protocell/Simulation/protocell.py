"""The protocell locomotion model (Uppington et al. 2023) as a CompuCell3D project.

The CC3DML (protocell.xml) holds the Potts settings and plugins; the PIF
(protocell.piff, written by `cpm.protocell.genome` from a genome: here the right-facing
hand-crafted one, one 400x400 walled zone) the initial cells; the steppables
(protocellSteppables.py) the per-cell constraints, the actuation, the link updates and
the recording.  With CC3DCaller, sim_input={"cycles": T, "zone": Z} sets the run length
and the zone side.  Runs unchanged in CompuCell3D and with `cpm run protocell.cc3d`.
"""
from cc3d import CompuCellSetup

from protocellSteppables import (ActuationSteppable, ConstraintInitializerSteppable, LinkUpdaterSteppable,
                                 RecordSteppable)

CompuCellSetup.register_steppable(steppable=ConstraintInitializerSteppable(frequency=1))
CompuCellSetup.register_steppable(steppable=ActuationSteppable(frequency=10))
CompuCellSetup.register_steppable(steppable=LinkUpdaterSteppable(frequency=10))
CompuCellSetup.register_steppable(steppable=RecordSteppable(frequency=100))
CompuCellSetup.run()
