"""<Potts><CustomAcceptanceFunction>: the acceptance probability is the user's expression in T
(the attempt's temperature) and DeltaE, replacing the Boltzmann function
(cpm/energy/custom_acceptance.py, compose's ``evaluate_at`` override)."""
import math

import numpy as np
import pytest

from cpm.model.spec import CustomAcceptanceSpec
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, volume


def _sim(expression=None, variables=None, seed=4, **potts):
    model = make_model((24, 22, 1), plugins=[volume(target=14.0, lam=1.0), contact(n_types=3, neighbor_order=2)],
                       n_types=3, neighbor_order=2, temperature=8.0, **potts)
    if expression is not None:
        model.potts.custom_acceptance = CustomAcceptanceSpec(expression, dict(variables or {}))
    sim = Simulation(model, sampler="exact", seed=seed)
    fill_random_cells(sim, n_cells=12, seed=seed, block=4)
    return sim


def _run(sim, n=4):
    acc = 0
    for _ in range(n):
        acc += sim.sweep().accepted
        sim.mcs += 1
    return acc


def test_boltzmann_written_as_an_expression_reproduces_the_default_run_bit_for_bit():
    ref, cus = _sim(), _sim("exp(-DeltaE/T)")
    assert cus.kernel_kind == "specialised" and [t.name for t in cus.terms][-1] == "CustomAcceptanceFunction"
    a, b = _run(ref), _run(cus)
    assert a == b > 100
    assert np.array_equal(ref.lattice.field, cus.lattice.field)


def test_constant_probabilities_accept_nothing_or_everything():
    sim = _sim("0")
    before = sim.lattice.field.copy()
    assert _run(sim, 2) == 0 and np.array_equal(before, sim.lattice.field)
    sim = _sim("1")
    st = sim.sweep()
    assert st.accepted == st.evaluated > 0


def test_probability_is_the_expression_of_the_attempts_temperature_and_delta():
    sim = _sim("min(1, exp(-DeltaE/(a*T)))", {"a": 2.0}, fluctuation_by_type={1: 3.0})
    rs = np.random.RandomState(2)
    field = sim.lattice.field
    checked = 0
    from tests.helpers import random_copy
    out = np.zeros_like(sim.term_out)
    while checked < 60:
        pair = random_copy(sim, rs)
        if pair is None or field[pair[0]] == field[pair[1]]:
            continue
        src, tgt = pair
        new, old = np.int32(field[src]), np.int32(field[tgt])
        dE, T, P = sim.K.evaluate(np.int64(tgt), np.int64(src), new, old, sim.S, sim.TP, sim.A, out)
        assert P == min(1.0, math.exp(-dE / (2.0 * T)))
        checked += 1
        # T is the attempt's temperature (Min of the two cells': 3 for type 1, 8 otherwise)
        types = [int(sim.cells.ci[c, 0]) for c in (new, old) if c]
        assert T == min(3.0 if t == 1 else 8.0 for t in types)


def test_parse_expression_variables_and_errors(tmp_path):
    from cc3dml.parse import load_model
    from cpm.model.errors import ModelErrors
    xml = tmp_path / "m.xml"

    def write(inner):
        xml.write_text('<CompuCell3D><Potts><Dimensions x="20" y="20" z="1"/><Temperature>5</Temperature>'
                       f'<CustomAcceptanceFunction>{inner}</CustomAcceptanceFunction></Potts></CompuCell3D>')
    write('<Variable Name="k" Value="0.5"/><Expression>exp(-k*DeltaE/T)</Expression>')
    spec = load_model(str(xml)).potts.custom_acceptance
    assert (spec.expression, spec.variables) == ("exp(-k*DeltaE/T)", {"k": 0.5})
    write('<Expression>exp(-dE/T)</Expression>')
    with pytest.raises(ModelErrors, match="CustomAcceptanceFunction"):
        load_model(str(xml))
    write('')
    with pytest.raises(ModelErrors, match="needs an <Expression>"):
        load_model(str(xml))
    write('<BuiltinVariable BuiltinName="DeltaE" Alias="dE"/><Expression>exp(-dE/T)</Expression>')
    with pytest.raises(ModelErrors) as e:
        load_model(str(xml))
    assert "CustomAcceptanceFunction BuiltinVariable" in e.value.not_implemented
