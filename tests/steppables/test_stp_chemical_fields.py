"""Chemical fields and Chemotaxis from steppables, as CompuCell3D's Python layer offers them:
``self.field.NAME`` (a numpy view of the engine's array: reads and writes, slices, no copy),
``CompuCell.getConcentrationField``, ``self.chemotaxisPlugin.addChemotaxisData`` — and where
DiffusionSolverFE runs in the MCS: after the sweep, before the Python steppables' step()
(a run-before-MCS steppable sees the field before it)."""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation
from steppables import RunBeforeMCSSteppableBasePy, SteppableBasePy, run_steppables

XML = """<CompuCell3D>
  <Potts><Dimensions x="16" y="12" z="1"/><Steps>4</Steps><Temperature>0</Temperature></Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1" Freeze=""/>
  </Plugin>
  <Plugin Name="Chemotaxis"><ChemicalField Name="FGF"><ChemotaxisByType Type="A" Lambda="2"/></ChemicalField>
  </Plugin>
  <Steppable Type="DiffusionSolverFE">
    <DiffusionField Name="FGF"><DiffusionData><DiffusionConstant>0</DiffusionConstant></DiffusionData>
      <SecretionData><Secretion Type="Medium">1</Secretion></SecretionData></DiffusionField>
    <DiffusionField Name="ATTR"><DiffusionData><DiffusionConstant>0.1</DiffusionConstant></DiffusionData>
    </DiffusionField>
  </Steppable>
</CompuCell3D>"""


def sim_for(version="4.8.0"):
    sim = Simulation(parse_xml_string(XML, None, "f.xml", cc3d_version=version), sampler="exact")
    sim.initialize()
    return sim


def test_field_views_cell_field_and_compucell_accessors():
    seen = {}

    class S(SteppableBasePy):
        def start(self):
            from cc3d.cpp import CompuCell
            fgf = self.field.FGF
            assert fgf.shape == (16, 12, 1) and fgf.dtype == np.float32
            assert np.shares_memory(fgf, self._session.sim.fields.storage)        # a view, no copy
            assert CompuCell.getConcentrationField(self.simulator, "FGF") is fgf
            assert CompuCell.getConcentrationField(self.simulator, "NOPE") is None
            assert CompuCell.getConcentrationFieldNames(self.simulator) == ["ATTR", "FGF"]
            with pytest.raises(KeyError, match="The requested field NOPE does not exist .fields: FGF, ATTR"):
                self.field.NOPE
            fgf[3, :, :] = 7.0                          # slice writes go to the engine's array
            fgf[4:6, 2:4, 0] = np.arange(4, dtype=np.float32).reshape(2, 2)
            seen["read"] = float(fgf[4, 3, 0])
            assert self.field.ATTR.get(type("P", (), {"x": 0, "y": 0, "z": 0})()) == 0.0
            assert self.raw_field.FGF is fgf and self.field.cell_field is self.cell_field

    from steppables.compat import aliases
    sim = sim_for()
    with aliases():
        run_steppables(sim, [S()], steps=1)
    assert seen["read"] == 1.0
    v = sim.fields.view("FGF")
    assert np.all(v[3] == 7.0) and v[5, 3, 0] == 3.0
    NX, NY, _ = sim.fields.padded_dims
    assert sim.fields.storage[sim.fields.index["FGF"], (3 + 1) + NX * (1 + NY)] == 7.0


def test_solver_runs_after_the_sweep_and_before_python_steps():
    log = []

    class Before(RunBeforeMCSSteppableBasePy):
        def step(self, mcs):
            log.append(("before", mcs, float(self.field.FGF[0, 0, 0])))

    class After(SteppableBasePy):
        def step(self, mcs):
            log.append(("after", mcs, float(self.field.FGF[0, 0, 0])))

    run_steppables(sim_for("4.8.0"), [After(), Before()], steps=4)
    # 4.7+: no sweep and no C++ steppable at MCS 0; Secretion 1 per solver step on Medium
    assert log == [("before", 0, 0.0), ("after", 0, 0.0), ("before", 1, 0.0), ("after", 1, 1.0),
                   ("before", 2, 1.0), ("after", 2, 2.0), ("before", 3, 2.0), ("after", 3, 3.0)]
    log.clear()
    run_steppables(sim_for("3.6.1"), [After()], steps=2)
    assert log == [("after", 0, 1.0), ("after", 1, 2.0)]               # before 4.7: a sweep (and solver) at MCS 0


def test_chemotaxis_data_from_a_steppable():
    out = {}

    class S(SteppableBasePy):
        def start(self):
            cell = self.new_cell(self.A)
            self.cell_field[4:7, 4:7, 0] = cell
            self.field.FGF[:, :, :] = np.arange(16, dtype=np.float32)[:, None, None]
            from cc3d.cpp import CompuCell
            assert CompuCell.getChemotaxisPlugin() is self.chemotaxisPlugin
            sim = self._session.sim
            tgt, src = int(sim.lattice.index(7, 5)), int(sim.lattice.index(6, 5))
            out["type"] = sim.delta_energy(tgt, cell.id, src=src)[1][0]
            cd = self.chemotaxisPlugin.addChemotaxisData(cell, "FGF")
            cd.setLambda(-3.0)
            cd.assignChemotactTowardsVectorTypes([self.MEDIUM])
            out["cell"] = sim.delta_energy(tgt, cell.id, src=src)[1][0]
            out["names"] = self.chemotaxisPlugin.getFieldNamesWithChemotaxisData(cell)
            out["same"] = self.chemotaxisPlugin.getChemotaxisData(cell, "FGF") is cd

    from steppables.compat import aliases
    with aliases():
        run_steppables(sim_for(), [S()], steps=1)
    assert out == {"type": (6 - 7) * 2.0, "cell": (6 - 7) * -3.0, "names": ["FGF"], "same": True}


def test_steering_the_solver():
    """get_xml_element on a DiffusionSolverFE constant: at the end of the MCS the solver re-reads
    its constants and re-scales them (CompuCell3D's update()); the concentrations stay."""
    xml = XML.replace("<DiffusionConstant>0.1</DiffusionConstant>", '<DiffusionConstant id="D">0.1</DiffusionConstant>')
    sim = Simulation(parse_xml_string(xml, None, "f.xml"), sampler="exact")
    sim.initialize()
    seen = []

    class S(SteppableBasePy):
        def step(self, mcs):
            info = self._session.sim.solvers[0].info()["ATTR"]
            seen.append((mcs, info["substeps"], float(self.field.FGF[0, 0, 0])))
            if mcs == 1:
                self.get_xml_element("D").cdata = 0.5

    run_steppables(sim, [S()], steps=3)
    assert seen == [(0, 1, 0.0), (1, 1, 1.0), (2, 3, 2.0)]
