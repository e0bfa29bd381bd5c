"""Cell sorting described with CompuCell3D's Python core specifications (cc3d.core.PyCoreSpecs,
CompuCell3D 4.3+): no XML anywhere; runs unchanged in CompuCell3D and in cpm.

The specs are registered in the order CompuCell3D writes them into the model XML.  A
steppable reads them back through ``self.specs`` and, half way through, lowers the
Condensing-NonCondensing adhesion energy with ``spec.steer()``.
"""
from cc3d import CompuCellSetup
from cc3d.core.PyCoreSpecs import (BlobInitializer, CellTypePlugin, ContactPlugin, Metadata,
                                   NeighborTrackerPlugin, PottsCore, VolumePlugin)

from cellsort_specsSteppables import SortingMonitor

CompuCellSetup.register_specs(Metadata(num_processors=1))
CompuCellSetup.register_specs(PottsCore(dim_x=100, dim_y=100, steps=1000, neighbor_order=2,
                                        fluctuation_amplitude=10.0))
CompuCellSetup.register_specs(CellTypePlugin("Condensing", "NonCondensing"))

volume = VolumePlugin()
volume.param_new("Condensing", target_volume=25, lambda_volume=2)
volume.param_new("NonCondensing", target_volume=25, lambda_volume=2)

contact = ContactPlugin(neighbor_order=2)
for t1, t2, energy in (("Medium", "Condensing", 16), ("Medium", "NonCondensing", 16),
                       ("Condensing", "Condensing", 2), ("Condensing", "NonCondensing", 11),
                       ("NonCondensing", "NonCondensing", 16)):
    contact.param_new(type_1=t1, type_2=t2, energy=energy)

blob = BlobInitializer()
blob.region_new(width=5, radius=20, center=(50, 50, 0), cell_types=["Condensing", "NonCondensing"])

CompuCellSetup.register_specs(volume, contact, NeighborTrackerPlugin(), blob)
CompuCellSetup.register_steppable(steppable=SortingMonitor(frequency=10))
CompuCellSetup.run()
