"""CompuCell3D's acceptance function at its edge cases (cc3d-semantics §2.5): T <= 0 gives
1 / 0.5 / 0 for ΔE < 0 / = 0 / > 0; ΔE <= Offset is always accepted; otherwise
exp(-(ΔE - Offset)/(k T)); FirstOrderExpansion clips at 0; never NaN for huge ΔE or T."""
import math

import numpy as np
import pytest

from cpm.simulation import Simulation
from tests.helpers import make_model, volume


def acceptance_fn(**potts):
    sim = Simulation(make_model((12, 12, 1), plugins=[volume()], **potts), sampler="exact", seed=1)
    return lambda dE, T: float(sim.K.acceptance(float(dE), float(T), sim.A))


def test_zero_and_negative_temperature_rule():
    acc = acceptance_fn()
    for T in (0.0, -1.0):
        assert acc(-1e-12, T) == 1.0
        assert acc(0.0, T) == 0.5
        assert acc(1e-12, T) == 0.0


def test_delta_e_at_or_below_offset_is_accepted():
    acc = acceptance_fn(offset=5.0)
    assert acc(5.0, 10.0) == 1.0
    assert acc(-100.0, 10.0) == 1.0
    assert acc(6.0, 10.0) == pytest.approx(math.exp(-0.1))
    assert acceptance_fn()(0.0, 10.0) == 1.0        # ΔE = 0 with no offset


def test_boltzmann_constant_scales_temperature():
    acc = acceptance_fn(k_boltzmann=2.0)
    assert acc(10.0, 5.0) == pytest.approx(math.exp(-1.0))


def test_first_order_expansion_clips_at_zero():
    acc = acceptance_fn(acceptance_function="FirstOrderExpansion")
    assert acc(5.0, 10.0) == pytest.approx(0.5)
    assert acc(50.0, 10.0) == 0.0


@pytest.mark.parametrize("dE", [1e300, 1e9, 1e-300, -1e300])
@pytest.mark.parametrize("T", [1e-300, 1e-9, 1.0, 1e9, 1e300])
def test_never_nan_or_outside_unit_interval(dE, T):
    p = acceptance_fn()(dE, T)
    assert not np.isnan(p) and 0.0 <= p <= 1.0
