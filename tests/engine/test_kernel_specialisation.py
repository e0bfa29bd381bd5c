"""Kernels are specialised to the declared terms (DESIGN property 2) and compiled once per
process per set of terms: a Contact-only scene's generated module holds no Volume or
Surface code and no surface tracking; parameters are runtime arrays, so models that differ
only in their values (target volume, lambda) share one kernel module."""
from pathlib import Path

import numpy as np
import pytest

from cpm.cells import SURFACE
from cpm.simulation import Simulation
from tests.helpers import contact, fill_random_cells, make_model, surface, volume

pytestmark = pytest.mark.usefixtures("specialised_kernels")   # what a specialised module holds


def kernel_text(sim) -> str:
    return Path(sim.K.__file__).read_text()


def test_contact_only_kernel_has_no_volume_or_surface_code():
    sim = Simulation(make_model((12, 12, 1), plugins=[contact()]), sampler="exact", seed=1)
    assert [tk.name for tk in sim.term_kernels] == ["Contact"]
    src = kernel_text(sim)
    assert "cpm.energy.contact" in src
    for absent in ("cpm.energy.volume", "cpm.energy.surface", "SURFACE]"):
        assert absent not in src, absent
    assert "surface" not in sim.trackers


def test_declared_volume_and_surface_are_in_the_kernel():
    sim = Simulation(make_model((12, 12, 1), plugins=[volume(), surface(), contact()]), sampler="exact", seed=1)
    src = kernel_text(sim)
    for present in ("cpm.energy.volume", "cpm.energy.surface", "cpm.energy.contact", "ci[new, SURFACE]"):
        assert present in src, present


def test_parameter_values_do_not_change_the_kernel():
    a = Simulation(make_model((12, 12, 1), plugins=[volume(target=20.0, lam=2.0), contact()]), seed=1)
    b = Simulation(make_model((14, 12, 1), plugins=[volume(target=55.0, lam=0.3), contact(seed=4)]), seed=2)
    assert a.K is b.K                     # one module per set of terms, loaded once per process
    fill_random_cells(a, n_cells=4, seed=1)
    K = a.K
    a.sweep()
    sigs = len(K.run_boundary.signatures)
    a.cells.cp[a.cells.alive_ids(), 0] = 9.0     # a new target volume for every cell
    a.refresh_params()
    a.sweep()
    assert a.K is K and len(K.run_boundary.signatures) == sigs


def test_different_terms_give_different_kernels():
    a = Simulation(make_model((12, 12, 1), plugins=[contact()]), seed=1)
    b = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), seed=1)
    assert a.K is not b.K
    assert not np.any(a.cells.ci[:, SURFACE])
