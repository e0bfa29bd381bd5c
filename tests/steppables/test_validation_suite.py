"""cc3d.core.Validation.PDESuiteTest (steppables/validation.py): the PDE test suite's steppable
measures what CompuCell3D's does: the largest relative error of each solver field against the
analytic solution (sign kept), the error fields, and the largest relative difference between
solvers, printed as CompuCell3D prints them."""
import math

import numpy as np

from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation
from steppables import run_steppables
from steppables.compat import aliases

NX = 40
XML = f"""<CompuCell3D>
  <Potts><Dimensions x="{NX}" y="3" z="1"/><Steps>11</Steps><Temperature>0</Temperature>
    <Boundary_x>Periodic</Boundary_x></Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/></Plugin>
  <Steppable Type="DiffusionSolverFE">
    <DiffusionField Name="A"><DiffusionData><DiffusionConstant>0.1</DiffusionConstant></DiffusionData></DiffusionField>
    <DiffusionField Name="B"><DiffusionData><DiffusionConstant>0.05</DiffusionConstant></DiffusionData></DiffusionField>
  </Steppable>
</CompuCell3D>"""


def _run(capsys):
    from cc3d.core.Validation.PDESuiteTest import PDESuiteTestSteppable

    class Sine(PDESuiteTestSteppable):
        def __init__(self):
            super().__init__(frequency=10)
            self.error_contours = True
            self.fields_list_names = ["A", "B"]
            self.load_transient_sine_coeffs(_dir="x", _diff_coeff=0.1, _mean_val=1.0, _ampl_val=0.5, _wave_num=1)
            self.load_inits()

        def start(self):
            PDESuiteTestSteppable.start(self)
            for x, y, z in self.every_pixel():
                self.field.A[x, y, z] = self.field.B[x, y, z] = self.analytic_lambda(x, y, z, 0)

        def step(self, mcs):
            PDESuiteTestSteppable.step(self, mcs)
            seen[mcs] = dict(err={k: v for k, v in self.max_error_dict.items()},
                             diff={k: dict(v) for k, v in self.max_diff_dict.items()},
                             a=np.array(self.field.A, dtype=np.float64), b=np.array(self.field.B, dtype=np.float64),
                             sol=np.array(self.analytic_sol, dtype=np.float64),
                             err_a=np.array(self.field.err_A, dtype=np.float64),
                             solver_steps=self._session.sim.solvers[0].steps)

    seen = {}
    sim = Simulation(parse_xml_string(XML, None, "v.xml"), sampler="boundary")
    sim.initialize()
    run_steppables(sim, [Sine()], steps=11)
    return seen, capsys.readouterr().out


def _extreme(v):
    i = int(np.argmax(np.abs(v)))          # first of largest magnitude in x, y, z order
    return float(v.flat[i])


def test_errors_differences_and_reports(capsys):
    with aliases():
        seen, out = _run(capsys)
    assert sorted(seen) == [0, 10]
    k = 2 * math.pi / NX
    x = np.arange(NX, dtype=np.float64)[:, None, None]
    for mcs, s in seen.items():
        # the analytic field is the continuous solution at t = mcs (float32 storage)
        exact = 1.0 + 0.5 * math.exp(-0.1 * mcs * k * k) * np.sin(k * x) * np.ones((1, 3, 1))
        assert np.allclose(s["sol"], exact.astype(np.float32), rtol=0, atol=0)
        err = (s["a"] - s["sol"]) / s["sol"]
        assert s["err"]["A"] == _extreme(err) and s["err"]["B"] == _extreme((s["b"] - s["sol"]) / s["sol"])
        assert np.allclose(s["err_a"], err.astype(np.float32), rtol=0, atol=0)
        assert s["diff"]["A"]["B"] == _extreme((s["b"] - s["a"]) / s["a"])
        assert s["diff"]["B"]["analytic"] == _extreme((s["sol"] - s["b"]) / s["b"])
        # after n explicit steps the sine mode has decayed by (1 - 0.1 (2 - 2 cos k))^n (exact for the
        # stencil); float32 storage adds < 1e-6
        n = s["solver_steps"]
        assert n == mcs            # 4.8 semantics: no sweep and no solver step at MCS 0
        fe = 1.0 + 0.5 * (1 - 0.1 * (2 - 2 * math.cos(k))) ** n * np.sin(k * x)
        assert np.max(np.abs(s["a"][:, :1, :] - fe)) < 1e-6
    assert "Error report (analytic): Step 10\n\t A :  " in out
    assert "Difference report: Step 0\n\tSolver:  A\n\t\tSolver B: " in out and "\t\tAnalytic: " in out


def test_sanity_checker_rejects_bad_identifiers():
    import pytest
    with aliases():
        from cc3d.core.Validation.sanity_checkers import validate_cc3d_entity_identifier
        validate_cc3d_entity_identifier("Field_1", "field")
        for bad, why in (("1abc", "must start with a letter"), ("a b", "Invalid character"), ("  ", "whitespaces")):
            with pytest.raises(AttributeError, match=why):
                validate_cc3d_entity_identifier(bad, "field")
