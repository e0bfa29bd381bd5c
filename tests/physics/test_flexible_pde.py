"""CompuCell3D's older PDE solvers (FlexibleDiffusionSolverFE, FastDiffusionSolver2DFE,
FlexibleDiffusionSolverADE, KernelDiffusionSolver), the Secretion plugin's <Field> secretion and
PDESolverCaller, against quantities they must conserve or reproduce.

Tolerances (derived, float32 fields):
* cosine mode: with no-flux ghosts (ghost = edge value) the mode cos(π(x + ½)/L) is an exact
  eigenvector of the explicit step with factor λ = 1 − 2·mu·(1 − cos(π/L)) (mu = D·DeltaT/DeltaX²),
  so after t steps the field is λ^t times the initial one; only float32 rounding remains: each
  step rounds ~6 operations by 2^-24 relative, so 6·t·2^-24 of the amplitude (plus the float32
  rounding of the initial values, 2^-24) bounds the error.
* mass: a no-flux explicit step moves equal amounts between neighbours; the sum drifts only by
  rounding, at most 6·2^-24 relative per step and site order, ``steps · 6 · 2^-24`` is used.
* kernel: the normalised weights sum to 1 within n·2^-24 (n weights, float sums); on a fully
  periodic lattice each step multiplies the mass by that sum.
* secretion: ``s`` added to float32 values that stay exact integers far below 2^24: exact.
"""
import numpy as np
import pytest

from cc3dml.parse import parse_xml_string
from cpm.pde.fixed import attempts
from cpm.simulation import Simulation

EPS32 = 2.0 ** -24


def model(solver="FlexibleDiffusionSolverFE", data="", secretion="", dims=(24, 1, 1), boundary="", field_extra="",
          plugins="", steppables=""):
    sec = f"<SecretionData>{secretion}</SecretionData>" if secretion else ""
    xml = f"""<CompuCell3D>
  <Potts><Dimensions x="{dims[0]}" y="{dims[1]}" z="{dims[2]}"/><Steps>1</Steps><Temperature>10</Temperature>
         {boundary}</Potts>
  <Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/></Plugin>
  {plugins}
  <Steppable Type="{solver}"><DiffusionField Name="F">{field_extra}
    <DiffusionData><FieldName>F</FieldName>{data}</DiffusionData>{sec}</DiffusionField></Steppable>{steppables}
</CompuCell3D>"""
    m = parse_xml_string(xml, None, "flex.xml")
    sim = Simulation(m, sampler="exact")
    sim.initialize()
    return sim


def cosine(sim, axis=0):
    L = sim.lattice.dims[axis]
    x = np.arange(L)
    shape = [1, 1, 1]
    shape[axis] = L
    mode = np.cos(np.pi * (x + 0.5) / L).reshape(shape)
    f = sim.fields.view("F")
    f[...] = 1.0 + 0.5 * mode
    return np.broadcast_to(0.5 * mode, f.shape).astype(np.float64), L


def run(sim, n):
    for m in range(n):
        sim.solvers[0].step(m)


# ------------------------------------------------------------------ explicit FE family
@pytest.mark.parametrize("solver,dims,axis", [("FlexibleDiffusionSolverFE", (24, 6, 1), 0),
                                              ("FastDiffusionSolver2DFE", (6, 24, 1), 1),
                                              ("FlexibleDiffusionSolverFE", (4, 4, 20), 2)])
def test_cosine_mode_decays_by_the_discrete_eigenvalue(solver, dims, axis):
    D, dt, dx, t = 0.1, 0.5, 0.8, 40
    sim = model(solver, f"<DiffusionConstant>{D}</DiffusionConstant><DeltaT>{dt}</DeltaT><DeltaX>{dx}</DeltaX>",
                dims=dims)
    mode, L = cosine(sim, axis)
    run(sim, t)
    mu = D * dt / dx ** 2
    lam = 1.0 - 2.0 * mu * (1.0 - np.cos(np.pi / L))
    got = sim.fields.view("F").astype(np.float64) - 1.0
    assert np.abs(got - lam ** t * mode).max() <= (6 * t + 1) * EPS32 * 1.5 + 1e-7


def test_extra_times_per_mcs_is_more_steps_per_call():
    D = 0.1
    one = model(data=f"<DiffusionConstant>{D}</DiffusionConstant>", dims=(20, 1, 1))
    three = model(data=f"<DiffusionConstant>{D}</DiffusionConstant><ExtraTimesPerMCS>2</ExtraTimesPerMCS>",
                  dims=(20, 1, 1))
    for s in (one, three):
        s.fields.view("F")[5, 0, 0] = 100.0
    run(one, 6)
    run(three, 2)
    assert np.array_equal(one.fields.view("F"), three.fields.view("F"))


def test_mass_is_conserved_with_no_flux_and_do_not_diffuse_to():
    sim = model(data="<DiffusionConstant>0.2</DiffusionConstant><DoNotDiffuseTo>A</DoNotDiffuseTo>",
                dims=(16, 16, 1))
    c = sim.create_cell(sim.type_ids["A"])
    sim.set_pixels(sim.lattice.box_indices(6, 9, 6, 9, 0, 0), c)
    f = sim.fields.view("F")
    f[2, 3, 0] = 50.0
    f[7, 7, 0] = 9.0                       # inside the DoNotDiffuseTo cell: stays
    m0 = float(f.sum(dtype=np.float64))
    run(sim, 30)
    assert f[7, 7, 0] == 9.0
    assert abs(float(f.sum(dtype=np.float64)) - m0) <= 30 * 6 * EPS32 * m0


