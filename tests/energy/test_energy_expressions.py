"""<VolumeEnergyExpression> / <SurfaceEnergyExpression>: E = Σ f(λ, V or s·S, target) with the
user's expression (cpm/energy/volume_expression.py, surface_expression.py): the kernel's ΔE
equals E(after) − E(before) recomputed from the lattice, 2D and 3D, NoFlux and periodic, in
every parameter mode (one kernel: the modes are runtime values)."""
import numpy as np
import pytest

from cpm.model.spec import PluginSpec, SurfaceParams, VolumeParams
from cpm.simulation import Simulation
from tests.energy.test_delta_matches_total import GEOMS, _check
from tests.helpers import fill_random_cells, make_model

VOL = "LambdaVolume*(Volume-Vtarget)^4/k + Volume"
SUR = "LambdaSurface*abs(Surface-Starget)^3"
MODES = {
    "global": dict(mode="global", target=14.0, lambda_=0.7),
    "by_type": dict(mode="by_type", by_type={1: (-12.0, 0.4), 2: (20.0, 1.3)}),
    "by_cell": dict(mode="by_cell"),
}


def _model(dims, bnd, mode):
    v = VolumeParams(expression=VOL, expression_variables={"k": 50.0}, **MODES[mode])
    s = SurfaceParams(expression=SUR, scale=0.8, **MODES[mode])
    return make_model(dims, bnd, [PluginSpec("Volume", v), PluginSpec("Surface", s)], n_types=3, neighbor_order=2)


@pytest.mark.parametrize("geom", GEOMS, ids=lambda g: f"{'3D' if g[0][2] > 1 else '2D'}-{'-'.join(b[0] for b in g[1])}")
@pytest.mark.parametrize("mode", list(MODES))
def test_delta_energy_equals_total_difference(mode, geom):
    sim = Simulation(_model(*geom, mode), sampler="exact", seed=3)
    assert [tk.module for tk in sim.term_kernels] == ["cpm.energy.volume_expression", "cpm.energy.surface_expression"]
    fill_random_cells(sim, n_cells=10, seed=8, block=3)
    _check(sim, np.random.RandomState(7))


def test_the_quadratic_expression_gives_the_default_terms_delta():
    # f = λ(V − T)² is the default Volume energy: the same ΔE as cpm/energy/volume.py's global mode
    from tests.helpers import volume
    dims, bnd = GEOMS[0]
    expr = make_model(dims, bnd, [PluginSpec("Volume", VolumeParams(mode="global", target=14.0, lambda_=0.7,
                                                                    expression="LambdaVolume*(Volume-Vtarget)^2"))])
    plain = make_model(dims, bnd, [volume("global", target=14.0, lam=0.7)])
    a, b = Simulation(expr, sampler="exact", seed=1), Simulation(plain, sampler="exact", seed=1)
    for s in (a, b):
        fill_random_cells(s, n_cells=6, seed=2, block=3)
    for tgt in range(0, a.lattice.n_sites, 7):
        for new in (0, 1, 3):
            assert a.delta_energy(tgt, new)[0] == pytest.approx(b.delta_energy(tgt, new)[0], rel=1e-12, abs=1e-12)


def test_parse_expression_and_variables(tmp_path):
    from cc3dml.parse import load_model
    from cpm.model.errors import ModelErrors
    xml = tmp_path / "m.xml"

    def write(vol):
        xml.write_text('<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/></Potts><Plugin Name="CellType">'
                       '<CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/></Plugin>'
                       f'<Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume>{vol}'
                       '</Plugin></CompuCell3D>')
    write('<VolumeEnergyExpression><Variable Name="k" Value="3"/><Expression>k*LambdaVolume*(Volume-Vtarget)^4'
          '</Expression></VolumeEnergyExpression>')
    p = load_model(str(xml)).plugin("Volume").params
    assert (p.expression, p.expression_variables, p.mode) == ("k*LambdaVolume*(Volume-Vtarget)^4", {"k": 3.0}, "global")
    write('<VolumeEnergyExpression><Expression>Lambda*(Volume-Vtarget)^2</Expression></VolumeEnergyExpression>')
    with pytest.raises(ModelErrors, match="VolumeEnergyExpression"):
        load_model(str(xml))
