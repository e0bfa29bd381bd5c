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


def pytest_configure(config):
    """The whole suite (no test paths given, e.g. the README's ``python3 -m pytest -q``) runs on one
    pytest-xdist worker per core unless ``-n`` says otherwise (``-n 0``, or CPM_TEST_WORKERS=0: one
    process); a run of chosen files stays in one process (no worker start-up).  (The cold xdist run
    with 127 failures on 2026-12-21 was of bcc9e88, whose tree lacked the FPP and Chemotaxis facade
    modules deleted in babeb6d; at 24538a1 the xdist run had 9 failures, all real and fixed in 1e5c339.)"""
    if os.environ.get("CPM_TEST_WORKERS", "auto") != "auto":
        return
    if hasattr(config, "workerinput") or not _whole_suite(config) or not config.pluginmanager.hasplugin("xdist"):
        return
    if config.getoption("numprocesses", None) is not None or config.getoption("usepdb", False) \
            or config.getoption("collectonly", False):
        return
    n = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if n >= 2:
        config.option.numprocesses = n
        config.option.dist = "load"
        config.option.tx = ["popen"] * n


def pytest_sessionstart(session):
    """A whole-suite run (no test paths given) on a kernel cache without the generic kernels:
    compile them first, one process per kernel (``cpm warmup --queries --jobs 2``), so that the
    test processes (pytest-xdist workers, ``cpm run`` subprocesses) load them from the cache
    instead of each compiling them again.  Runs once, in the controller (xdist workers skip
    it); a narrower run compiles what it uses, as it goes."""
    import subprocess
    import sys
    import time
    cfg = session.config
    if hasattr(cfg, "workerinput") or not _whole_suite(cfg):
        return
    from cpm.cli.warmup import KERNELS, all_compiled
    if all_compiled(queries=True):
        return
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "cpm.cli", "warmup", "--queries", "--jobs", str(len(KERNELS))],
                       cwd=ROOT, capture_output=True, text=True)
    tw = cfg.pluginmanager.get_plugin("terminalreporter")
    each = "; ".join(ln.split("] ", 1)[-1] for ln in p.stderr.splitlines() if ln.startswith("[#"))
    msg = (f"cpm: compiled the {len(KERNELS)} generic kernels for the tests in {time.perf_counter() - t0:.0f} s"
           f" ({each})" if p.returncode == 0 else f"cpm: compiling the generic kernels failed:\n{p.stderr[-3000:]}")
    if tw is not None:
        tw.write_line(msg)
    else:
        print(msg)


def _whole_suite(cfg) -> bool:
    """No test paths on the command line (pytest's testpaths), or only the tests folder/root."""
    if getattr(cfg, "args_source", None) == pytest.Config.ArgsSource.TESTPATHS:
        return True
    return all(Path(a).resolve() in (ROOT, ROOT / "tests") for a in cfg.args)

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
