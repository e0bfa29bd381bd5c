"""ReactionDiffusionSolverFE (CompuCell3D's explicit reaction-diffusion scheme).

Tolerances (derived, float32 fields, double reaction terms):
* pure diffusion against DiffusionSolverFE: on a square lattice both solvers compute
  ``D0 (Σ c_n − N c0) + (1 − k0) c0`` with the same float32 operations in the same order; they
  differ only in where a ConstantValue / ConstantDerivative neighbour comes from (DiffusionSolverFE
  adds the double value to the float sum and rounds once; ReactionDiffusionSolverFE reads a float
  ghost).  For a ConstantValue that is a float the two round identically, and for zero-flux or
  periodic boundaries there is nothing to differ: bit for bit.  A ConstantDerivative v ≠ 0 rounds the
  ghost c0 ∓ v first: ≤ ½ ulp of the ghost, times D0 < 1/4, plus at most one ulp more in the
  site's final rounding, per step; the scheme (weights ≥ 0 summing to 1) does not amplify
  differences in max norm, so after t steps |Δ| ≤ t · 2 · 2^-24 · max|c|.
* linear growth ``r F`` alone (sites with D = 0): each sub-step is u = fl(c + dt·r·c) (one float
  rounding of a double value), so F = F0 (1 + r/n)^(n t) up to n·t·2^-24 relative; forward Euler's
  own error ln(e^{rt}/(1 + r/n)^{nt}) = r²t/(2n) + O(n^-2) halves when n doubles.
* logistic F(1 − F): the same recurrence replayed in numpy (double term, float32 store) must
  agree bit for bit.
* u' = −k u v, v' = +k u v with diffusion: u + v is conserved up to the float rounding of each
  field's update, ≤ 5 operations · 2^-24 relative per site per sub-step (as DiffusionSolverFE's
  mass bound), so |Δ(Σ u + v)| ≤ n t · 5 · 2^-24 · Σ(u + v).
"""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation

EPS32 = 2.0 ** -24
TYPES = """<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>
    <CellType TypeName="W" TypeId="2"/></Plugin>"""


def field_xml(name, data="", secretion="", bc=""):
    sec = f"<SecretionData>{secretion}</SecretionData>" if secretion else ""
    bcs = f"<BoundaryConditions>{bc}</BoundaryConditions>" if bc else ""
    return (f'<DiffusionField Name="{name}"><DiffusionData><FieldName>{name}</FieldName>{data}</DiffusionData>'
            f'{sec}{bcs}</DiffusionField>')


