"""Shared fixtures.  Compiled kernels are cached on disk (numba cache=True under
``CPM_CACHE_DIR``) and loaded once per process, so tests share them.

Tests run on the generic kernel (cpm/kernels/generic.py: one compile per sampler and random
stream for the whole suite, results bit-identical to the specialised kernels) unless they
ask for the specialised one with the ``specialised_kernels`` fixture (tests of what a
specialised module contains, and tests/engine/test_generic_kernel.py, which compares both).
Subprocesses (``cpm run`` in CLI tests) inherit the choice."""
import os
from pathlib import Path

import pytest

os.environ.setdefault("CPM_KERNEL", "generic")

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
if not SHARED.exists():  # CI clones next to a copy of shared/
    SHARED = Path(os.environ.get("CPM_SHARED", ROOT.parent / "shared"))
CONFORMANCE = SHARED / "cc3d-conformance"


@pytest.fixture(scope="session")
def conformance_dir():
    if not CONFORMANCE.exists():
        pytest.skip(f"conformance data not found at {CONFORMANCE}")
    return CONFORMANCE


def scene(name):
    d = CONFORMANCE / name
    cc3d = sorted(d.glob("*.cc3d"))
    if not cc3d:                       # a clone without the shared conformance data: skip, not IndexError
        pytest.skip(f"conformance scene not found at {d}")
    return cc3d[0]


@pytest.fixture
def specialised_kernels(monkeypatch):
    """Simulations built in this test get the kernel specialised to their terms."""
    monkeypatch.setenv("CPM_KERNEL", "specialised")


def model_path(p: str) -> str:
    """A model of the checkout (``models/...``) or, written ``@<scene folder>/<file>``, of the shared
    conformance scenes (skipped with the reason when they are not there)."""
    if p.startswith("@"):
        f = CONFORMANCE / p[1:]
        if not f.exists():
            pytest.skip(f"conformance scene not found at {f}")
        return str(f)
    return str(ROOT / p)
