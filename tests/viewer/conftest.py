"""Small recorded runs shared by the viewer tests: a 2D run (32x24, two cell types, a secreted and
decaying field F) and a 3D run (14x12x10, the same model), each with frames every 3 MCS over 10
MCS (frames at 3, 6, 9 and the final 10), plus the simulation's own state at the end."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cpm import api

ROOT = Path(__file__).resolve().parents[2]


def model_xml(dims, width):
    nx, ny, nz = dims
    return f"""<CompuCell3D>
 <Potts><Dimensions x="{nx}" y="{ny}" z="{nz}"/><Steps>10</Steps><Temperature>10</Temperature>
  <NeighborOrder>2</NeighborOrder><RandomSeed>7</RandomSeed></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/>
  <CellType TypeId="2" TypeName="B"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>{width ** (3 if nz > 1 else 2)}</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
 <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="A" Type2="A">4</Energy>
  <Energy Type1="B" Type2="B">4</Energy><Energy Type1="A" Type2="B">12</Energy>
  <Energy Type1="A" Type2="Medium">10</Energy><Energy Type1="B" Type2="Medium">10</Energy>
  <NeighborOrder>2</NeighborOrder></Plugin>
 <Steppable Type="DiffusionSolverFE"><DiffusionField Name="F"><DiffusionData><FieldName>F</FieldName>
  <DiffusionConstant>0.1</DiffusionConstant><DecayConstant>0.01</DecayConstant></DiffusionData>
  <SecretionData><Secretion Type="A">0.5</Secretion></SecretionData></DiffusionField></Steppable>
 <Steppable Type="UniformInitializer"><Region><BoxMin x="2" y="2" z="{2 if nz > 1 else 0}"/>
  <BoxMax x="{nx - 2}" y="{ny - 2}" z="{nz - 2 if nz > 1 else 1}"/><Gap>0</Gap><Width>{width}</Width>
  <Types>A,B</Types></Region></Steppable>
</CompuCell3D>"""


class Run:
    """A recorded run folder and the simulation that wrote it (state after the last MCS)."""

    def __init__(self, out, sim):
        self.out = Path(out)
        self.sim = sim
        self.final_ids = np.asarray(sim.lattice.grid).copy()
        self.final_field = np.asarray(sim.fields.view("F")).copy()
        self.final_rows = sim.cell_table_rows()


def record(tmp, dims, width, every=3, steps=10):
    path = tmp / "model.xml"
    path.write_text(model_xml(dims, width))
    sim = api.simulation(str(path), seed=7)
    result = api.run(sim, steps=steps, out=str(tmp / "run"), snapshot_every=every)
    api.write_outputs(sim, result, str(tmp / "run"))
    return Run(tmp / "run", sim)


@pytest.fixture(scope="session")
def run2d(tmp_path_factory):
    return record(tmp_path_factory.mktemp("run2d"), (32, 24, 1), 4)


@pytest.fixture(scope="session")
def run3d(tmp_path_factory):
    return record(tmp_path_factory.mktemp("run3d"), (14, 12, 10), 3)


def cpm(*args):
    return subprocess.run([sys.executable, "-m", "cpm.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT)


def fnv(values) -> int:
    """FNV-1a 32 over the values as little-endian uint32 (the page's cpmView.digests())."""
    h = 2166136261
    for b in np.ascontiguousarray(values, dtype="<u4").tobytes():
        h = ((h ^ b) * 16777619) & 0xFFFFFFFF
    return h
