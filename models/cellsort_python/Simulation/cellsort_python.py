"""Cell sorting driven entirely from Python (a CompuCell3D project; runs unchanged in cpm).

The model XML is built here with ElementCC3D (the project has no XMLScript); the cells
are made in CellSortInitializer.start() through cell_field slices.  A second steppable
records the mean number of unlike neighbours (the sorting order parameter) and the
return object CC3DCaller hands back.
"""
from cc3d import CompuCellSetup
from cc3d.core.XMLUtils import ElementCC3D

from cellsort_pythonSteppables import CellSortInitializer, SortingMonitor


def configure_simulation():
    root = ElementCC3D("CompuCell3D", {"Revision": "0", "Version": "4.8.0"})
    meta = root.ElementCC3D("Metadata")
    meta.ElementCC3D("NumberOfProcessors", {}, 1)

    potts = root.ElementCC3D("Potts")
    potts.ElementCC3D("Dimensions", {"x": 80, "y": 80, "z": 1})
    potts.ElementCC3D("Steps", {}, 1000)
    potts.ElementCC3D("Temperature", {"id": "temperature"}, 10.0)
    potts.ElementCC3D("NeighborOrder", {}, 2)
    potts.ElementCC3D("Boundary_x", {}, "NoFlux")
    potts.ElementCC3D("Boundary_y", {}, "NoFlux")

    ct = root.ElementCC3D("Plugin", {"Name": "CellType"})
    ct.ElementCC3D("CellType", {"TypeId": 0, "TypeName": "Medium"})
    ct.ElementCC3D("CellType", {"TypeId": 1, "TypeName": "Condensing"})
    ct.ElementCC3D("CellType", {"TypeId": 2, "TypeName": "NonCondensing"})

    vol = root.ElementCC3D("Plugin", {"Name": "Volume"})
    vol.ElementCC3D("TargetVolume", {"id": "target_volume"}, 25)
    vol.ElementCC3D("LambdaVolume", {}, 2.0)

    contact = root.ElementCC3D("Plugin", {"Name": "Contact"})
    for t1, t2, e in (("Medium", "Medium", 0), ("NonCondensing", "NonCondensing", 16),
                      ("Condensing", "Condensing", 2), ("NonCondensing", "Condensing", 11),
                      ("NonCondensing", "Medium", 16), ("Condensing", "Medium", 16)):
        contact.ElementCC3D("Energy", {"Type1": t1, "Type2": t2}, e)
    contact.ElementCC3D("NeighborOrder", {}, 2)

    root.ElementCC3D("Plugin", {"Name": "NeighborTracker"})
    CompuCellSetup.setSimulationXMLDescription(root)


configure_simulation()
CompuCellSetup.register_steppable(steppable=CellSortInitializer(frequency=1))
CompuCellSetup.register_steppable(steppable=SortingMonitor(frequency=50))
CompuCellSetup.run()