def test_flexible_secretion_and_uptake_are_applied_once_per_step_unscaled():
    # no diffusion or decay: the step is secretion only; c: 0 -> 2 (secretion 2, uptake of c_before = 0)
    # -> 2 + 2 - min(MaxUptake 1, 0.25 * 2) = 3.5 -> 3.5 + 2 - min(1, 0.875) = 4.625 in Medium
    sim = model(data="<DiffusionConstant>0</DiffusionConstant>", dims=(6, 6, 1),
                secretion='<Secretion Type="Medium">2</Secretion>'
                          '<Uptake Type="Medium" MaxUptake="1" RelativeUptakeRate="0.25"/>')
    run(sim, 3)
    assert np.all(sim.fields.view("F") == np.float32(4.625))


# ------------------------------------------------------------------ ADE
def test_ade_keeps_a_uniform_field_and_spreads_a_mode_near_the_continuum_rate():
    sim = model("FlexibleDiffusionSolverADE", "<DiffusionConstant>0.05</DiffusionConstant>", dims=(30, 6, 1))
    f = sim.fields.view("F")
    f[...] = 3.0
    run(sim, 5)
    # A + 2d·B = 1 up to float32 rounding of A and B (2 ulps) times the value
    assert np.abs(f - 3.0).max() <= 3.0 * 8 * EPS32
    mode, L = cosine(sim, 0)
    t = 50
    run(sim, t)
    ratio = float(((f.astype(np.float64) - 1.0) * mode).sum() / (mode * mode).sum())   # amplitude / initial
    rate = 0.05 * 2 * (1 - np.cos(np.pi / L))          # the discrete Laplacian's eigenvalue
    # Saul'yev's scheme is second order in time for the averaged sweeps: |error| ~ (mu·k²)² t, far
    # below 1e-3 here (mu·k² = 5e-4); 1e-3 relative is used
    assert ratio == pytest.approx(np.exp(-rate * t), rel=1e-3)


# ------------------------------------------------------------------ KernelDiffusionSolver
@pytest.mark.parametrize("dims,kernel,cg", [((24, 24, 1), 3, 1), ((24, 24, 1), 2, 2), ((12, 12, 12), 2, 1)])
def test_kernel_conserves_mass_on_a_periodic_lattice(dims, kernel, cg):
    per = "<Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y>"
    if dims[2] > 1:
        per += "<Boundary_z>Periodic</Boundary_z>"
    sim = model("KernelDiffusionSolver", "<DiffusionConstant>1.0</DiffusionConstant>", dims=dims, boundary=per,
                field_extra=f"<Kernel>{kernel}</Kernel><CoarseGrainFactor>{cg}</CoarseGrainFactor>")
    f = sim.fields.view("F")
    f[4:4 + cg, 6:6 + cg, 0:max(1, cg if dims[2] > 1 else 1)] = 64.0
    m0 = float(f.sum(dtype=np.float64))
    off, w, g = sim.solvers[0].kernels[0]
    assert abs(float(w.astype(np.float64).sum()) - 1.0) <= len(w) * EPS32
    run(sim, 5)
    tol = 5 * (len(w) * EPS32 + 6 * EPS32)
    assert float(f.sum(dtype=np.float64)) == pytest.approx(m0, rel=tol)
    if cg > 1:                              # every coarse block holds one value
        b = f[:, :, 0].reshape(dims[0] // cg, cg, dims[1] // cg, cg)
        assert np.all(b == b[:, :1, :, :1])


# ------------------------------------------------------------------ fixed steppers
@pytest.mark.parametrize("n,times", [(100, 1), (101, 2), (2500, 9), (7, 6)])
def test_fixed_stepper_attempts_follow_compucell3d_condition(n, times):
    r, q = n % (times + 1), n // (times + 1)
    expected = [a for a in range(n) if (a - r) % q == 0 and a > r]
    assert attempts(n, times) == expected


def test_secretion_plugin_field_secretes_times_per_mcs_and_pde_solver_caller_calls():
    sim = model("FlexibleDiffusionSolverFE", "<DiffusionConstant>0</DiffusionConstant>", dims=(10, 10, 1),
                plugins='<Plugin Name="Secretion"><Field Name="F" ExtraTimesPerMC="2">'
                        '<Secretion Type="Medium">0.5</Secretion></Field></Plugin>'
                        '<Plugin Name="PDESolverCaller"><CallPDE PDESolverName="FlexibleDiffusionSolverFE" '
                        'ExtraTimesPerMC="3"/></Plugin>')
    for _ in range(4):
        sim.sweep()
        sim.mcs += 1
    # 4 MCS x 3 secretions of 0.5 at every site (no cells: no copies); the solver itself does nothing
    assert np.all(sim.fields.view("F") == np.float32(6.0))
    assert sim.solvers[0].steps == 4 * (1 + 3)
