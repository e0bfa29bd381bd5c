"""DiffusionSolverFE (CompuCell3D's explicit scheme) against the physics it discretises.

Tolerances (derived, float32 fields):
* mass: one site update is ~4 float32 operations, each rounding by at most 2^-24 relative, so
  the total mass can drift by at most 4·2^-24 ≈ 2.4e-7 relative per step (worst case, errors
  of one sign); ``steps · 2.4e-7`` is used (observed drift is far smaller).
* variance of a point source: for CompuCell3D's first-order stencil a step moves the fraction
  D of a site's content to each face neighbour, so the variance along each axis grows by
  exactly 2D per step (2·D·t after t steps) while the mass stays away from the edges; the only
  error is float32 rounding of the moments, 1e-4 relative is used.
* decay: (1 − k)^t with t float32 multiplications: t·2^-24 relative.
* steady state with ConstantValue planes: the relaxation time of the slowest mode is
  L²/(π² D); after 14 of them the residual is e^-14 ≈ 1e-6 of the initial error.  float32
  sets the floor: a site stops changing once D·Δc (Δc its discrete Laplacian) is below half an
  ulp of c ≤ 1, i.e. |Δc| < 2^-24/D, and a curvature that small over L sites bends the line by
  up to L²/8 · 2^-24/D ≈ 3.4e-5 for L = 30, D = 0.2: 5e-5 is used.
"""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation

EPS32 = 2.0 ** -24


def model(data="", secretion="", bc="", dims=(20, 20, 1), boundary="", steppable_attrs="", version=None,
          extra_plugins="", name="F"):
    sec = f"<SecretionData>{secretion}</SecretionData>" if secretion else ""
    bcs = f"<BoundaryConditions>{bc}</BoundaryConditions>" if bc else ""
    xml = f"""<CompuCell3D>
  <Potts><Dimensions x="{dims[0]}" y="{dims[1]}" z="{dims[2]}"/><Steps>1</Steps><Temperature>10</Temperature>
         {boundary}</Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>
    <CellType TypeName="W" TypeId="2"/></Plugin>{extra_plugins}
  <Steppable Type="DiffusionSolverFE" {steppable_attrs}><DiffusionField Name="{name}">
    <DiffusionData><FieldName>{name}</FieldName>{data}</DiffusionData>{sec}{bcs}</DiffusionField></Steppable>
</CompuCell3D>"""
    m = parse_xml_string(xml, None, "diff.xml", cc3d_version=version)
    sim = Simulation(m, sampler="exact")
    sim.initialize()
    return sim


def box(sim, type_name, lo, hi):
    c = sim.create_cell(sim.type_ids[type_name])
    sim.set_pixels(sim.lattice.box_indices(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]), c)
    return c


def steps(sim, n):
    for m in range(n):
        sim.solvers[0].step(m)


def field(sim, name="F"):
    return sim.fields.view(name)


# ------------------------------------------------------------------ conservation, decay, spreading
@pytest.mark.parametrize("variable", [False, True])
def test_mass_is_conserved_with_no_flux_and_no_decay(variable):
    data = "<DiffusionConstant>0.2</DiffusionConstant>"
    if variable:
        data += '<DiffusionCoefficient CellType="A">0.05</DiffusionCoefficient>' \
                '<DiffusionCoefficient CellType="W">0</DiffusionCoefficient>'
    sim = model(data, dims=(30, 24, 1))
    box(sim, "A", (3, 3, 0), (12, 10, 0))
    box(sim, "W", (15, 0, 0), (16, 15, 0))
    rs = np.random.RandomState(1)
    f = field(sim)
    f[:] = rs.uniform(0, 1, f.shape).astype(np.float32)
    wall_before = f[15:17, 0:16].copy()
    m0 = float(np.sum(f, dtype=np.float64))
    n = 60
    steps(sim, n)
    m1 = float(np.sum(f, dtype=np.float64))
    assert abs(m1 - m0) / m0 <= n * 4 * EPS32
    assert np.abs(f - 0.5).max() < 0.5                        # it did diffuse (values stay in the range)
    if variable:
        np.testing.assert_array_equal(f[15:17, 0:16], wall_before)   # D = 0 in the wall: nothing in or out


