"""Shared fixtures.  Compiled kernels are cached on disk (numba cache=True under
``CPM_CACHE_DIR``) and loaded once per process, so tests share them."""
import os
from pathlib import Path

import pytest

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
