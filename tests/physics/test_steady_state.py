"""SteadyStateDiffusionSolver(2D) (cpm/pde/steady_state.py): the discrete Helmholtz problem
CompuCell3D hands to FISHPACK (grid spacing N/(N-1), periodic ring of N-1 points, mirror ghosts
for ConstantDerivative), solved exactly: a uniform source between two ConstantValue planes
gives the discrete (= continuous) parabola, every boundary combination leaves a residual at
rounding level in 2D and 3D, and a secreting cell's steady state with decay balances the total."""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.pde.steady_state import solve_helmholtz, unknowns
from cpm.simulation import Simulation


def _residual(u, F, modes, bd, lam):
    """FISHPACK's equation at every unknown, written out with explicit ghosts."""
    dims = u.shape
    worst = 0.0
    for p in np.ndindex(*[len(unknowns(m, n)) for m, n in zip(modes, dims)]):
        idx = tuple(unknowns(m, n)[i] for m, n, i in zip(modes, dims, p))
        tot = lam * u[idx]
        for a, (m, n) in enumerate(zip(modes, dims)):
            h = n / (n - 1)

            def at(t):
                q = list(idx)
                if m == 0:
                    q[a] = t % (n - 1)
                    return u[tuple(q)]
                if t < 0:
                    q[a] = 1
                    return u[tuple(q)] - 2 * h * bd[a][0]
                if t > n - 1:
                    q[a] = n - 2
                    return u[tuple(q)] + 2 * h * bd[a][1]
                q[a] = t
                return u[tuple(q)]
            tot += (at(idx[a] - 1) - 2 * u[idx] + at(idx[a] + 1)) / (h * h)
        worst = max(worst, abs(tot - F[idx]))
    return worst


def test_uniform_source_between_constant_values_is_the_parabola():
    n, s = 12, 0.7
    h = n / (n - 1)
    x = np.arange(n) * h
    F = np.full((n, 5), -s)
    F[0], F[-1] = 0.0, 2.0                           # the ConstantValue ends
    u = solve_helmholtz(F, [1, 0], [(0, 0), (0, 0)], 0.0)
    L = (n - 1) * h                                  # the second difference of a parabola is exact
    want = s / 2 * x * (L - x) + 2.0 * x / L
    assert np.allclose(u, want[:, None], rtol=0, atol=1e-12)


@pytest.mark.parametrize("modes", [[0, 3, 2], [4, 1, 3], [2, 0, 4], [3, 3, 3]])
def test_every_boundary_combination_solves_the_discrete_equation_3d(modes):
    rng = np.random.default_rng(7)
    dims = (7, 6, 5)
    F = rng.normal(size=dims)
    bd = [(0.3, -0.2), (0.1, 0.5), (-0.4, 0.2)]
    u = solve_helmholtz(F, modes, bd, -0.3)
    assert _residual(u, F, modes, bd, -0.3) < 1e-12


def test_periodic_end_repeats_the_first_point_and_singular_problem_drops_its_mean():
    F = np.random.default_rng(3).normal(size=(9, 8))
    u = solve_helmholtz(F, [0, 3], [(0, 0), (0, 0)], 0.0)
    assert np.array_equal(u[-1], u[0])
    # lam = 0 with no fixed value: only F minus its (FISHPACK-weighted) mean is solvable
    w = np.ones(8)
    w[[0, -1]] = 0.5                                 # the mirror rows weigh the end points half
    mean = (F[:-1] * w).sum() / (8 * w.sum())
    assert _residual(u, F - mean, [0, 3], [(0, 0), (0, 0)], 0.0) < 1e-10


def test_secreting_cell_with_decay_balances_in_total():
    xml = """<CompuCell3D>
      <Potts><Dimensions x="16" y="14" z="1"/><Steps>1</Steps><Temperature>0</Temperature></Potts>
      <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
      <Steppable Type="SteadyStateDiffusionSolver2D"><DiffusionField Name="S">
        <DiffusionData><DiffusionConstant>0.5</DiffusionConstant><DecayConstant>0.02</DecayConstant></DiffusionData>
        <SecretionData><Secretion Type="A">2</Secretion></SecretionData></DiffusionField></Steppable>
      <Steppable Type="UniformInitializer"><Region><BoxMin x="5" y="5" z="0"/><BoxMax x="8" y="8" z="1"/>
        <Gap>0</Gap><Width>3</Width><Types>A</Types></Region></Steppable>
    </CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml, None, "ss.xml"), sampler="boundary")
    sim.initialize()
    s = sim.solvers[0]
    s.step(0)
    u = sim.fields.view("S")[:, :, 0].astype(np.float64)
    # periodic ring of 15 x 13 points (h = 16/15, 14/13): D sum Lap_h u = k sum u - 2 * 9 sites
    ring = u[:-1, :-1]
    assert ring.sum() * 0.02 == pytest.approx(2 * 9, rel=1e-5)          # float32 storage of ~200 values
    assert np.array_equal(u[-1], u[0]) and np.array_equal(u[:, -1], u[:, 0])
    assert u[6, 6] == u.max()