def test_exponential_decay_and_per_type_decay():
    sim = model("<DiffusionConstant>0.1</DiffusionConstant><DecayConstant>0.01</DecayConstant>"
                '<DecayCoefficient CellType="A">0.05</DecayCoefficient>', dims=(16, 16, 1))
    box(sim, "A", (0, 0, 0), (15, 15, 0))                     # the whole lattice is type A
    f = field(sim)
    f[:] = 3.0
    t = 80
    steps(sim, t)
    assert np.allclose(f, 3.0 * 0.95 ** t, rtol=t * EPS32 * 2, atol=0)
    sim2 = model("<DecayConstant>0.01</DecayConstant>", dims=(8, 8, 1))
    field(sim2)[:] = 3.0
    steps(sim2, t)
    assert np.allclose(field(sim2), 3.0 * 0.99 ** t, rtol=t * EPS32 * 2, atol=0)


def _moments(c, centre):
    c = np.asarray(c, dtype=np.float64)
    idx = np.indices(c.shape)
    m = c.sum()
    return m, [float(((idx[a] - centre[a]) ** 2 * c).sum() / m) for a in range(c.ndim)]


@pytest.mark.parametrize("dims,D,t,substeps", [((81, 81, 1), 0.2, 40, 1),
                                               ((81, 81, 1), 0.5, 30, 3),       # above 0.23: 3 sub-steps
                                               ((31, 31, 31), 0.1, 25, 1),
                                               ((31, 31, 31), 0.3, 12, 3)])     # above 0.14 in 3D