def build(solver, fields, dims=(20, 20, 1), boundary=""):
    xml = f"""<CompuCell3D>
  <Potts><Dimensions x="{dims[0]}" y="{dims[1]}" z="{dims[2]}"/><Steps>1</Steps><Temperature>10</Temperature>
         {boundary}</Potts>
  {TYPES}
  <Steppable Type="{solver}">{''.join(fields)}</Steppable>
</CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml, None, "rd.xml"), sampler="exact")
    sim.initialize()
    return sim


def box(sim, type_name, lo, hi):
    c = sim.create_cell(sim.type_ids[type_name])
    sim.set_pixels(sim.lattice.box_indices(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]), c)
    return c


def run(sim, n):
    for m in range(n):
        sim.solvers[0].step(m)


# ------------------------------------------------------------------ pure diffusion = DiffusionSolverFE
CASES = {
    "noflux-variable": ("<DiffusionConstant>0.2</DiffusionConstant><DecayConstant>0.01</DecayConstant>"
                        '<DiffusionCoefficient CellType="A">0.05</DiffusionCoefficient>'
                        '<DiffusionCoefficient CellType="W">0</DiffusionCoefficient>', "", (30, 24, 1), "", 0),
    "periodic-substeps": ("<DiffusionConstant>0.5</DiffusionConstant>", "", (26, 22, 1),
                          "<Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y>", 0),
    "constant-value": ("<DiffusionConstant>0.2</DiffusionConstant>",
                       '<Plane Axis="X"><ConstantValue PlanePosition="Min" Value="1"/>'
                       '<ConstantValue PlanePosition="Max" Value="0.5"/></Plane>'
                       '<Plane Axis="Y"><ConstantDerivative PlanePosition="Min" Value="0"/>'
                       '<ConstantDerivative PlanePosition="Max" Value="0"/></Plane>', (24, 20, 1), "", 0),
    "3d": ("<DiffusionConstant>0.1</DiffusionConstant>"
           '<DiffusionCoefficient CellType="W">0</DiffusionCoefficient>', "", (14, 12, 10), "", 0),
    "derivative": ("<DiffusionConstant>0.2</DiffusionConstant>",
                   '<Plane Axis="X"><ConstantDerivative PlanePosition="Min" Value="0.1"/>'
                   '<ConstantDerivative PlanePosition="Max" Value="-0.05"/></Plane>'
                   '<Plane Axis="Y"><Periodic/></Plane>', (24, 20, 1), "", 1),
}


@pytest.mark.parametrize("case", list(CASES))
def test_pure_diffusion_equals_diffusion_solver_fe(case):
    data, bc, dims, boundary, tolerant = CASES[case]
    rs = np.random.RandomState(7)
    start = rs.uniform(0, 1, dims).astype(np.float32)
    out = []
    for solver in ("DiffusionSolverFE", "ReactionDiffusionSolverFE"):
        sim = build(solver, [field_xml("F", data, bc=bc)], dims, boundary)
        box(sim, "A", (2, 2, 0), (8, 7, dims[2] - 1))
        box(sim, "W", (11, 0, 0), (12, 9, dims[2] - 1))
        sim.fields.view("F")[:] = start
        run(sim, 25)
        out.append(np.array(sim.fields.view("F")))
        if solver == "ReactionDiffusionSolverFE":
            assert sim.solvers[0].info()["F"]["reaction"] is None
    fe, rd = out
    assert np.abs(rd - start).max() > 1e-3                     # it did diffuse
    if not tolerant:
        np.testing.assert_array_equal(rd, fe)
    else:
        tol = 25 * 2 * EPS32 * float(np.abs(fe).max())
        assert np.abs(rd - fe).max() <= tol


# ------------------------------------------------------------------ reactions against exact solutions
def _uniform_reaction(term, D_medium, dims=(6, 5, 1), start=0.5):
    """Every site of type A (D = 0 there): the reaction alone; Medium's D sets the sub-steps."""
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("F", f"<DiffusionConstant>{D_medium}</DiffusionConstant>"
                                '<DiffusionCoefficient CellType="A">0</DiffusionCoefficient>'
                                f"<AdditionalTerm>{term}</AdditionalTerm>")], dims)
    box(sim, "A", (0, 0, 0), (dims[0] - 1, dims[1] - 1, 0))
    sim.fields.view("F")[:] = start
    return sim


@pytest.mark.parametrize("D,n", [(0.1, 1), (0.4, 2), (0.9, 4)])
def test_linear_growth_and_substeps(D, n):
    r, t = 0.05, 40
    sim = _uniform_reaction(f"{r}*F", D)
    assert sim.solvers[0].info()["F"]["substeps"] == n
    run(sim, t)
    f = np.asarray(sim.fields.view("F"), dtype=np.float64)
    discrete = 0.5 * (1 + float(np.float32(1.0 / n)) * r) ** (n * t)
    assert np.allclose(f, discrete, rtol=n * t * EPS32 * 2, atol=0)
    # forward Euler's error against e^{rt}: r²t/(2n) relative, to O(n^-2)
    err = np.log(0.5 * np.exp(r * t) / f[0, 0, 0])
    assert abs(err - r * r * t / (2 * n)) <= r ** 3 * t / n ** 2


def test_logistic_replayed_bit_for_bit():
    sim = _uniform_reaction("F*(1-F)", 0.5, start=0.01)                 # n = 3
    n, t = 3, 30
    run(sim, t)
    dt = np.float64(np.float32(1.0 / n))
    c = np.float32(0.01)
    for _ in range(n * t):
        c64 = np.float64(c)
        c = np.float32(c64 + dt * (c64 * (1 - c64)))
    np.testing.assert_array_equal(np.asarray(sim.fields.view("F")), np.full((6, 5, 1), c, dtype=np.float32))
    exact = 1.0 / (1.0 + (1 / 0.01 - 1) * np.exp(-t))
    assert abs(float(c) - exact) < 0.05                                  # Euler with h = 1/3: close to it


