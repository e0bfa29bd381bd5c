"""ReactionDiffusionSolverFVM (cpm/pde/fvm.py) against what its discretisation must conserve or
reach exactly: mass with no-flux boundaries (2D and 3D, constant and permeable interfaces), the
forward-Euler decay of a Neumann eigenmode (lengths, time units), the linear steady state between
two ConstantValue planes, reactions in muParser (decay, source, t), and the steady state of a
point source against a direct solve of the same finite-volume equations."""
import math

import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation


def _sim(dims, solver, types="", initializer=""):
    nx, ny, nz = dims
    xml = f"""<CompuCell3D>
      <Potts><Dimensions x="{nx}" y="{ny}" z="{nz}"/><Steps>1</Steps><Temperature>0</Temperature></Potts>
      <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>{types}
      </Plugin>
      <Steppable Type="ReactionDiffusionSolverFVM">{solver}</Steppable>{initializer}
    </CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml, None, "fvm.xml"), sampler="boundary")
    sim.initialize()
    return sim, sim.solvers[0]


def _field(name, data, bc="", reaction=""):
    return (f'<DiffusionField Name="{name}"><DiffusionData>{data}</DiffusionData>'
            f'{reaction}<BoundaryConditions>{bc}</BoundaryConditions></DiffusionField>')


@pytest.mark.parametrize("dims", [(12, 9, 1), (6, 5, 4)])
def test_no_flux_boundaries_conserve_mass(dims):
    sim, s = _sim(dims, "<AutoTimeSubStep/><DeltaT>7</DeltaT>" + _field(
        "C", "<DiffusionConstant>0.4</DiffusionConstant><InitialConcentrationExpression>x*y+z</InitialConcentrationExpression>"))
    m0 = s.conc[0].sum()
    for k in range(5):
        s.step(k)
    # double sums of an antisymmetric flux: only rounding (1e-13 relative per step)
    assert abs(s.conc[0].sum() - m0) < 1e-12 * m0
    assert s.conc[0].std() < 0.5 * np.std(s.conc[0] * 0 + np.arange(s.n))   # it did diffuse
    assert np.array_equal(sim.fields.view("C").ravel(order="F"), s.conc[0].astype(np.float32))


def test_permeable_interfaces_conserve_mass_with_bias():
    init = """<Steppable Type="UniformInitializer"><Region><BoxMin x="3" y="2" z="0"/><BoxMax x="9" y="7" z="1"/>
              <Gap>0</Gap><Width>3</Width><Types>A</Types></Region></Steppable>"""
    data = ("<DiffusionConstant>0.2</DiffusionConstant><SimplePermInt/>"
            '<PermIntCoefficient Type1="A" Type2="Medium">0.05</PermIntCoefficient>'
            '<PermIntCoefficient Type1="A" Type2="A">0.1</PermIntCoefficient>'
            '<PermIntBias Type1="A" Type2="Medium">0.25</PermIntBias>'
            "<InitialConcentrationExpression>1</InitialConcentrationExpression>")
    sim, s = _sim((12, 10, 1), "<AutoTimeSubStep/><DeltaT>3</DeltaT>" + _field("C", data), initializer=init)
    m0 = s.conc[0].sum()
    for k in range(6):
        s.step(k)
    c = s.conc[0].reshape(12, 10, order="F")
    assert abs(s.conc[0].sum() - m0) < 1e-12 * m0
    # the bias 1/4 on the cells' side of the membrane drives mass into the cells
    inside = sim.lattice.field.reshape(12, 10, order="F") > 0
    assert c[inside].mean() > 1.0 > c[~inside].mean()


# dt D 8 / L^2 < 2: every mode of the explicit step stays stable (rounding noise does not grow)
@pytest.mark.parametrize("length,unit,scale,dt", [(1.0, "s", 1.0, 0.5), (2.0, "min", 60.0, 0.02)])
def test_neumann_eigenmode_decays_by_the_forward_euler_factor(length, unit, scale, dt):
    n, D = 16, 0.3
    sim, s = _sim((n, 3, 1), f'<DeltaT unit="{unit}">{dt}</DeltaT><DeltaX>{length}</DeltaX>' + _field(
        "C", f"<DiffusionConstant>{D}</DiffusionConstant>"
             f"<InitialConcentrationExpression>1+0.5*cos(_pi*(x+0.5)/{n})</InitialConcentrationExpression>"))
    steps = 7
    for k in range(steps):
        s.step(k)
    lam = D * (2 - 2 * math.cos(math.pi / n)) / float(np.float32(length)) ** 2   # FV Laplacian eigenvalue
    step = float(np.float32(dt)) * float(np.float32(scale))
    x = np.arange(n)
    want = 1 + 0.5 * (1 - step * lam) ** steps * np.cos(np.pi * (x + 0.5) / n)
    got = s.conc[0].reshape(n, 3, order="F")
    assert np.allclose(got, want[:, None], rtol=0, atol=1e-12)
    assert s.phys_time == pytest.approx(steps * step)


def test_two_constant_values_give_the_half_cell_linear_profile():
    n = 10
    bc = ('<Plane Axis="X"><ConstantValue PlanePosition="Min" Value="0"/>'
          '<ConstantValue PlanePosition="Max" Value="1"/></Plane>')
    sim, s = _sim((n, 3, 1), "<AutoTimeSubStep/><DeltaT>60</DeltaT>" + _field(
        "C", "<DiffusionConstant>0.5</DiffusionConstant>", bc))
    for k in range(20):             # 1200 s: the slowest mode (rate 0.049/s) has decayed by e^-59
        s.step(k)
    want = (np.arange(n) + 0.5) / n   # the faces at -1/2 and n - 1/2 hold 0 and 1
    assert np.allclose(s.conc[0].reshape(n, 3, order="F"), want[:, None], rtol=0, atol=1e-12)


def test_reactions_multiplier_independent_and_time():
    sim, s = _sim((4, 3, 1), "<DeltaT>0.25</DeltaT>" + _field(
        "U", "<DiffusionConstant>0.1</DiffusionConstant><InitialConcentrationExpression>2</InitialConcentrationExpression>",
        reaction="<ReactionData><ExpressionSymbol>u</ExpressionSymbol><ExpressionMult>-0.5</ExpressionMult>"
                 "<ExpressionIndep>0.1+t</ExpressionIndep></ReactionData>")
        + _field("V", "<DiffusionConstant>0</DiffusionConstant>",
                 reaction="<ReactionData><ExpressionIndep>u*u</ExpressionIndep></ReactionData>"))
    u, v, t = 2.0, 0.0, 0.0
    for k in range(4):
        s.step(k)
        u, v, t = u + 0.25 * (-0.5 * u + 0.1 + t), v + 0.25 * u * u, t + 0.25   # uniform: no diffusion
    assert np.allclose(s.conc[0], u, rtol=1e-14) and np.allclose(s.conc[1], v, rtol=1e-14)


def test_point_source_steady_state_equals_the_direct_solve():
    n, D, k = 9, 0.4, 0.05
    src = "(x==4)*(y==3)"
    sim, s = _sim((n, n, 1), "<AutoTimeSubStep/><DeltaT>100</DeltaT>" + _field(
        "C", f"<DiffusionConstant>{D}</DiffusionConstant>",
        reaction=f"<ReactionData><ExpressionMult>-{k}</ExpressionMult><ExpressionIndep>{src}</ExpressionIndep>"
                 "</ReactionData>"))
    for j in range(10):             # 1000 s; slowest rate k = 0.05/s: e^-50
        s.step(j)
    # the same equations, D (sum of neighbours - own) - k c + source = 0, no-flux edges
    A = np.zeros((n * n, n * n))
    b = np.zeros(n * n)
    for y in range(n):
        for x in range(n):
            p = x + n * y
            A[p, p] -= k
            for xx, yy in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                if 0 <= xx < n and 0 <= yy < n:
                    A[p, p] -= D
                    A[p, xx + n * yy] += D
    b[4 + n * 3] = -1.0
    want = np.linalg.solve(A, b)
    assert np.allclose(s.conc[0], want, rtol=1e-9, atol=0)
    assert s.conc[0].sum() == pytest.approx(1 / k, rel=1e-9)     # source = decay in total


def test_python_writes_and_the_diffusivity_field_in_medium():
    sim, s = _sim((8, 4, 1), "<DeltaT>1</DeltaT>" + _field("C", "<DiffusivityFieldInMedium/>"))
    assert sim.fields.names == ["C", "CDiff"]
    c = sim.fields.view("C")
    c[3, :, 0] = 1.0                     # a steppable's write is read before the next step
    s.step(0)
    assert np.allclose(s.conc[0].reshape(8, 4, order="F")[3], 1.0)      # diffusivity field still 0
    sim.fields.view("CDiff")[:, :, :] = 0.1
    s.step(1)
    got = s.conc[0].reshape(8, 4, order="F")[:, 0]
    assert np.allclose(got[2:5], [0.1, 0.8, 0.1], rtol=0, atol=1e-7)   # one explicit step of D = 0.1