def test_point_source_variance_is_2Dt_per_axis(dims, D, t, substeps):
    sim = model(f"<DiffusionConstant>{D}</DiffusionConstant>", dims=dims)
    assert sim.solvers[0].info()["F"]["substeps"] == substeps
    c0 = tuple(d // 2 for d in dims)
    f = field(sim)
    f[c0] = 1000.0
    steps(sim, t)
    m, var = _moments(f, c0)
    assert abs(m - 1000.0) / 1000.0 <= t * substeps * 4 * EPS32 * 10
    for a in range(3):
        if dims[a] > 1:
            assert var[a] == pytest.approx(2 * D * t, rel=1e-4)
    assert f.min() >= 0.0                                    # stable: no negative concentrations


def test_without_sub_steps_a_large_D_would_be_unstable():
    """Negative control for the sub-stepping: one explicit step with D = 0.5 in 2D makes the
    source site negative (1 − 4·0.5); CompuCell3D's solver takes ceil(0.5/0.23) = 3 steps of D/3."""
    sim = model("<DiffusionConstant>0.5</DiffusionConstant>", dims=(21, 21, 1))
    f = field(sim)
    f[10, 10, 0] = 1.0
    solver = sim.solvers[0]
    fld = solver.fields[0]
    assert fld.n_sub == 3 and fld.diff[0] == np.float32(np.float32(0.5) / np.float32(3))
    fld.n_sub, fld.diff[:] = 1, np.float32(0.5)
    steps(sim, 1)
    assert f[10, 10, 0] == pytest.approx(-1.0)


# ------------------------------------------------------------------ boundaries
def test_constant_value_planes_reach_the_linear_steady_state():
    sim = model("<DiffusionConstant>0.2</DiffusionConstant>", dims=(30, 4, 1),
                bc='<Plane Axis="X"><ConstantValue PlanePosition="Min" Value="1"/>'
                   '<ConstantValue PlanePosition="Max" Value="0"/></Plane>'
                   '<Plane Axis="Y"><ConstantDerivative PlanePosition="Min" Value="0"/>'
                   '<ConstantDerivative PlanePosition="Max" Value="0"/></Plane>')
    tau = 30 ** 2 / (np.pi ** 2 * 0.2)
    steps(sim, int(14 * tau))
    x = np.arange(30)
    expect = 1.0 - (x + 1) / 31.0                            # linear between the ghosts at x = −1 and x = 30
    np.testing.assert_allclose(field(sim)[:, :, 0], np.repeat(expect[:, None], 4, axis=1), atol=5e-5, rtol=0)


def test_constant_derivative_is_a_fixed_flux():
    """Min plane, value g: the ghost is c − g (DeltaX 1), so every edge site loses D·g per step;
    max plane, value h: it gains D·h (CompuCell3D's signs)."""
    sim = model("<DiffusionConstant>0.2</DiffusionConstant>", dims=(20, 5, 1),
                bc='<Plane Axis="X"><ConstantDerivative PlanePosition="Min" Value="0.1"/>'
                   '<ConstantDerivative PlanePosition="Max" Value="0.3"/></Plane>'
                   '<Plane Axis="Y"><ConstantDerivative PlanePosition="Min" Value="0"/>'
                   '<ConstantDerivative PlanePosition="Max" Value="0"/></Plane>')
    f = field(sim)
    f[:] = 5.0
    t = 50
    steps(sim, t)
    m = float(np.sum(f, dtype=np.float64))
    assert m == pytest.approx(100 * 5.0 + t * 5 * 0.2 * (0.3 - 0.1), rel=t * 4 * EPS32 * 10)


def test_boundary_follows_potts_unless_given_and_periodic_wraps():
    sim = model("<DiffusionConstant>0.2</DiffusionConstant>", dims=(20, 9, 1),
                boundary="<Boundary_x>Periodic</Boundary_x>")
    assert list(sim.solvers[0].fields[0].bc_kinds) == [0, 0, 2, 2, 2, 2]   # periodic x, no-flux y and z
    f = field(sim)
    f[0, 4, 0] = 1.0
    steps(sim, 6)
    np.testing.assert_array_equal(f[1:7, :, 0], f[19:13:-1, :, 0])          # symmetric across the wrap
    assert float(np.sum(f, dtype=np.float64)) == pytest.approx(1.0, rel=6 * 4 * EPS32)


# ------------------------------------------------------------------ secretion
def test_secretion_without_diffusion_runs_once_per_mcs():
    sim = model("<DiffusionConstant>0</DiffusionConstant>", secretion='<Secretion Type="A">2.5</Secretion>',
                dims=(10, 10, 1))
    box(sim, "A", (2, 2, 0), (4, 4, 0))
    assert sim.solvers[0].fields[0].n_sub == 0
    steps(sim, 4)
    f = field(sim)
    assert np.all(f[2:5, 2:5] == 10.0) and f.sum() == 90.0


def test_secretion_is_scaled_by_the_sub_steps_and_follows_diffusion():
    sim = model("<DiffusionConstant>0.5</DiffusionConstant>", secretion='<Secretion Type="A">3</Secretion>',
                dims=(15, 15, 1))
    box(sim, "A", (7, 7, 0), (7, 7, 0))
    steps(sim, 1)
    f = field(sim)
    assert float(np.sum(f, dtype=np.float64)) == pytest.approx(3.0, rel=1e-6)   # 3 sub-steps of 1 each
    # after the first sub-step (secretion follows diffusion) the site holds 1, then it spreads
    assert f[7, 7, 0] < 3.0 and f[8, 7, 0] > 0 and f[9, 7, 0] > 0 and f[10, 7, 0] == 0


def test_uptake_constant_concentration_and_secretion_on_contact():
    sim = model("<DiffusionConstant>0</DiffusionConstant>",
                secretion='<Uptake Type="Medium" MaxUptake="0.5" RelativeUptakeRate="0.1"/>'
                          '<ConstantConcentration Type="W">7</ConstantConcentration>'
                          '<SecretionOnContact Type="A" SecreteOnContactWith="W">4</SecretionOnContact>'
                          '<SecretionOnContact Type="A" SecreteOnContactWith="Medium">1</SecretionOnContact>',
                dims=(12, 6, 1))
    box(sim, "A", (2, 1, 0), (5, 4, 0))
    box(sim, "W", (6, 1, 0), (7, 4, 0))
    f = field(sim)
    f[:] = 2.0
    f[0, 0, 0] = 10.0
    steps(sim, 1)
    assert f[0, 0, 0] == np.float32(10.0) - np.float32(0.5)               # 10·0.1 > MaxUptake
    assert f[10, 5, 0] == np.float32(2.0) - np.float32(2.0) * np.float32(0.1)
    assert np.all(f[6:8, 1:5] == 7.0)                                       # ConstantConcentration
    assert np.all(f[5, 2:4] == 6.0)                                         # next to W only: 2 + 4
    assert f[5, 1, 0] in (np.float32(3.0), np.float32(6.0))                 # corner: W and Medium; the last wins
    assert np.all(f[3:5, 2:4] == 2.0)                                       # interior of A: no contact
    assert np.all(f[2, 2:4] == 3.0)                                         # next to Medium: 2 + 1


def test_thresholds_clamp():
    sim = model("<DiffusionConstant>0</DiffusionConstant><DecayConstant>0.5</DecayConstant>"
                '<ConcentrationThresholds MinConcentration="0.3" MaxConcentration="4"/>',
                secretion='<Secretion Type="A">10</Secretion>', dims=(6, 6, 1))
    box(sim, "A", (0, 0, 0), (1, 1, 0))
    f = field(sim)
    f[:] = 1.0
    steps(sim, 1)
    assert np.all(f[2:, 2:] == 0.5) and np.all(f[0:2, 0:2] == np.float32(0.5) + 10)   # clamp before secretion
    steps(sim, 3)
    assert np.all(f[2:, 2:] == np.float32(0.3))


# ------------------------------------------------------------------ initial values and the schedule
def test_initial_expression_and_file(tmp_path):
    sim = model("<InitialConcentrationExpression>x*y + 0.5*z + _pi</InitialConcentrationExpression>",
                dims=(5, 4, 3))
    f = field(sim)
    x, y, z = np.indices(f.shape)
    np.testing.assert_array_equal(f, (x * y + 0.5 * z + np.pi).astype(np.float32))
    p = tmp_path / "c.txt"
    p.write_text("0 0 0 1.5\n3 2 0 -2\n\n3 2 0 4.25\n")
    xml_dir = str(tmp_path)
    m = parse_xml_string(f"""<CompuCell3D><Potts><Dimensions x="5" y="4" z="1"/></Potts>
      <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/></Plugin>
      <Steppable Type="DiffusionSolverFE"><DiffusionField Name="F"><DiffusionData>
        <ConcentrationFileName>c.txt</ConcentrationFileName></DiffusionData></DiffusionField></Steppable>
      </CompuCell3D>""", xml_dir, "m.xml")
    s2 = Simulation(m, sampler="exact")
    assert np.all(s2.fields.view("F") == 0)
    s2.initialize()
    v = s2.fields.view("F")
    assert v[0, 0, 0] == 1.5 and v[3, 2, 0] == 4.25 and np.count_nonzero(v) == 2   # a later line wins


@pytest.mark.parametrize("version,solver_steps", [("4.8.0", 4), ("3.6.1", 5)])
def test_solver_runs_after_each_sweep(version, solver_steps):
    """Steps 5: CompuCell3D 4.7+ skips the sweep at MCS 0 (and with it the C++ steppables), so the
    solver runs 4 times; before 4.7 it runs 5 times.  Frequency 2: only at even MCS."""
    from cpm import api
    for freq, expect in ((1, solver_steps), (2, 2 if version == "4.8.0" else 3)):
        sim = model("<DiffusionConstant>0</DiffusionConstant>", secretion='<Secretion Type="Medium">1</Secretion>',
                    dims=(8, 8, 1), version=version, steppable_attrs=f'Frequency="{freq}"')
        api.run(sim, steps=5)                        # no cells: the sweeps copy nothing, every site is Medium
        assert sim.solvers[0].steps == expect
        assert field(sim)[3, 3, 0] == float(expect)


def test_a_scene_without_fields_pays_nothing():
    from tests.helpers import make_model, volume
    sim = Simulation(make_model(plugins=[volume()]), sampler="boundary")
    assert sim.solvers == [] and sim.fields.storage.size == 0
    assert not any(tk.source for tk in sim.term_kernels)


# ------------------------------------------------------------------ an independent reference
def test_kernel_matches_a_numpy_reference_3d():
    """A 3D field with per-type coefficients (one zero), decay, and the three boundary kinds on
    different planes: one step compared with a vectorised float32 re-derivation of CompuCell3D's
    update (same neighbour order, so the same rounding: equal to the last bit).  Edge sites take a
    ConstantValue/ConstantDerivative neighbour's value from the plane (always counted, the
    derivative from the site's own value, DeltaX 1) and a periodic neighbour from the far side."""
    sim = model("<DiffusionConstant>0.1</DiffusionConstant><DecayConstant>0.02</DecayConstant>"
                '<DiffusionCoefficient CellType="A">0.05</DiffusionCoefficient>'
                '<DiffusionCoefficient CellType="W">0</DiffusionCoefficient>', dims=(9, 8, 7),
                bc='<Plane Axis="X"><ConstantValue PlanePosition="Min" Value="2"/>'
                   '<ConstantDerivative PlanePosition="Max" Value="0.5"/></Plane>'
                   '<Plane Axis="Y"><Periodic/></Plane>'
                   '<Plane Axis="Z"><ConstantDerivative PlanePosition="Min" Value="-0.25"/>'
                   '<ConstantValue PlanePosition="Max" Value="1"/></Plane>')
    box(sim, "A", (1, 1, 1), (4, 6, 3))
    box(sim, "W", (6, 0, 2), (7, 7, 4))
    rs = np.random.RandomState(5)
    f = field(sim)
    f[:] = rs.uniform(0, 3, f.shape).astype(np.float32)
    c0 = np.asarray(f, dtype=np.float32).copy()
    solver = sim.solvers[0]
    fl = solver.fields[0]
    assert fl.n_sub == 1 and fl.variable
    steps(sim, 1)

    f32 = np.float32
    eps = f32(np.finfo(np.float32).eps)
    dims = c0.shape
    grid = sim.lattice.grid
    t = np.where(grid != 0, sim.cells.ci[grid, 0], 0)
    Dt = fl.diff[t]
    c64 = c0.astype(np.float64)
    plane = {(0, -1): lambda: np.full(dims, 2.0), (0, 1): lambda: c64 + 0.5,      # Min value 2, Max dc/dx 0.5
             (2, -1): lambda: c64 - (-0.25), (2, 1): lambda: np.full(dims, 1.0)}  # Min dc/dx −0.25, Max value 1
    idx = np.indices(dims)
    csum = np.zeros(dims, dtype=np.float32)
    vsum = np.zeros(dims, dtype=np.float32)
    nn = np.full(dims, f32(len(solver.potts_off)), dtype=np.float32)
    for off in solver.potts_off:
        q = [idx[a] + off[a] for a in range(3)]
        q[1] %= dims[1]                                       # periodic y
        out = np.zeros(dims, dtype=bool)
        bc = np.zeros(dims)
        for a in (0, 2):
            if off[a]:
                o = (q[a] < 0) | (q[a] >= dims[a])
                out |= o
                bc = np.where(o, plane[(a, int(off[a]))](), bc)
                q[a] = np.clip(q[a], 0, dims[a] - 1)          # a ghost has the type of the site it copies
        cn = c0[q[0], q[1], q[2]]
        Dn = Dt[q[0], q[1], q[2]]
        counts = out | (np.abs(Dn) >= eps)
        csum = np.where(out, (csum.astype(np.float64) + bc).astype(np.float32),
                        np.where(counts, csum + cn, csum))
        nn = np.where(counts, nn, nn - f32(1))
        cn = np.where(out, bc.astype(np.float32), cn)
        vsum = vsum + Dn * (cn - c0)
    csum = (csum - nn * c0) * Dt
    diffusive = np.abs(Dt) > eps
    csum = np.where(diffusive, csum / f32(2), csum)
    vsum = np.where(diffusive, vsum / f32(2), f32(0))
    expect = (csum + vsum) + (f32(1) - fl.decay[t]) * c0
    assert expect.dtype == np.float32
    np.testing.assert_array_equal(np.asarray(f), expect)
