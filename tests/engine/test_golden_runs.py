"""Golden values: fixed-seed runs pinned before the architecture and compile-model work.

Every value below was recorded at commit a27246c (2026-12-21) with the code of that commit.
They guard refactors that promise bit-identical behaviour: a kernel composed differently, a
moved module, a new task runner.  A difference here means the simulation changed (another
accepted copy, another float rounding); it is never to be "updated to pass" unless the change
in behaviour is intended, explained in the commit, and re-recorded from the new code.

What is pinned per lattice scene: accepted copies summed over the run and a digest of the final
cell-id field plus the alive cells' integer and float64 columns (volume, surface, centre of mass,
targets ...).  For `cpm measure` the displacement vectors (float64 repr), for `cpm evolve` the
sha256 of generations.csv (genomes, fitness and seeds of every individual).
"""
import hashlib
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import ROOT, model_path

LATTICE = {
    # name: (model path, sampler, seed, MCS, accepted, digest)
    "cellsort_boundary": ("models/cellsort/cellsort.xml", "boundary", 7, 300, 199590, "15ac6c534a4c22cfb4a71b70"),
    "cellsort_exact": ("models/cellsort/cellsort.xml", "exact", 7, 30, 19207, "c19d1b1e30b495d5ef2e8b95"),
    "elongation3d_boundary": ("@elongationTest3D_test_run/elongationTest3D.cc3d", "boundary", 5, 40, 1268,
                              "d1cf8b6e7f507e537ae6d7fa"),
    "fpp_boundary": ("@FocalPointPlasticity_test_run/FocalPointPlasticity.cc3d", "boundary", 5, 60, 885,
                     "d16ed7d83c6658ac2c3b0e78"),
    "chemotaxis_boundary": ("@chemotaxis_by_cell_id_test_run/chemotaxis_by_cell_id.cc3d", "boundary", 5, 40, 285,
                            "6e128a68c192d49ad6f7a57b"),
    "connectivity_global_boundary": ("@connectivity_global_fast_test_run/connectivity_global_fast.cc3d", "boundary",
                                     5, 40, 45799, "396701f6aa1af06112f7f163"),
}


def state_digest(sim) -> str:
    h = hashlib.sha256(np.ascontiguousarray(sim.lattice.field).tobytes())
    ids = sim.cells.alive_ids()
    h.update(np.ascontiguousarray(sim.cells.ci[ids]).tobytes())
    h.update(np.ascontiguousarray(sim.cells.cf[ids]).tobytes())
    return h.hexdigest()[:24]


@pytest.mark.parametrize("name", sorted(LATTICE))
def test_fixed_seed_run_is_unchanged(name):
    from cpm import api
    path, sampler, seed, mcs, accepted, digest = LATTICE[name]
    sim = api.simulation(model_path(path), sampler=sampler, seed=seed)
    acc = sum(sim.sweep().accepted for _ in range(mcs))
    assert (acc, state_digest(sim)) == (accepted, digest)


def _cpm(*args, cwd):
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    r = subprocess.run([sys.executable, "-m", "cpm.cli", *args], cwd=cwd, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


MEASURE = {
    # --cc3d-version: (D_um, circular sigma in degrees, the two runs' displacement vectors in um)
    "4.2.4": (1.9654881973604157, 3.3167564817908453,
              [[1.7468074151615696, -0.06306825671936167], [2.1761088783194396, 0.17370575029522684]]),
    "4.8": (1.4843376897638638, 16.132000558385382,
            [[0.3726592727160778, -1.2774416446638526], [1.2232587125789678, -1.0893295585937466]]),
}


@pytest.mark.parametrize("version", sorted(MEASURE))
def test_fixed_seed_measure_is_unchanged(version, tmp_path):
    out = _cpm("measure", "hand-crafted-right", "--runs", "2", "--cycles", "2", "--zone", "200", "--seed", "3",
               "--jobs", "1", "--json", "-q", "--cc3d-version", version, cwd=tmp_path)
    d = json.loads(out)
    D, sigma, vectors = MEASURE[version]
    assert (d["D_um"], d["vectors"]) == (D, vectors)          # the runs, bit for bit
    # sigma is numpy's cos/sin of these same vectors: its last bits follow the CPU's SIMD code
    # path (16.132000558385382 on one machine, ...354 on another, same vectors, same numpy)
    assert d["sigma_circular_deg"] == pytest.approx(sigma, rel=1e-13)


def test_fixed_seed_evolution_is_unchanged(tmp_path):
    _cpm("evolve", str(ROOT / "models/protocell/evolve.yaml"), "--population", "8", "--generations", "2",
         "--runs", "1", "--cycles", "1", "--workers", "1", "--seed", "4", "-q", "--out", "evo", cwd=tmp_path)
    data = (tmp_path / "evo" / "generations.csv").read_bytes()
    assert hashlib.sha256(data).hexdigest() == "7d3c80cb7feef552d97e3391d22e678e69184a0321f3e1c09e83ba5d1f41c407"