def test_celltype_coordinates_and_conditional_variables():
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("F", "<DiffusionConstant>0.1</DiffusionConstant>"
                                '<DiffusionCoefficient CellType="A">0</DiffusionCoefficient>'
                                '<DiffusionCoefficient CellType="Medium">0</DiffusionCoefficient>'
                                "<AdditionalTerm><![CDATA[ x + 10*y + (CellType == 1 ? 100 : 0) ]]></AdditionalTerm>")],
                (7, 6, 1))
    box(sim, "A", (0, 0, 0), (2, 5, 0))
    run(sim, 1)
    x, y = np.indices((7, 6))
    want = (x + 10 * y + np.where(x <= 2, 100, 0)).astype(np.float32)
    np.testing.assert_array_equal(sim.fields.view("F")[:, :, 0], want)


def test_two_fields_update_together_from_old_values():
    """u' = −v, v' = u (a rotation): CompuCell3D reads every field's old value, so one sub-step is
    (u − dt v, v + dt u), not the Gauss-Seidel (u − dt v, v + dt (u − dt v))."""
    nodiff = '<DiffusionCoefficient CellType="A">0</DiffusionCoefficient>'
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("u", f"<DiffusionConstant>0.1</DiffusionConstant>{nodiff}<AdditionalTerm>-v</AdditionalTerm>"),
                 field_xml("v", f"<DiffusionConstant>0.1</DiffusionConstant>{nodiff}<AdditionalTerm>u</AdditionalTerm>")],
                (4, 4, 1))
    box(sim, "A", (0, 0, 0), (3, 3, 0))
    sim.fields.view("u")[:] = 1.0
    sim.fields.view("v")[:] = 0.0
    run(sim, 1)
    assert np.all(sim.fields.view("u") == 1.0) and np.all(sim.fields.view("v") == 1.0)
    run(sim, 1)
    assert np.all(sim.fields.view("u") == 0.0) and np.all(sim.fields.view("v") == 2.0)


def test_coupled_reaction_with_diffusion_conserves_u_plus_v():
    k = 0.3
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("u", f"<DiffusionConstant>0.2</DiffusionConstant><AdditionalTerm>-{k}*u*v</AdditionalTerm>"),
                 field_xml("v", f"<DiffusionConstant>0.35</DiffusionConstant><AdditionalTerm>{k}*u*v</AdditionalTerm>")],
                (24, 20, 1))
    n = sim.solvers[0].info()["u"]["substeps"]
    assert n == 2 and sim.solvers[0].info()["v"]["substeps"] == 2      # the solver's largest count, for all
    rs = np.random.RandomState(3)
    u, v = sim.fields.view("u"), sim.fields.view("v")
    u[:] = rs.uniform(0.5, 1.5, u.shape).astype(np.float32)
    v[:] = rs.uniform(0.0, 0.2, v.shape).astype(np.float32)
    total0 = float(np.sum(u, dtype=np.float64) + np.sum(v, dtype=np.float64))
    u0 = float(np.sum(u, dtype=np.float64))
    t = 40
    run(sim, t)
    total = float(np.sum(u, dtype=np.float64) + np.sum(v, dtype=np.float64))
    assert abs(total - total0) <= n * t * 5 * EPS32 * total0
    assert float(np.sum(u, dtype=np.float64)) < 0.5 * u0                 # the reaction did run


def test_secretion_runs_n_times_per_mcs_before_the_reactions():
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("F", "<DiffusionConstant>0.5</DiffusionConstant>", '<Secretion Type="A">0.3</Secretion>')],
                (16, 16, 1))
    box(sim, "A", (5, 5, 0), (8, 8, 0))
    assert sim.solvers[0].info()["F"]["substeps"] == 3
    run(sim, 4)
    mass = float(np.sum(sim.fields.view("F"), dtype=np.float64))
    # no-flux: all of it stays, up to 6 roundings (secretion + DiffusionSolverFE's 5) per sub-step
    assert abs(mass - 4 * 16 * 0.3) <= 4 * 3 * 6 * EPS32 * (4 * 16 * 0.3)


def test_nothing_happens_when_no_field_diffuses_or_decays():
    sim = build("ReactionDiffusionSolverFE",
                [field_xml("F", "<AdditionalTerm>1</AdditionalTerm>", '<Secretion Type="Medium">2</Secretion>')],
                (5, 5, 1))
    run(sim, 3)
    assert sim.solvers[0].n_sub == 0
    assert np.all(sim.fields.view("F") == 0.0)                            # CompuCell3D: 0 sub-steps
