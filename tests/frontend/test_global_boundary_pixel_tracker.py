"""GlobalBoundaryPixelTracker: parsed (NeighborOrder, Depth winning as in CompuCell3D) and without
effect on a run with the default Metropolis algorithm (CompuCell3D's set is read only by
BoundaryWalker: cpm/model/plugins/global_boundary_pixel_tracker.py), which stays not implemented."""
import numpy as np
import pytest

from cc3dml import ModelErrors, parse_xml_string
from cpm.simulation import Simulation

XML = """<CompuCell3D><Potts><Dimensions x="24" y="24" z="1"/><Temperature>8</Temperature>
<NeighborOrder>2</NeighborOrder>{algo}</Potts>
<Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>
<Plugin Name="Volume"><TargetVolume>20</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
<Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="A" Type2="Medium">6</Energy>
<Energy Type1="A" Type2="A">3</Energy><NeighborOrder>2</NeighborOrder></Plugin>
{tracker}
<Steppable Type="BlobInitializer"><Region><Center x="12" y="12" z="0"/><Radius>7</Radius><Gap>0</Gap>
<Width>4</Width><Types>A</Types></Region></Steppable></CompuCell3D>"""


def _model(tracker="", algo=""):
    return parse_xml_string(XML.format(tracker=tracker, algo=algo))


def test_parameters():
    p = _model('<Plugin Name="GlobalBoundaryPixelTracker"><NeighborOrder>2</NeighborOrder></Plugin>')
    assert p.plugin("GlobalBoundaryPixelTracker").params.neighbor_order == 2
    p = _model('<Plugin Name="GlobalBoundaryPixelTracker"><Depth>1.1</Depth></Plugin>')
    assert p.plugin("GlobalBoundaryPixelTracker").params.neighbor_order == 1
    assert _model('<Plugin Name="GlobalBoundaryPixelTracker"/>').plugin("GlobalBoundaryPixelTracker").params.neighbor_order == 1


def test_a_run_is_the_same_with_and_without_it():
    fields = []
    for tracker in ("", '<Plugin Name="GlobalBoundaryPixelTracker"><NeighborOrder>2</NeighborOrder></Plugin>'):
        sim = Simulation(_model(tracker), sampler="exact", seed=4)
        sim.initialize()
        sim.sweeps(3)
        fields.append(sim.lattice.field.copy())
    assert np.array_equal(fields[0], fields[1]) and fields[0].any()


def test_boundary_walker_is_still_reported_not_implemented():
    with pytest.raises(ModelErrors) as e:
        _model('<Plugin Name="GlobalBoundaryPixelTracker"/>',
               "<MetropolisAlgorithm>BoundaryWalker</MetropolisAlgorithm>")
    assert any("BoundaryWalker" in n for n in e.value.not_implemented)
